#pragma once
// The grasping strategy of thesis 4.5.1 / 4.6.1 behind the Policy interface. One attempt is a
// short sequence of decisions on one frame:
//   plan  (fresh frame)  candidates in the strategy's rank order (PlanGrasp) -> approach
//   close                the gripper closes in place; the touch signal says whether it holds
//   lift  (when held)    10 cm up and a 1 s hold; success when the touch signal is still on
//   retreat (otherwise)  open, rise, home; the next attempt captures a new frame
// Strategies alternate between attempts (flatness priority first); grasping points that failed
// are excluded (GraspPlannerOptions::exclusion_radius). Only what a real robot knows is used:
// the parse, the joints and the touch signal; a referee may add its own test (the suites check
// the held cloth's height with the simulator's ground truth).

#include <Eigen/Core>
#include <vector>

#include "policies/grasping/grasp_planner.h"
#include "policies/grasping/strategy.h"
#include "policies/policy.h"

namespace cb::policies {

struct GraspingPolicyOptions {
  /// Grasp attempts at most (the thesis's hardest case took 4).
  int max_attempts = 5;
  /// Strategy of the first attempt; later ones alternate (thesis 4.5.1, 4.6.1).
  GraspStrategy first_strategy = GraspStrategy::kFlatnessPriority;
  GraspPlannerOptions planner;
  bool IsValid(std::string* why) const;
};

class GraspingPolicy : public Policy {
 public:
  explicit GraspingPolicy(const GraspingPolicyOptions& options = {});
  std::string Name() const override { return "grasping"; }
  void Reset() override;
  Decision Decide(const Observation& observation) override;
  /// After close: {"touch_after_close"}; after the lift: {"touch_after_hold"}.
  nlohmann::json Judge(const std::vector<Outcome>& outcomes) override;

 private:
  enum class Step { kPlan, kClose, kAfterClose, kAfterLift, kAfterRetreat };
  Decision Plan(const Observation& obs);
  Decision Retreat(const Observation& obs, nlohmann::json details);
  bool Touch(const std::vector<Outcome>& outcomes) const;

  GraspingPolicyOptions options_;
  Step step_ = Step::kPlan;
  int attempt_ = 0;  // 0-based attempt in progress
  int arm_ = -1;     // arm of the attempt
  bool held_ = false;
  std::vector<Eigen::Vector3d> failed_points_;
  Eigen::Vector3d point_ = Eigen::Vector3d::Zero();  // grasping point of the attempt
};

}  // namespace cb::policies
