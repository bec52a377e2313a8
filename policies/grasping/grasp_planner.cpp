#include "policies/grasping/grasp_planner.h"

#include <cmath>
#include <cstdio>
#include <limits>

#include "cell/error.h"
#include "robot/ik.h"

namespace cb::policies {
namespace {

bool Fail(std::string* why, const std::string& m) {
  if (why) *why = m;
  return false;
}

std::vector<ArmJoints> OtherArms(const RobotState& state, int arm) {
  std::vector<ArmJoints> others;
  for (int i = 0; i < static_cast<int>(state.joints.size()); ++i)
    if (i != arm) others.push_back(state.joints[i]);
  return others;
}

// Appends `tail` (which starts where `head` ends) to `head` on one time line. The tail's first
// point duplicates the head's last one: its gripper command moves onto that point.
void Append(ArmTrajectory* head, const ArmTrajectory& tail) {
  if (tail.points.empty()) return;
  if (head->points.empty()) {
    *head = tail;
    return;
  }
  const double t0 = head->points.back().time;
  if (tail.points.front().gripper != GripperCommand::kNone)
    head->points.back().gripper = tail.points.front().gripper;
  for (size_t i = 1; i < tail.points.size(); ++i) {
    JointWaypoint p = tail.points[i];
    p.time += t0;
    head->points.push_back(p);
  }
}

// A trajectory that stays at q for `dt` and applies `command` at the end.
ArmTrajectory StayThen(int arm, const ArmJoints& q, double dt, GripperCommand command) {
  ArmTrajectory t;
  t.arm = arm;
  t.points.push_back({0.0, q, GripperCommand::kNone});
  t.points.push_back({dt, q, command});
  return t;
}

void CheckState(const robot::RobotModel& model, const RobotState& state) {
  if (static_cast<int>(state.joints.size()) != model.ArmCount())
    throw Error("grasp planner: the cell reports " + std::to_string(state.joints.size()) +
                " arms, the robot model has " + std::to_string(model.ArmCount()));
}

}  // namespace

bool GraspPlannerOptions::IsValid(std::string* why) const {
  std::string w;
  if (!poses.IsValid(&w)) return Fail(why, w);
  if (!trajectory.IsValid(&w)) return Fail(why, "grasp planner: trajectory: " + w);
  if (!transfer.IsValid(&w)) return Fail(why, "grasp planner: transfer: " + w);
  if (!(lift_height > 0 && lift_height < 1.0))
    return Fail(why, "grasp planner: lift_height must be in (0, 1) m");
  if (!(hold_time >= 0 && hold_time < 60))
    return Fail(why, "grasp planner: hold_time must be in [0, 60) s");
  if (!(gripper_time > 0 && gripper_time < 10))
    return Fail(why, "grasp planner: gripper_time must be in (0, 10) s");
  if (max_candidates < 1) return Fail(why, "grasp planner: max_candidates must be >= 1");
  if (!(exclusion_radius >= 0 && exclusion_radius < 1))
    return Fail(why, "grasp planner: exclusion_radius must be in [0, 1) m");
  return true;
}

std::vector<int> ArmOrderForPoint(const robot::RobotModel& model, const RobotState& state,
                                  const Eigen::Vector3d& point, bool try_both) {
  const int n = model.ArmCount();
  int best = 0;
  double best_d = std::numeric_limits<double>::infinity();
  for (int a = 0; a < n; ++a) {
    const Eigen::Vector3d base = model.LinkPoses(a, state.joints[a]).front().translation();
    const double d = (base - point).head<2>().norm();
    if (d < best_d) {
      best_d = d;
      best = a;
    }
  }
  std::vector<int> order = {best};
  if (try_both)
    for (int a = 0; a < n; ++a)
      if (a != best) order.push_back(a);
  return order;
}

GraspPlan PlanGrasp(const robot::RobotModel& model, const RobotState& state,
                    const std::vector<perception::GraspCandidate>& candidates,
                    const CameraModel& camera, GraspStrategy strategy,
                    const GraspPlannerOptions& options,
                    const std::vector<Eigen::Vector3d>& failed_points) {
  std::string why;
  if (!options.IsValid(&why)) throw Error(why);
  CheckState(model, state);
  GraspPlan plan;
  plan.strategy = strategy;
  if (candidates.empty()) {
    plan.why = "no grasp candidates";
    return plan;
  }
  // The fingers' geometry is the robot model's.
  GraspPoseOptions pose_options = options.poses;
  pose_options.opening = model.gripper().max_opening;
  pose_options.finger_thickness = model.gripper().finger_thickness;
  pose_options.finger_width = model.gripper().finger_width;
  const std::vector<int> order = CandidatesInRankOrder(candidates, strategy);
  int tried = 0;
  for (size_t k = 0; k < order.size(); ++k) {
    if (tried >= options.max_candidates) break;
    const int ci = order[k];
    const perception::GraspCandidate& c = candidates[ci];
    GraspPoses poses;
    try {
      poses = ComputeGraspPoses(c, camera, pose_options);
    } catch (const Error& e) {
      plan.skips.push_back({ci, -1, std::string("poses: ") + e.what()});
      continue;
    }
    if (!poses.fits) {
      char text[128];
      std::snprintf(text, sizeof(text),
                    "poses: the tilted gripper's tips would go below the table (ridge %.1f cm "
                    "high, normal %.0f deg from vertical)",
                    100.0 * poses.point.z(),
                    std::acos(poses.normal.z()) * 180.0 / 3.14159265358979);
      plan.skips.push_back({ci, -1, text});
      continue;
    }
    bool excluded = false;
    for (const auto& f : failed_points)
      if ((f - poses.point).head<2>().norm() < options.exclusion_radius) {
        char text[96];
        std::snprintf(text, sizeof(text), "excluded: %.1f cm from a failed grasp",
                      100.0 * (f - poses.point).head<2>().norm());
        plan.skips.push_back({ci, -1, text});
        excluded = true;
        break;
      }
    if (excluded) continue;
    ++tried;
    for (int arm : ArmOrderForPoint(model, state, poses.point, options.try_both_arms)) {
      ++plan.planned;
      const std::vector<ArmJoints> others = OtherArms(state, arm);
      const ArmJoints& start = state.joints[arm];
      // First leg: straight in Cartesian space from where the tool is; when the straight line
      // is refused (it may sweep through the table or a singularity), a joint-space move to an
      // IK solution of the before pose.
      ArmTrajectory traj;
      bool joint_move = false;
      robot::PlannedPath leg1 = robot::PlanCartesianPath(
          model, arm, start, {{poses.before, GripperCommand::kOpen}}, others, options.transfer);
      if (!leg1.ok) {
        const robot::IkResult ik =
            robot::SolveIk(model, arm, poses.before, start, options.transfer.ik);
        if (!ik.ok) {
          plan.skips.push_back({ci, arm, "before pose: " + ik.why});
          continue;
        }
        robot::PlannedPath jm =
            robot::PlanJointMove(model, arm, start, ik.q, others, options.transfer);
        if (!jm.ok) {
          plan.skips.push_back(
              {ci, arm, "to before pose: " + leg1.why + "; joint move: " + jm.why});
          continue;
        }
        // The gripper opens at the start of the approach.
        if (!jm.trajectory.points.empty())
          jm.trajectory.points.front().gripper = GripperCommand::kOpen;
        leg1 = jm;
        joint_move = true;
      } else if (!leg1.trajectory.points.empty()) {
        // Open at the start rather than at the before pose: the fingers are apart on the way.
        leg1.trajectory.points.front().gripper = GripperCommand::kOpen;
        leg1.trajectory.points.back().gripper = GripperCommand::kNone;
      }
      if (leg1.trajectory.points.empty()) {
        plan.skips.push_back({ci, arm, "to before pose: empty path"});
        continue;
      }
      const ArmJoints q_before = leg1.trajectory.points.back().q;
      const robot::PlannedPath leg2 = robot::PlanCartesianPath(
          model, arm, q_before, {{poses.after, GripperCommand::kNone}}, others, options.trajectory);
      if (!leg2.ok || leg2.trajectory.points.empty()) {
        plan.skips.push_back(
            {ci, arm, "descent: " + (leg2.ok ? std::string("empty path") : leg2.why)});
        continue;
      }
      traj = leg1.trajectory;
      traj.arm = arm;
      Append(&traj, leg2.trajectory);
      plan.ok = true;
      plan.candidate = ci;
      plan.rank = strategy == GraspStrategy::kFlatnessPriority ? c.flatness_rank : c.height_rank;
      plan.arm = arm;
      plan.poses = poses;
      plan.q_before = q_before;
      plan.q_after = traj.points.back().q;
      plan.approach_joint_move = joint_move;
      plan.approach.arms = {traj};
      plan.approach.label = "approach";
      return plan;
    }
  }
  plan.why = "all " + std::to_string(tried) + " candidates tried were refused";
  if (tried == 0)
    plan.why = "no candidate left to try (" + std::to_string(plan.skips.size()) +
               " excluded or without poses)";
  return plan;
}

RobotMotionAction GripperInPlace(int arm, const ArmJoints& q, GripperCommand command,
                                 const GraspPlannerOptions& options) {
  RobotMotionAction m;
  m.arms = {StayThen(arm, q, options.gripper_time, command)};
  m.label = command == GripperCommand::kClose ? "close" : "open";
  return m;
}

PlannedMotion PlanLift(const robot::RobotModel& model, const RobotState& state, int arm,
                       const GraspPlannerOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw Error(why);
  CheckState(model, state);
  PlannedMotion out;
  const ArmJoints& q = state.joints.at(arm);
  Eigen::Isometry3d up = model.ForwardKinematics(arm, q);
  up.translation().z() += options.lift_height;
  const robot::PlannedPath p = robot::PlanCartesianPath(
      model, arm, q, {{up, GripperCommand::kNone}}, OtherArms(state, arm), options.trajectory);
  if (!p.ok) {
    out.why = "lift: " + p.why;
    return out;
  }
  out.ok = true;
  out.motion.arms = {p.trajectory};
  out.motion.arms.front().arm = arm;
  out.motion.hold_time = options.hold_time;
  out.motion.label = "lift";
  return out;
}

PlannedMotion PlanReleaseAndRetreat(const robot::RobotModel& model, const RobotState& state,
                                    int arm, const GraspPlannerOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw Error(why);
  CheckState(model, state);
  PlannedMotion out;
  const ArmJoints& q = state.joints.at(arm);
  const std::vector<ArmJoints> others = OtherArms(state, arm);
  ArmTrajectory traj = StayThen(arm, q, options.gripper_time, GripperCommand::kOpen);
  Eigen::Isometry3d up = model.ForwardKinematics(arm, q);
  up.translation().z() += options.poses.approach_distance;
  const robot::PlannedPath rise = robot::PlanCartesianPath(
      model, arm, q, {{up, GripperCommand::kNone}}, others, options.trajectory);
  ArmJoints from = q;
  if (rise.ok && !rise.trajectory.points.empty()) {
    Append(&traj, rise.trajectory);
    from = rise.trajectory.points.back().q;
  }
  // Without a straight rise (rare: the tool is already high), go home in joint space directly.
  const robot::PlannedPath home =
      robot::PlanJointMove(model, arm, from, model.arm(arm).home, others, options.transfer);
  if (!home.ok) {
    out.why =
        "retreat: " + (rise.ok ? std::string() : "rise: " + rise.why + "; ") + "home: " + home.why;
    return out;
  }
  Append(&traj, home.trajectory);
  out.ok = true;
  out.motion.arms = {traj};
  out.motion.settle_after = true;
  out.motion.label = "retreat";
  return out;
}

}  // namespace cb::policies
