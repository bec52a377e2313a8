#pragma once
// A simulated stereo head (thesis 2.1.2, 2.1.4): two colour cameras side by side with a baseline
// and a toe-in (vergence), rendering textured surfaces, with optional radial lens distortion.
// Each camera is a DepthRenderer (sim/render/depth_renderer.h) with the procedural texture on;
// distortion is applied afterwards by resampling a pinhole image (docs/stereo.md
// "Rendered stereo pairs").

#include <Eigen/Geometry>
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "cell/frame.h"
#include "sim/render/depth_renderer.h"
#include "sim/render/triangle_mesh.h"

namespace cb::sim {

/// The head's geometry. The head frame follows the camera convention (x right, y down, z
/// forward, viewing direction); its origin is midway between the optical centres. The left
/// camera sits at x = -baseline / 2, the right one at +baseline / 2, each turned about the head's
/// y axis by vergence / 2 towards the other, so that the optical axes cross on the head's z axis
/// at baseline / (2 tan(vergence / 2)). Both cameras have the same intrinsics.
struct StereoHeadGeometry {
  int width = 640;        ///< [px] image width of each camera (the real head: 4928)
  int height = 480;       ///< [px] (the real head: 3264)
  double focal = 780.0;   ///< [px] fx = fy; principal point at the image centre
  double baseline = 0.2;  ///< [m] distance between the optical centres
  /// [rad] full toe-in angle between the optical axes (0 = parallel). Default: the axes cross
  /// at 1 m, 2 atan(0.1 / 1).
  double vergence = 0.19933730498232408;
  /// Radial distortion of both lenses, OpenCV's model x_d = x (1 + k1 r^2 + k2 r^4) on
  /// normalised coordinates (perception/stereo/calibration.h keeps (k1, k2, 0, 0, 0)).
  double k1 = 0.0, k2 = 0.0;
  /// Pose of the head frame in the world.
  Eigen::Isometry3d world_T_head = Eigen::Isometry3d::Identity();

  /// True when the sizes are in [16, 8192] px, focal, baseline are positive and finite,
  /// |vergence| < 60 deg, the distortion is finite and monotonic over the image (the radial map
  /// r -> r (1 + k1 r^2 + k2 r^4) increasing up to the image corner) and the pose is rigid.
  bool IsValid(std::string* why) const;
  /// Left / right camera model (pose in the world, intrinsics, dist = (k1, k2, 0, 0, 0)).
  CameraModel Left() const;
  CameraModel Right() const;
  /// head_T_left / head_T_right.
  Eigen::Isometry3d HeadTLeft() const;
  Eigen::Isometry3d HeadTRight() const;
  /// Pose of the right camera in the left one's frame inverted: X_r = R X_l + T with
  /// (R, T) = right_T_left (OpenCV's stereoCalibrate convention).
  Eigen::Isometry3d RightTLeft() const;

  /// The figures of the CloPeMa head (thesis 2.1.2: two Nikon D5100, 16 MP, 4928 x 3264),
  /// focal, baseline and vergence being our assumptions (docs/stereo.md): f = 6000 px (a 28.7 mm
  /// lens on the D5100's 4.78 um pixels), baseline 0.2 m, axes crossing at 1 m.
  static StereoHeadGeometry ClopemaHead();
  /// The same head scaled to `width` px wide (height, focal follow; the scaled-down default).
  StereoHeadGeometry Scaled(int width) const;
};

/// One rendering of the pair: each frame carries the camera's exact z-depth (CV_32F, NaN = no
/// surface), its cloth mask and its textured colour image (CV_8UC3 BGR), at the distorted
/// camera's pixels when the head has distortion.
struct StereoPair {
  Frame left, right;
};

/// Options of StereoRenderer.
struct StereoRendererOptions {
  double near_clip = 0.05;  ///< [m], as DepthRendererOptions
  double far_clip = 5.0;    ///< [m]
  SurfaceTexture texture = [] {
    SurfaceTexture t;
    t.enabled = true;
    return t;
  }();
  bool IsValid(std::string* why) const;
};

/// Renders both cameras of a StereoHeadGeometry. Deterministic: the same meshes give the same
/// images bit for bit. Throws cb::Error for invalid geometry or options.
class StereoRenderer {
 public:
  StereoRenderer(const StereoHeadGeometry& geometry, const StereoRendererOptions& options = {});
  ~StereoRenderer();
  StereoRenderer(const StereoRenderer&) = delete;
  StereoRenderer& operator=(const StereoRenderer&) = delete;

  /// Renders the meshes through both cameras. Null pointers are ignored.
  StereoPair Render(const std::vector<const TriangleMesh*>& meshes, double timestamp = 0.0);
  /// Moves the head (the cameras keep their places in it). Throws for a pose that is not rigid.
  void SetHeadPose(const Eigen::Isometry3d& world_T_head);
  const StereoHeadGeometry& geometry() const { return geometry_; }

 private:
  struct Camera;
  StereoHeadGeometry geometry_;
  StereoRendererOptions options_;
  std::unique_ptr<Camera> left_, right_;
};

/// Pixel (u, v) of a distorted camera -> the pinhole pixel of the same ray (same fx, fy, cx,
/// cy), inverting x_d = x (1 + k1 r^2 + k2 r^4) by Newton's method. Exposed for tests.
Eigen::Vector2d UndistortPixel(const CameraModel& camera, double u, double v);
/// The forward map: pinhole pixel -> distorted pixel.
Eigen::Vector2d DistortPixel(const CameraModel& camera, double u, double v);

}  // namespace cb::sim
