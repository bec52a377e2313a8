// Stage 6: multi-scale ridge detection and ridge non-maximum suppression (thesis 3.5, Alg. 2).
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <string>

#include "cell/error.h"
#include "perception/surface/internal.h"
#include "perception/surface/surface.h"

namespace cb::perception {
namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

bool RidgeOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = "RidgeOptions: " + m;
    return false;
  };
  if (levels < 1 || levels > 3) return fail("levels must be 1, 2 or 3");
  if (!(level_sigma > 0) || !(level_factor > 1) || !std::isfinite(level_factor))
    return fail("need level_sigma > 0 [px] and level_factor > 1");
  for (int l = 0; l < levels; ++l)
    if (!(thresholds[l] > 0 && std::isfinite(thresholds[l])))
      return fail("thresholds must be positive and finite [1/m]");
  std::string w;
  if (!level_derivatives.IsValid(&w)) return fail(w);
  if (border < 0) return fail("border must be >= 0 px");
  return true;
}

void DetectRidges(const RidgeOptions& options, const CameraModel& camera, SurfaceMaps* maps) {
  std::string why;
  if (!options.IsValid(&why)) throw Error("DetectRidges: " + why);
  const cv::Size size = maps->valid.size();
  if (maps->k_max.size() != size || maps->depth.size() != size)
    throw Error("DetectRidges: run ComputeCurvatures first (k_max or depth missing)");
  maps->ridges = internal::Zeros(size, CV_8U);
  if (cv::countNonZero(maps->valid) == 0) return;

  // Pixels near the outside of `valid` see filled-in depth in their neighbourhood.
  cv::Mat core = maps->valid.clone();
  if (options.border > 0) {
    cv::Mat frame_border = internal::Zeros(size, CV_8U);
    frame_border.setTo(255);
    cv::rectangle(frame_border, {0, 0}, {size.width - 1, size.height - 1}, 0, 1);
    cv::erode(core & frame_border, core,
              cv::getStructuringElement(cv::MORPH_RECT,
                                        {2 * options.border + 1, 2 * options.border + 1}));
  }
  // Level 1: the full-resolution k_max.
  cv::Mat raw = (maps->k_max > options.thresholds[0]) & core;
  // Levels 2..n: Gaussian pyramid (blur sigma sqrt 2, sub-sampling by sqrt 2; thesis 3.5),
  // built over the valid region's bounding box plus a margin (the cloth is usually a fraction of
  // the image); the camera's principal point moves with the crop.
  constexpr int kMargin = 16;  // [px] > the blur and derivative kernels' radii at every level
  const cv::Rect box = internal::ValidBox(core);
  if (box.area() == 0) {
    maps->ridges = internal::Zeros(size, CV_8U);
    return;
  }
  const cv::Rect roi = (box + cv::Size(2 * kMargin, 2 * kMargin) - cv::Point(kMargin, kMargin)) &
                       cv::Rect(0, 0, size.width, size.height);
  cv::Mat level = maps->depth(roi);
  cv::Mat level_valid = core(roi);
  CameraModel cam = camera;
  cam.width = roi.width;
  cam.height = roi.height;
  cam.cx -= roi.x;
  cam.cy -= roi.y;
  cv::Mat raw_roi = raw(roi);
  const cv::Mat& level_valid_full = core;
  for (int l = 1; l < options.levels; ++l) {
    const CameraModel next = cam.Scaled(1.0 / options.level_factor);
    if (next.width < 3 || next.height < 3) break;
    cv::Mat blurred, down, down_valid;
    cv::GaussianBlur(level, blurred, {0, 0}, options.level_sigma, options.level_sigma,
                     cv::BORDER_REPLICATE);
    cv::resize(blurred, down, {next.width, next.height}, 0, 0, cv::INTER_LINEAR);
    cv::resize(level_valid, down_valid, {next.width, next.height}, 0, 0, cv::INTER_NEAREST);
    // k_max of the level (stage 3 and Eq. 3.2-3.4 per pixel, without the maps).
    const PixelDerivatives g = GaussianDerivatives(down, options.level_derivatives);
    cv::Mat hit = internal::Zeros(down.size(), CV_8U), up;
    const double ifx = 1.0 / next.fx, ify = 1.0 / next.fy;
    const cv::Rect box = internal::ValidBox(down_valid);
    for (int v = box.y; v < box.y + box.height; ++v) {
      const uint8_t* ok = down_valid.ptr<uint8_t>(v);
      uint8_t* out = hit.ptr<uint8_t>(v);
      const double b = (v - next.cy) * ify;
      for (int u = box.x; u < box.x + box.width; ++u) {
        if (!ok[u]) continue;
        const internal::MetricPoint m = internal::ToMetric(
            g.z.at<float>(v, u), g.zu.at<float>(v, u), g.zv.at<float>(v, u), g.zuu.at<float>(v, u),
            g.zvv.at<float>(v, u), g.zuv.at<float>(v, u), (u - next.cx) * ifx, b, ifx, ify);
        if (m.ok &&
            internal::CurvaturesOf(m.hx, m.hy, m.hxx, m.hxy, m.hyy).kmax > options.thresholds[l])
          out[u] = 255;
      }
    }
    cv::resize(hit, up, roi.size(), 0, 0, cv::INTER_NEAREST);
    raw_roi |= up & level_valid_full(roi);
    level = down;
    level_valid = down_valid;
    cam = next;
  }

  // Alg. 2: keep a raw ridge pixel if it is the maximum of the magnitude (height, or k_max)
  // among its two neighbours along the direction of maximal curvature, discretised to
  // 8 directions. Ties are broken to one side (strict on one neighbour) so that a crest lying
  // exactly between two pixels keeps one of them.
  const cv::Mat& mag = options.magnitude == RidgeMagnitude::kHeight ? maps->height : maps->k_max;
  cv::Mat nms = internal::Zeros(size, CV_8U);
  for (int v = 0; v < size.height; ++v) {
    const uint8_t* r = raw.ptr<uint8_t>(v);
    for (int u = 0; u < size.width; ++u) {
      if (!r[u]) continue;
      const double th = maps->k_max_direction.at<float>(v, u);  // (-pi/2, pi/2]
      int du, dv;
      if (std::abs(th) < kPi / 8) {
        du = 1, dv = 0;
      } else if (std::abs(th) > 3 * kPi / 8) {
        du = 0, dv = 1;
      } else {
        du = 1, dv = th > 0 ? 1 : -1;
      }
      const int ua = u + du, va = v + dv, ub = u - du, vb = v - dv;
      auto value = [&](int x, int y) {
        if (x < 0 || y < 0 || x >= size.width || y >= size.height || !maps->valid.at<uint8_t>(y, x))
          return -1e30f;
        return mag.at<float>(y, x);
      };
      const float c = mag.at<float>(v, u);
      if (c >= value(ua, va) && c > value(ub, vb)) nms.at<uint8_t>(v, u) = 255;
    }
  }
  maps->ridges = options.thin ? internal::ThinLines(nms) : nms;
}

}  // namespace cb::perception
