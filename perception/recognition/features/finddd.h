#pragma once
// The FINDDD + bag-of-features baseline of thesis 5.4.2 (Ramisa et al., "FINDDD: a fast 3D
// descriptor to characterize textiles for robot manipulation", IROS 2013): dense descriptors of
// surface-normal orientation histograms over a square region split into 4 x 4 cells, computed
// with one integral image per orientation bin, hard-assigned to a K = 512 k-means codebook.
//
// Parameters from the thesis (5.4.2): 13 orientation bins, region 43 px (Xtion VGA) or 85 px
// (16 MP stereo head), 512 codewords. The bin layout and the soft vote are this implementation's
// (documented in docs/recognition.md); the thesis does not give them.

#include <Eigen/Core>
#include <string>

#include "perception/recognition/features/features.h"
#include "perception/surface/surface_maps.h"

namespace cb::perception::recognition {

/// Options of the FINDDD descriptor.
struct FindddOptions {
  int bins = 13;      ///< orientation bins (thesis 5.4.2); only 13 is supported (fixed layout)
  int region = 43;    ///< [px] side of the described square (thesis 5.4.2: 43 VGA, 85 16 MP)
  int cells = 4;      ///< cells per side (4 x 4, as SIFT-like descriptors)
  int stride = 0;     ///< [px] grid step of the dense sampling; 0 = region / 2
  bool IsValid(std::string* why) const;
};

/// The 13 unit bin directions (camera frame, z towards the camera): the pole, 4 at 30 degrees
/// from it and 8 at 60 degrees, evenly spread in azimuth.
const Eigen::Matrix<double, 13, 3>& FindddBinDirections();

/// The 13 vote weights of a unit normal: 1 - angle / 45 degrees for the bins nearer than 45
/// degrees, normalised to sum 1 (the nearest bin alone when none is that near).
Eigen::Matrix<double, 13, 1> FindddVotes(const Eigen::Vector3d& normal);

/// N x (cells^2 * 13) descriptors on a grid of step `stride` over the regions lying wholly in the
/// image whose every pixel is valid; normals n = (-h_x, -h_y, 1) / |.| from maps.fx, maps.fy.
/// Each cell's 13 sums are concatenated (row-major cells) and the descriptor L2-normalised.
Eigen::MatrixXf FindddDescriptors(const SurfaceMaps& maps, const FindddOptions& options);

/// Bag of features: the histogram of nearest codewords of the rows of `descriptors`,
/// L2-normalised (all zero without descriptors). Throws cb::Error on a dimension mismatch.
Eigen::VectorXd BagOfFeatures(const Eigen::MatrixXf& descriptors, const Codebook& codebook);

/// The layout of the baseline's feature vector: "finddd:512".
FeatureLayout FindddLayout();

/// The FINDDD + BoF vector (512 dims, block "finddd") of `maps` with a K = 512 codebook of
/// cells^2 * 13-dimensional words (throws cb::Error otherwise). Zero without descriptors.
FeatureVector ComputeFindddFeatures(const SurfaceMaps& maps, const Codebook& codebook,
                                    const FindddOptions& options = {});

}  // namespace cb::perception::recognition
