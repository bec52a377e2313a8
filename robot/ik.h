#pragma once
// Inverse kinematics of one arm with joint limits (our damped least squares; docs/robot.md has
// the measured success rate and time).

#include <Eigen/Geometry>
#include <string>

#include "robot/robot_model.h"

namespace cb::robot {

/// Options of the IK solver.
struct IkOptions {
  double position_tolerance = 1e-4;  ///< [m] (issue: FK agrees within 0.1 mm)
  double rotation_tolerance = 1e-3;  ///< [rad]
  int max_iterations = 200;
  /// Extra deterministic starts tried when the given seed fails: 8 fixed shapes aimed at the
  /// target, then seeded random ones (32: 99 % of random reachable targets, docs/robot.md).
  int restarts = 32;
  bool IsValid(std::string* why) const;
};

/// Result of an IK solve.
struct IkResult {
  bool ok = false;
  ArmJoints q{};              ///< the solution (within limits) when ok
  std::string why;            ///< "unreachable: ...", "joint limits", "did not converge", ...
  double position_error = 0;  ///< [m] at q
  double rotation_error = 0;  ///< [rad] at q
  int iterations = 0;
};

/// Joints q within limits with ForwardKinematics(arm, q) = target, starting from `seed`
/// (nearest solution to the seed is preferred). Deterministic. Never throws for an unreachable
/// target: ok = false with the reason.
IkResult SolveIk(const RobotModel& model, int arm, const Eigen::Isometry3d& target,
                 const ArmJoints& seed, const IkOptions& options = {});

/// Cheap reachability answer: the target position is within the arm's workspace shell and an
/// IK solve succeeds (the same as SolveIk(...).ok, with the reason when not).
bool Reachable(const RobotModel& model, int arm, const Eigen::Isometry3d& target,
               const ArmJoints& seed, std::string* why = nullptr);

}  // namespace cb::robot
