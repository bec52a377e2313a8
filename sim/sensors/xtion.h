#pragma once
// An Xtion / Kinect-class structured-light depth sensor (thesis 2.2, 4.6.2): the ideal
// renderer's depth turned into what such a sensor reports. The noise is a pure function of a
// depth image, its camera and a seed, so it is tested without Bullet or OpenGL; XtionSensor
// wraps any DepthSensor with it. Every constant and its source: docs/sensors.md.
//
//   1. incidence angle theta per pixel, from normals estimated on the true depth
//   2. lateral noise (Nguyen, Izadi and Lovell 2012): each pixel's ray is displaced by
//      N(0, sigma_L(theta)) px; it changes only which surface a pixel sees (edges wobble),
//      never the depth of a pixel that stays on its own surface
//   3. missing data: at depth discontinuities (a band of `edge_band` px, and the projector's
//      shadow on the far side), at grazing incidence (theta > max_incidence), outside the range
//   4. axial noise (Nguyen et al. 2012): z + N(0, sigma_z(z, theta))
//   5. disparity quantisation (Khoshelham and Elberink 2012): d = f b / z rounded to
//      `disparity_step` px, z = f b / d

#include <cstdint>
#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "cell/cell.h"
#include "cell/depth_noise.h"

namespace cb::sim {

/// The sensor model's constants (docs/sensors.md has the source of each).
struct XtionOptions {
  // Nguyen, Izadi and Lovell 2012, Eq. for the axial noise:
  //   sigma_z(z, theta) = 0.0012 + 0.0019 (z - 0.4)^2 + 0.0001 / sqrt(z) theta^2 / (pi/2 - theta)^2
  double axial_offset = 0.0012;     ///< [m]
  double axial_quadratic = 0.0019;  ///< [1/m]
  double axial_reference = 0.4;     ///< [m]
  double axial_angle = 0.0001;      ///< [m^1.5] coefficient of the angle term
  // Nguyen et al. 2012, lateral noise: sigma_L(theta) = 0.8 + 0.035 theta / (pi/2 - theta) px
  double lateral_px = 0.8;          ///< [px]
  double lateral_angle = 0.035;     ///< [px]
  // Khoshelham and Elberink 2012: depth from a disparity in 1/8 px steps, baseline 7.5 cm.
  double baseline = 0.075;          ///< [m] projector-camera baseline
  double disparity_step = 0.125;    ///< [px]
  // Missing data.
  double min_range = 0.5;           ///< [m] nearer: no data
  double max_range = 3.5;           ///< [m] farther: no data
  /// [rad] steeper incidence gives no data. 75 deg: Nguyen et al. measured up to ~70-80 deg
  /// before the sensor stopped returning depth, and their angle term grows without bound
  /// towards 90 deg (docs/sensors.md, "Grazing angles").
  double max_incidence = 75.0 * 3.14159265358979323846 / 180.0;
  /// A neighbour whose true depth differs by more than edge_jump x z is across a discontinuity
  /// (1 %: 1 cm at 1 m, a slope of 80 deg at VGA; no surface seen at up to max_incidence
  /// jumps that much between neighbouring pixels).
  double edge_jump = 0.01;
  /// [px] half-width of the band without data along a discontinuity (both sides).
  int edge_band = 1;
  /// The far side of a discontinuity also loses the projector's shadow: f b (1/z_near - 1/z_far)
  /// px, to the left of a near surface when true (projector left of the camera, as on the
  /// Kinect and Xtion), to the right when false.
  bool projector_left = true;
  // Switches, for tests that measure one effect at a time (all on for the sensor).
  bool axial = true;
  bool lateral = true;
  bool quantise = true;
  bool dropouts = true;

  /// True when every constant is finite and in range (why names the field).
  bool IsValid(std::string* why) const;
  /// The frame-level model perception reads (cell/depth_noise.h) for a camera of focal `fx`.
  DepthNoise NoiseModel(double fx) const;
  /// [m] Nguyen et al. 2012 axial sigma at depth z [m] and incidence theta [rad].
  double AxialSigma(double z, double theta) const;
  /// [px] Nguyen et al. 2012 lateral sigma at incidence theta [rad].
  double LateralSigma(double theta) const;
};

/// The Xtion / Kinect VGA depth camera at `world_T_camera`: 640 x 480, fx = fy = 570.3 px
/// (a 58.6 deg horizontal field of view, the Xtion's 58 deg; docs/sensors.md), centred
/// principal point. The xtion sensor's default camera when the cell YAML names none.
CameraModel XtionCamera(const Eigen::Isometry3d& world_T_camera);

/// [rad] Incidence angle per pixel: between the surface normal, estimated from central
/// differences of the back-projected depth among neighbours on the same surface (|dz| <=
/// edge_jump x z), and the ray to the pixel. NaN where the depth is missing or no normal can be
/// made (an isolated pixel). Throws cb::Error when depth is not CV_32F of the camera's size.
cv::Mat IncidenceAngles(const cv::Mat& depth, const CameraModel& camera, double edge_jump);

/// The sensor's depth for the true z-depth `depth` (CV_32F [m], NaN = no surface) seen through
/// `camera`: steps 1-5 above. Deterministic: the random numbers of pixel i in capture k come
/// from a counter-based stream of (seed, k, i), so the same inputs give the same image bit for
/// bit in any thread. Throws cb::Error for invalid options or a depth that does not fit.
cv::Mat ApplyXtionNoise(const cv::Mat& depth, const CameraModel& camera,
                        const XtionOptions& options, std::uint64_t seed, std::uint64_t capture);

/// A DepthSensor that captures through `ideal` and applies ApplyXtionNoise to each frame (the
/// k-th capture uses stream (seed, k)); frames carry options.NoiseModel. The mask and colour of
/// the ideal frame are kept (a simulator's knowledge; a real cell has no mask).
class XtionSensor : public DepthSensor {
 public:
  XtionSensor(DepthSensor* ideal, const XtionOptions& options, std::uint64_t seed);
  CameraModel Camera() const override { return ideal_->Camera(); }
  /// Captures made so far.
  std::uint64_t captures() const { return capture_; }

 protected:
  Frame DoCapture() override;

 private:
  DepthSensor* ideal_;
  XtionOptions options_;
  std::uint64_t seed_;
  std::uint64_t capture_ = 0;
};

}  // namespace cb::sim
