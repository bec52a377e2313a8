// Stage 1: mask and NaN handling, hole filling (thesis 4.4.1 pre-processing).
#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "cell/error.h"
#include "perception/surface/internal.h"
#include "perception/surface/surface.h"

namespace cb::perception {
namespace {

// Push-pull interpolation: missing pixels (weight 0) take a smooth blend of the valid data
// from a pyramid of weighted averages. Valid pixels keep their value exactly.
cv::Mat PushPullFill(const cv::Mat& depth, const cv::Mat& source) {
  std::vector<cv::Mat> sum, weight;
  cv::Mat w;
  source.convertTo(w, CV_32F, 1.0 / 255.0);
  cv::Mat d = internal::Zeros(depth.size(), CV_32F);
  depth.copyTo(d, source);
  sum.push_back(d);
  weight.push_back(w);
  while (sum.back().rows > 1 || sum.back().cols > 1) {
    cv::Mat ds, ws;
    cv::pyrDown(sum.back(), ds);
    cv::pyrDown(weight.back(), ws);
    sum.push_back(ds);
    weight.push_back(ws);
    if (sum.back().rows <= 2 && sum.back().cols <= 2) break;
  }
  // Coarsest level: the weighted mean of whatever it holds (a constant if the weight is tiny).
  const int top = static_cast<int>(sum.size()) - 1;
  const double total_w = cv::sum(weight[top])[0];
  const double mean = total_w > 0 ? cv::sum(sum[top])[0] / total_w : 0.0;
  cv::Mat value(sum[top].size(), CV_32F);
  for (int y = 0; y < value.rows; ++y) {
    for (int x = 0; x < value.cols; ++x) {
      const float wt = weight[top].at<float>(y, x);
      value.at<float>(y, x) = wt > 1e-6f ? sum[top].at<float>(y, x) / wt : static_cast<float>(mean);
    }
  }
  for (int l = top - 1; l >= 0; --l) {
    cv::Mat up;
    cv::pyrUp(value, up, sum[l].size());
    cv::Mat next(sum[l].size(), CV_32F);
    for (int y = 0; y < next.rows; ++y) {
      const float* s = sum[l].ptr<float>(y);
      const float* wt = weight[l].ptr<float>(y);
      const float* u = up.ptr<float>(y);
      float* o = next.ptr<float>(y);
      for (int x = 0; x < next.cols; ++x) {
        // Blend by the fraction of valid data under this coarse pixel (exactly 0 or 1 at level 0).
        const float a = std::min(wt[x], 1.0f);
        o[x] = a > 1e-6f ? a * (s[x] / wt[x]) + (1.0f - a) * u[x] : u[x];
      }
    }
    value = next;
  }
  return value;
}

}  // namespace

bool PreprocessOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = "PreprocessOptions: " + m;
    return false;
  };
  if (!(min_depth > 0 && max_depth > min_depth && std::isfinite(max_depth)))
    return fail("need 0 < min_depth < max_depth (finite) [m]");
  if (max_hole_area < 0) return fail("max_hole_area must be >= 0 px");
  if (min_valid_pixels < 1) return fail("min_valid_pixels must be >= 1");
  return true;
}

PreprocessedDepth Preprocess(const Frame& frame, const PreprocessOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw Error("Preprocess: " + why);
  if (!frame.IsValid(&why)) throw Error("Preprocess: invalid frame: " + why);
  const int rows = frame.depth.rows, cols = frame.depth.cols;
  PreprocessedDepth out;
  out.camera = frame.camera;
  out.depth = internal::Zeros({cols, rows}, CV_32F);
  out.valid = internal::Zeros({cols, rows}, CV_8U);

  // Usable depth: finite and within the plausible range; cloth: the mask (or every pixel).
  cv::Mat data(rows, cols, CV_8U), cloth(rows, cols, CV_8U);
  for (int y = 0; y < rows; ++y) {
    const float* z = frame.depth.ptr<float>(y);
    const uint8_t* m = frame.mask.empty() ? nullptr : frame.mask.ptr<uint8_t>(y);
    uint8_t* d = data.ptr<uint8_t>(y);
    uint8_t* c = cloth.ptr<uint8_t>(y);
    for (int x = 0; x < cols; ++x) {
      d[x] =
          (std::isfinite(z[x]) && z[x] >= options.min_depth && z[x] <= options.max_depth) ? 255 : 0;
      c[x] = (m == nullptr || m[x] != 0) ? 255 : 0;
    }
  }
  cv::Mat valid = cloth & data;
  if (cv::countNonZero(valid) < options.min_valid_pixels) return out;

  // Holes: missing depth inside the cloth. Small ones enclosed by cloth become valid once
  // filled; the others (large, or open to the outside of the mask / the image border) are
  // filled for the fit only.
  cv::Mat holes = cloth & ~data;
  if (options.max_hole_area > 0 && cv::countNonZero(holes) > 0) {
    cv::Mat labels, stats, centroids;
    const int n = cv::connectedComponentsWithStats(holes, labels, stats, centroids, 8, CV_32S);
    std::vector<char> open(n, 0);
    cv::Mat near_outside;
    cv::dilate(~cloth, near_outside, cv::getStructuringElement(cv::MORPH_CROSS, {3, 3}));
    for (int y = 0; y < rows; ++y) {
      const int* l = labels.ptr<int>(y);
      const uint8_t* no = near_outside.ptr<uint8_t>(y);
      for (int x = 0; x < cols; ++x) {
        if (l[x] == 0) continue;
        if (no[x] || x == 0 || y == 0 || x == cols - 1 || y == rows - 1) open[l[x]] = 1;
      }
    }
    for (int y = 0; y < rows; ++y) {
      const int* l = labels.ptr<int>(y);
      uint8_t* v = valid.ptr<uint8_t>(y);
      for (int x = 0; x < cols; ++x) {
        if (l[x] != 0 && !open[l[x]] &&
            stats.at<int>(l[x], cv::CC_STAT_AREA) <= options.max_hole_area)
          v[x] = 255;
      }
    }
  }
  // Sources of the fill are the measured cloth pixels only (never the table around it).
  const cv::Mat source = cloth & data;
  cv::Mat clean = frame.depth.clone();
  clean.setTo(0, ~source);  // no NaN may enter the filter arithmetic
  out.depth = PushPullFill(clean, source);
  out.valid = valid;
  out.valid_count = cv::countNonZero(valid);

  // Reference depth: median over valid pixels (every second row and column: plenty of samples).
  std::vector<float> samples;
  samples.reserve(static_cast<size_t>(out.valid_count) / 4 + 16);
  for (int y = 0; y < rows; y += 2) {
    const float* z = out.depth.ptr<float>(y);
    const uint8_t* v = valid.ptr<uint8_t>(y);
    for (int x = 0; x < cols; x += 2)
      if (v[x]) samples.push_back(z[x]);
  }
  if (samples.empty()) {  // a valid region too thin to be sampled on the even grid
    for (int y = 0; y < rows; ++y)
      for (int x = 0; x < cols; ++x)
        if (valid.at<uint8_t>(y, x)) samples.push_back(out.depth.at<float>(y, x));
  }
  std::nth_element(samples.begin(), samples.begin() + samples.size() / 2, samples.end());
  out.reference_depth = samples[samples.size() / 2];
  return out;
}

}  // namespace cb::perception
