#include "benchmarks/grasp/grasp_trial.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

#include "cell/error.h"
#include "sim/cloth_material.h"

namespace cb::bench {
namespace {

using Clock = std::chrono::steady_clock;
using nlohmann::json;

double MsSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

json Vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

json PoseJson(const Eigen::Isometry3d& p) {
  const Eigen::Quaterniond q(p.linear());
  return {{"position", Vec(p.translation())},
          {"quaternion_wxyz", json::array({q.w(), q.x(), q.y(), q.z()})}};
}

json Joints(const ArmJoints& q) { return json(std::vector<double>(q.begin(), q.end())); }

json OutcomeJson(const Outcome& o) {
  json j = {{"status", ToString(o.status)},
            {"sim_time_s", o.action_time},
            {"wall_ms", 1000.0 * o.wall_time}};
  if (!o.reason.empty()) j["reason"] = o.reason;
  return j;
}

// SplitMix64 (Steele, Lea, Flood 2014): a bijective mixer, so distinct inputs never collide.
uint64_t SplitMix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// Lowest and mean height of the nodes arm `arm` holds (NaN when none).
void HeldHeights(const sim::ClothWorld& world, int arm, double* min_z, double* mean_z) {
  const std::vector<int>& held = world.HeldNodes(arm);
  *min_z = std::numeric_limits<double>::quiet_NaN();
  *mean_z = *min_z;
  if (held.empty()) return;
  const std::vector<Eigen::Vector3f> p = world.NodePositions();
  double lo = std::numeric_limits<double>::infinity(), sum = 0;
  for (int i : held) {
    lo = std::min(lo, static_cast<double>(p[i].z()));
    sum += p[i].z();
  }
  *min_z = lo;
  *mean_z = sum / static_cast<double>(held.size());
}

json NullIfNan(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

// Executes and throws for a simulation failure (the trial cannot go on; the runner records it).
Outcome Run(sim::SimCell& cell, const Action& a, const std::string& what) {
  const Outcome o = cell.Execute(a);
  if (o.status == OutcomeStatus::kFailed) throw Error(what + ": simulation failed: " + o.reason);
  return o;
}

bool Touch(const Outcome& o, int arm) {
  return arm >= 0 && arm < static_cast<int>(o.touch.size()) && o.touch[arm];
}

}  // namespace

GraspTrialOptions::GraspTrialOptions() {
  parse.method = perception::ParseMethod::kGeometry;
  parse.compute_grasps = true;
  parse.compute_flatness = false;  // the grasp policy does not use flatness
  parse.keep_maps = false;
  drop.drops = 1;
  cell.render.render_rgb = false;  // perception reads depth and mask only
  // the arms' free-space legs over the resting dropped cloth need no cloth steps (~2.2 of a
  // trial's ~6 simulated seconds); 1 mm/s is a fifth of the 5 mm/s rest criterion
  cell.robot.freeze_speed = 0.001;
}

bool GraspTrialOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (max_attempts < 1 || max_attempts > 100) return fail("max_attempts must be in [1, 100]");
  if (parse.method != perception::ParseMethod::kGeometry)
    return fail("parse.method must be geometry (the only method with grasp candidates)");
  if (!parse.compute_grasps) return fail("parse.compute_grasps must be on");
  if (cell.urdf.empty()) return fail("cell.urdf must name the arms' URDF");
  if (!(success_height > 0 && success_height < 1))
    return fail("success_height must be in (0, 1) m");
  std::string w;
  if (!planner.IsValid(&w)) return fail(w);
  if (!parse.IsValid(&w)) return fail("parse: " + w);
  if (!cell.IsValid(&w)) return fail("cell: " + w);
  if (!drop.IsValid(&w)) return fail("drop: " + w);
  return true;
}

std::string GraspTrialId(const GraspItem& item, int trial) {
  char buf[16];
  std::snprintf(buf, sizeof(buf), "%02d", trial);
  return item.name + "/" + buf;
}

uint64_t GraspTrialSeed(uint64_t base_seed, int item_index, int trial) {
  return SplitMix64(SplitMix64(base_seed) ^ (static_cast<uint64_t>(item_index) << 32) ^
                    static_cast<uint64_t>(trial));
}

json RunGraspTrial(const GraspTrialSpec& spec, const GraspTrialOptions& options) {
  const auto t_trial = Clock::now();
  std::string why;
  if (!options.IsValid(&why)) throw Error("grasp trial: " + why);
  const sim::ClothMaterial material = sim::LoadMaterialYaml(spec.item.material);
  sim::SimCell cell(material, options.cell);
  const robot::RobotModel* model = cell.robot_model();
  if (!model) throw Error("grasp trial: the cell has no arms (" + options.cell.urdf + ")");

  json rec = {{"suite", "grasp"},
              {"trial_id", GraspTrialId(spec.item, spec.trial)},
              {"item", spec.item.name},
              {"category", spec.item.category},
              {"item_index", spec.item.index},
              {"trial", spec.trial},
              {"seed", spec.seed},
              {"material_fingerprint", material.Fingerprint()},
              {"max_attempts", options.max_attempts},
              {"first_strategy", policies::GraspStrategyName(options.first_strategy)}};

  // The random drop state.
  const auto t_drop = Clock::now();
  sim::CrumpleOptions drop = options.drop;
  drop.seed = spec.seed;
  const sim::CrumpleResult dropped = sim::Crumple(&cell.world(), drop);
  if (!dropped.ok)
    throw Error("grasp trial " + GraspTrialId(spec.item, spec.trial) + ": drop: " + dropped.reason);
  json drops = json::array();
  for (const auto& d : dropped.drops)
    drops.push_back({{"grasp_point", Vec(d.grasp_point)},
                     {"lift_height", d.lift_height},
                     {"sideways", json::array({d.sideways.x(), d.sideways.y()})}});
  rec["drop"] = {{"drops", drops}, {"sim_time_s", dropped.sim_time}, {"wall_ms", MsSince(t_drop)}};

  json attempts = json::array();
  std::vector<Eigen::Vector3d> failed_points;
  std::string halt = "max_attempts";
  int success_attempt = 0;  // 1-based, 0 = none
  int total_refusals = 0;
  for (int a = 0; a < options.max_attempts; ++a) {
    const policies::GraspStrategy strategy =
        policies::StrategyForAttempt(a, options.first_strategy);
    json at = {{"attempt", a + 1}, {"strategy", policies::GraspStrategyName(strategy)}};
    json timings = json::object();
    auto t = Clock::now();
    const Frame frame = cell.Sensor().Capture();
    timings["capture_ms"] = MsSince(t);
    t = Clock::now();
    const perception::Parse parse = perception::ParseFrame(frame, options.parse);
    timings["parse_ms"] = MsSince(t);
    at["n_wrinkles"] = parse.wrinkles.size();
    at["n_candidates"] = parse.grasps.size();
    t = Clock::now();
    const policies::GraspPlan plan = policies::PlanGrasp(
        *model, cell.Robot(), parse.grasps, frame.camera, strategy, options.planner, failed_points);
    timings["plan_ms"] = MsSince(t);
    json skips = json::array();
    for (const auto& s : plan.skips)
      skips.push_back({{"candidate", s.candidate}, {"arm", s.arm}, {"reason", s.reason}});
    total_refusals += static_cast<int>(plan.skips.size());
    at["skips"] = skips;
    at["planned"] = plan.planned;
    if (!plan.ok) {
      // Nothing to grasp in this view: re-capturing the unchanged cloth would see the same.
      at["executed"] = false;
      at["plan_failure"] = plan.why;
      at["timings"] = timings;
      attempts.push_back(at);
      halt = parse.grasps.empty() ? "no_candidates" : "no_plannable_candidate";
      break;
    }
    const perception::GraspCandidate& c = parse.grasps[plan.candidate];
    at["executed"] = true;
    at["arm"] = plan.arm;
    at["candidate"] = {{"index", plan.candidate},
                       {"rank", plan.rank},
                       {"height_rank", c.height_rank},
                       {"flatness_rank", c.flatness_rank},
                       {"px", json::array({c.px.x(), c.px.y()})},
                       {"point", Vec(plan.poses.point)},
                       {"normal", Vec(plan.poses.normal)},
                       {"normal_replaced", plan.poses.normal_replaced},
                       {"gripper_rotation", c.gripper_rotation},
                       {"height", c.height},
                       {"width", c.width},
                       {"flatness", c.flatness}};
    at["poses"] = {{"before", PoseJson(plan.poses.before)},
                   {"after", PoseJson(plan.poses.after)},
                   {"depth", plan.poses.depth},
                   {"q_before", Joints(plan.q_before)},
                   {"q_after", Joints(plan.q_after)},
                   {"approach_joint_move", plan.approach_joint_move}};
    const int arm = plan.arm;
    json motions = json::object();
    bool held = false, touch_after_hold = false, success = false;
    double held_min_z = std::numeric_limits<double>::quiet_NaN(), held_mean_z = held_min_z;
    int held_nodes = 0;
    const Outcome approach = Run(cell, plan.approach, "approach");
    motions["approach"] = OutcomeJson(approach);
    if (approach.ok()) {
      const Outcome close = Run(cell,
                                policies::GripperInPlace(arm, cell.Robot().joints[arm],
                                                         GripperCommand::kClose, options.planner),
                                "close");
      motions["close"] = OutcomeJson(close);
      held = close.ok() && Touch(close, arm);
      held_nodes = static_cast<int>(cell.world().HeldNodes(arm).size());
      if (held) {
        const policies::PlannedMotion lift =
            policies::PlanLift(*model, cell.Robot(), arm, options.planner);
        if (lift.ok) {
          const Outcome lifted = Run(cell, lift.motion, "lift");
          motions["lift"] = OutcomeJson(lifted);
          touch_after_hold = lifted.ok() && Touch(lifted, arm);
          HeldHeights(cell.world(), arm, &held_min_z, &held_mean_z);
          success =
              touch_after_hold && std::isfinite(held_min_z) && held_min_z >= options.success_height;
        } else {
          motions["lift"] = {{"status", "not_planned"}, {"reason", lift.why}};
        }
      }
    }
    at["touch_after_close"] = held;
    at["held_nodes"] = held_nodes;
    at["touch_after_hold"] = touch_after_hold;
    at["held_min_z"] = NullIfNan(held_min_z);
    at["held_mean_z"] = NullIfNan(held_mean_z);
    at["success"] = success;
    if (success) {
      at["motions"] = motions;
      at["timings"] = timings;
      attempts.push_back(at);
      success_attempt = a + 1;
      halt = "success";
      break;
    }
    failed_points.push_back(plan.poses.point);
    // Release (if anything is held), rise, go home; the cloth settles before the next capture.
    t = Clock::now();
    const policies::PlannedMotion back =
        policies::PlanReleaseAndRetreat(*model, cell.Robot(), arm, options.planner);
    timings["retreat_plan_ms"] = MsSince(t);
    if (back.ok) {
      motions["retreat"] = OutcomeJson(Run(cell, back.motion, "retreat"));
    } else {
      motions["retreat"] = {{"status", "not_planned"}, {"reason", back.why}};
    }
    at["motions"] = motions;
    at["timings"] = timings;
    attempts.push_back(at);
    if (!back.ok || motions["retreat"]["status"] != "ok") {
      // The arm could not go home: the next capture would see it over the cloth.
      halt = "retreat_failed";
      break;
    }
  }
  int executed = 0;
  for (const auto& at : attempts) executed += at.value("executed", false) ? 1 : 0;
  rec["attempts"] = attempts;
  rec["n_attempts"] = executed;
  rec["success"] = success_attempt > 0;
  rec["first_attempt_success"] = success_attempt == 1;
  rec["attempts_to_success"] = success_attempt > 0 ? json(success_attempt) : json(nullptr);
  rec["planner_refusals"] = total_refusals;
  rec["halt"] = halt;
  rec["status"] = "ok";
  rec["sim_time_s"] = cell.world().Time();
  rec["wall_time_s"] = MsSince(t_trial) / 1000.0;
  return rec;
}

}  // namespace cb::bench
