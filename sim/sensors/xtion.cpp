// The Xtion / Kinect-class sensor model (docs/sensors.md; Nguyen, Izadi and Lovell 2012;
// Khoshelham and Elberink 2012).
#include "sim/sensors/xtion.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "cell/error.h"

namespace cb::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// SplitMix64 (Steele, Lea and Flood 2014): a bijective mixer; as a counter-based generator it
// gives each (stream, counter) its own 64 random bits, independent of evaluation order.
std::uint64_t Mix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// Uniform in (0, 1), never 0 (for the logarithm of Box-Muller).
double Uniform(std::uint64_t bits) { return (static_cast<double>(bits >> 11) + 0.5) * 0x1.0p-53; }

// Two independent standard normals from the counter `c` of `stream` (Box and Muller 1958).
void Normals(std::uint64_t stream, std::uint64_t c, double* a, double* b) {
  const double r = std::sqrt(-2.0 * std::log(Uniform(Mix(stream ^ Mix(2 * c)))));
  const double t = 2.0 * kPi * Uniform(Mix(stream ^ Mix(2 * c + 1)));
  *a = r * std::cos(t);
  *b = r * std::sin(t);
}

bool Finite(float z) { return std::isfinite(z) && z > 0; }

void CheckDepth(const cv::Mat& depth, const CameraModel& camera, const char* who) {
  std::string why;
  if (!camera.IsValid(&why)) throw Error(std::string(who) + ": camera: " + why);
  if (depth.type() != CV_32FC1 || depth.cols != camera.width || depth.rows != camera.height)
    throw Error(std::string(who) + ": depth must be CV_32F of the camera's size (" +
                std::to_string(camera.width) + "x" + std::to_string(camera.height) + ")");
}

}  // namespace

bool XtionOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& m) {
    if (why) *why = "xtion sensor: " + m;
    return false;
  };
  const double nonneg[] = {axial_offset, axial_quadratic, axial_reference, axial_angle,
                           lateral_px, lateral_angle};
  for (double v : nonneg)
    if (!(std::isfinite(v) && v >= 0)) return fail("noise coefficients must be finite and >= 0");
  if (!(baseline > 0 && std::isfinite(baseline))) return fail("baseline must be > 0 m");
  if (!(disparity_step > 0 && disparity_step < 10)) return fail("disparity_step must be in (0, 10) px");
  if (!(min_range > 0 && max_range > min_range && std::isfinite(max_range)))
    return fail("need 0 < min_range < max_range [m]");
  if (!(max_incidence > 0 && max_incidence < kPi / 2))
    return fail("max_incidence must be in (0, pi/2) rad");
  if (!(edge_jump > 0 && edge_jump < 1)) return fail("edge_jump must be in (0, 1)");
  if (edge_band < 0 || edge_band > 10) return fail("edge_band must be in [0, 10] px");
  return true;
}

DepthNoise XtionOptions::NoiseModel(double fx) const {
  DepthNoise n;
  if (axial) {
    n.axial_offset = axial_offset;
    n.axial_quadratic = axial_quadratic;
    n.axial_reference = axial_reference;
  }
  if (quantise) {
    n.focal_baseline = fx * baseline;
    n.disparity_step = disparity_step;
  }
  return n;
}

double XtionOptions::AxialSigma(double z, double theta) const {
  const double g = theta / (kPi / 2 - theta);
  return axial_offset + axial_quadratic * (z - axial_reference) * (z - axial_reference) +
         axial_angle / std::sqrt(z) * g * g;
}

double XtionOptions::LateralSigma(double theta) const {
  return lateral_px + lateral_angle * theta / (kPi / 2 - theta);
}

CameraModel XtionCamera(const Eigen::Isometry3d& world_T_camera) {
  CameraModel c;  // the struct's defaults are the Kinect-like VGA intrinsics
  c.width = 640;
  c.height = 480;
  c.fx = c.fy = 570.3;
  c.cx = 319.5;
  c.cy = 239.5;
  c.world_T_camera = world_T_camera;
  return c;
}

cv::Mat IncidenceAngles(const cv::Mat& depth, const CameraModel& camera, double edge_jump) {
  CheckDepth(depth, camera, "IncidenceAngles");
  const int rows = depth.rows, cols = depth.cols;
  cv::Mat theta(rows, cols, CV_32F, cv::Scalar(kNaN));
  auto z_at = [&](int u, int v) { return depth.at<float>(v, u); };
  // Tangent along one image axis: central difference when both neighbours are on the surface,
  // else the one-sided difference that is; false when neither is.
  auto tangent = [&](int u, int v, int du, int dv, Eigen::Vector3d* t) {
    const double z = z_at(u, v);
    const Eigen::Vector3d p = camera.Backproject(u, v, z);
    auto on = [&](int uu, int vv) {
      if (uu < 0 || vv < 0 || uu >= cols || vv >= rows) return false;
      const float zz = z_at(uu, vv);
      return Finite(zz) && std::abs(zz - z) <= edge_jump * z;
    };
    const bool fwd = on(u + du, v + dv), back = on(u - du, v - dv);
    if (fwd && back) {
      *t = camera.Backproject(u + du, v + dv, z_at(u + du, v + dv)) -
           camera.Backproject(u - du, v - dv, z_at(u - du, v - dv));
    } else if (fwd) {
      *t = camera.Backproject(u + du, v + dv, z_at(u + du, v + dv)) - p;
    } else if (back) {
      *t = p - camera.Backproject(u - du, v - dv, z_at(u - du, v - dv));
    } else {
      return false;
    }
    return true;
  };
  for (int v = 0; v < rows; ++v) {
    for (int u = 0; u < cols; ++u) {
      const float z = z_at(u, v);
      if (!Finite(z)) continue;
      Eigen::Vector3d tu, tv;
      if (!tangent(u, v, 1, 0, &tu) || !tangent(u, v, 0, 1, &tv)) continue;
      const Eigen::Vector3d n = tu.cross(tv);
      const Eigen::Vector3d ray = camera.Backproject(u, v, 1.0);
      const double c = std::abs(n.dot(ray)) / (n.norm() * ray.norm());
      if (!std::isfinite(c)) continue;
      theta.at<float>(v, u) = static_cast<float>(std::acos(std::min(1.0, c)));
    }
  }
  return theta;
}

cv::Mat ApplyXtionNoise(const cv::Mat& depth, const CameraModel& camera, const XtionOptions& o,
                        std::uint64_t seed, std::uint64_t capture) {
  std::string why;
  if (!o.IsValid(&why)) throw Error("ApplyXtionNoise: " + why);
  CheckDepth(depth, camera, "ApplyXtionNoise");
  const int rows = depth.rows, cols = depth.cols;
  const std::uint64_t stream = Mix(seed ^ Mix(capture ^ 0x58746F6E00000000ull));  // "Xton"
  const cv::Mat theta = IncidenceAngles(depth, camera, o.edge_jump);
  auto same_surface = [&](float a, float b) {
    return Finite(a) && Finite(b) && std::abs(a - b) <= o.edge_jump * a;
  };

  // 2. Lateral noise: the pixel sees what its displaced ray sees when that is another surface
  // (or nothing); on its own surface it keeps its own depth and angle.
  cv::Mat z_seen = depth.clone(), th_seen = theta.clone();
  std::vector<std::array<double, 2>> axial_normals(static_cast<size_t>(rows) * cols);
  for (int v = 0; v < rows; ++v) {
    for (int u = 0; u < cols; ++u) {
      const std::uint64_t i = static_cast<std::uint64_t>(v) * cols + u;
      double du, dv, n1, n2;
      Normals(stream, 2 * i, &du, &dv);
      Normals(stream, 2 * i + 1, &n1, &n2);
      axial_normals[i] = {n1, n2};
      if (!o.lateral) continue;
      const float t = theta.at<float>(v, u);
      const double s = o.LateralSigma(std::isfinite(t) ? t : 0.0);
      const int uu = std::clamp(u + static_cast<int>(std::lround(s * du)), 0, cols - 1);
      const int vv = std::clamp(v + static_cast<int>(std::lround(s * dv)), 0, rows - 1);
      if (uu == u && vv == v) continue;
      const float z = depth.at<float>(v, u), zq = depth.at<float>(vv, uu);
      if (same_surface(z, zq)) continue;
      z_seen.at<float>(v, u) = zq;
      th_seen.at<float>(v, u) = theta.at<float>(vv, uu);
    }
  }

  // 3. Missing data, decided on what each pixel sees.
  cv::Mat drop(rows, cols, CV_8U, cv::Scalar(0));
  if (o.dropouts) {
    const double fb = camera.fx * o.baseline;
    for (int v = 0; v < rows; ++v) {
      for (int u = 0; u < cols; ++u) {
        const float z = z_seen.at<float>(v, u);
        if (!Finite(z)) continue;
        const float t = th_seen.at<float>(v, u);
        if (!std::isfinite(t) || t > o.max_incidence) drop.at<uint8_t>(v, u) = 255;
        // discontinuity band: any neighbour within edge_band px on another surface
        for (int dv = -o.edge_band; dv <= o.edge_band && !drop.at<uint8_t>(v, u); ++dv)
          for (int du = -o.edge_band; du <= o.edge_band; ++du) {
            const int uu = u + du, vv = v + dv;
            if ((du == 0 && dv == 0) || uu < 0 || vv < 0 || uu >= cols || vv >= rows) continue;
            const float zq = z_seen.at<float>(vv, uu);
            if (Finite(zq) && !same_surface(z, zq)) {
              drop.at<uint8_t>(v, u) = 255;
              break;
            }
          }
      }
      // projector shadow: the far surface beside a near one loses the disparity difference
      for (int u = 0; u + 1 < cols; ++u) {
        const int far_u = o.projector_left ? u : u + 1, near_u = o.projector_left ? u + 1 : u;
        const float zf = z_seen.at<float>(v, far_u), zn = z_seen.at<float>(v, near_u);
        if (!Finite(zf) || !Finite(zn) || zf - zn <= o.edge_jump * zn) continue;
        const int w = static_cast<int>(std::ceil(fb * (1.0 / zn - 1.0 / zf)));
        const int step = o.projector_left ? -1 : 1;
        for (int k = 0, x = far_u; k < w && x >= 0 && x < cols; ++k, x += step)
          drop.at<uint8_t>(v, x) = 255;
      }
    }
  }

  // 4-5. Axial noise, then disparity quantisation, then the range.
  cv::Mat out(rows, cols, CV_32F, cv::Scalar(kNaN));
  const double fb = camera.fx * o.baseline;
  for (int v = 0; v < rows; ++v) {
    for (int u = 0; u < cols; ++u) {
      const float z0 = z_seen.at<float>(v, u);
      if (!Finite(z0) || drop.at<uint8_t>(v, u)) continue;
      if (z0 < o.min_range || z0 > o.max_range) continue;
      double z = z0;
      if (o.axial) {
        const float t = th_seen.at<float>(v, u);
        z += o.AxialSigma(z0, std::isfinite(t) ? t : 0.0) *
             axial_normals[static_cast<size_t>(v) * cols + u][0];
      }
      if (o.quantise) {
        if (!(z > 0)) continue;
        const double d = std::round(fb / z / o.disparity_step) * o.disparity_step;
        if (!(d > 0)) continue;
        z = fb / d;
      }
      if (z < o.min_range || z > o.max_range) continue;
      out.at<float>(v, u) = static_cast<float>(z);
    }
  }
  return out;
}

XtionSensor::XtionSensor(DepthSensor* ideal, const XtionOptions& options, std::uint64_t seed)
    : ideal_(ideal), options_(options), seed_(seed) {
  if (ideal_ == nullptr) throw Error("xtion sensor: no ideal sensor to wrap");
  std::string why;
  if (!options_.IsValid(&why)) throw Error(why);
}

Frame XtionSensor::DoCapture() {
  Frame f = ideal_->Capture();
  f.depth = ApplyXtionNoise(f.depth, f.camera, options_, seed_, capture_++);
  f.noise = options_.NoiseModel(f.camera.fx);
  return f;
}

}  // namespace cb::sim
