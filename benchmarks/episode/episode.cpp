#include "benchmarks/episode/episode.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "cell/error.h"

namespace cb::bench {
namespace {

using Clock = std::chrono::steady_clock;
using policies::HaltReason;

double MsSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

nlohmann::json V(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
nlohmann::json V(const Eigen::Vector2d& v) { return {v.x(), v.y()}; }

// A summary of an action's parameters (trajectories are summarised, not copied).
nlohmann::json ActionParams(const Action& action) {
  struct Visitor {
    nlohmann::json operator()(const PullAction& p) const {
      return {{"grasp_point", V(p.grasp_point)},
              {"displacement", V(p.displacement)},
              {"speed", p.speed},
              {"grasp_radius", p.grasp_radius}};
    }
    nlohmann::json operator()(const GraspLiftDropAction& g) const {
      return {{"grasp_point", V(g.grasp_point)}, {"grasp_radius", g.grasp_radius},
              {"lift_height", g.lift_height},    {"sideways", V(g.sideways)},
              {"speed", g.speed}};
    }
    nlohmann::json operator()(const SettleAction& s) const { return {{"max_time", s.max_time}}; }
    nlohmann::json operator()(const RobotMotionAction& m) const {
      nlohmann::json arms = nlohmann::json::array();
      for (const auto& a : m.arms)
        arms.push_back({{"arm", a.arm},
                        {"waypoints", a.points.size()},
                        {"duration", a.points.empty() ? 0.0 : a.points.back().time}});
      return {{"arms", arms}, {"hold_time", m.hold_time}, {"settle_after", m.settle_after}};
    }
  };
  return std::visit(Visitor{}, action);
}

std::string ActionLabel(const Action& action) {
  if (const auto* m = std::get_if<RobotMotionAction>(&action))
    if (!m->label.empty()) return m->label;
  return ActionKind(action);
}

// Held nodes per arm and their heights, from the ground truth.
HeldRecord Held(const GroundTruth& truth, int arms) {
  HeldRecord h;
  std::vector<Eigen::Vector3d> p;
  for (int arm = 0; arm < arms; ++arm) {
    const std::vector<int> held = truth.HeldNodes(arm);
    double lo = std::numeric_limits<double>::quiet_NaN(), mean = lo;
    if (!held.empty()) {
      if (p.empty()) p = truth.NodePositions();
      lo = std::numeric_limits<double>::infinity();
      double sum = 0;
      for (int i : held) {
        lo = std::min(lo, p[i].z());
        sum += p[i].z();
      }
      mean = sum / static_cast<double>(held.size());
    }
    h.held_nodes.push_back(static_cast<int>(held.size()));
    h.held_min_z.push_back(lo);
    h.held_mean_z.push_back(mean);
  }
  return h;
}

}  // namespace

bool EpisodeOptions::IsValid(std::string* why) const {
  if (max_iterations < 0) {
    if (why) *why = "max_iterations must be >= 0";
    return false;
  }
  return !referee || referee->IsValid(why);
}

int ClothPixelsOnImageBorder(const Frame& frame) {
  auto cloth = [&](int v, int u) {
    if (!frame.mask.empty()) return frame.mask.at<uint8_t>(v, u) != 0;
    return std::isfinite(frame.depth.at<float>(v, u));
  };
  const int w = frame.depth.cols, h = frame.depth.rows;
  int n = 0;
  for (int u = 0; u < w; ++u) n += cloth(0, u) + (h > 1 ? cloth(h - 1, u) : 0);
  for (int v = 1; v + 1 < h; ++v) n += cloth(v, 0) + (w > 1 ? cloth(v, w - 1) : 0);
  return n;
}

PerceptionRecord SummarisePerception(const Frame& frame, const perception::Parse& parse) {
  PerceptionRecord p;
  p.wrinkle_count = static_cast<int>(parse.wrinkles.size());
  for (const auto& w : parse.wrinkles)
    p.max_flattening_distance = std::max(p.max_flattening_distance, w.flattening_distance);
  // undefined flatness (no cloth in view) stays NaN and is written as null
  p.global_flatness_raw = parse.flatness.global_instability;
  p.global_flatness = parse.flatness.global_percent;
  p.local_flatness_raw = parse.flatness.local_score;
  p.local_flatness = parse.flatness.local_percent;
  p.coverage = parse.flatness.coverage;
  p.grasp_candidates = static_cast<int>(parse.grasps.size());
  p.border_pixels = ClothPixelsOnImageBorder(frame);
  p.camera_position = frame.camera.world_T_camera.translation();
  return p;
}

EpisodeResult RunEpisode(Cell& cell, const Perceiver& perceive, policies::Policy& policy,
                         const EpisodeOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw Error("episode options: " + why);
  const auto t_episode = Clock::now();
  EpisodeResult result;
  EpisodeRecord& rec = result.record;
  rec.cell = cell.Name();
  rec.policy = policy.Name();
  rec.max_iterations = options.max_iterations;
  policy.Reset();
  const GroundTruth* truth = cell.ground_truth();
  const robot::RobotModel* model = cell.robot_model();

  Frame frame;
  perception::Parse parse;
  std::vector<Outcome> last;
  bool observe = true;
  int acted = 0;
  for (int iter = 0;; ++iter) {
    IterationRecord it;
    it.iter = iter;
    if (truth && options.referee) {
      const auto t = Clock::now();
      if (const auto cloth = RefereeClothOf(*truth)) it.referee = Judge(*cloth, *options.referee);
      it.timings.stages_ms["referee"] = MsSince(t);
    }
    const bool fresh = observe || iter == 0;
    if (fresh) {
      auto t = Clock::now();
      frame = cell.Sensor().Capture();
      it.timings.capture_ms = MsSince(t);
      if (!frame.fault.empty()) {
        // a sensor that gave no depth (a stereo pair without texture, ...): planning on the
        // empty map would be a silent wrong answer, so the trial fails with the sensor's reason
        rec.status = "failed";
        rec.failure = "sensor: " + frame.fault;
        rec.halt = HaltReason::kError;
        rec.halt_why = rec.failure;
        rec.iterations.push_back(std::move(it));
        break;
      }
      t = Clock::now();
      parse = perceive(frame);
      it.timings.parse_ms = MsSince(t);
      it.timings.stages_ms["surface"] = parse.timings.surface_ms;
      it.timings.stages_ms["wrinkles"] = parse.timings.wrinkles_ms;
      it.timings.stages_ms["grasps"] = parse.timings.grasps_ms;
      it.timings.stages_ms["flatness"] = parse.timings.flatness_ms;
      it.perception = SummarisePerception(frame, parse);
      if (options.max_border_pixels >= 0 &&
          it.perception->border_pixels >= options.max_border_pixels) {
        rec.halt = HaltReason::kOutOfView;
        rec.halt_why = "the cloth reaches the image border";
        if (options.picture)
          result.pictures.push_back(options.picture(frame, parse, nullptr, rec.halt));
        rec.iterations.push_back(std::move(it));
        break;
      }
    }
    policies::Observation obs;
    obs.frame = &frame;
    obs.parse = &parse;
    obs.fresh = fresh;
    obs.robot = cell.Robot();
    obs.model = model;
    obs.last_outcomes = last;
    obs.iteration = iter;
    obs.may_act = acted < options.max_iterations;
    auto t = Clock::now();
    const policies::Decision d = policy.Decide(obs);
    it.timings.decide_ms = MsSince(t);
    it.decision = {d.kind, d.halt, d.why, d.details};
    HaltReason halt = d.halt;
    std::string halt_why = d.why;
    if (halt == HaltReason::kNone && d.actions.empty()) {
      halt = obs.may_act ? HaltReason::kNoAction : HaltReason::kMaxIterations;
      halt_why = obs.may_act ? "the policy returned no action" : "the action budget is spent";
    }
    if (options.picture) result.pictures.push_back(options.picture(frame, parse, &d, halt));
    if (halt != HaltReason::kNone) {
      rec.halt = halt;
      rec.halt_why = halt_why;
      rec.iterations.push_back(std::move(it));
      break;
    }
    t = Clock::now();
    std::vector<Outcome> outcomes;
    bool stop = false;
    for (const Action& action : d.actions) {
      const auto ta = Clock::now();
      const Outcome o = cell.Execute(action);
      it.timings.actions_ms.push_back(MsSince(ta));
      ActionRecord a;
      a.kind = ActionKind(action);
      a.label = ActionLabel(action);
      a.params = ActionParams(action);
      a.outcome = {o.status,        o.reason,      o.touch,         o.settle.settled,
                   o.settle.time,   o.action_time, o.slipped_nodes, o.grasp_lost};
      if (truth && !obs.robot.joints.empty())
        a.held = Held(*truth, static_cast<int>(obs.robot.joints.size()));
      it.actions.push_back(std::move(a));
      outcomes.push_back(o);
      if (o.ok()) continue;
      if (o.status == OutcomeStatus::kFailed) {
        rec.status = "failed";
        rec.failure = o.reason;
        rec.halt = HaltReason::kActionFailed;
        rec.halt_why = o.reason;
        stop = true;
      } else if (d.stop_on_refusal) {
        rec.halt = HaltReason::kActionRefused;
        rec.halt_why = o.reason;
        stop = true;
      }
      break;
    }
    it.timings.act_ms = MsSince(t);
    it.judgement = policy.Judge(outcomes);
    rec.iterations.push_back(std::move(it));
    if (stop) break;
    ++acted;
    last = std::move(outcomes);
    observe = d.observe_next;
  }
  rec.actions = acted;
  rec.sim_time_s = truth ? truth->SimTime() : std::numeric_limits<double>::quiet_NaN();
  rec.wall_time_s = MsSince(t_episode) / 1000.0;
  return result;
}

}  // namespace cb::bench
