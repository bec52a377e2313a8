#pragma once
// Inverse kinematics of one arm with joint limits (our damped least squares; docs/robot.md has
// the measured success rate and time).

#include <Eigen/Geometry>
#include <string>

#include "robot/robot_model.h"

namespace cb::robot {

/// Options of the IK solver.
struct IkOptions {
  /// [m] the FK-vs-DH agreement asked of the model (0.1 mm), far below the thesis' grasp errors
  double position_tolerance = 1e-4;
  double rotation_tolerance = 1e-3;  ///< [rad] about 0.06 deg
  int max_iterations = 200;          ///< per start (a start also ends when it stalls)
  /// Extra deterministic starts tried when the given seed fails: 8 fixed shapes aimed at the
  /// target, then seeded random ones (32: 99 % of random reachable targets, docs/robot.md).
  int restarts = 32;
  /// False, with the reason in `why`, for non-positive tolerances or iteration counts.
  bool IsValid(std::string* why) const;
};

/// Result of an IK solve.
struct IkResult {
  bool ok = false;            ///< within both tolerances
  ArmJoints q{};              ///< the solution (within limits) when ok, else the best attempt
  std::string why;            ///< "unreachable: target ... beyond its reach ...", "unreachable:
                              ///< IK did not converge from 33 starts (...)", "invalid options: ..."
  double position_error = 0;  ///< [m] at q
  double rotation_error = 0;  ///< [rad] at q
  int iterations = 0;         ///< summed over the starts tried
};

/// Joints q within limits with ForwardKinematics(arm, q) = target, starting from `seed`
/// (nearest solution to the seed is preferred). Deterministic. Never throws for an unreachable
/// target: ok = false with the reason.
IkResult SolveIk(const RobotModel& model, int arm, const Eigen::Isometry3d& target,
                 const ArmJoints& seed, const IkOptions& options = {});

/// Reachability answer: the target position is within a bound of the arm's reach (a cheap
/// first test) and an IK solve with default options succeeds (the same as SolveIk(...).ok,
/// with the reason when not).
bool Reachable(const RobotModel& model, int arm, const Eigen::Isometry3d& target,
               const ArmJoints& seed, std::string* why = nullptr);

}  // namespace cb::robot
