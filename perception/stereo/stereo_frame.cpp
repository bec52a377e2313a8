#include "perception/stereo/stereo_frame.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>

#include "cell/error.h"

namespace cb::perception::stereo {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

cv::Mat ToCv(const Eigen::Matrix3d& K) {
  cv::Mat m(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m.at<double>(r, c) = K(r, c);
  return m;
}

bool HasDistortion(const std::array<double, 5>& dist) {
  return std::any_of(dist.begin(), dist.end(), [](double d) { return d != 0.0; });
}

cv::Mat Undistort(const cv::Mat& image, const Eigen::Matrix3d& K,
                  const std::array<double, 5>& dist) {
  if (!HasDistortion(dist)) return image;
  cv::Mat out;
  cv::undistort(image, out, ToCv(K), cv::Mat(1, 5, CV_64F, const_cast<double*>(dist.data())));
  return out;
}

std::string Size(const cv::Mat& m) {
  return std::to_string(m.cols) + " x " + std::to_string(m.rows);
}

// Why a pair has (almost) no depth: the fraction, and the share of each reason the matcher gave.
std::string FaultText(const StereoResult& match, double fraction, double min_fraction) {
  const double total = static_cast<double>(match.reason.total());
  std::array<int, 6> count{};
  for (int y = 0; y < match.reason.rows; ++y) {
    const uint8_t* r = match.reason.ptr<uint8_t>(y);
    for (int x = 0; x < match.reason.cols; ++x)
      if (r[x] < count.size()) ++count[r[x]];
  }
  char buf[160];
  std::snprintf(buf, sizeof(buf), "stereo pair: only %.2f %% of the pixels matched (below %.2f %%)",
                100.0 * fraction, 100.0 * min_fraction);
  std::string why = buf;
  std::string reasons;
  for (int k = 1; k < 6; ++k) {
    if (count[k] == 0) continue;
    std::snprintf(buf, sizeof(buf), "%s%s %.1f %%", reasons.empty() ? "" : ", ",
                  InvalidName(static_cast<Invalid>(k)), 100.0 * count[k] / total);
    reasons += buf;
  }
  if (!reasons.empty()) why += "; no match: " + reasons;
  if (count[static_cast<int>(Invalid::kTextureless)] > 0.5 * total)
    why += " (the scene has no texture to match)";
  return why;
}

}  // namespace

DisparityRange DisparityRangeFor(const StereoCalibration& c, double z_min, double z_max) {
  const Eigen::Matrix3d Kl_inv = c.K_left.inverse();
  double lo = 1e300, hi = -1e300, dy_max = 0;
  constexpr int kGrid = 16;  // 17 x 17 pixels
  for (int i = 0; i <= kGrid; ++i) {
    for (int j = 0; j <= kGrid; ++j) {
      const double u = (c.width - 1) * i / double(kGrid);
      const double v = (c.height - 1) * j / double(kGrid);
      for (double z : {z_min, z_max}) {
        const Eigen::Vector3d X = z * (Kl_inv * Eigen::Vector3d(u, v, 1.0));
        const Eigen::Vector3d Xr = c.R * X + c.T;
        if (Xr.z() <= 0) continue;  // behind the right camera: no match there anyway
        const Eigen::Vector3d p = c.K_right * (Xr / Xr.z());
        lo = std::min(lo, u - p.x());
        hi = std::max(hi, u - p.x());
        dy_max = std::max(dy_max, std::abs(v - p.y()));
      }
    }
  }
  if (lo > hi) return {};
  // 2 px of slack either way: the matcher's sub-pixel peak needs a neighbour on both sides;
  // kEps keeps an exact integer (f B / z) from rounding outwards by float error
  constexpr double kEps = 1e-6;
  return {static_cast<int>(std::floor(lo + kEps)) - 2, static_cast<int>(std::ceil(hi - kEps)) + 2,
          dy_max < 0.25 ? 0 : static_cast<int>(std::ceil(dy_max - kEps)) + 1};
}

CameraModel LeftFrameCamera(const StereoCalibration& c, const Eigen::Isometry3d& world_T_left) {
  CameraModel m;
  m.width = c.width;
  m.height = c.height;
  m.fx = c.K_left(0, 0);
  m.fy = c.K_left(1, 1);
  m.cx = c.K_left(0, 2);
  m.cy = c.K_left(1, 2);
  m.world_T_camera = world_T_left;
  return m;
}

bool StereoFrameOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (!(z_min > 0 && z_max > z_min && std::isfinite(z_max)))
    return fail("stereo pair: need 0 < z_min < z_max, both finite [m]");
  if (!(disparity_sigma >= 0 && std::isfinite(disparity_sigma)))
    return fail("stereo pair: disparity_sigma must be finite and >= 0 [px]");
  if (!(min_valid_fraction >= 0 && min_valid_fraction <= 1))
    return fail("stereo pair: min_valid_fraction must be in [0, 1]");
  return true;
}

StereoFrame DepthFrameFromPair(const cv::Mat& left, const cv::Mat& right,
                               const StereoCalibration& calibration,
                               const Eigen::Isometry3d& world_T_left,
                               const StereoFrameOptions& options, double timestamp) {
  std::string why;
  if (!options.IsValid(&why)) throw Error(why);
  if (!calibration.IsValid(&why)) throw Error("stereo pair: invalid calibration: " + why);
  if (left.empty() || right.empty()) throw Error("stereo pair: an image of the pair is empty");
  if (left.size() != right.size())
    throw Error("stereo pair: the left image is " + Size(left) + " px but the right one is " +
                Size(right) + " px (a pair must have one size)");
  if (left.type() != right.type())
    throw Error("stereo pair: the left and right images have different pixel types");
  if (left.cols != calibration.width || left.rows != calibration.height)
    throw Error("stereo pair: the pair is " + Size(left) + " px but the calibration is for " +
                std::to_string(calibration.width) + " x " + std::to_string(calibration.height) +
                " px");

  StereoFrame out;
  const cv::Mat l = Undistort(left, calibration.K_left, calibration.dist_left);
  const cv::Mat r = Undistort(right, calibration.K_right, calibration.dist_right);
  StereoCalibration pinhole = calibration;
  pinhole.dist_left = pinhole.dist_right = {0, 0, 0, 0, 0};

  StereoOptions matcher = options.matcher;
  const DisparityRange range = DisparityRangeFor(pinhole, options.z_min, options.z_max);
  matcher.min_dx = range.min_dx;
  matcher.max_dx = std::max(range.max_dx, range.min_dx + 1);
  matcher.max_dy = range.max_dy;
  out.match = MatchStereo(l, r, matcher);

  Frame& f = out.frame;
  f.depth = Triangulate(out.match, pinhole);
  const float lo = static_cast<float>(0.5 * options.z_min);
  const float hi = static_cast<float>(2.0 * options.z_max);
  int valid = 0;
  for (int y = 0; y < f.depth.rows; ++y) {
    float* z = f.depth.ptr<float>(y);
    for (int x = 0; x < f.depth.cols; ++x) {
      if (!(z[x] >= lo && z[x] <= hi)) z[x] = kNaN;  // far outside the searched range
      if (!std::isnan(z[x])) ++valid;
    }
  }
  out.valid_fraction = valid / static_cast<double>(f.depth.total());
  if (out.valid_fraction < options.min_valid_fraction) {
    f.fault = FaultText(out.match, out.valid_fraction, options.min_valid_fraction);
    f.depth.setTo(cv::Scalar(kNaN));
  }
  f.camera = LeftFrameCamera(calibration, world_T_left);
  if (l.type() == CV_8UC3) {
    f.rgb = l.clone();
  } else if (l.type() == CV_8UC1) {
    cv::cvtColor(l, f.rgb, cv::COLOR_GRAY2BGR);
  }
  f.timestamp = timestamp;
  // the random depth error of a stereo pair, the disparity's error scaled by Z^2 / (f B):
  // DepthNoise's quadratic term about z = 0
  f.noise.axial_quadratic = options.disparity_sigma / (f.camera.fx * calibration.T.norm());
  f.noise.axial_reference = 0;
  return out;
}

}  // namespace cb::perception::stereo
