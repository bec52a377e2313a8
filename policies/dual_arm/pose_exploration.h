#pragma once
// The pose exploration of thesis Alg. 7 ("The Pose Exploration Algorithm for Planing Dual-Arms
// Grasping"): when the ideal grasping directions D_L, D_R of the two arms cannot be planned, try
// directions offset from them in steps of d_I, up to N_E steps, and keep the planable pair with
// the smallest whole error.
//
// Our reading of the thesis's pseudo code, and where we had to choose:
// - An offset is a rotation of the grasping (approach) direction about the vertical, applied to
//   the ideal direction of that arm. The thesis loops d = 0, d_I, ..., N_E d_I for each arm and
//   calls N_E "the maximum numbers of exploration in each side": we explore both sides of the
//   ideal direction, in the order 0, +d_I, -d_I, +2 d_I, -2 d_I, ..., +N_E d_I, -N_E d_I
//   (2 N_E + 1 directions per arm), the left arm in the outer loop as in the thesis.
// - The error of an arm is e = |offset| / d_I, the whole error e_lr = e_l x e_r as in the thesis,
//   and a pair replaces the best only when its error is strictly smaller. With the product alone
//   every pair with one ideal arm scores 0 whatever the other arm's offset, so among equal
//   products we prefer the smaller e_l + e_r (then the first found): this changes the answer
//   only between pairs the thesis's rule cannot tell apart.

#include <functional>
#include <string>
#include <vector>

namespace cb::policies {

/// Options of Alg. 7. The thesis gives no values for d_I and N_E.
struct PoseExplorationOptions {
  /// [rad] d_I, the direction interval: 10 deg, so that N_E = 3 spans +-30 deg, within which a
  /// grasp across a straight edge still meets the edge at >= 60 deg.
  double interval = 10.0 * 3.14159265358979323846 / 180.0;
  /// N_E, explorations on each side of the ideal direction.
  int max_explorations = 3;
  bool IsValid(std::string* why) const;
};

/// The offsets tried for one arm, in order: 0, +d_I, -d_I, ..., +N_E d_I, -N_E d_I [rad].
std::vector<double> ExplorationOffsets(const PoseExplorationOptions& options);

/// Alg. 7's answer.
struct PoseExplorationResult {
  bool ok = false;        ///< a planable pair was found
  bool ideal = false;     ///< it was the ideal pair (D_L, D_R) itself
  double left = 0;        ///< [rad] offset of the left arm's grasping direction
  double right = 0;       ///< [rad] offset of the right arm's
  double error = 0;       ///< e_l x e_r of the answer
  int evaluations = 0;    ///< calls of the predicate
};

/// A planability predicate on the offsets (left, right) [rad] from the ideal directions.
using PairPlanable = std::function<bool(double left, double right)>;

/// Alg. 7 on a predicate (deterministic: the order above).
PoseExplorationResult ExplorePoses(const PoseExplorationOptions& options,
                                   const PairPlanable& planable);

/// The one-arm analogue used by the single-arm fallback: the first planable offset in the order
/// of ExplorationOffsets (the smallest |offset|, + before -).
PoseExplorationResult ExploreSingle(const PoseExplorationOptions& options,
                                    const std::function<bool(double)>& planable);

}  // namespace cb::policies
