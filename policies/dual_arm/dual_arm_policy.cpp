#include "policies/dual_arm/dual_arm_policy.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>

#include "cell/error.h"

namespace cb::policies {

const char* DualArmModeName(DualArmMode mode) {
  return mode == DualArmMode::kDual ? "dual" : "single";
}

DualArmMode DualArmModeFromName(const std::string& name) {
  if (name == "dual") return DualArmMode::kDual;
  if (name == "single") return DualArmMode::kSingle;
  throw Error("unknown dual-arm policy mode '" + name + "' (expected 'dual' or 'single')");
}

bool DualArmOptions::IsValid(std::string* why) const {
  std::string w;
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!(std::isfinite(halt_distance) && halt_distance > 0))
    return fail("halt_distance must be positive");
  if (!geometry.IsValid(&w)) return fail("geometry: " + w);
  if (!exploration.IsValid(&w)) return fail("exploration: " + w);
  if (!poses.IsValid(&w)) return fail("poses: " + w);
  if (!trajectory.IsValid(&w)) return fail("trajectory: " + w);
  if (!(grasp_hold_time >= 0)) return fail("grasp_hold_time must be >= 0");
  if (wrinkle_rank < 0) return fail("wrinkle_rank must be >= 0");
  return true;
}

void AppendTrajectory(ArmTrajectory* a, const ArmTrajectory& b) {
  if (b.points.empty()) return;
  if (a->points.empty()) {
    *a = b;
    return;
  }
  const double t0 = a->points.back().time;
  if (b.points.front().gripper != GripperCommand::kNone)
    a->points.back().gripper = b.points.front().gripper;
  for (size_t i = 1; i < b.points.size(); ++i) {
    JointWaypoint p = b.points[i];
    p.time += t0 - b.points.front().time;
    a->points.push_back(p);
  }
}

void StretchTrajectory(ArmTrajectory* t, double factor) {
  if (!(factor > 1.0)) return;
  for (auto& p : t->points) p.time *= factor;
}

namespace {

double Duration(const ArmTrajectory& t) { return t.points.empty() ? 0.0 : t.points.back().time; }

std::string PrefixWhy(const std::string& what, const std::string& why) { return what + ": " + why; }

}  // namespace

ArmFlatteningPlan PlanArmFlattening(const robot::RobotModel& model, int arm,
                                    const ArmJoints& start,
                                    const std::array<robot::ToolWaypoint, 7>& poses,
                                    const std::vector<ArmJoints>& others,
                                    const DualArmOptions& options) {
  ArmFlatteningPlan plan;
  const auto& names = FlatteningPoseNames();
  const robot::TrajectoryOptions& topt = options.trajectory;
  // the plan pose by IK (the thesis's "error-tolerance planning" to it), then Cartesian
  const robot::IkResult ik = robot::SolveIk(model, arm, poses[0].pose, start, topt.ik);
  if (!ik.ok) {
    plan.why = PrefixWhy("pose 1 (plan): IK", ik.why);
    return plan;
  }
  robot::PlannedPath to_plan = robot::PlanJointMove(model, arm, start, ik.q, others, topt);
  if (!to_plan.ok) {
    plan.why = PrefixWhy("move to pose 1 (plan)", to_plan.why);
    return plan;
  }
  if (!to_plan.trajectory.points.empty()) to_plan.trajectory.points.back().gripper = poses[0].gripper;
  const robot::PlannedPath approach =
      robot::PlanCartesianPath(model, arm, ik.q, {poses[1], poses[2]}, others, topt);
  if (!approach.ok || approach.trajectory.points.empty()) {
    plan.why = PrefixWhy("poses 2-3 (touch_table, grasp)", approach.why);
    return plan;
  }
  plan.to_grasp = to_plan.trajectory;
  AppendTrajectory(&plan.to_grasp, approach.trajectory);
  plan.to_grasp.points.back().gripper = GripperCommand::kClose;
  const ArmJoints q_grasp = plan.to_grasp.points.back().q;
  const robot::PlannedPath rest = robot::PlanCartesianPath(
      model, arm, q_grasp, {poses[3], poses[4], poses[5], poses[6]}, others, topt);
  if (!rest.ok || rest.trajectory.points.empty()) {
    plan.why = PrefixWhy(std::string("poses 4-7 (") + names[3] + " ... " + names[6] + ")",
                         rest.why);
    return plan;
  }
  const robot::PlannedPath home =
      robot::PlanJointMove(model, arm, rest.trajectory.points.back().q, model.arm(arm).home,
                           others, topt);
  if (!home.ok) {
    plan.why = PrefixWhy("move home", home.why);
    return plan;
  }
  plan.from_grasp = rest.trajectory;
  AppendTrajectory(&plan.from_grasp, home.trajectory);
  plan.to_grasp.arm = plan.from_grasp.arm = arm;
  plan.ok = true;
  return plan;
}

DualArmDecision DecideDualArm(const Frame& frame, const std::vector<perception::Wrinkle>& wrinkles,
                              const robot::RobotModel& model, const RobotState& state,
                              const DualArmOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  DualArmDecision d;
  auto done = [&]() -> DualArmDecision {
    d.planning_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return d;
  };
  auto halt = [&](const std::string& h, const std::string& why) {
    d.kind = "halt";
    d.halt = h;
    d.why = why;
    return done();
  };
  std::string why;
  if (!options.IsValid(&why)) return halt("invalid_options", why);
  for (const auto& w : wrinkles) d.max_distance = std::max(d.max_distance, w.flattening_distance);
  if (wrinkles.empty()) return halt("no_wrinkle", "no wrinkle detected");
  if (IsFlat(wrinkles, options.halt_distance)) return halt("flat", "every flattening distance < "
                                                              "halt_distance");
  // the largest wrinkle by volume among those worth flattening (the next after missed grasps)
  d.wrinkle_index = WrinkleByVolumeRank(wrinkles, options.halt_distance, options.wrinkle_rank);
  if (d.wrinkle_index < 0)  // not flat, yet no finite distance >= halt_distance: NaN distances
    return halt("no_wrinkle", "no wrinkle has a finite flattening distance");
  const perception::Wrinkle& w = wrinkles[d.wrinkle_index];
  d.wrinkle_volume = w.volume;
  d.wrinkle_distance = w.flattening_distance;
  if (model.ArmCount() < 2 || state.joints.size() < 2)
    return halt("no_robot", "the cell has no two arms");

  d.geometry = ComputeGraspGeometry(frame, wrinkles, d.wrinkle_index, options.geometry);
  if (!d.geometry.ok) return halt("no_geometry", d.geometry.why);
  const auto a = ToWorld(frame, d.geometry.dual[0], d.geometry.pull_dir_px, w.flattening_distance);
  const auto b = ToWorld(frame, d.geometry.dual[1], d.geometry.pull_dir_px, w.flattening_distance);
  d.single_params =
      ToWorld(frame, d.geometry.single, d.geometry.pull_dir_px, w.flattening_distance);
  if (!a || !b || !d.single_params)
    return halt("no_geometry", "a grasp point does not meet the table plane");
  const bool a_left = a->grasp_point.x() <= b->grasp_point.x();
  // assignment 0: the half with the smaller x to the left arm; 1: swapped
  const std::array<std::array<std::optional<FlatteningParameters>, 2>, 2> assignments = {
      {{a_left ? a : b, a_left ? b : a}, {a_left ? b : a, a_left ? a : b}}};
  d.dual_params = assignments[0];
  d.single_arm = ArmForPullDirection(d.single_params->pull_dir);

  const std::vector<double> offsets = ExplorationOffsets(options.exploration);
  // per-arm plans, cached by (arm, offset index): Alg. 7 asks for each many times
  std::map<std::pair<int, int>, ArmFlatteningPlan> cache;
  auto offset_index = [&](double off) {
    for (size_t k = 0; k < offsets.size(); ++k)
      if (offsets[k] == off) return static_cast<int>(k);
    return 0;
  };
  auto poses_of = [&](int arm, const FlatteningParameters& p, double off) {
    return FlatteningPoses(p, options.poses, model.gripper(),
                           model.BasePose(arm).translation().head<2>(), off);
  };
  auto plan_arm = [&](int arm, const FlatteningParameters& p, double off,
                      bool dual) -> const ArmFlatteningPlan& {
    // single-arm grasps (key 4, 5) differ from the halves' (key arm + 2 x assignment)
    const int key_arm = dual ? arm + 2 * d.dual_assignment : arm + 4;
    const auto key = std::make_pair(key_arm, offset_index(off));
    auto it = cache.find(key);
    if (it != cache.end()) return it->second;
    std::vector<ArmJoints> others;
    for (int k = 0; k < static_cast<int>(state.joints.size()); ++k)
      if (k != arm) others.push_back(state.joints[k]);
    ArmFlatteningPlan plan = PlanArmFlattening(model, arm, state.joints[arm], poses_of(arm, p, off),
                                               others, options);
    if (!plan.ok) d.refusals.push_back({{arm}, {off}, plan.why});
    return cache.emplace(key, std::move(plan)).first->second;
  };
  // the simultaneous dual motions (equal durations per phase), or why they collide
  auto dual_motions = [&](double dl, double dr, std::vector<RobotMotionAction>* out,
                          std::string* why_not) {
    const ArmFlatteningPlan& l = plan_arm(0, *d.dual_params[0], dl, true);
    const ArmFlatteningPlan& r = plan_arm(1, *d.dual_params[1], dr, true);
    if (!l.ok || !r.ok) {
      *why_not = "an arm is not planable";
      return false;
    }
    std::array<ArmTrajectory, 2> ga = {l.to_grasp, r.to_grasp};
    std::array<ArmTrajectory, 2> gb = {l.from_grasp, r.from_grasp};
    for (auto* pair : {&ga, &gb}) {
      const double t = std::max(Duration((*pair)[0]), Duration((*pair)[1]));
      for (auto& tr : *pair)
        if (Duration(tr) > 0) StretchTrajectory(&tr, t / Duration(tr));
    }
    const std::vector<ArmJoints> start_a = {state.joints[0], state.joints[1]};
    const std::vector<ArmJoints> start_b = {ga[0].points.back().q, ga[1].points.back().q};
    std::string w1;
    if (!robot::CheckDualMotion(model, {ga[0], ga[1]}, start_a, options.trajectory.collision,
                                &w1)) {
      *why_not = "dual motion to the grasp: " + w1;
      return false;
    }
    if (!robot::CheckDualMotion(model, {gb[0], gb[1]}, start_b, options.trajectory.collision,
                                &w1)) {
      *why_not = "dual motion from the grasp: " + w1;
      return false;
    }
    if (out) {
      RobotMotionAction m1, m2;
      m1.arms = {ga[0], ga[1]};
      m1.hold_time = options.grasp_hold_time;
      m1.label = "dual_grasp";
      m2.arms = {gb[0], gb[1]};
      m2.settle_after = true;
      m2.label = "dual_pull_release";
      *out = {m1, m2};
    }
    return true;
  };

  if (options.mode == DualArmMode::kDual) {
    // Alg. 7 with the halves assigned by x; when no pair is planable so, with the halves
    // swapped (a wrinkle along the robot's viewing direction puts both grasps on one side,
    // where the x order makes the arms cross)
    for (int asg = 0; asg < 2 && !d.exploration.ok; ++asg) {
      d.dual_assignment = asg;
      d.dual_params = assignments[asg];
      d.exploration = ExplorePoses(options.exploration, [&](double dl, double dr) {
        std::string why_not;
        const bool ok = dual_motions(dl, dr, nullptr, &why_not);
        // arm-level refusals are recorded by plan_arm; here only the pair's own (collisions)
        if (!ok && why_not != "an arm is not planable")
          d.refusals.push_back({{0, 1}, {dl, dr}, why_not});
        return ok;
      });
    }
    if (!d.exploration.ok) {
      d.dual_assignment = 0;
      d.dual_params = assignments[0];
    }
    if (d.exploration.ok) {
      std::string unused;
      dual_motions(d.exploration.left, d.exploration.right, &d.motions, &unused);
      d.dual_planned = true;
      d.kind = "dual";
      d.arms = {0, 1};
      d.offsets = {d.exploration.left, d.exploration.right};
      d.poses = {poses_of(0, *d.dual_params[0], d.exploration.left),
                 poses_of(1, *d.dual_params[1], d.exploration.right)};
      return done();
    }
  }
  // one arm, chosen by the pulling direction (footnote 9), along the bisector
  const int arm = d.single_arm;
  d.single_exploration = ExploreSingle(options.exploration, [&](double off) {
    return plan_arm(arm, *d.single_params, off, false).ok;
  });
  if (!d.single_exploration.ok)
    return halt("no_plan", options.mode == DualArmMode::kDual
                               ? "neither the dual-arm pair nor the single arm is planable"
                               : "the single arm is not planable");
  const double off = d.single_exploration.left;
  const ArmFlatteningPlan& p = plan_arm(arm, *d.single_params, off, false);
  RobotMotionAction m1, m2;
  m1.arms = {p.to_grasp};
  m1.hold_time = options.grasp_hold_time;
  m1.label = "single_grasp";
  m2.arms = {p.from_grasp};
  m2.settle_after = true;
  m2.label = "single_pull_release";
  d.motions = {m1, m2};
  d.kind = "single";
  d.arms = {arm};
  d.offsets = {off};
  d.poses = {poses_of(arm, *d.single_params, off)};
  return done();
}

}  // namespace cb::policies
