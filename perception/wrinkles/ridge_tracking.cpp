#include "perception/wrinkles/ridge_tracking.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <opencv2/imgproc.hpp>
#include <tuple>

#include "cell/error.h"

namespace cb::perception {
namespace {

// 8-neighbourhood in a fixed order (determinism of the tracking order).
constexpr int kDu[8] = {1, 1, 0, -1, -1, -1, 0, 1};
constexpr int kDv[8] = {0, 1, 1, 1, 0, -1, -1, -1};

bool SetWhy(std::string* why, const std::string& text) {
  if (why) *why = text;
  return false;
}

// Union-find with deterministic representatives (the smaller index wins).
struct UnionFind {
  explicit UnionFind(int n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int Find(int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  }
  void Unite(int a, int b) {
    a = Find(a);
    b = Find(b);
    if (a == b) return;
    if (a < b) std::swap(a, b);
    parent[a] = b;
  }
  std::vector<int> parent;
};

void CheckSameSize(const cv::Mat& a, const cv::Mat& b, const char* what) {
  if (!b.empty() && b.size() != a.size()) {
    throw Error(std::string("wrinkles: ") + what + " is " + std::to_string(b.cols) + "x" +
                std::to_string(b.rows) + " but the ridge map is " + std::to_string(a.cols) + "x" +
                std::to_string(a.rows));
  }
}

}  // namespace

bool JunctionOptions::IsValid(std::string* why) const {
  if (!(rejoin_angle >= 0 && rejoin_angle <= 1.5708))
    return SetWhy(why, "junction.rejoin_angle must be in [0, pi/2] rad");
  if (attach_distance_px < 1 || attach_distance_px > 10)
    return SetWhy(why, "junction.attach_distance_px must be in [1, 10]");
  if (!(end_direction_px >= 2 && end_direction_px <= 50))
    return SetWhy(why, "junction.end_direction_px must be in [2, 50]");
  return true;
}

bool GroupingOptions::IsValid(std::string* why) const {
  if (!(max_gap >= 0 && std::isfinite(max_gap)))
    return SetWhy(why, "grouping.max_gap must be finite and >= 0 (0 = unbounded)");
  return true;
}

JunctionCut CutRidgesAtJunctions(const cv::Mat& ridges, const cv::Mat& shape_type,
                                 const JunctionOptions& options) {
  JunctionCut cut;
  if (ridges.empty()) return cut;
  if (ridges.type() != CV_8U) throw Error("wrinkles: the ridge map must be CV_8U");
  CheckSameSize(ridges, shape_type, "the shape-type map");
  cut.ridges = ridges.clone();
  cut.junction_labels = cv::Mat::zeros(ridges.size(), CV_32S);
  if (!options.enabled || shape_type.empty() || options.junction_types.empty()) return cut;
  if (shape_type.type() != CV_8U) throw Error("wrinkles: the shape-type map must be CV_8U");
  bool is_junction[256] = {};
  for (ShapeType t : options.junction_types) is_junction[static_cast<uint8_t>(t)] = true;
  cv::Mat removed = cv::Mat::zeros(ridges.size(), CV_8U);
  bool any = false;
  for (int v = 0; v < ridges.rows; ++v) {
    const uint8_t* r = ridges.ptr<uint8_t>(v);
    const uint8_t* s = shape_type.ptr<uint8_t>(v);
    uint8_t* out = cut.ridges.ptr<uint8_t>(v);
    uint8_t* rem = removed.ptr<uint8_t>(v);
    for (int u = 0; u < ridges.cols; ++u) {
      if (r[u] && is_junction[s[u]]) {
        out[u] = 0;
        rem[u] = 255;
        any = true;
      }
    }
  }
  if (any) {
    cut.junction_count =
        cv::connectedComponents(removed, cut.junction_labels, 8, CV_32S) - 1;  // minus background
  }
  return cut;
}

std::vector<RidgeSegment> TrackRidgeSegments(const cv::Mat& ridges) {
  std::vector<RidgeSegment> segments;
  if (ridges.empty()) return segments;
  if (ridges.type() != CV_8U) throw Error("wrinkles: the ridge map must be CV_8U");
  // Alg. 3: grow each segment from its seed through its active points until it stops growing;
  // tracked pixels are removed from the pool ("visited").
  cv::Mat visited = cv::Mat::zeros(ridges.size(), CV_8U);
  auto is_ridge = [&](int u, int v) {
    return u >= 0 && v >= 0 && u < ridges.cols && v < ridges.rows && ridges.at<uint8_t>(v, u);
  };
  for (int v0 = 0; v0 < ridges.rows; ++v0) {
    for (int u0 = 0; u0 < ridges.cols; ++u0) {
      if (!ridges.at<uint8_t>(v0, u0) || visited.at<uint8_t>(v0, u0)) continue;
      RidgeSegment seg;
      seg.pixels.emplace_back(u0, v0);
      visited.at<uint8_t>(v0, u0) = 1;
      for (size_t head = 0; head < seg.pixels.size(); ++head) {  // active points
        const cv::Point p = seg.pixels[head];
        for (int k = 0; k < 8; ++k) {
          const int u = p.x + kDu[k], v = p.y + kDv[k];
          if (is_ridge(u, v) && !visited.at<uint8_t>(v, u)) {
            visited.at<uint8_t>(v, u) = 1;
            seg.pixels.emplace_back(u, v);
          }
        }
      }
      // End points: at most one neighbour inside the segment (every neighbour that is a ridge
      // pixel belongs to this segment, by 8-connectivity).
      for (const cv::Point& p : seg.pixels) {
        int n = 0;
        for (int k = 0; k < 8; ++k) n += is_ridge(p.x + kDu[k], p.y + kDv[k]) ? 1 : 0;
        if (n <= 1) seg.ends.push_back(p);
      }
      if (seg.ends.empty()) {
        seg.ends.push_back(seg.pixels.front());
        if (seg.pixels.size() > 1) seg.ends.push_back(seg.pixels.back());
      }
      segments.push_back(std::move(seg));
    }
  }
  return segments;
}

std::vector<int> RejoinAtJunctions(const std::vector<RidgeSegment>& segments,
                                   const JunctionCut& cut, const JunctionOptions& options) {
  const int n = static_cast<int>(segments.size());
  UnionFind uf(n);
  if (cut.junction_count > 0 && !cut.junction_labels.empty()) {
    const cv::Mat& labels = cut.junction_labels;
    // For every end next to a junction blob: (blob, segment, outward unit direction).
    struct End {
      int blob, segment;
      double dx, dy;
    };
    std::vector<End> ends;
    const int a = options.attach_distance_px;
    const double r2 = options.end_direction_px * options.end_direction_px;
    for (int s = 0; s < n; ++s) {
      for (const cv::Point& e : segments[s].ends) {
        int blob = 0;
        for (int dv = -a; dv <= a; ++dv) {
          for (int du = -a; du <= a; ++du) {
            const int u = e.x + du, v = e.y + dv;
            if (u < 0 || v < 0 || u >= labels.cols || v >= labels.rows) continue;
            const int l = labels.at<int>(v, u);
            if (l > 0 && (blob == 0 || l < blob)) blob = l;
          }
        }
        if (blob == 0) continue;
        // Outward direction: from the mean of the nearby piece pixels to the end.
        double mx = 0, my = 0;
        int m = 0;
        for (const cv::Point& p : segments[s].pixels) {
          const double dx = p.x - e.x, dy = p.y - e.y;
          if (dx * dx + dy * dy <= r2) {
            mx += p.x;
            my += p.y;
            ++m;
          }
        }
        const double dx = e.x - mx / m, dy = e.y - my / m;
        const double len = std::hypot(dx, dy);
        if (len < 0.5) continue;  // too short a piece to have a direction
        ends.push_back({blob, s, dx / len, dy / len});
      }
    }
    // Pair ends at the same blob whose directions are most nearly opposite, best first.
    std::vector<std::tuple<double, int, int>> pairs;  // (deviation angle, end i, end j)
    for (size_t i = 0; i < ends.size(); ++i) {
      for (size_t j = i + 1; j < ends.size(); ++j) {
        if (ends[i].blob != ends[j].blob || ends[i].segment == ends[j].segment) continue;
        const double c = -(ends[i].dx * ends[j].dx + ends[i].dy * ends[j].dy);
        const double dev = std::acos(std::clamp(c, -1.0, 1.0));
        if (dev <= options.rejoin_angle) pairs.emplace_back(dev, static_cast<int>(i), j);
      }
    }
    std::sort(pairs.begin(), pairs.end());
    std::vector<char> used(ends.size(), 0);
    for (const auto& [dev, i, j] : pairs) {
      if (used[i] || used[j]) continue;
      used[i] = used[j] = 1;
      uf.Unite(ends[i].segment, ends[j].segment);
    }
  }
  std::vector<int> groups(n);
  for (int s = 0; s < n; ++s) groups[s] = uf.Find(s);
  return groups;
}

std::vector<std::vector<cv::Point>> GroupSegments(const std::vector<RidgeSegment>& segments,
                                                  const std::vector<int>& initial_groups,
                                                  const cv::Mat& shape_type, double pixel_pitch,
                                                  const GroupingOptions& options) {
  const int n = static_cast<int>(segments.size());
  if (!initial_groups.empty() && static_cast<int>(initial_groups.size()) != n)
    throw Error("wrinkles: GroupSegments got " + std::to_string(initial_groups.size()) +
                " initial group ids for " + std::to_string(n) + " segments");
  UnionFind uf(n);
  for (int s = 0; s < n && !initial_groups.empty(); ++s) {
    if (initial_groups[s] < 0 || initial_groups[s] >= n)
      throw Error("wrinkles: GroupSegments initial group id out of range");
    uf.Unite(s, initial_groups[s]);
  }
  // Eq. 3.7: distance between two segments = the smallest distance between their active points
  // that lie in the same 'ridge' region; infinite otherwise. Single-linkage merging of every
  // finite (and, if bounded, short enough) pair gives the same groups as Alg. 4's repeated
  // merging of the closest pair, independently of the order.
  cv::Mat region;
  // Without a shape-type map there is no ridge region: every distance is infinite.
  const bool can_merge = !options.require_ridge_region || !shape_type.empty();
  if (options.require_ridge_region && !shape_type.empty()) {
    if (shape_type.type() != CV_8U) throw Error("wrinkles: the shape-type map must be CV_8U");
    cv::Mat is_ridge = shape_type == static_cast<uint8_t>(ShapeType::kRidge);
    cv::connectedComponents(is_ridge, region, 8, CV_32S);
  }
  const double max_gap_px =
      options.max_gap > 0 && pixel_pitch > 0 ? options.max_gap / pixel_pitch : 0.0;
  auto label_of = [&](const cv::Point& p) {
    if (region.empty()) return 1;
    if (p.x < 0 || p.y < 0 || p.x >= region.cols || p.y >= region.rows) return 0;
    return region.at<int>(p);
  };
  // Active points by region label (ordered map: deterministic), then pairs within a label.
  std::map<int, std::vector<std::pair<int, cv::Point>>> by_region;  // label -> (segment, point)
  for (int i = 0; i < n && can_merge; ++i)
    for (const cv::Point& a : segments[i].ends)
      if (const int l = label_of(a); l != 0) by_region[l].emplace_back(i, a);
  for (const auto& [label, pts] : by_region) {
    if (max_gap_px <= 0) {  // unbounded: everything in the region is at finite distance
      for (size_t k = 1; k < pts.size(); ++k) uf.Unite(pts[0].first, pts[k].first);
      continue;
    }
    for (size_t a = 0; a < pts.size(); ++a) {
      for (size_t b = a + 1; b < pts.size(); ++b) {
        if (pts[a].first == pts[b].first) continue;
        const cv::Point d = pts[a].second - pts[b].second;
        if (std::hypot(d.x, d.y) <= max_gap_px) uf.Unite(pts[a].first, pts[b].first);
      }
    }
  }
  // Collect in order of each group's first segment.
  std::vector<int> slot(n, -1);
  std::vector<std::vector<cv::Point>> groups;
  for (int s = 0; s < n; ++s) {
    const int root = uf.Find(s);
    if (slot[root] < 0) {
      slot[root] = static_cast<int>(groups.size());
      groups.emplace_back();
    }
    auto& g = groups[slot[root]];
    g.insert(g.end(), segments[s].pixels.begin(), segments[s].pixels.end());
  }
  return groups;
}

}  // namespace cb::perception
