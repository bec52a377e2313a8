#include "policies/dual_arm/pose_exploration.h"

#include <cmath>
#include <limits>

namespace cb::policies {

bool PoseExplorationOptions::IsValid(std::string* why) const {
  if (!(std::isfinite(interval) && interval > 0)) {
    if (why) *why = "interval (d_I) must be positive";
    return false;
  }
  if (max_explorations < 0 || max_explorations > 90) {
    if (why) *why = "max_explorations (N_E) must be in [0, 90]";
    return false;
  }
  return true;
}

std::vector<double> ExplorationOffsets(const PoseExplorationOptions& options) {
  std::vector<double> out = {0.0};
  for (int k = 1; k <= options.max_explorations; ++k) {
    out.push_back(k * options.interval);
    out.push_back(-k * options.interval);
  }
  return out;
}

PoseExplorationResult ExplorePoses(const PoseExplorationOptions& options,
                                   const PairPlanable& planable) {
  PoseExplorationResult r;
  if (!options.IsValid(nullptr)) return r;
  ++r.evaluations;
  if (planable(0.0, 0.0)) {
    r.ok = r.ideal = true;
    return r;
  }
  const std::vector<double> offsets = ExplorationOffsets(options);
  double e_min = std::numeric_limits<double>::infinity(), s_min = e_min;
  for (double dl : offsets) {
    for (double dr : offsets) {
      if (dl == 0.0 && dr == 0.0) continue;  // the ideal pair, tried above
      const double el = std::round(std::abs(dl) / options.interval);
      const double er = std::round(std::abs(dr) / options.interval);
      const double e = el * er, s = el + er;
      // only a pair that could improve is planned (planning is the expensive part)
      if (!(e < e_min || (e == e_min && s < s_min))) continue;
      ++r.evaluations;
      if (!planable(dl, dr)) continue;
      r.ok = true;
      r.left = dl;
      r.right = dr;
      r.error = e;
      e_min = e;
      s_min = s;
    }
  }
  return r;
}

PoseExplorationResult ExploreSingle(const PoseExplorationOptions& options,
                                    const std::function<bool(double)>& planable) {
  PoseExplorationResult r;
  if (!options.IsValid(nullptr)) return r;
  for (double d : ExplorationOffsets(options)) {
    ++r.evaluations;
    if (planable(d)) {
      r.ok = true;
      r.ideal = d == 0.0;
      r.left = r.right = d;
      r.error = std::round(std::abs(d) / options.interval);
      return r;
    }
  }
  return r;
}

}  // namespace cb::policies
