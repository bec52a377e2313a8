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
  std::vector<float> res(s.size());
  for (size_t i = 0; i < s.size(); ++i) res[i] = std::abs(s[i].z - float(plane.At(s[i].u, s[i].v)));
  std::vector<float> sorted = res;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const float cut = std::max(3.0f * sorted[sorted.size() / 2], 1e-3f);
  for (size_t i = 0; i < s.size(); ++i) use[i] = res[i] <= cut;
  ReferencePlane refit;
  if (Solve(s, use, &refit)) plane = refit;
  return plane;
}

}  // namespace cb::perception
