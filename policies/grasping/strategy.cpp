#include "policies/grasping/strategy.h"

#include <algorithm>
#include <limits>
#include <numeric>

#include "cell/error.h"

namespace cb::policies {

const char* GraspStrategyName(GraspStrategy strategy) {
  return strategy == GraspStrategy::kFlatnessPriority ? "flatness" : "height";
}

GraspStrategy GraspStrategyFromName(std::string_view name) {
  if (name == "flatness") return GraspStrategy::kFlatnessPriority;
  if (name == "height") return GraspStrategy::kHeightPriority;
  throw Error("unknown grasp strategy '" + std::string(name) +
              "' (expected 'flatness' or 'height')");
}

GraspStrategy StrategyForAttempt(int attempt, GraspStrategy first) {
  const GraspStrategy other = first == GraspStrategy::kFlatnessPriority
                                  ? GraspStrategy::kHeightPriority
                                  : GraspStrategy::kFlatnessPriority;
  return (attempt % 2 == 0) ? first : other;
}

std::vector<int> CandidatesInRankOrder(const std::vector<perception::GraspCandidate>& candidates,
                                       GraspStrategy strategy) {
  std::vector<int> order(candidates.size());
  std::iota(order.begin(), order.end(), 0);
  auto rank = [&](int i) {
    const int r = strategy == GraspStrategy::kFlatnessPriority ? candidates[i].flatness_rank
                                                               : candidates[i].height_rank;
    return r < 0 ? std::numeric_limits<int>::max() : r;
  };
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return rank(a) < rank(b); });
  return order;
}

}  // namespace cb::policies
