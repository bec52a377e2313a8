// Stage 5: shape index (Eq. 3.6), its nine types and the majority rank filter (thesis 3.5).
#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "cell/error.h"
#include "perception/surface/internal.h"
#include "perception/surface/surface.h"

namespace cb::perception {
namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

bool ShapeIndexOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = "ShapeIndexOptions: " + m;
    return false;
  };
  if (!(planar_curvedness >= 0 && std::isfinite(planar_curvedness)))
    return fail("planar_curvedness must be finite and >= 0 [1/m]");
  if (majority_radius < 0 || majority_radius > 50)
    return fail("majority_radius must be in [0, 50] px");
  return true;
}

ShapeType ShapeTypeOf(double s) {
  // Nine intervals of width 0.25, the outer two of width 0.125 (thesis author's code).
  static constexpr std::array<double, 8> kEdges = {-0.875, -0.625, -0.375, -0.125,
                                                   0.125,  0.375,  0.625,  0.875};
  int k = 0;
  while (k < 8 && s >= kEdges[k]) ++k;
  return static_cast<ShapeType>(k);
}

cv::Mat MajorityFilter(const cv::Mat& labels, const cv::Mat& valid, int radius, uint8_t fill) {
  if (labels.type() != CV_8UC1 || valid.type() != CV_8UC1 || labels.size() != valid.size())
    throw Error("MajorityFilter: labels and valid must be CV_8U of the same size");
  if (radius < 0) throw Error("MajorityFilter: radius must be >= 0");
  const int rows = labels.rows, cols = labels.cols;
  cv::Mat out(labels.size(), CV_8U, cv::Scalar(fill));
  // Compact the labels present, so the histogram and its arg-max stay small.
  std::array<int, 256> index;
  index.fill(-1);
  std::vector<uint8_t> present;
  for (int y = 0; y < rows; ++y) {
    const uint8_t* l = labels.ptr<uint8_t>(y);
    const uint8_t* m = valid.ptr<uint8_t>(y);
    for (int x = 0; x < cols; ++x)
      if (m[x] && index[l[x]] < 0) {
        index[l[x]] = 0;
        present.push_back(l[x]);
      }
  }
  std::sort(present.begin(), present.end());
  for (size_t i = 0; i < present.size(); ++i) index[present[i]] = static_cast<int>(i);
  const int n = static_cast<int>(present.size());
  if (n == 0) return out;
  // Disk half-widths per row offset.
  std::vector<int> half(2 * radius + 1);
  for (int dy = -radius; dy <= radius; ++dy)
    half[dy + radius] = static_cast<int>(std::floor(std::sqrt(double(radius * radius - dy * dy))));
  // Compact label index per pixel, -1 where invalid, padded by the radius: no bounds checks in
  // the sliding loop.
  cv::Mat idx(rows + 2 * radius, cols + 2 * radius, CV_16S, cv::Scalar(-1));
  for (int y = 0; y < rows; ++y) {
    const uint8_t* l = labels.ptr<uint8_t>(y);
    const uint8_t* m = valid.ptr<uint8_t>(y);
    int16_t* d = idx.ptr<int16_t>(y + radius) + radius;
    for (int x = 0; x < cols; ++x) d[x] = m[x] ? static_cast<int16_t>(index[l[x]]) : -1;
  }
  std::vector<int> hist(n + 1);  // slot n counts invalid pixels (ignored)
  int* h = hist.data() + 1;      // h[-1] is the invalid slot
  std::vector<const int16_t*> row_ptr(2 * radius + 1);
  // Sliding histogram along each row: move the disk one pixel right by removing its left edge
  // and adding its new right edge. Only the valid pixels' bounding box needs outputs.
  const cv::Rect box = internal::ValidBox(valid);
  for (int y = box.y; y < box.y + box.height; ++y) {
    std::fill(hist.begin(), hist.end(), 0);
    for (int dy = -radius; dy <= radius; ++dy) {
      row_ptr[dy + radius] = idx.ptr<int16_t>(y + radius + dy) + radius;
      for (int dx = -half[dy + radius]; dx <= half[dy + radius]; ++dx)
        ++h[row_ptr[dy + radius][box.x + dx]];
    }
    const uint8_t* m = valid.ptr<uint8_t>(y);
    const uint8_t* l = labels.ptr<uint8_t>(y);
    uint8_t* o = out.ptr<uint8_t>(y);
    for (int x = box.x; x < box.x + box.width; ++x) {
      if (x > box.x) {
        for (int k = 0; k <= 2 * radius; ++k) {
          const int w = half[k];
          --h[row_ptr[k][x - 1 - w]];
          ++h[row_ptr[k][x + w]];
        }
      }
      if (!m[x]) continue;
      // Arg-max; ties keep the centre's label, else the lowest label (deterministic).
      const int centre = index[l[x]];
      int best = centre;
      for (int k = 0; k < n; ++k)
        if (h[k] > h[best]) best = k;
      o[x] = present[best];
    }
  }
  return out;
}

void ComputeShapeIndex(const ShapeIndexOptions& options, SurfaceMaps* maps) {
  std::string why;
  if (!options.IsValid(&why)) throw Error("ComputeShapeIndex: " + why);
  const cv::Size size = maps->valid.size();
  if (maps->k_max.size() != size) throw Error("ComputeShapeIndex: run ComputeCurvatures first");
  maps->shape_index = internal::Zeros(size, CV_32F);
  cv::Mat raw(size, CV_8U, cv::Scalar(static_cast<uint8_t>(ShapeType::kNone)));
  const double planar2 = options.planar_curvedness * options.planar_curvedness;
  const cv::Rect box = internal::ValidBox(maps->valid);
  for (int v = box.y; v < box.y + box.height; ++v) {
    const uint8_t* ok = maps->valid.ptr<uint8_t>(v);
    const float* kx = maps->k_max.ptr<float>(v);
    const float* kn = maps->k_min.ptr<float>(v);
    float* si = maps->shape_index.ptr<float>(v);
    uint8_t* t = raw.ptr<uint8_t>(v);
    for (int u = box.x; u < box.x + box.width; ++u) {
      if (!ok[u]) continue;
      const double a = kx[u], b = kn[u];
      if (0.5 * (a * a + b * b) < planar2) continue;  // planar: no type, index 0
      // Eq. 3.6 under the convex-positive convention; k_max - k_min >= 0 so atan2 is exact
      // also at umbilics (index +-1).
      const double s = 2.0 / kPi * std::atan2(a + b, a - b);
      si[u] = static_cast<float>(s);
      t[u] = static_cast<uint8_t>(ShapeTypeOf(s));
    }
  }
  maps->shape_type = options.majority_radius > 0
                         ? MajorityFilter(raw, maps->valid, options.majority_radius,
                                          static_cast<uint8_t>(ShapeType::kNone))
                         : raw;
}

}  // namespace cb::perception
