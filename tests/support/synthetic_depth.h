#pragma once
// Synthetic depth maps for perception tests: an analytic height field z = h(x, y) over the table
// (world frame, metres), seen through a real CameraModel by exact per-pixel ray casting.
//
//   camera (1 m up, looking down)
//        \  |  /
//         \ | /      each pixel's ray is marched down to the first crossing of z = h(x, y),
//   ~~~~~~~~~~~~~~   then refined by bisection to far below 1 um.
//   ==============   table z = 0 (outside the cloth region h is 0 and the mask is 0)

#include <cmath>
#include <functional>
#include <limits>
#include <random>

#include "cell/frame.h"

namespace cb::testing {

/// Height [m] above the table at world (x, y) [m].
using HeightField = std::function<double(double x, double y)>;
/// True where world (x, y) belongs to the cloth (mask 255); elsewhere the surface is the table.
using Region = std::function<bool(double x, double y)>;

struct SyntheticOptions {
  double z_max = 0.15;        ///< [m] the height field lies below this
  double march_step = 5e-4;   ///< [m] vertical step of the march (smaller than any feature)
  double noise_sigma = 0.0;   ///< [m] Gaussian noise added to the depth (0 = none)
  uint64_t seed = 1;          ///< noise seed
};

/// Renders h through `camera`. Pixels whose hit point lies in `region` are cloth (mask 255) and
/// see h; the others see the table plane z = 0 (mask 0). Depth is camera z in metres.
inline Frame RenderHeightField(const CameraModel& camera, const HeightField& h,
                               const Region& region, const SyntheticOptions& opt = {}) {
  Frame f;
  f.camera = camera;
  f.depth = cv::Mat(camera.height, camera.width, CV_32F);
  f.mask = cv::Mat::zeros(camera.height, camera.width, CV_8U);
  const Eigen::Vector3d o = camera.world_T_camera.translation();
  const Eigen::Matrix3d r = camera.world_T_camera.linear();
  const Eigen::Isometry3d c_T_w = camera.world_T_camera.inverse();
  auto surface = [&](double x, double y) { return region(x, y) ? h(x, y) : 0.0; };
  std::mt19937_64 rng(opt.seed);
  std::normal_distribution<double> noise(0.0, opt.noise_sigma > 0 ? opt.noise_sigma : 1.0);
  for (int v = 0; v < camera.height; ++v) {
    for (int u = 0; u < camera.width; ++u) {
      const Eigen::Vector3d d = r * camera.Backproject(u, v, 1.0);
      float depth = std::numeric_limits<float>::quiet_NaN();
      if (d.z() < 0) {
        // g(t) = ray height - surface height: positive above the surface.
        auto g = [&](double t) {
          const Eigen::Vector3d p = o + t * d;
          return p.z() - surface(p.x(), p.y());
        };
        double t0 = (o.z() - opt.z_max) / -d.z();
        const double dt = opt.march_step / -d.z();
        const double t_end = (o.z() + 0.01) / -d.z();  // 1 cm below the table: always a crossing
        double t1 = t0;
        while (t1 < t_end && g(t1) > 0) {
          t0 = t1;
          t1 += dt;
        }
        for (int it = 0; it < 40; ++it) {
          const double tm = 0.5 * (t0 + t1);
          (g(tm) > 0 ? t0 : t1) = tm;
        }
        const Eigen::Vector3d p = o + 0.5 * (t0 + t1) * d;
        double z = (c_T_w * p).z();
        if (opt.noise_sigma > 0) z += noise(rng);
        depth = static_cast<float>(z);
        if (region(p.x(), p.y())) f.mask.at<uint8_t>(v, u) = 255;
      }
      f.depth.at<float>(v, u) = depth;
    }
  }
  return f;
}

/// A rectangle region centred on the table origin, of full size sx x sy [m].
inline Region Rectangle(double sx, double sy) {
  return [=](double x, double y) { return std::abs(x) <= 0.5 * sx && std::abs(y) <= 0.5 * sy; };
}

/// A Gaussian ridge of peak `height` [m] and standard deviation `sigma` [m] across, running
/// through (x0, y0) along direction `angle` [rad] from world +x, on a base plane at `base` [m].
inline HeightField GaussianRidge(double height, double sigma, double angle, double x0 = 0,
                                 double y0 = 0, double base = 0.005) {
  const double nx = -std::sin(angle), ny = std::cos(angle);  // unit normal to the ridge line
  return [=](double x, double y) {
    const double s = (x - x0) * nx + (y - y0) * ny;
    return base + height * std::exp(-0.5 * s * s / (sigma * sigma));
  };
}

/// A spherical cap of radius R [m] centred above (x0, y0), its top at height `top` [m]; outside
/// the cap the surface is the base plane at `base`.
inline HeightField SphereCap(double radius, double top, double x0 = 0, double y0 = 0,
                             double base = 0.005) {
  return [=](double x, double y) {
    const double r2 = (x - x0) * (x - x0) + (y - y0) * (y - y0);
    if (r2 >= radius * radius) return base;
    const double z = top - radius + std::sqrt(radius * radius - r2);
    return z > base ? z : base;
  };
}

}  // namespace cb::testing
