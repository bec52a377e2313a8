#pragma once
// Clothing-recognition features of thesis 5.3.3-5.3.4 (docs/recognition.md, "Features"), computed
// on the surface maps of perception/surface (B-spline fit, curvatures, shape index, ridges,
// wrinkle contours are reused, not recomputed):
//
//   SI   9   histogram of the nine shape-index types over the cloth (Eq. 5.1), L2
//   LBP  174 uniform LBP (VLFeat's 58-bin mapping) on a 3-level Gaussian pyramid of the depth, L2
//   TSD  100 10 x 10 histogram of (ridge-to-contour distance, height difference) (Eq. 5.2-5.3), L2
//   BSP  256 5 x 5 B-spline control points of 21 x 21 patches on ridge pixels (Eq. 5.4-5.6),
//            LLC-coded (Eq. 5.7-5.8, k = 5) against a K = 256 codebook, sum-pooled (Eq. 5.9), L2
//
// The fused L-S-T-B vector (539 dims) is FeatureLayout::Lstb(). Units: depth in metres inside;
// TSD heights and BSP control points in millimetres (the thesis's units for them).

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "cell/frame.h"
#include "perception/surface/surface.h"
#include "perception/surface/surface_maps.h"

namespace cb::perception::recognition {

// ---------------------------------------------------------------------------------------------
// Shape-index histogram (thesis 5.3.3, Eq. 5.1).

/// Counts of the nine shape types (cup .. cap, ShapeType order) of maps.shape_type over
/// maps.valid, i.e. of the majority-filtered types of the B-spline-fitted surface (thesis 5.3.3);
/// planar pixels (ShapeType::kNone) are not counted.
Eigen::VectorXd ShapeIndexCounts(const SurfaceMaps& maps);
/// ShapeIndexCounts, L2-normalised (all zero when no pixel is curved).
Eigen::VectorXd ShapeIndexHistogram(const SurfaceMaps& maps);

// ---------------------------------------------------------------------------------------------
// Local binary patterns (thesis 5.3.3, Fig. 5.4; VLFeat vl_lbp, uniform mapping).

/// Number of LBP bins per scale: 56 uniform patterns with one or more but not all neighbours
/// brighter (8 rotations x 1..7 ones), bin 56 for the flat patterns 0x00 / 0xff, bin 57 for every
/// non-uniform pattern (VLFeat's VlLbpUniform, dimension 58).
constexpr int kLbpBins = 58;

/// The 8-bit pattern -> bin table of VLFeat's uniform mapping (non-transposed).
const std::vector<uint8_t>& LbpUniformMapping();

/// Per-pixel bin (0..57) of CV_32F `image`: bit k is set when the k-th neighbour (E, SE, S, SW,
/// W, NW, N, NE; image rows down) is strictly greater than the centre (VLFeat's order). Border
/// pixels, which lack a neighbour, get 255. Throws cb::Error unless CV_32FC1.
cv::Mat LbpCodes(const cv::Mat& image);

/// Options of the multi-scale LBP histogram.
struct LbpOptions {
  int levels = 3;         ///< pyramid levels (thesis 5.3.3: triple-layer)
  double sigma = 0.375;   ///< [px] Gaussian smoothing before each sub-division (thesis 5.3.3)
  int factor = 2;         ///< sub-division factor (thesis 5.3.3)
  bool IsValid(std::string* why) const;
};

/// levels x 58 histogram: per level the LBP bins of the pixels whose 3 x 3 neighbourhood lies in
/// `valid` (sub-sampled with the level), each level L2-normalised and the whole vector divided by
/// sqrt(levels) so it has unit L2 norm too. `depth` CV_32F finite (e.g. SurfaceMaps::depth).
Eigen::VectorXd LbpHistogram(const cv::Mat& depth, const cv::Mat& valid, const LbpOptions& options);

// ---------------------------------------------------------------------------------------------
// Topology spatial distances (thesis 5.3.3, Eq. 5.2-5.3).

/// Options of the TSD histogram (thesis 5.3.3 defaults).
struct TsdOptions {
  int bins = 10;                ///< per axis
  double range_min = 1.0;       ///< lower end of both axes' bins (px and mm)
  double range_max = 50.0;      ///< upper end of both axes' bins (px and mm)
  double min_width = 5.0;       ///< [px] ridge points nearer to a contour are dropped
  double max_width = 50.0;      ///< [px] ridge points farther from every contour are dropped
  bool IsValid(std::string* why) const;
};

/// One ridge point's TSD pair: Euclidean pixel distance to the nearest contour pixel (Eq. 5.2)
/// and the height difference h(ridge) - h(contour) [mm] of the smoothed surface (Eq. 5.3 with
/// h = -depth: positive when the ridge is nearer to the camera, i.e. on top).
struct TsdPoint {
  int u = 0, v = 0;
  double width_px = 0;
  double height_mm = 0;
};
/// The TSD pairs of every ridge pixel of `maps` (none when there is no contour pixel).
std::vector<TsdPoint> TsdPoints(const SurfaceMaps& maps);
/// bins x bins counts (row = width bin, column = height bin, flattened row-major) of the points
/// with width in [min_width, max_width]; heights outside the range go to the first/last bin.
Eigen::VectorXd TsdCounts(const std::vector<TsdPoint>& points, const TsdOptions& options);
/// The L2-normalised TSD histogram of `maps` (all zero when no ridge point qualifies).
Eigen::VectorXd TsdHistogram(const SurfaceMaps& maps, const TsdOptions& options);

// ---------------------------------------------------------------------------------------------
// B-spline patch descriptors (thesis 5.3.4, Eq. 5.4-5.6).

/// Options of the BSP descriptor.
struct BspOptions {
  int patch = 21;  ///< [px] side of the depth patch (odd), fitted by 5 x 5 control points
  int stride = 1;  ///< use every stride-th ridge pixel in raster order (1 = dense, thesis 5.3.4)
  bool IsValid(std::string* why) const;
};

/// N x 25 descriptors: for each ridge pixel whose patch lies inside the image and whose centre is
/// valid, the least-squares 5 x 5 control points (Eq. 5.6, cubic, knot vector [0 0 0 0 1 2 2 2 2],
/// separable: Omega = B+ P B+^T) of the patch of maps.depth in millimetres, mean removed, row-major.
Eigen::MatrixXf BspDescriptors(const SurfaceMaps& maps, const BspOptions& options);
/// The 25-d descriptor of one patch (CV_32F, patch x patch, metres).
Eigen::VectorXf BspDescriptor(const cv::Mat& patch_m);

// ---------------------------------------------------------------------------------------------
// Codebook (k-means) and LLC coding (thesis 5.3.4, Eq. 5.7-5.9; Wang et al. 2010).

/// A k-means codebook: K codewords of dimension D and their cluster sizes n_j on the training
/// descriptors (needed by the weights of Eq. 5.8).
struct Codebook {
  Eigen::MatrixXf words;   ///< K x D
  Eigen::VectorXd sizes;   ///< K, descriptors assigned to each cluster in training
  std::string kind = "bsp";  ///< which descriptor it codes ("bsp")

  int K() const { return static_cast<int>(words.rows()); }
  int D() const { return static_cast<int>(words.cols()); }
  /// Eq. 5.8: omega_j = 1 / (1 + exp(-sigma (n_j - n_mean))), n_mean = N / K.
  Eigen::VectorXd Weights(double sigma) const;

  /// Text file "clothbench-codebook 1", then "kind", "K", "D", "sizes ...", K rows of D values
  /// (%.9g). Throws cb::Error naming the file on I/O failure.
  void Save(const std::string& path) const;
  /// Reads a file written by Save; throws cb::Error naming the file and the problem (wrong magic
  /// or version, short or non-numeric data, non-finite values).
  static Codebook Load(const std::string& path);
};

/// Options of k-means (Lloyd with k-means++ seeding).
struct KMeansOptions {
  int K = 256;                 ///< codewords (thesis 5.4.2)
  int max_train = 100000;      ///< at most this many descriptors, sampled without replacement
  int iterations = 30;         ///< Lloyd iterations at most (stops when no assignment changes)
  uint64_t seed = 1;           ///< sampling and seeding (mt19937_64)
  bool IsValid(std::string* why) const;
};

/// Trains a codebook on the rows of `descriptors` (needs at least K rows). Deterministic for a
/// seed. Empty clusters are re-seeded with the point farthest from its centre.
Codebook TrainCodebook(const Eigen::MatrixXf& descriptors, const KMeansOptions& options);

/// Options of LLC coding.
struct LlcOptions {
  int k = 5;               ///< nearest codewords (thesis 5.3.4, footnote 2)
  double sigma = 0.5e-2;   ///< Eq. 5.8
  double beta = 1e-4;      ///< conditioning of the local covariance (Wang et al. 2010, Alg. 4.1)
  bool IsValid(std::string* why) const;
};

/// The LLC code of one descriptor (K values, k non-zero, summing to 1): the k codewords of least
/// weighted distance omega_j |x - b_j|^2 (Eq. 5.7's locality term), then the constrained least
/// squares min |x - c B|^2 s.t. sum c = 1 on them (Wang et al. 2010's approximation:
/// (C + beta tr(C) I) w = 1, C = (B_k - x)(B_k - x)^T, w / sum w). A descriptor equal to a
/// codeword gets that codeword alone (the exact minimiser of Eq. 5.7).
Eigen::VectorXd LlcCode(const Eigen::VectorXf& x, const Codebook& codebook,
                        const Eigen::VectorXd& weights, const LlcOptions& options);
/// Sum pooling (Eq. 5.9) of the LLC codes of the rows of `descriptors`, L2-normalised (all zero
/// when there are no descriptors). Throws cb::Error if the dimensions differ.
Eigen::VectorXd LlcSumPool(const Eigen::MatrixXf& descriptors, const Codebook& codebook,
                           const LlcOptions& options);

// ---------------------------------------------------------------------------------------------
// Fusion (thesis 5.4.2: L-S-T-B).

/// A named block of a feature vector.
struct FeatureBlock {
  std::string name;
  int dimension = 0;
};
/// The blocks of a feature vector in order.
struct FeatureLayout {
  std::vector<FeatureBlock> blocks;
  int Dimension() const;
  /// "lbp:174,si:9,tsd:100,bsp:256"
  std::string ToString() const;
  /// Parses ToString's form; throws cb::Error on a malformed string.
  static FeatureLayout Parse(const std::string& text);
  /// LBP 174, SI 9, TSD 100, BSP 256 = 539 (thesis 5.4.2).
  static FeatureLayout Lstb();
  bool operator==(const FeatureLayout& o) const;
};

/// Options of the whole feature extraction.
struct FeatureOptions {
  SurfaceOptions surface;  ///< the surface chain (perception/surface)
  LbpOptions lbp;
  TsdOptions tsd;
  BspOptions bsp;
  LlcOptions llc;
  bool IsValid(std::string* why) const;
};

/// Wall-clock time of each feature stage [ms].
struct FeatureTimings {
  double surface_ms = 0, si_ms = 0, lbp_ms = 0, tsd_ms = 0, bsp_ms = 0, llc_ms = 0, total_ms = 0;
  std::string Summary() const;
};

/// The features of one depth map.
struct FeatureVector {
  FeatureLayout layout;
  Eigen::VectorXd values;   ///< layout.Dimension() values, blocks in order
  int ridge_points = 0;     ///< ridge pixels of the surface maps
  int bsp_descriptors = 0;  ///< descriptors coded
  FeatureTimings timings;
  /// The values of block `name`; throws cb::Error if there is none.
  Eigen::VectorXd Block(const std::string& name) const;
};

/// Runs the surface chain on `frame` and computes the L-S-T-B vector with `codebook` (K must be
/// 256 and D 25 for the Lstb layout; throws cb::Error otherwise or on invalid options). A frame
/// without usable cloth gives all-zero blocks.
FeatureVector ComputeFeatures(const Frame& frame, const Codebook& codebook,
                              const FeatureOptions& options = {});
/// The same on surface maps already computed with options.surface.
FeatureVector ComputeFeatures(const SurfaceMaps& maps, const Codebook& codebook,
                              const FeatureOptions& options = {});

}  // namespace cb::perception::recognition
