#include "perception/stereo/stereo_frame.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "cell/error.h"

namespace cb::perception::stereo {
namespace {

cv::Mat ToCv(const Eigen::Matrix3d& K) {
  cv::Mat m(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m.at<double>(r, c) = K(r, c);
  return m;
}

cv::Mat Undistort(const cv::Mat& image, const Eigen::Matrix3d& K,
                  const std::array<double, 5>& dist) {
  if (std::all_of(dist.begin(), dist.end(), [](double d) { return d == 0.0; })) return image;
  cv::Mat out;
  cv::undistort(image, out, ToCv(K), cv::Mat(1, 5, CV_64F, const_cast<double*>(dist.data())));
  return out;
}

}  // namespace

DisparityRange DisparityRangeFor(const StereoCalibration& c, double z_min, double z_max) {
  const Eigen::Matrix3d Kl_inv = c.K_left.inverse();
  double lo = 1e300, hi = -1e300, dy_max = 0;
  constexpr int kGrid = 9;
  for (int i = 0; i < kGrid; ++i) {
    for (int j = 0; j < kGrid; ++j) {
      const double u = (c.width - 1) * i / double(kGrid - 1);
      const double v = (c.height - 1) * j / double(kGrid - 1);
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
  // a hair of slack so that an exact integer (f B / z) does not round up by float error
  constexpr double kEps = 1e-6;
  return {static_cast<int>(std::floor(lo + kEps)), static_cast<int>(std::ceil(hi - kEps)),
          static_cast<int>(std::ceil(dy_max - kEps))};
}

bool StereoFrameOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (!(z_min > 0 && z_max > z_min && std::isfinite(z_max)))
    return fail("stereo frame: need 0 < z_min < z_max, both finite [m]");
  if (!(disparity_sigma >= 0 && std::isfinite(disparity_sigma)))
    return fail("stereo frame: disparity_sigma must be finite and >= 0 [px]");
  if (!(min_coverage >= 0 && min_coverage <= 1))
    return fail("stereo frame: min_coverage must be in [0, 1]");
  return true;
}

StereoFrame DepthFrameFromPair(const cv::Mat& left, const cv::Mat& right,
                               const StereoCalibration& calibration,
                               const Eigen::Isometry3d& world_T_left,
                               const StereoFrameOptions& options, double timestamp) {
  std::string why;
  if (!options.IsValid(&why)) throw Error(why);
  if (!calibration.IsValid(&why)) throw Error("stereo frame: invalid calibration: " + why);
  if (left.empty() || right.empty()) throw Error("stereo frame: an image of the pair is empty");
  if (left.size() != right.size())
    throw Error("stereo frame: the left image is " + std::to_string(left.cols) + "x" +
                std::to_string(left.rows) + " but the right one " + std::to_string(right.cols) +
                "x" + std::to_string(right.rows));
  if (left.cols != calibration.width || left.rows != calibration.height)
    throw Error("stereo frame: the images are " + std::to_string(left.cols) + "x" +
                std::to_string(left.rows) + " but the calibration is for " +
                std::to_string(calibration.width) + "x" + std::to_string(calibration.height));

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
  f.camera.width = calibration.width;
  f.camera.height = calibration.height;
  f.camera.fx = calibration.K_left(0, 0);
  f.camera.fy = calibration.K_left(1, 1);
  f.camera.cx = calibration.K_left(0, 2);
  f.camera.cy = calibration.K_left(1, 2);
  f.camera.world_T_camera = world_T_left;
  if (l.type() == CV_8UC3) {
    f.rgb = l.clone();
  } else if (l.type() == CV_8UC1) {
    cv::cvtColor(l, f.rgb, cv::COLOR_GRAY2BGR);
  }
  f.timestamp = timestamp;
  // Random depth error of a stereo pair: the disparity's sub-pixel error scaled by Z^2 / (f B).
  f.noise.focal_baseline = f.camera.fx * calibration.T.norm();
  f.noise.axial_quadratic = 0;
  f.noise.axial_offset = 0;
  f.noise.disparity_step = options.disparity_sigma * std::sqrt(12.0);  // uniform-equivalent step

  const double coverage = static_cast<double>(cv::countNonZero(f.depth == f.depth)) /
                          static_cast<double>(f.depth.total());
  if (coverage < options.min_coverage) {
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "stereo frame: only %.2f %% of the pixels have depth (at least %.2f %% "
                  "expected): no texture, or the pair does not overlap",
                  100 * coverage, 100 * options.min_coverage);
    out.problem = buf;
  }
  return out;
}

}  // namespace cb::perception::stereo
