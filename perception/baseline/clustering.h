#pragma once
// The clustering-based wrinkle baseline (thesis 3.4, Eq. 3.1, Alg. 1, Fig. 3.4):
//
//   depth --|d - d_c| box means at 5/10/20 px--> average --Gaussian--> feature D
//         --D > sigma_1--> wrinkle pixels --k-means (100 centres, on u, v)--> centres
//         --single-linkage merge while distance <= sigma_2 (35 px)--> wrinkles, largest first.
//
// Every wrinkle is returned as the shared cb::perception::Wrinkle, measured metrically through
// the camera so that the score (which a policy reads) is defined as for the geometry method.
// These measures are the baseline's own and not comparable with the geometry method's triplet
// measures (its height is a peak amplitude, ~2.5x a triplet height on a Gaussian ridge), so the
// local flatness does not read them: ParseFrame measures it with the geometry parser for both
// methods (flatness.h).
//   length  = 3D distance between the Alg. 1 end points (back-projected with their depth),
//   height  = 95th percentile of |d - d_c| over the wrinkle's pixels (a robust peak of the same
//             deviation the detector thresholds),
//   width   = metric area of the wrinkle's pixels / length,
//   score   = ln(max(1, length_mm x height_mm)) (the thesis's local-flatness score, 3.7.2),
//   volume  = length x width x height (Eq. 4.6 with the cluster as a single "triplet"; not the
//             local flatness, which needs real triplets),
//   flattening_distance = (arc length - chord) of the depth profile across the wrinkle through
//             its centre, x Coeff_spring (Eq. 4.7 with one cross-section).
// No triplets are produced (the baseline has none: thesis 3.4).

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "cell/frame.h"
#include "perception/types.h"

namespace cb::perception {

/// Options of the clustering baseline. Pixel sizes are those of the thesis's 640 x 480 maps.
struct ClusteringOptions {
  /// Square patch sizes [px] of the absolute mean deviation (thesis Fig. 3.4 b-d).
  std::array<int, 3> patch_sizes{5, 10, 20};
  /// Sigma [px] of the Gaussian smoothing of the merged map (Fig. 3.4 e; the thesis gives no
  /// value: 2 px keeps the 5 px patch's detail).
  double smoothing_sigma_px = 2.0;
  /// sigma_1 [m]: wrinkle-pixel threshold on the feature. The thesis uses 0.5 of its simulator
  /// units on noise-free maps: 0.5 kThesisUnit = 0.53 mm on the 0.5 x 0.4 m benchmark cloth (1
  /// unit = its diagonal / 600). This default is for the noise-free simulated camera; a real
  /// sensor should use ForDepthNoise(its sigma_z).
  double sigma1 = 0.5 * kThesisUnit;
  /// N_c: number of k-means centres (thesis Fig. 3.4, Alg. 1).
  int num_centres = 100;
  /// sigma_2 [px]: hierarchical clustering stops above this centre distance (Fig. 3.4).
  double sigma2_px = 35.0;
  /// Lloyd iterations cap (deterministic run time; k-means++ seeding converges in a few).
  int kmeans_max_iterations = 20;
  /// At most this many wrinkle pixels (an even stride over them) fit the k-means centres; every
  /// pixel is then assigned to its nearest centre. Keeps the baseline within 30 ms at VGA.
  int kmeans_max_samples = 4000;
  /// Seed of the k-means++ seeding (std::mt19937_64).
  uint64_t seed = 1;
  /// Wrinkles with fewer pixels are dropped (noise specks; 0.5% of a 100 x 100 px cloth).
  int min_wrinkle_pixels = 50;
  /// Fit d_c as an affine plane (see reference_plane.h) instead of the thesis's mean depth.
  bool fit_reference_plane = true;
  /// Coeff_spring of Eq. 4.7 (thesis 4.5.2: 1.10).
  double coeff_spring = 1.10;

  /// Options for a depth sensor whose depth error has standard deviation `sigma_z` [m]:
  /// sigma1 = 0.5 kThesisUnit + 2 sigma_z, the rest the defaults. Derivation: on a flat cloth
  /// the feature is a local mean of |d - d_c| = |e|, the depth error. White noise is averaged
  /// to its mean sqrt(2 / pi) sigma_z = 0.8 sigma_z (the 5 x 5 patch leaves a spread of
  /// 0.6 sigma_z / 5 = 0.12 sigma_z); error correlated over a patch (a Kinect's disparity
  /// terraces, steps of ~2 sigma_z, and its low-frequency bias) is not averaged, and |e| stays
  /// below 2 sigma_z for 95 % of a Gaussian error and always for a quantisation of step 2
  /// sigma_z (|e| <= sigma_z). So 2 sigma_z bounds the noise's own feature, and the thesis's
  /// 0.5 units is kept as the margin above it. sigma_z = 0 (the simulated camera) gives the
  /// thesis's 0.53 mm; a Kinect at 1.2 m (sigma_z = 1.4e-3 z^2 = 2 mm) 4.5 mm.
  static ClusteringOptions ForDepthNoise(double sigma_z);
  /// True when every option is in range; otherwise says which one in `why`.
  bool IsValid(std::string* why) const;
};

/// Intermediate maps and clusters of one run (for pictures like thesis Fig. 3.4 and for tests).
struct ClusteringDebug {
  std::array<cv::Mat, 3> amd;  ///< CV_32F absolute mean deviation [m] per patch size (b-d)
  cv::Mat feature;             ///< CV_32F averaged and smoothed feature D [m] (e)
  cv::Mat wrinkle_pixels;      ///< CV_8U 255 where D > sigma_1 inside the cloth (f)
  std::vector<Eigen::Vector2d> centres;  ///< k-means centres [px] (g)
  std::vector<int> centre_wrinkle;  ///< per centre: index into the result, -1 if dropped
  cv::Mat labels;              ///< CV_32S per pixel: index into the result, -1 elsewhere (h)
};

/// Runs the baseline on `frame` (cloth = mask and finite depth; an empty mask means every
/// pixel with depth). Returns the wrinkles sorted by pixel count, largest (Alg. 1's output)
/// first; empty when there is no cloth or no pixel above sigma_1. Throws cb::Error when the
/// options or the frame are invalid.
std::vector<Wrinkle> DetectWrinklesClustering(const Frame& frame, const ClusteringOptions& options,
                                              ClusteringDebug* debug = nullptr);

/// The cloth support used by every perception stage: mask (or everything when empty) and
/// finite, positive depth. CV_8U 255 / 0.
cv::Mat ClothSupport(const Frame& frame);

}  // namespace cb::perception
