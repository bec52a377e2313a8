#pragma once
// Pinhole camera model shared by the simulated and the real depth sensors.

#include <Eigen/Geometry>
#include <array>
#include <string>
#include <string_view>

namespace cb {

/// A pinhole camera with OpenCV conventions: camera frame x right, y down, z forward (optical
/// axis); pixel (u, v) has its centre at integer coordinates. Lengths in metres.
///
/// The world frame of the cell is z up, table top at z = 0, origin at the table centre.
struct CameraModel {
  int width = 640;   ///< image width [px]
  int height = 480;  ///< image height [px]
  double fx = 570.3, fy = 570.3;  ///< focal lengths [px] (Kinect-like VGA default)
  double cx = 319.5, cy = 239.5;  ///< principal point [px]
  /// Distortion (k1, k2, p1, p2, k3) as in OpenCV. The simulated camera has none; perception
  /// assumes undistorted images (a hardware backend rectifies before handing frames over).
  std::array<double, 5> dist{0, 0, 0, 0, 0};
  /// Pose of the camera frame in the world frame.
  Eigen::Isometry3d world_T_camera = Eigen::Isometry3d::Identity();

  /// A camera of the given size and horizontal field of view [rad] at `eye` looking at `target`,
  /// with image "up" (-y of the camera) as close to `up` as possible.
  static CameraModel LookAt(int width, int height, double hfov, const Eigen::Vector3d& eye,
                            const Eigen::Vector3d& target, const Eigen::Vector3d& up);
  /// The default cell camera (thesis 3.3): 640 x 480, straight down on the table from 1 m.
  static CameraModel DefaultOverhead(int width = 640, int height = 480);

  /// Point in the camera frame [m] seen at pixel (u, v) with z-depth `depth` [m].
  Eigen::Vector3d Backproject(double u, double v, double depth) const {
    return {(u - cx) / fx * depth, (v - cy) / fy * depth, depth};
  }
  /// Pixel of a point given in the camera frame (z > 0 expected).
  Eigen::Vector2d Project(const Eigen::Vector3d& p_camera) const {
    return {fx * p_camera.x() / p_camera.z() + cx, fy * p_camera.y() / p_camera.z() + cy};
  }
  /// The same camera with the image scaled by `factor` (intrinsics follow the pixel grid).
  CameraModel Scaled(double factor) const;

  /// True when sizes are positive, focal lengths positive and finite, the pose is rigid.
  bool IsValid(std::string* why) const;
};

/// Where a cell's depth camera stands at each capture.
enum class CameraFraming {
  kFixed,        ///< where the camera model says (the real cell's head)
  kFollowCloth,  ///< moved sideways over the centre of the cloth's bounding box before each
                 ///< capture, height, orientation and intrinsics kept (metric scale stays):
                 ///< the thesis's range map is made from all the cloth's particles (3.3), so
                 ///< its cloth never leaves the view. Needs a cell that knows where the cloth is.
};
/// "fixed" / "follow_cloth".
const char* CameraFramingName(CameraFraming framing);
/// Parses "fixed" / "follow_cloth"; throws cb::Error naming the accepted names otherwise.
CameraFraming CameraFramingFromName(std::string_view name);

}  // namespace cb
