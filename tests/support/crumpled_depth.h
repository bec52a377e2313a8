#pragma once
// A synthetic crumpled-cloth depth map for feature tests and speed programs: a garment-sized
// ellipse (0.5 x 0.4 m) on a table 1 m below the camera, covered with random elongated Gaussian
// wrinkles (3-20 mm high, 6-25 mm wide, 5-25 cm long) and a few broad bumps, in the camera's
// depth directly (orthographic approximation x = (u - cx) z0 / fx), quantised to 0.1 mm like the
// clothes dataset's depth maps (thesis 5.4.1). The same seed gives the same cloth at any
// resolution (the geometry is metric).
#include <cmath>
#include <random>
#include <vector>

#include "cell/frame.h"

namespace cb::testing {

inline Frame CrumpledClothFrame(const CameraModel& camera, uint64_t seed, int wrinkles = 40) {
  struct Wrinkle {
    double x, y, c, s, height, sigma, half_length;
  };
  std::mt19937_64 rng(seed);
  auto uni = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  std::vector<Wrinkle> w(static_cast<size_t>(wrinkles));
  for (Wrinkle& k : w) {
    const double angle = uni(0, 3.14159265358979);
    k = {uni(-0.22, 0.22), uni(-0.17, 0.17), std::cos(angle), std::sin(angle), uni(0.003, 0.020),
         uni(0.006, 0.025), uni(0.05, 0.25)};
  }
  const double z0 = 1.0, table = 1.0;
  Frame f;
  f.camera = camera;
  f.depth = cv::Mat(camera.height, camera.width, CV_32F);
  f.mask = cv::Mat::zeros(camera.height, camera.width, CV_8U);
  for (int v = 0; v < camera.height; ++v) {
    float* d = f.depth.ptr<float>(v);
    uint8_t* m = f.mask.ptr<uint8_t>(v);
    const double y = (v - camera.cy) / camera.fy * z0;
    for (int u = 0; u < camera.width; ++u) {
      const double x = (u - camera.cx) / camera.fx * z0;
      const double e = (x / 0.25) * (x / 0.25) + (y / 0.20) * (y / 0.20);
      if (e > 1) {
        d[u] = static_cast<float>(table);
        continue;
      }
      double h = 0.01;  // cloth lying 1 cm thick on average
      for (const Wrinkle& k : w) {
        const double dx = x - k.x, dy = y - k.y;
        const double across = -k.s * dx + k.c * dy, along = k.c * dx + k.s * dy;
        const double q = across * across / (2 * k.sigma * k.sigma) +
                         along * along / (2 * k.half_length * k.half_length);
        if (q < 12) h += k.height * std::exp(-q);
      }
      d[u] = static_cast<float>(std::round((table - h) * 1e4) * 1e-4);
      m[u] = 255;
    }
  }
  return f;
}

}  // namespace cb::testing
