#pragma once
// Feature extraction over the clothes dataset or single depth maps, as `clothbench recognition
// features` runs it (apps/clothbench/recognition_commands.cpp): collect BSP descriptors, train
// or load the codebook, compute the L-S-T-B vector of each capture, write a feature file.

#include <functional>
#include <string>
#include <vector>

#include "perception/recognition/features/dataset.h"
#include "perception/recognition/features/feature_file.h"
#include "perception/recognition/features/features.h"
#include "perception/recognition/features/finddd.h"

namespace cb::perception::recognition {

/// One depth map to extract features from, loaded when needed (a dataset of 16 MP maps does not
/// fit in memory at once).
struct FeatureInput {
  std::function<Frame()> load;  ///< reads the frame (throws cb::Error naming its files)
  int item = 0, category = 0, configuration = 0;
  std::string name;  ///< for messages (the depth file)
};

/// Called after each input with (index, count, input, its features); may be empty.
using FeatureProgress =
    std::function<void(int, int, const FeatureInput&, const FeatureVector&)>;

/// Which feature vector to extract.
enum class FeatureSet {
  kLstb,    ///< LBP + SI + TSD + BSP/LLC, 539 dims (thesis 5.3)
  kFinddd,  ///< FINDDD + bag of features, 512 dims (thesis 5.4.2 baseline)
};

/// The local descriptors of the inputs (BSP for kLstb, FINDDD for kFinddd; options.surface chain
/// on each), at most `max_total` of them sampled without replacement (seeded): the training set
/// of the codebook (thesis 5.4.2: 10^5).
Eigen::MatrixXf CollectDescriptors(const std::vector<FeatureInput>& inputs,
                                   const FeatureOptions& options, int max_total, uint64_t seed,
                                   FeatureSet set = FeatureSet::kLstb,
                                   const FindddOptions& finddd = {});

/// The feature table of the inputs (layout Lstb or FindddLayout). Throws cb::Error naming the
/// input whose frame is malformed.
FeatureTable ExtractFeatureTable(const std::vector<FeatureInput>& inputs, const Codebook& codebook,
                                 const FeatureOptions& options, const FeatureProgress& progress = {},
                                 FeatureSet set = FeatureSet::kLstb,
                                 const FindddOptions& finddd = {});

/// The inputs of a dataset directory (ListDataset; each loads with LoadDatasetFrame).
std::vector<FeatureInput> LoadDatasetInputs(const std::string& dir);

}  // namespace cb::perception::recognition

namespace cb::perception::recognition {
/// An input holding an already loaded frame.
FeatureInput FrameInput(const Frame& frame, const std::string& name, int item = 0,
                        int category = 0, int configuration = 0);
}  // namespace cb::perception::recognition
