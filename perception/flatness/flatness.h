#pragma once
// Flatness of the visible cloth (thesis 3.7.2), from either perception method.
//
// Global instability: surface normals of the back-projected depth (smoothed only as much as the
// sensor's noise needs, FlatnessOptions::ForDepthNoise) are turned into inclination and azimuth
// about the cloth's mean normal; in square windows tiling the image the entropy (natural log,
// nats) of the two-dimensional (inclination, azimuth) histogram is taken (Ramisa et al. 2012,
// "wrinkledness"), and the entropies are averaged over the windows on the cloth, weighted by
// their normal counts. 0 for a plane.
//
//   inclination: an azimuth-free cap [0, cap) (azimuth is undefined for a normal along the
//   axis, and noise would otherwise spread a flat cloth over every azimuth bin), then rings of
//   `inclination_bin` up to 90 deg, each split into `azimuth_bins` sectors. With the defaults
//   (cap 5 deg, rings of 5 deg, 8 sectors of 45 deg) there are 1 + 17 x 8 = 137 bins, so the
//   entropy lies in [0, ln 137 = 4.92] nats.
//
// Local flatness (thesis 3.7.2: "the score of the current largest wrinkle (calculated by Eq.
// 4.6)"): the Eq. 4.6 volume of the largest wrinkle, volume_w = l_r x mean over its triplets of
// w_t h_t, on a log scale, ln(volume / 1 mm^3). Eq. 4.6 needs triplets, so only the geometry
// parser's wrinkles carry it; ParseFrame runs the geometry wrinkle extraction for this figure
// whichever method drives the policy, so both methods' local flatness is one measure. Anchors
// (docs/perception.md, "Local flatness"): 100 % at ln(smallest volume the detector admits) =
// ln(min length x min width x min height) (MinimumDetectableVolume in wrinkles.h; no wrinkle
// reads 100 % too), 0 % at the calibration's local_worst.
// Both global and local are mapped linearly to 100 % (flat value or better) .. 0 % (worst
// value), clamped. Coverage = visible cloth area / flat-cloth area, areas through the camera.

#include <string>
#include <vector>

#include "cell/frame.h"
#include "perception/types.h"

namespace cb::perception {

/// Options of the global flatness measure. Lengths are metric and turned into pixels with the
/// pixel pitch at the cloth's median depth, so the measure does not change with resolution.
/// The defaults are ForDepthNoise(0): the benchmark's simulated camera, whose depth is exact to
/// ~1e-6 relative (docs/rendering.md). A real sensor should use ForDepthNoise(its sigma_z).
struct FlatnessOptions {
  /// [m] side of the square entropy windows (Ramisa et al. 2012 use local neighbourhoods; 2 cm
  /// holds a few normals across a 1-2 cm wide wrinkle flank: 11 px at VGA from 1 m).
  double window = 0.02;
  /// [m] Gaussian sigma of the depth smoothing before normals (0 = none). See ForDepthNoise.
  double smoothing_sigma = 0.0;
  /// [m] half baseline of the central differences giving the tangents. See ForDepthNoise.
  double normal_step = 0.002;
  /// [rad] half-angle of the azimuth-free cap: normals closer than this to the cloth's mean
  /// normal count as flat, whatever their azimuth. See ForDepthNoise.
  double cap = 5.0 * 3.14159265358979323846 / 180.0;
  /// [rad] width of the inclination rings beyond the cap.
  double inclination_bin = 5.0 * 3.14159265358979323846 / 180.0;
  /// Azimuth sectors per inclination ring (45 deg each).
  int azimuth_bins = 8;
  /// A window counts when at least this fraction of its pixels has a normal.
  double min_window_fill = 0.5;

  /// Options for a depth sensor whose depth error has standard deviation `sigma_z` [m] (0 for
  /// the noise-free simulated camera). The derivation (docs/perception.md, "Global flatness"):
  ///   - The smallest wrinkle the measure must see is a ridge of amplitude A = 2 mm and sigma
  ///     s = 10 mm (the thesis halts at wrinkles ~0.5 cm; ours must still rank 2 mm ones). Its
  ///     steepest slope is A/s e^{-1/2} = 0.121 (6.9 deg). Cap and rings are 5 deg, so that
  ///     ridge leaves the cap and the ridges of 2, 5, 10, 20 mm (steepest 6.9, 16.9, 31.2, 50.5
  ///     deg) fill 1, 3, 6, 10 rings.
  ///   - Noise must stay in the cap. Model the depth error, conservatively, as steps of 2 sigma_z
  ///     (a Kinect's disparity step is about 2 sigma_z, Khoshelham & Elberink 2012; for white
  ///     noise it bounds neighbour differences at 1.4 sigma and gives no credit for averaging).
  ///     A step H smoothed by a Gaussian of sigma_s has its steepest slope H / (sqrt(2 pi)
  ///     sigma_s), and central differences average that slope, so the tilt it causes is at most
  ///     2 sigma_z / (sqrt(2 pi) sigma_s). Keeping it below tan(cap) gives
  ///     sigma_s = 2 sigma_z / (sqrt(2 pi) tan 5 deg) = 9.1 sigma_z.
  ///   - Smoothing also lowers a wrinkle's slope: a ridge of sigma s becomes one of
  ///     sqrt(s^2 + sigma_s^2), its steepest slope scaled by s^2 / (s^2 + sigma_s^2). Beyond
  ///     sigma_s = 10 mm the smallest wrinkle (s = 10 mm) would lose more than half of it, so
  ///     sigma_s stops there and the cap widens instead to atan(2 sigma_z / (sqrt(2 pi) 1 cm)):
  ///     a Kinect at 1.2-1.3 m (sigma_z = 1.4e-3 z^2 = 2.0-2.4 mm) gets 1 cm and a 9.1-10.8
  ///     deg cap.
  ///   - normal_step = max(2 mm, sigma_s / 2): central differences over +-d read the steepest
  ///     slope of a Gaussian profile of sigma s' low by d^2 / (3 s'^2) (Taylor), so d = sigma_s / 2
  ///     (s' >= sigma_s) loses at most 8 %; 2 mm (about one pixel of the benchmark camera, 1.8 mm
  ///     at 1 m) loses 1.3 % of the unsmoothed smallest wrinkle and is the finest the sampling
  ///     gives. The noise-free camera (depth exact to ~1e-6 m) needs no smoothing at all.
  static FlatnessOptions ForDepthNoise(double sigma_z);

  /// True when every option is in range; otherwise says which one in `why`.
  bool IsValid(std::string* why) const;
};

/// Calibration constants of the 0-100 % scales (thesis 3.7.2: a flat cloth is 100 %, the worst
/// state seen in 20 grasp-and-drops is 0 %), and the flat cloth's area for coverage.
struct FlatnessCalibration {
  double global_flat = 0.0;    ///< instability of a flat cloth [nats]
  double global_worst = 0.0;   ///< worst instability over the calibration drops [nats]
  /// 100 % anchor of the local scale: ln(MinimumDetectableVolume [mm^3]) of the geometry
  /// parser's options (derived, not measured: ln(20 x 10 x 2) = ln 400 = 5.99 by default).
  double local_flat = 0.0;
  /// 0 % anchor: the largest ln(Eq. 4.6 volume [mm^3]) over the calibration drops.
  double local_worst = 0.0;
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
  /// [m^3] thesis Eq. 4.6 volume of the largest wrinkle with triplets (the geometry parser's):
  /// length x mean over its triplets of width x height; 0 when there is none.
  double local_volume = 0;
  /// ln(local_volume / 1 mm^3), or the calibration's local_flat when that is larger (no
  /// wrinkle, or one below the smallest admitted volume): the value the local percent maps.
  double local_log_volume = 0;
  /// The same value as local_log_volume, under its former name (benchmarks/episode records it
  /// as local_flatness_raw). It is no longer the Eq. 3.9 score of a wrinkle.
  double local_score = 0;
  double local_percent = 0;       ///< 100 % flat .. 0 % worst
  double visible_area = 0;        ///< [m^2] cloth area seen by the camera
  double coverage = 0;            ///< visible_area / calibration flat_area (NaN if unknown)
  int windows = 0;                ///< windows that entered the global mean
  int cloth_pixels = 0;           ///< pixels of the cloth support

  /// One line: "global 97.1 % (0.12 nats), local 100.0 % (Eq. 4.6 volume 0 mm^3), coverage
  /// 99.0 %".
  std::string Summary() const;
};

/// Thesis Eq. 4.6: volume_w = l_r x (sum over triplets of w_t h_t) / N_t [m^3]; 0 without
/// triplets (the clustering baseline's wrinkles have none). For a geometry wrinkle this equals
/// Wrinkle::volume as MeasureWrinkle sets it.
double Eq46Volume(const Wrinkle& wrinkle);

/// Global instability [nats] of the frame's cloth; NaN without any usable window. When
/// `window_entropy` is given it receives a CV_32F map (per window, NaN outside) for pictures;
/// `windows` receives the number of windows averaged.
double GlobalInstability(const Frame& frame, const FlatnessOptions& options,
                         cv::Mat* window_entropy = nullptr, int* windows = nullptr);
/// Visible cloth area [m^2]: sum of pixel footprints z^2 / (fx fy) over the cloth support (the
/// area projected on a plane perpendicular to the optical axis: the table for an overhead camera).
double VisibleArea(const Frame& frame);
/// Global, local and coverage figures. The local figure is the largest Eq46Volume over
/// `wrinkles`: pass the geometry parser's wrinkles (ParseFrame does, for either method);
/// wrinkles without triplets count as none. Throws cb::Error on invalid frame, options or
/// calibration.
Flatness ComputeFlatness(const Frame& frame, const std::vector<Wrinkle>& wrinkles,
                         const FlatnessCalibration& calibration,
                         const FlatnessOptions& options = {});
/// Linear map of `value` to 100 (at `flat` or better) .. 0 (at `worst` or worse); NaN stays NaN.
double ToPercent(double value, double flat, double worst);

}  // namespace cb::perception
