#include "cell/camera_model.h"

#include <cmath>

#include "cell/error.h"

namespace cb {

CameraModel CameraModel::LookAt(int width, int height, double hfov, const Eigen::Vector3d& eye,
                                const Eigen::Vector3d& target, const Eigen::Vector3d& up) {
  CameraModel cam;
  cam.width = width;
  cam.height = height;
  cam.fx = cam.fy = 0.5 * width / std::tan(0.5 * hfov);
  cam.cx = 0.5 * (width - 1);
  cam.cy = 0.5 * (height - 1);
  const Eigen::Vector3d z = (target - eye).normalized();
  // Image y points down, so camera y is -up (made orthogonal to z) and x = y cross z.
  Eigen::Vector3d x = (-up).cross(z);
  if (x.norm() < 1e-9) x = z.unitOrthogonal();
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d r;
  r.col(0) = x;
  r.col(1) = y;
  r.col(2) = z;
  cam.world_T_camera = Eigen::Isometry3d::Identity();
  cam.world_T_camera.linear() = r;
  cam.world_T_camera.translation() = eye;
  return cam;
}

CameraModel CameraModel::DefaultOverhead(int width, int height) {
  // 1 m above the table centre; image up points along world +y. A 60 degree horizontal field of
  // view sees about 1.15 x 0.87 m of table at 1 m: the whole 0.5 x 0.4 m cloth with margin.
  constexpr double kPi = 3.14159265358979323846;
  return LookAt(width, height, 60.0 * kPi / 180.0, {0, 0, 1.0}, {0, 0, 0}, {0, 1, 0});
}

CameraModel CameraModel::Scaled(double factor) const {
  CameraModel c = *this;
  c.width = static_cast<int>(std::lround(width * factor));
  c.height = static_cast<int>(std::lround(height * factor));
  c.fx = fx * factor;
  c.fy = fy * factor;
  // Pixel centres at integers: the continuous image coordinate of a centre scales about -0.5.
  c.cx = (cx + 0.5) * factor - 0.5;
  c.cy = (cy + 0.5) * factor - 0.5;
  return c;
}

bool CameraModel::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (width <= 0 || height <= 0) return fail("image size must be positive");
  if (!(std::isfinite(fx) && std::isfinite(fy) && fx > 0 && fy > 0))
    return fail("focal lengths fx, fy must be positive and finite");
  if (!(std::isfinite(cx) && std::isfinite(cy))) return fail("principal point must be finite");
  const Eigen::Matrix3d r = world_T_camera.linear();
  if (!r.allFinite() || !world_T_camera.translation().allFinite())
    return fail("world_T_camera must be finite");
  if ((r.transpose() * r - Eigen::Matrix3d::Identity()).norm() > 1e-6 ||
      std::abs(r.determinant() - 1.0) > 1e-6)
    return fail("world_T_camera rotation must be orthonormal with determinant +1");
  return true;
}

const char* CameraFramingName(CameraFraming framing) {
  return framing == CameraFraming::kFollowCloth ? "follow_cloth" : "fixed";
}

CameraFraming CameraFramingFromName(std::string_view name) {
  if (name == "fixed") return CameraFraming::kFixed;
  if (name == "follow_cloth") return CameraFraming::kFollowCloth;
  throw Error("camera framing '" + std::string(name) + "': expected fixed or follow_cloth");
}

}  // namespace cb
