#pragma once
// Flatness of the visible cloth (thesis 3.7.2), from either perception method.
//
// Global instability: surface normals of the back-projected, lightly smoothed depth are turned
// into inclination and azimuth about the cloth's mean normal; in square windows tiling the image
// the entropy of the two-dimensional (inclination, azimuth) histogram is taken (Ramisa et al.
// 2012, "wrinkledness"), and the entropies are averaged over the windows on the cloth, weighted
// by their normal counts. 0 for a plane.
//
//   inclination bins of 10 deg: [0,10) is one "cap" bin (azimuth is undefined for a normal along
//   the axis, and noise would otherwise spread a flat cloth over every azimuth bin), then
//   [10,20) ... [80,90], each split into 8 azimuth sectors of 45 deg: 1 + 8 x 8 = 65 bins, so
//   the entropy lies in [0, ln 65 = 4.17] nats.
//
// Local score: the score of the largest-scoring wrinkle (Wrinkle::score, ln(length_mm x
// height_mm)), as the thesis uses the largest wrinkle's score; a cloth without wrinkles has the
// calibration's flat value.
// Both are mapped linearly to 100 % (flat calibration value or better) .. 0 % (worst value),
// clamped. Coverage = visible cloth area / flat-cloth area, areas through the camera.

#include <string>
#include <vector>

#include "cell/frame.h"
#include "perception/types.h"

namespace cb::perception {

/// Options of the global flatness measure. Lengths are metric and turned into pixels with the
/// pixel pitch at the cloth's median depth, so the measure does not change with resolution.
struct FlatnessOptions {
  /// [m] side of the square entropy windows (Ramisa et al. 2012 use local neighbourhoods; 2 cm
  /// holds a few normals across a 1-2 cm wide wrinkle flank: 11 px at VGA from 1 m).
  double window = 0.02;
  /// [m] Gaussian sigma of the depth smoothing before normals. Real depth sensors need it: the
  /// three CTU Kinect maps (garments spread flat, 1.0-1.3 m) give 1.4-1.7 nats with 3 mm
  /// (disparity steps of 3-4 mm and sigma 1.5-3 mm noise dominate the normals), 0.15-0.3 nats
  /// with 10 mm. A 1 cm sigma still leaves a 1 cm x 6 cm wrinkle's flanks steeper than the cap.
  double smoothing_sigma = 0.01;
  /// [m] half baseline of the central differences giving the tangents (3 px at VGA from 1 m).
  double normal_step = 0.005;
  /// [rad] inclination bin width; the first bin is the azimuth-free cap (see above).
  double inclination_bin = 10.0 * 3.14159265358979323846 / 180.0;
  /// Azimuth sectors per inclination ring (45 deg each).
  int azimuth_bins = 8;
  /// A window counts when at least this fraction of its pixels has a normal.
  double min_window_fill = 0.5;

  /// True when every option is in range; otherwise says which one in `why`.
  bool IsValid(std::string* why) const;
};

/// Calibration constants of the 0-100 % scales (thesis 3.7.2: a flat cloth is 100 %, the worst
/// state seen in 20 grasp-and-drops is 0 %), and the flat cloth's area for coverage.
struct FlatnessCalibration {
  double global_flat = 0.0;    ///< instability of a flat cloth [nats]
  double global_worst = 0.0;   ///< worst instability over the calibration drops [nats]
  double local_flat = 0.0;     ///< score of the flat cloth (no wrinkle: this value)
  double local_worst = 0.0;    ///< largest score over the calibration drops
  double flat_area = 0.0;      ///< [m^2] visible area of the flat cloth (0 = coverage unknown)
  bool provisional = true;     ///< true unless measured in the simulator
  std::string source;          ///< how the constants were made (free text)

  /// True when worst > flat for both scales and the area is >= 0.
  bool IsValid(std::string* why) const;
};

/// The committed constants (identical to results/calibration/flatness.yaml; a test checks).
FlatnessCalibration DefaultFlatnessCalibration();
/// Reads a calibration YAML (OpenCV FileStorage). Throws cb::Error naming the file and field.
FlatnessCalibration ReadFlatnessCalibration(const std::string& path);
/// Writes a calibration YAML. Throws cb::Error naming the file when it cannot be written.
void WriteFlatnessCalibration(const std::string& path, const FlatnessCalibration& calibration);

/// Every flatness figure of one frame. NaN where undefined (no cloth, no window).
struct Flatness {
  double global_instability = 0;  ///< mean window entropy [nats]
  double global_percent = 0;      ///< 100 % flat .. 0 % worst
  double local_score = 0;         ///< largest wrinkle's score (calibration flat value if none)
  double local_percent = 0;       ///< 100 % flat .. 0 % worst
  double visible_area = 0;        ///< [m^2] cloth area seen by the camera
  double coverage = 0;            ///< visible_area / calibration flat_area (NaN if unknown)
  int windows = 0;                ///< windows that entered the global mean
  int cloth_pixels = 0;           ///< pixels of the cloth support

  /// One line: "global 97.1 % (0.12 nats), local 100.0 % (score 0.00), coverage 99.0 %".
  std::string Summary() const;
};

/// Global instability [nats] of the frame's cloth; NaN without any usable window. When
/// `window_entropy` is given it receives a CV_32F map (per window, NaN outside) for pictures;
/// `windows` receives the number of windows averaged.
double GlobalInstability(const Frame& frame, const FlatnessOptions& options,
                         cv::Mat* window_entropy = nullptr, int* windows = nullptr);
/// Visible cloth area [m^2]: sum of pixel footprints z^2 / (fx fy) over the cloth support (the
/// area projected on a plane perpendicular to the optical axis: the table for an overhead camera).
double VisibleArea(const Frame& frame);
/// Global, local and coverage figures. Throws cb::Error on invalid frame, options or calibration.
Flatness ComputeFlatness(const Frame& frame, const std::vector<Wrinkle>& wrinkles,
                         const FlatnessCalibration& calibration,
                         const FlatnessOptions& options = {});
/// Linear map of `value` to 100 (at `flat` or better) .. 0 (at `worst` or worse); NaN stays NaN.
double ToPercent(double value, double flat, double worst);

}  // namespace cb::perception
