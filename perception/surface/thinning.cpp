// One-pixel-wide lines from binary maps (used by the ridge and contour stages).
#include <array>
#include <cstdlib>
#include <vector>

#include "perception/surface/internal.h"

namespace cb::perception::internal {
namespace {

// Ring of the 8 neighbours, clockwise from north: P2..P9 in Zhang & Suen's notation.
constexpr std::array<int, 8> kDy = {-1, -1, 0, 1, 1, 1, 0, -1};
constexpr std::array<int, 8> kDx = {0, 1, 1, 1, 0, -1, -1, -1};

// Number of 8-connected components among the set ring pixels (positions i, j adjacent when
// their offsets differ by at most 1 in each coordinate).
int RingComponents(const std::array<bool, 8>& p) {
  std::array<int, 8> comp{};
  comp.fill(-1);
  int n = 0;
  for (int s = 0; s < 8; ++s) {
    if (!p[s] || comp[s] >= 0) continue;
    std::array<int, 8> stack{};
    int top = 0;
    stack[top++] = s;
    comp[s] = n;
    while (top > 0) {
      const int i = stack[--top];
      for (int j = 0; j < 8; ++j) {
        if (!p[j] || comp[j] >= 0) continue;
        if (std::abs(kDy[i] - kDy[j]) <= 1 && std::abs(kDx[i] - kDx[j]) <= 1) {
          comp[j] = n;
          stack[top++] = j;
        }
      }
    }
    ++n;
  }
  return n;
}

}  // namespace

cv::Mat ThinLines(const cv::Mat& binary) {
  // Work on a copy with a one-pixel empty frame: neighbours always exist.
  cv::Mat img = Zeros({binary.cols + 2, binary.rows + 2}, CV_8U);
  for (int y = 0; y < binary.rows; ++y) {
    const uint8_t* b = binary.ptr<uint8_t>(y);
    uint8_t* d = img.ptr<uint8_t>(y + 1) + 1;
    for (int x = 0; x < binary.cols; ++x) d[x] = b[x] ? 1 : 0;
  }
  auto ring = [&](int y, int x) {
    std::array<bool, 8> p{};
    for (int i = 0; i < 8; ++i) p[i] = img.at<uint8_t>(y + kDy[i], x + kDx[i]) != 0;
    return p;
  };
  // The set pixels, in raster order; only they are ever visited (lines are sparse).
  std::vector<cv::Point> live;
  for (int y = 1; y < img.rows - 1; ++y) {
    const uint8_t* r = img.ptr<uint8_t>(y);
    for (int x = 1; x < img.cols - 1; ++x)
      if (r[x]) live.emplace_back(x, y);
  }
  // Zhang-Suen: two sub-iterations until nothing changes. Candidates are collected first and
  // deleted together (parallel semantics of the original algorithm).
  std::vector<cv::Point> del;
  bool changed = true;
  while (changed) {
    changed = false;
    for (int pass = 0; pass < 2; ++pass) {
      del.clear();
      for (const cv::Point& q : live) {
        const auto p = ring(q.y, q.x);
        int b = 0, a = 0;
        for (int i = 0; i < 8; ++i) {
          b += p[i];
          a += (!p[i] && p[(i + 1) % 8]);
        }
        if (b < 2 || b > 6 || a != 1) continue;
        // p[0] = N (P2), p[2] = E (P4), p[4] = S (P6), p[6] = W (P8).
        const bool c1 = pass == 0 ? !(p[0] && p[2] && p[4]) : !(p[0] && p[2] && p[6]);
        const bool c2 = pass == 0 ? !(p[2] && p[4] && p[6]) : !(p[0] && p[4] && p[6]);
        if (c1 && c2) del.push_back(q);
      }
      for (const auto& q : del) img.at<uint8_t>(q.y, q.x) = 0;
      if (!del.empty()) {
        changed = true;
        std::erase_if(live, [&](const cv::Point& q) { return img.at<uint8_t>(q.y, q.x) == 0; });
      }
    }
  }
  // Staircase elbows: two set 4-neighbours in adjacent directions (they touch diagonally), the
  // ring stays one 8-connected piece without this pixel, and it is not an end point. Sequential
  // in raster order (each removal is seen by the next test).
  for (const cv::Point& q : live) {
    const auto p = ring(q.y, q.x);
    int b = 0;
    for (bool s : p) b += s;
    const bool elbow = (p[0] && p[2]) || (p[2] && p[4]) || (p[4] && p[6]) || (p[6] && p[0]);
    if (b >= 2 && elbow && RingComponents(p) == 1) img.at<uint8_t>(q.y, q.x) = 0;
  }
  cv::Mat out(binary.size(), CV_8U);
  for (int y = 0; y < binary.rows; ++y) {
    const uint8_t* s = img.ptr<uint8_t>(y + 1) + 1;
    uint8_t* d = out.ptr<uint8_t>(y);
    for (int x = 0; x < binary.cols; ++x) d[x] = s[x] ? 255 : 0;
  }
  return out;
}

}  // namespace cb::perception::internal
