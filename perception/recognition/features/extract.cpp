// Feature extraction over many depth maps (extract.h).
#include "perception/recognition/features/extract.h"

#include <algorithm>
#include <numeric>
#include <random>

#include "cell/error.h"

namespace cb::perception::recognition {

Eigen::MatrixXf CollectDescriptors(const std::vector<FeatureInput>& inputs,
                                   const FeatureOptions& options, int max_total, uint64_t seed,
                                   FeatureSet set, const FindddOptions& finddd) {
  std::string why;
  if (!options.IsValid(&why)) throw Error(why);
  std::vector<Eigen::MatrixXf> parts;
  Eigen::Index total = 0;
  for (const FeatureInput& in : inputs) {
    SurfaceOptions so = options.surface;
    so.stop_after = set == FeatureSet::kLstb ? SurfaceStage::kRidges : SurfaceStage::kMetric;
    SurfaceMaps maps;
    try {
      maps = ComputeSurfaceMaps(in.load(), so);
    } catch (const Error& e) {
      throw Error(in.name + ": " + e.what());
    }
    parts.push_back(set == FeatureSet::kLstb ? BspDescriptors(maps, options.bsp)
                                             : FindddDescriptors(maps, finddd));
    // A map without descriptors (no ridge, e.g. a garment lying flat) adds nothing; counting
    // the previous map's rows again here left rows of `all` unset (garbage descriptors).
    if (parts.back().rows() == 0) parts.pop_back();
    else total += parts.back().rows();
  }
  std::vector<Eigen::Index> idx(static_cast<size_t>(total));
  std::iota(idx.begin(), idx.end(), Eigen::Index{0});
  if (max_total >= 0 && total > max_total) {
    std::mt19937_64 rng(seed);
    for (Eigen::Index i = 0; i < max_total; ++i) {
      std::uniform_int_distribution<Eigen::Index> pick(i, total - 1);
      std::swap(idx[static_cast<size_t>(i)], idx[static_cast<size_t>(pick(rng))]);
    }
    idx.resize(static_cast<size_t>(max_total));
    std::sort(idx.begin(), idx.end());
  }
  const Eigen::Index dim = parts.empty() ? 0 : parts[0].cols();
  Eigen::MatrixXf all(total, dim);
  Eigen::Index at = 0;
  for (const Eigen::MatrixXf& p : parts) {
    all.middleRows(at, p.rows()) = p;
    at += p.rows();
  }
  Eigen::MatrixXf out(static_cast<Eigen::Index>(idx.size()), dim);
  for (size_t i = 0; i < idx.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = all.row(idx[i]);
  return out;
}

FeatureTable ExtractFeatureTable(const std::vector<FeatureInput>& inputs, const Codebook& codebook,
                                 const FeatureOptions& options, const FeatureProgress& progress,
                                 FeatureSet set, const FindddOptions& finddd) {
  FeatureTable t;
  t.layout = set == FeatureSet::kLstb ? FeatureLayout::Lstb() : FindddLayout();
  t.values.resize(static_cast<Eigen::Index>(inputs.size()), t.layout.Dimension());
  for (size_t i = 0; i < inputs.size(); ++i) {
    const FeatureInput& in = inputs[i];
    FeatureVector v;
    try {
      if (set == FeatureSet::kLstb) {
        v = ComputeFeatures(in.load(), codebook, options);
      } else {
        SurfaceOptions so = options.surface;
        so.stop_after = SurfaceStage::kMetric;
        v = ComputeFindddFeatures(ComputeSurfaceMaps(in.load(), so), codebook, finddd);
      }
    } catch (const Error& e) {
      throw Error(in.name + ": " + e.what());
    }
    t.items.push_back(in.item);
    t.categories.push_back(in.category);
    t.configurations.push_back(in.configuration);
    t.values.row(static_cast<Eigen::Index>(i)) = v.values.transpose();
    if (progress) progress(static_cast<int>(i), static_cast<int>(inputs.size()), in, v);
  }
  return t;
}

std::vector<FeatureInput> LoadDatasetInputs(const std::string& dir) {
  std::vector<FeatureInput> out;
  for (const DatasetSample& s : ListDataset(dir)) {
    FeatureInput in;
    in.load = [s] { return LoadDatasetFrame(s.depth_path, s.mask_path); };
    in.item = s.item;
    in.category = s.category;
    in.configuration = s.configuration;
    in.name = s.depth_path;
    out.push_back(std::move(in));
  }
  return out;
}

FeatureInput FrameInput(const Frame& frame, const std::string& name, int item, int category,
                        int configuration) {
  FeatureInput in;
  in.load = [frame] { return frame; };
  in.name = name;
  in.item = item;
  in.category = category;
  in.configuration = configuration;
  return in;
}

}  // namespace cb::perception::recognition
