#pragma once
// Single-arm flattening policy (thesis 3.6): one in-plane pull per iteration at the cloth border,
// along the perpendicular bisector of the highest-scoring wrinkle, away from it, with a magnitude
// linear in the wrinkle's score. No special treatment of corners (constraints 1-2 of 3.7.1).

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "cell/action.h"
#include "cell/frame.h"
#include "perception/types.h"

namespace cb::policies {

struct SingleArmOptions {
  /// Pull length per unit of wrinkle score [m]. The thesis scales force = 20 x score in its
  /// simulator's units (3.6 footnote 2, "practical experience"); our actuator is a displacement,
  /// so the constant is a length. Default: see docs/policies.md ("pull calibration").
  double metres_per_score = 0.012;
  double min_pull = 0.01;   ///< [m] shorter pulls are lengthened to this
  double max_pull = 0.20;   ///< [m] longer pulls are clipped (a gripper's reach per action)
  double speed = 0.2;       ///< [m/s] drag speed
  double grasp_radius = 0.015;  ///< [m] nodes held around the grasp point
  /// The grasp point is moved this far inside the border along the bisector [m], so that the
  /// gripper holds cloth rather than the edge's last pixel.
  double border_inset = 0.01;

  bool IsValid(std::string* why) const;
};

/// Why the policy chose what it chose (for pictures and trial records).
struct SingleArmDecision {
  std::optional<PullAction> pull;  ///< empty: no action possible (see `why_none`)
  std::string why_none;
  int wrinkle_index = -1;          ///< chosen wrinkle (the parse's largest: 0)
  double wrinkle_score = 0;
  Eigen::Vector2d centre_px = Eigen::Vector2d::Zero();   ///< wrinkle centre (PCA)
  Eigen::Vector2d end_a_px = Eigen::Vector2d::Zero(), end_b_px = Eigen::Vector2d::Zero();
  Eigen::Vector2d border_px = Eigen::Vector2d::Zero();   ///< where the bisector meets the border
  Eigen::Vector2d pull_dir_px = Eigen::Vector2d::Zero(); ///< unit, image space
};

/// Decides one pull from the frame (its mask gives the cloth border) and the detected wrinkles.
/// Works with wrinkles from either perception method (it uses only polyline/end points and score).
SingleArmDecision DecideSingleArmPull(const Frame& frame,
                                      const std::vector<perception::Wrinkle>& wrinkles,
                                      const SingleArmOptions& options = {});

}  // namespace cb::policies
