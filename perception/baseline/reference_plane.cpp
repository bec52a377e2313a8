#include "perception/baseline/reference_plane.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <vector>

namespace cb::perception {
namespace {

struct Sample {
  float u, v, z;
};

bool Solve(const std::vector<Sample>& s, const std::vector<char>& use, ReferencePlane* p) {
  // Normal equations in double precision (sums of u^2 stay exact enough at 2464 px).
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d atb = Eigen::Vector3d::Zero();
  int n = 0;
  for (size_t i = 0; i < s.size(); ++i) {
    if (!use[i]) continue;
    const Eigen::Vector3d row(1.0, s[i].u, s[i].v);
    ata += row * row.transpose();
    atb += row * (1.0 / double(s[i].z));
    ++n;
  }
  if (n < 3) return false;
  Eigen::LDLT<Eigen::Matrix3d> ldlt(ata);
  Eigen::Vector3d x = ldlt.solve(atb);
  if (!x.allFinite() || ldlt.info() != Eigen::Success) {
    // Degenerate support (all pixels on one line): fall back to the mean (Eq. 3.1).
    x = Eigen::Vector3d(atb(0) / n, 0, 0);
  }
  p->a = x(0);
  p->b = x(1);
  p->c = x(2);
  p->valid = std::isfinite(p->a) && p->a > 0;
  return p->valid;
}

}  // namespace

ReferencePlane FitReferencePlane(const cv::Mat& depth, const cv::Mat& support, int stride) {
  ReferencePlane plane;
  stride = std::max(stride, 1);
  // Every stride^2-th usable pixel in scan order (not a fixed lattice, which a regular pattern
  // of holes could miss entirely).
  std::vector<Sample> s;
  const int every = stride * stride;
  int k = 0;
  for (int v = 0; v < depth.rows; ++v) {
    const float* d = depth.ptr<float>(v);
    const uint8_t* m = support.ptr<uint8_t>(v);
    for (int u = 0; u < depth.cols; ++u)
      if (m[u] && std::isfinite(d[u]) && k++ % every == 0) s.push_back({float(u), float(v), d[u]});
  }
  if (s.size() < 3) return plane;
  std::vector<char> use(s.size(), 1);
  if (!Solve(s, use, &plane)) return plane;
  // Refit without the outliers of the current plane until the inlier set is stable. One refit
  // is not enough for a tall wrinkle: it pulls the first plane towards itself (a 2 cm ridge of
  // sigma 1.5 cm across a 0.5 x 0.4 m cloth by 0.5 mm), so its flanks up to ~1.5 mm stay
  // inliers and keep ~0.5 mm of that bias, as much as the thesis's sigma_1 (0.53 mm). Each
  // refit drops what lies above the cut; the flat cloth's residuals shrink, the cut with them
  // down to its 1 mm floor, and what remains is the bias of the wrinkle's tails under 1 mm
  // (~0.03 mm for that ridge).
  std::vector<float> res(s.size()), sorted;
  for (int iter = 0; iter < 10; ++iter) {
    for (size_t i = 0; i < s.size(); ++i)
      res[i] = std::abs(s[i].z - float(plane.At(s[i].u, s[i].v)));
    sorted = res;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const float cut = std::max(3.0f * sorted[sorted.size() / 2], 1e-3f);
    bool changed = false;
    for (size_t i = 0; i < s.size(); ++i) {
      const char in = res[i] <= cut;
      changed |= in != use[i];
      use[i] = in;
    }
    if (!changed) break;
    ReferencePlane refit;
    if (!Solve(s, use, &refit)) break;
    plane = refit;
  }
  return plane;
}

}  // namespace cb::perception
