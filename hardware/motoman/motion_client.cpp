#include "hardware/motoman/motion_client.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <set>
#include <thread>

#include "robot/trajectory.h"

namespace cb::hardware::motoman {

namespace {

using Clock = std::chrono::steady_clock;

constexpr double kSameTime = 1e-4;  ///< [s] waypoint times this close are merged

std::string Num(double v, const char* fmt = "%.3f") {
  char b[48];
  std::snprintf(b, sizeof(b), fmt, v);
  return b;
}

/// An arm's joints at time t (linear between waypoints, held after the last).
ArmJoints JointsAt(const ArmTrajectory& tr, double t, ArmJoints* slope) {
  const auto& p = tr.points;
  slope->fill(0);
  if (t <= p.front().time) return p.front().q;
  if (t >= p.back().time) return p.back().q;
  size_t k = 1;
  while (p[k].time < t) ++k;
  const double dt = p[k].time - p[k - 1].time, s = (t - p[k - 1].time) / dt;
  ArmJoints q;
  for (int i = 0; i < 6; ++i) {
    q[i] = p[k - 1].q[i] + s * (p[k].q[i] - p[k - 1].q[i]);
    (*slope)[i] = (p[k].q[i] - p[k - 1].q[i]) / dt;
  }
  return q;
}

/// Velocity at waypoint time t exactly: mean of the adjacent slopes (zero at the ends).
ArmJoints VelocityAtWaypoint(const ArmTrajectory& tr, size_t k) {
  ArmJoints v{};
  const auto& p = tr.points;
  if (k == 0 || k + 1 >= p.size()) return v;
  for (int i = 0; i < 6; ++i) {
    const double a = (p[k].q[i] - p[k - 1].q[i]) / (p[k].time - p[k - 1].time);
    const double b = (p[k + 1].q[i] - p[k].q[i]) / (p[k + 1].time - p[k].time);
    v[i] = 0.5 * (a + b);
  }
  return v;
}

sm::GroupPoint GroupPointAt(const ArmTrajectory& tr, double t) {
  sm::GroupPoint g;
  g.group = tr.arm;
  g.valid_fields = sm::kValidTime | sm::kValidPosition | sm::kValidVelocity;
  g.time = static_cast<float>(t);
  ArmJoints slope;
  const ArmJoints q = JointsAt(tr, t, &slope);
  ArmJoints v = slope;
  for (size_t k = 0; k < tr.points.size(); ++k)
    if (std::abs(tr.points[k].time - t) <= kSameTime) v = VelocityAtWaypoint(tr, k);
  if (t >= tr.points.back().time) v.fill(0);
  for (int i = 0; i < 6; ++i) {
    g.pos[i] = static_cast<float>(q[i]);
    g.vel[i] = static_cast<float>(v[i]);
  }
  return g;
}

}  // namespace

bool MotionClientOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* w) {
    if (why) *why = w;
    return false;
  };
  if (port <= 0 || port > 65535) return fail("port must be in 1..65535");
  if (!(connect_timeout > 0) || !(reply_timeout > 0)) return fail("timeouts must be positive");
  if (busy_retries < 0) return fail("busy_retries must not be negative");
  if (!(busy_backoff > 0) || !(busy_backoff_max >= busy_backoff))
    return fail("busy_backoff must be positive and at most busy_backoff_max");
  if (!(start_tolerance > 0) || !(goal_tolerance > 0)) return fail("tolerances must be positive");
  if (!(finish_margin >= 0)) return fail("finish_margin must not be negative");
  if (!(stale_after > 0)) return fail("stale_after must be positive");
  if (!collision.IsValid(why)) return false;
  return true;
}

const char* ToString(MotionState s) {
  switch (s) {
    case MotionState::kIdle: return "idle";
    case MotionState::kDone: return "done";
    case MotionState::kRefused: return "refused";
    case MotionState::kAborted: return "aborted";
    case MotionState::kDryRun: return "dry-run";
  }
  return "?";
}

Outcome MotionResult::ToOutcome() const {
  Outcome o;
  switch (state) {
    case MotionState::kRefused: o = Outcome::Refused(reason); break;
    case MotionState::kAborted: o = Outcome::Failed(reason); break;
    default: break;
  }
  o.wall_time = duration;
  o.touch = touch;
  return o;
}

namespace {

// One logged step of a motion, stamped with the time since `t0` and the Unix time, and sent to
// the console too.
MotionEvent Event(Clock::time_point t0, const std::string& label, const std::string& what) {
  MotionEvent e;
  e.t = std::chrono::duration<double>(Clock::now() - t0).count();
  e.unix_time =
      std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  e.what = what;
  spdlog::info("motion '{}' t={:.3f}s: {}", label, e.t, what);
  return e;
}

// Each group's points of the wire messages, as (time, joints) in the messages' float32 values.
std::map<int, std::vector<std::pair<double, sm::JointArray>>> WirePoints(
    const std::vector<sm::Message>& points) {
  std::map<int, std::vector<std::pair<double, sm::JointArray>>> out;
  for (const sm::Message& m : points) {
    if (const auto* p = std::get_if<sm::JointTrajPtFull>(&m.body))
      out[p->group].emplace_back(p->time, p->pos);
    if (const auto* p = std::get_if<sm::JointTrajPtFullEx>(&m.body))
      for (const sm::GroupPoint& g : p->groups) out[g.group].emplace_back(g.time, g.pos);
  }
  return out;
}

// The largest joint speed over its limit along the wire points (1 = at a limit).
double WorstVelocityRatio(const robot::RobotModel& model, const std::vector<sm::Message>& points) {
  double worst = 0;
  for (const auto& [group, pts] : WirePoints(points)) {
    if (group < 0 || group >= model.ArmCount()) continue;
    const auto& limits = model.arm(group).limits;
    for (size_t k = 1; k < pts.size(); ++k) {
      const double dt = pts[k].first - pts[k - 1].first;
      for (int i = 0; i < 6; ++i) {
        const double v = std::abs(double(pts[k].second[i]) - double(pts[k - 1].second[i])) / dt;
        worst = std::max(worst, v / limits[i].velocity);
      }
    }
  }
  return worst;
}

}  // namespace

double FitVelocityLimitsOnTheWire(const robot::RobotModel& model,
                                  std::vector<sm::Message>* points) {
  // a few ppm is float32 rounding of the times and joints; more is a motion that was not
  // within the limits in the first place
  constexpr double kRounding = 1e-4;
  double stretch = 1.0;
  for (int round = 0; round < 4; ++round) {
    const double worst = WorstVelocityRatio(model, *points);
    if (worst <= 1.0) return stretch;
    if (worst > 1.0 + kRounding) return -1.0;
    const double s = worst * (1.0 + 1e-6);
    stretch *= s;
    for (sm::Message& m : *points) {
      if (auto* p = std::get_if<sm::JointTrajPtFull>(&m.body))
        p->time = static_cast<float>(p->time * s);
      if (auto* p = std::get_if<sm::JointTrajPtFullEx>(&m.body))
        for (sm::GroupPoint& g : p->groups) g.time = static_cast<float>(g.time * s);
    }
  }
  return WorstVelocityRatio(model, *points) <= 1.0 ? stretch : -1.0;
}

std::vector<MotionSegment> SplitAtGripperCommands(const RobotMotionAction& motion) {
  std::set<double> cuts;
  for (const ArmTrajectory& a : motion.arms)
    for (const JointWaypoint& w : a.points)
      if (w.gripper != GripperCommand::kNone) cuts.insert(w.time);
  double end = 0;
  for (const ArmTrajectory& a : motion.arms) end = std::max(end, a.points.back().time);
  std::vector<double> bounds(cuts.begin(), cuts.end());
  if (bounds.empty() || bounds.back() < end - kSameTime) bounds.push_back(end);

  std::vector<MotionSegment> out;
  double from = 0;
  for (double to : bounds) {
    MotionSegment seg;
    seg.motion.label = motion.label;
    if (to > from + kSameTime) {
      for (const ArmTrajectory& a : motion.arms) {
        if (a.points.back().time <= from + kSameTime) continue;  // this arm is done already
        ArmTrajectory part;
        part.arm = a.arm;
        ArmJoints slope;
        part.points.push_back({0.0, JointsAt(a, from, &slope), GripperCommand::kNone});
        for (const JointWaypoint& w : a.points)
          if (w.time > from + kSameTime && w.time < to - kSameTime)
            part.points.push_back({w.time - from, w.q, GripperCommand::kNone});
        const double stop = std::min(to, a.points.back().time);
        part.points.push_back({stop - from, JointsAt(a, stop, &slope), GripperCommand::kNone});
        seg.motion.arms.push_back(std::move(part));
      }
    }
    for (const ArmTrajectory& a : motion.arms)
      for (const JointWaypoint& w : a.points)
        if (w.gripper != GripperCommand::kNone && std::abs(w.time - to) <= kSameTime)
          seg.commands.emplace_back(a.arm, w.gripper);
    out.push_back(std::move(seg));
    from = to;
  }
  out.back().motion.hold_time = motion.hold_time;
  out.back().motion.settle_after = motion.settle_after;
  return out;
}

std::vector<sm::Message> TrajectoryMessages(const RobotMotionAction& motion) {
  std::set<double> all;
  for (const ArmTrajectory& a : motion.arms)
    for (const JointWaypoint& w : a.points) all.insert(w.time);
  // times closer than kSameTime are one point (0.3 / 3 and 0.2 / 2 differ in the last bit, and
  // would be equal, so not increasing, once rounded to float32 on the wire)
  std::vector<double> times;
  for (double t : all)
    if (times.empty() || t - times.back() > kSameTime) times.push_back(t);
  std::vector<sm::Message> out;
  int32_t seq = 0;
  for (double t : times) {
    if (motion.arms.size() == 1) {
      const sm::GroupPoint g = GroupPointAt(motion.arms[0], t);
      out.push_back(sm::Request(
          sm::JointTrajPtFull{g.group, seq, g.valid_fields, g.time, g.pos, g.vel, g.acc}));
    } else {
      sm::JointTrajPtFullEx ex;
      ex.sequence = seq;
      for (const ArmTrajectory& a : motion.arms) ex.groups.push_back(GroupPointAt(a, t));
      out.push_back(sm::Request(ex));
    }
    ++seq;
  }
  return out;
}

MotionClient::MotionClient(const robot::RobotModel& model, MotionClientOptions options,
                           const StateReader* state, GripperIo* gripper)
    : model_(model), options_(std::move(options)), state_reader_(state), gripper_(gripper) {
  std::string why;
  if (!options_.IsValid(&why)) throw cb::Error("MotionClientOptions: " + why);
  if (!state_reader_ && !options_.dry_run)
    throw cb::Error("MotionClient: a state reader is needed unless dry_run is set");
}

std::string MotionClient::Validate(const RobotMotionAction& motion) const {
  if (motion.arms.empty()) return "no arm trajectory";
  if (motion.arms.size() > 2) return "more than two arm trajectories";
  std::set<int> seen;
  for (const ArmTrajectory& a : motion.arms) {
    const std::string arm = "arm " + std::to_string(a.arm);
    if (a.arm < 0 || a.arm >= model_.ArmCount()) return arm + ": no such arm in the model";
    if (!seen.insert(a.arm).second) return arm + ": given twice";
    if (a.points.size() < 2) return arm + ": fewer than two waypoints";
    std::string why;
    if (!robot::WithinVelocityLimits(model_, a, &why)) return arm + ": " + why;
    for (size_t k = 0; k < a.points.size(); ++k)
      if (a.points[k].gripper != GripperCommand::kNone && !gripper_)
        return arm + ": waypoint " + std::to_string(k) +
               ": a gripper command, but this client has no gripper I/O configured";
      else if (a.points[k].gripper != GripperCommand::kNone && a.arm >= gripper_->arms())
        return arm + ": waypoint " + std::to_string(k) + ": no gripper channel for this arm";
  }
  if (!std::isfinite(motion.hold_time) || motion.hold_time < 0)
    return "hold_time must be finite and not negative";
  // arm-arm and arm-table collisions along the motion (robot/collision.h), the arms that do
  // not move held where the feedback says (or at home, without a state reader)
  std::optional<ControllerState> state;
  if (state_reader_) state = state_reader_->Snapshot();
  std::vector<ArmJoints> start;
  for (int a = 0; a < model_.ArmCount(); ++a) {
    ArmJoints q = model_.arm(a).home;
    for (const ArmTrajectory& t : motion.arms)
      if (t.arm == a) q = t.points[0].q;
    if (state && state->groups[a].seen)
      for (int i = 0; i < 6; ++i) q[i] = state->groups[a].pos[i];
    start.push_back(q);
  }
  // the moving arms' start is their first waypoint here (the feedback is compared below)
  for (const ArmTrajectory& t : motion.arms) start[t.arm] = t.points[0].q;
  if (std::string why; !robot::CheckDualMotion(model_, motion.arms, start, options_.collision, &why))
    return "collision: " + why;
  if (state_reader_) {
    const ControllerState& s = *state;
    for (const ArmTrajectory& a : motion.arms) {
      const GroupState& g = s.groups[a.arm];
      if (!g.seen) return "arm " + std::to_string(a.arm) + ": no feedback from group " +
                          std::to_string(a.arm) + " yet";
      for (int i = 0; i < 6; ++i) {
        const double d = std::abs(a.points[0].q[i] - g.pos[i]);
        if (d > options_.start_tolerance)
          return "arm " + std::to_string(a.arm) + ": waypoint 0 joint '" +
                 model_.arm(a.arm).joint_names[i] + "' is " + Num(d, "%.4f") +
                 " rad from the arm's position (tolerance " +
                 Num(options_.start_tolerance, "%.4f") + " rad)";
      }
    }
  }
  return "";
}

MotionResult MotionClient::Execute(const RobotMotionAction& motion) {
  bool grips = false;
  for (const ArmTrajectory& a : motion.arms)
    for (const JointWaypoint& w : a.points) grips = grips || w.gripper != GripperCommand::kNone;
  const Clock::time_point t0 = Clock::now();
  MotionResult total;
  auto note = [&](const std::string& what) { total.log.push_back(Event(t0, motion.label, what)); };
  auto end = [&](MotionState s, std::string reason) {
    total.state = s;
    total.reason = std::move(reason);
    total.duration = std::chrono::duration<double>(Clock::now() - t0).count();
    state_ = s;
    return total;
  };
  auto read_touch = [&]() {
    if (!gripper_ || options_.dry_run) return std::string();
    try {
      total.touch.clear();
      for (int a = 0; a < gripper_->arms(); ++a) total.touch.push_back(gripper_->Touch(a));
      return std::string();
    } catch (const cb::Error& e) {
      return std::string("gripper I/O: ") + e.what();
    }
  };
  if (!grips) {
    MotionResult r = ExecuteTrajectory(motion);
    if (r.state != MotionState::kDone) return r;
    total = std::move(r);
    if (const std::string e = read_touch(); !e.empty()) return end(MotionState::kAborted, e);
    return total;
  }
  // the whole motion is checked once before any of its segments moves
  if (!options_.dry_run && state_reader_)
    if (const std::string p = StateProblem(state_reader_->Snapshot(), options_.stale_after);
        !p.empty())
      return end(MotionState::kRefused, p);
  if (const std::string why = Validate(motion); !why.empty())
    return end(MotionState::kRefused, why);
  const std::vector<MotionSegment> segments = SplitAtGripperCommands(motion);
  for (size_t k = 0; k < segments.size(); ++k) {
    const MotionSegment& seg = segments[k];
    const std::string where =
        "segment " + std::to_string(k + 1) + " of " + std::to_string(segments.size());
    if (!seg.motion.arms.empty() && options_.dry_run) {
      // the arms do not move in a dry run, so a later segment's start would not match the
      // feedback: the whole motion was validated above
      const size_t n = TrajectoryMessages(seg.motion).size();
      total.points_total += static_cast<int>(n);
      note(where + ": dry-run: would send " + std::to_string(n) + " trajectory points");
    } else if (!seg.motion.arms.empty()) {
      MotionResult r = ExecuteTrajectory(seg.motion);
      total.points_total += r.points_total;
      total.points_accepted += r.points_accepted;
      total.busy_replies += r.busy_replies;
      for (MotionEvent& e : r.log) {
        e.what = where + ": " + e.what;
        total.log.push_back(std::move(e));
      }
      if (r.state != MotionState::kDone && r.state != MotionState::kDryRun)
        return end(r.state == MotionState::kRefused && k == 0 ? MotionState::kRefused
                                                              : MotionState::kAborted,
                   where + ": " + r.reason);
    }
    for (const auto& [arm, command] : seg.commands) {
      const std::string what = std::string(command == GripperCommand::kClose ? "close" : "open") +
                               " gripper of arm " + std::to_string(arm);
      if (options_.dry_run) {
        note("dry-run: would " + what);
        continue;
      }
      note(what);
      try {
        gripper_->Command(arm, command);
      } catch (const cb::Error& e) {
        return end(MotionState::kAborted, where + ": " + what + ": " + e.what());
      }
    }
  }
  if (const std::string e = read_touch(); !e.empty()) return end(MotionState::kAborted, e);
  return end(options_.dry_run ? MotionState::kDryRun : MotionState::kDone, "");
}

MotionResult MotionClient::ExecuteTrajectory(const RobotMotionAction& motion) {
  const Clock::time_point t0 = Clock::now();
  MotionResult r;
  auto log = [&](const std::string& what) { r.log.push_back(Event(t0, motion.label, what)); };
  auto finish = [&](MotionState s, std::string reason) {
    r.state = s;
    r.reason = std::move(reason);
    r.duration = std::chrono::duration<double>(Clock::now() - t0).count();
    state_ = s;
    log(std::string("end: ") + ToString(s) + (r.reason.empty() ? "" : ": " + r.reason));
    return r;
  };

  auto state_problem = [&]() { return StateProblem(state_reader_->Snapshot(), options_.stale_after); };
  // a controller that cannot move is the clearer reason, before the start check against its
  // (then meaningless) feedback
  if (!options_.dry_run)
    if (const std::string p = state_problem(); !p.empty()) return finish(MotionState::kRefused, p);
  const std::string invalid = Validate(motion);
  if (!invalid.empty()) return finish(MotionState::kRefused, invalid);
  std::vector<sm::Message> points = TrajectoryMessages(motion);
  if (const double stretch = FitVelocityLimitsOnTheWire(model_, &points); stretch > 1.0)
    log("times stretched by " + Num((stretch - 1) * 1e6, "%.2f") +
        " ppm: float32 rounding put a point over a velocity limit");
  else if (stretch < 0)
    return finish(MotionState::kRefused,
                  "the float32 points on the wire exceed a velocity limit by more than rounding");
  r.points_total = static_cast<int>(points.size());
  double duration = 0;
  for (const ArmTrajectory& a : motion.arms) duration = std::max(duration, a.points.back().time);
  log("validated: " + std::to_string(points.size()) + " points over " + Num(duration) + " s");

  auto describe = [](const sm::Message& m) {
    std::string s = sm::TypeName(static_cast<int32_t>(sm::TypeOf(m.body)));
    if (const auto* p = std::get_if<sm::JointTrajPtFull>(&m.body))
      s += " seq " + std::to_string(p->sequence) + " t=" + Num(p->time);
    if (const auto* p = std::get_if<sm::JointTrajPtFullEx>(&m.body))
      s += " seq " + std::to_string(p->sequence) + " t=" + Num(p->groups[0].time);
    return s;
  };
  if (options_.dry_run) {
    for (const sm::Message& m : points) log("dry-run: would send " + describe(m));
    return finish(MotionState::kDryRun, "");
  }

  std::optional<sm::Link> link;
  // abandons the trajectory: stop the arms if the link still works, then hang up
  auto abort = [&](const std::string& reason) {
    if (link && link->is_open()) {
      try {
        link->Send(sm::Request(sm::MotionCtrl{0, 0, static_cast<int32_t>(sm::Command::kStopMotion), {}}),
                   0.2);
        log("send STOP_MOTION");
        const auto reply = link->Receive(0.2);
        log(reply ? "STOP_MOTION answered" : "STOP_MOTION: no answer");
      } catch (const cb::Error& e) {
        log(std::string("STOP_MOTION could not be sent: ") + e.what());
      }
      link->Close();
    }
    return finish(MotionState::kAborted, reason);
  };

  // sends one request and waits for its reply, watching the state stream meanwhile;
  // returns the reply or sets `error`
  auto exchange = [&](const sm::Message& request, int32_t command, int32_t sequence,
                      std::string* error) -> std::optional<sm::MotionReply> {
    try {
      link->Send(request, options_.reply_timeout);
      const Clock::time_point deadline =
          Clock::now() + std::chrono::duration_cast<Clock::duration>(
                             std::chrono::duration<double>(options_.reply_timeout));
      for (;;) {
        if (const std::string p = state_problem(); !p.empty()) {
          *error = p;
          return std::nullopt;
        }
        if (auto m = link->Receive(0.02)) {
          const auto* reply = std::get_if<sm::MotionReply>(&m->body);
          if (!reply) {
            *error = "motion server sent " + sm::TypeName(static_cast<int32_t>(sm::TypeOf(m->body))) +
                     " where a MOTO_MOTION_REPLY was expected";
            return std::nullopt;
          }
          if (reply->command != command || reply->sequence != sequence) {
            *error = "motion server replied to " + sm::CommandName(reply->command) + " seq " +
                     std::to_string(reply->sequence) + " where " + sm::CommandName(command) +
                     " seq " + std::to_string(sequence) + " was asked";
            return std::nullopt;
          }
          if (m->reply == sm::ReplyCode::kFailure && reply->result == 0) {
            *error = sm::CommandName(command) + ": reply_code FAILURE";
            return std::nullopt;
          }
          return *reply;
        }
        if (Clock::now() > deadline) {
          *error = sm::CommandName(command) + ": no reply within " + Num(options_.reply_timeout, "%.2f") + " s";
          return std::nullopt;
        }
      }
    } catch (const sm::ConnectionClosed& e) {
      *error = e.what();
      link->Close();
      return std::nullopt;
    } catch (const cb::Error& e) {  // a malformed reply or a write timeout: STOP_MOTION is tried
      *error = e.what();
      return std::nullopt;
    }
  };
  auto command = [&](sm::Command c, std::string* error) {
    const int32_t code = static_cast<int32_t>(c);
    log("send " + sm::CommandName(code));
    const auto reply = exchange(sm::Request(sm::MotionCtrl{0, 0, code, {}}), code, 0, error);
    if (!reply) return false;
    log("reply " + sm::DescribeResult(reply->result, reply->subcode));
    if (reply->result != static_cast<int32_t>(sm::Result::kSuccess)) {
      *error = sm::CommandName(code) + " refused by the controller: " +
               sm::DescribeResult(reply->result, reply->subcode);
      return false;
    }
    return true;
  };

  try {
    link.emplace(net::TcpStream::Connect(options_.host, options_.port, options_.connect_timeout,
                                         "motion"));
    log("connected to " + link->peer());
  } catch (const cb::Error& e) {
    return finish(MotionState::kAborted, e.what());  // nothing was sent
  }
  std::string error;
  if (!command(sm::Command::kCheckMotionReady, &error)) return abort(error);
  if (!command(sm::Command::kStartTrajMode, &error)) return abort(error);

  Clock::time_point motion_start = Clock::now();
  for (const sm::Message& point : points) {
    const bool ex = std::holds_alternative<sm::JointTrajPtFullEx>(point.body);
    const int32_t type = static_cast<int32_t>(sm::TypeOf(point.body));
    const int32_t seq = ex ? std::get<sm::JointTrajPtFullEx>(point.body).sequence
                           : std::get<sm::JointTrajPtFull>(point.body).sequence;
    double backoff = options_.busy_backoff;
    for (int attempt = 0;; ++attempt) {
      log("send " + describe(point) + (attempt ? " (resend " + std::to_string(attempt) + ")" : ""));
      const auto reply = exchange(point, type, seq, &error);
      if (!reply) return abort(error);
      if (reply->result == static_cast<int32_t>(sm::Result::kSuccess)) {
        ++r.points_accepted;
        if (seq == 0) motion_start = Clock::now();
        break;
      }
      if (reply->result != static_cast<int32_t>(sm::Result::kBusy))
        return abort(describe(point) + " refused by the controller: " +
                     sm::DescribeResult(reply->result, reply->subcode));
      ++r.busy_replies;
      if (attempt >= options_.busy_retries)
        return abort(describe(point) + ": controller still BUSY after " +
                     std::to_string(options_.busy_retries) + " resends");
      log("reply BUSY: resend in " + Num(backoff * 1e3, "%.1f") + " ms");
      std::this_thread::sleep_for(std::chrono::duration<double>(backoff));
      backoff = std::min(2 * backoff, options_.busy_backoff_max);
    }
  }
  log("all " + std::to_string(points.size()) + " points accepted");

  // wait for the arms to reach the last waypoint, then hold
  const double limit = duration + options_.finish_margin;
  for (;;) {
    if (const std::string p = state_problem(); !p.empty()) return abort(p);
    const double elapsed = std::chrono::duration<double>(Clock::now() - motion_start).count();
    const ControllerState s = state_reader_->Snapshot();
    // there: the time is up, every joint within tolerance and the controller says it has
    // stopped (STOP_TRAJ_MODE while it still moves would cut the last few millimetres)
    bool there = elapsed >= duration && s.status && s.status->in_motion != 1;
    for (const ArmTrajectory& a : motion.arms)
      for (int i = 0; i < 6; ++i)
        there = there && std::abs(s.groups[a.arm].pos[i] - a.points.back().q[i]) <=
                             options_.goal_tolerance;
    if (there) break;
    if (elapsed > limit)
      return abort("the arms did not reach the last waypoint within " + Num(limit, "%.2f") +
                   " s of the motion's start");
    state_reader_->WaitForUpdate(s.updates, 0.02);
  }
  log("goal reached");
  const Clock::time_point hold_end =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(
                         std::chrono::duration<double>(motion.hold_time));
  while (Clock::now() < hold_end) {
    if (const std::string p = state_problem(); !p.empty()) return abort(p);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (!command(sm::Command::kStopTrajMode, &error)) return abort(error);
  link->Close();
  return finish(MotionState::kDone, "");
}

}  // namespace cb::hardware::motoman
