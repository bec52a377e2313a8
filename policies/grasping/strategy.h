#pragma once
// The two grasping strategies of thesis 4.5.1 and their alternation: height priority (the
// highest candidates first) and flatness priority (largest h / w, Eq. 4.5, first), "selected
// alternately until the grasping is completed". The first attempt uses flatness priority, as
// in the thesis's experiments (4.6.1: "the flatness-priority grasping is attempted first").

#include <string>
#include <string_view>
#include <vector>

#include "perception/types.h"

namespace cb::policies {

/// Which ranking of the grasp candidates an attempt follows.
enum class GraspStrategy {
  kFlatnessPriority,  ///< GraspCandidate::flatness_rank (0 = largest h / w)
  kHeightPriority,    ///< GraspCandidate::height_rank (0 = highest in the world)
};

/// "flatness" or "height".
const char* GraspStrategyName(GraspStrategy strategy);
/// Parses "flatness" / "height"; throws cb::Error naming the accepted names otherwise.
GraspStrategy GraspStrategyFromName(std::string_view name);

/// Strategy of attempt `attempt` (0-based): `first` on even attempts, the other on odd ones.
GraspStrategy StrategyForAttempt(int attempt,
                                 GraspStrategy first = GraspStrategy::kFlatnessPriority);

/// Indices of `candidates` in the strategy's rank order (rank 0 first). Candidates without a
/// rank (-1) come last in their input order; equal ranks keep the input order.
std::vector<int> CandidatesInRankOrder(const std::vector<perception::GraspCandidate>& candidates,
                                       GraspStrategy strategy);

}  // namespace cb::policies
