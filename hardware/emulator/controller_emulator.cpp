#include "hardware/emulator/controller_emulator.h"

#include <algorithm>
#include <cmath>


namespace cb::hardware::emulator {

namespace {

sm::MotionReply MakeReply(int32_t group, int32_t sequence, int32_t command, sm::Result result,
                          int32_t sub = 0) {
  sm::MotionReply r;
  r.group = group;
  r.sequence = sequence;
  r.command = command;
  r.result = static_cast<int32_t>(result);
  r.subcode = sub;
  return r;
}

}  // namespace

ControllerEmulator::ControllerEmulator(EmulatorOptions options)
    : options_(std::move(options)),
      motion_listener_(options_.motion_port, "emulator motion"),
      state_listener_(options_.state_port, "emulator state"),
      io_listener_(options_.io_port, "emulator I/O") {
  if (options_.groups < 1 || options_.groups > sm::kMaxGroups)
    throw cb::Error("EmulatorOptions: groups must be 1 to 4");
  if (!(options_.feedback_rate > 0) || options_.queue_capacity < 1)
    throw cb::Error("EmulatorOptions: feedback_rate and queue_capacity must be positive");
  held_ = options_.initial;
  if (held_.empty()) held_.assign(options_.groups, Joints{});
  if (static_cast<int>(held_.size()) != options_.groups)
    throw cb::Error("EmulatorOptions: initial needs one entry per group");
  cloth_between_.assign(options_.grippers.size(), false);
  started_ = Clock::now();
  motion_thread_ = std::thread([this] { MotionLoop(); });
  state_thread_ = std::thread([this] { StateLoop(); });
  io_thread_ = std::thread([this] { IoLoop(); });
}

ControllerEmulator::~ControllerEmulator() { Stop(); }

void ControllerEmulator::Stop() {
  stop_ = true;
  if (motion_thread_.joinable()) motion_thread_.join();
  if (state_thread_.joinable()) state_thread_.join();
  if (io_thread_.joinable()) io_thread_.join();
  motion_listener_.Close();
  state_listener_.Close();
  io_listener_.Close();
}

void ControllerEmulator::Inject(const Fault& fault) {
  std::lock_guard<std::mutex> lock(mutex_);
  fault_ = fault;
  fault_fired_ = false;
  MaybeFireLocked();
}

void ControllerEmulator::Reset() {
  std::lock_guard<std::mutex> lock(mutex_);
  alarm_ = estop_ = stalled_ = false;
  alarm_code_ = 0;
  busy_left_ = 0;
  fault_ = Fault{};
}

std::vector<Joints> ControllerEmulator::Positions() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return PositionsLocked(Clock::now());
}

bool ControllerEmulator::Moving() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return !trajectory_.empty() && Clock::now() < trajectory_.back().end;
}

EmulatorStats ControllerEmulator::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

std::vector<Joints> ControllerEmulator::PositionsLocked(Clock::time_point now) const {
  if (trajectory_.empty()) return held_;
  // segment k runs from trajectory_[k].start to .end (MotoROS plays the queued points one
  // after the other, each taking its time difference, however late it arrived)
  for (size_t k = 1; k < trajectory_.size(); ++k) {
    const Point& p = trajectory_[k];
    if (now < p.start) return trajectory_[k - 1].q;
    if (now < p.end) {
      const double s = std::chrono::duration<double>(now - p.start).count() /
                       std::chrono::duration<double>(p.end - p.start).count();
      std::vector<Joints> q = trajectory_[k - 1].q;
      for (size_t g = 0; g < q.size(); ++g)
        for (int i = 0; i < sm::kMaxJoints; ++i) q[g][i] += s * (p.q[g][i] - q[g][i]);
      return q;
    }
  }
  return trajectory_.back().q;
}

void ControllerEmulator::FreezeLocked() {
  const Clock::time_point now = Clock::now();
  if (options_.on_trajectory && !trajectory_.empty()) {
    // the plant follows what the arms played of the trajectory before they stopped
    PlantMotion played;
    played.times.push_back(trajectory_[0].time);
    played.joints.push_back(trajectory_[0].q);
    for (size_t k = 1; k < trajectory_.size(); ++k) {
      const Point& p = trajectory_[k];
      if (now >= p.end) {
        played.times.push_back(p.time);
        played.joints.push_back(p.q);
        continue;
      }
      if (now > p.start) {
        const double s = std::chrono::duration<double>(now - p.start).count() /
                         std::chrono::duration<double>(p.end - p.start).count();
        played.times.push_back(trajectory_[k - 1].time + s * (p.time - trajectory_[k - 1].time));
        played.joints.push_back(PositionsLocked(now));
      }
      break;
    }
    if (played.times.size() >= 2) pending_plant_.push_back(std::move(played));
  }
  held_ = PositionsLocked(now);
  trajectory_.clear();
  last_sequence_ = -1;
}

void ControllerEmulator::DeliverToPlant() {
  std::vector<PlantMotion> pending;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    pending.swap(pending_plant_);
  }
  for (const PlantMotion& m : pending) {
    const std::string refused = options_.on_trajectory(m.times, m.joints);
    if (refused.empty()) continue;
    std::lock_guard<std::mutex> lock(mutex_);
    plant_fault_ = refused;
    alarm_ = true;
    alarm_code_ = 9000;
  }
}

void ControllerEmulator::MaybeFireLocked() {
  if (fault_.kind == FaultKind::kNone || fault_fired_ || accepted_in_traj_ < fault_.after_points)
    return;
  switch (fault_.kind) {
    case FaultKind::kAlarm:
      alarm_ = true;
      alarm_code_ = fault_.code;
      FreezeLocked();
      break;
    case FaultKind::kEStop:
      estop_ = true;
      FreezeLocked();
      break;
    case FaultKind::kStallState: stalled_ = true; break;
    case FaultKind::kMalformedState: send_malformed_state_ = true; break;
    case FaultKind::kTruncatedState: send_truncated_state_ = true; break;
    case FaultKind::kBusyStorm: busy_left_ = fault_.count; break;
    default: return;  // fired by the motion server when a point arrives
  }
  fault_fired_ = true;
}

sm::RobotStatus ControllerEmulator::StatusLocked() const {
  sm::RobotStatus s;
  s.drives_powered = estop_ ? 0 : 1;
  s.e_stopped = estop_ ? 1 : 0;
  s.error_code = alarm_ ? alarm_code_ : 0;
  s.in_error = alarm_ ? 1 : 0;
  s.in_motion = (!trajectory_.empty() && Clock::now() < trajectory_.back().end) ? 1 : 0;
  s.mode = 2;  // auto (play), what MotoROS needs to move
  s.motion_possible = (alarm_ || estop_) ? 0 : 1;
  return s;
}

void ControllerEmulator::SetClothBetweenFingers(int arm, bool cloth) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (arm < 0 || arm >= static_cast<int>(cloth_between_.size()))
    throw cb::Error("emulator: no gripper " + std::to_string(arm));
  cloth_between_[arm] = cloth;
  UpdateTouchLocked();
}

int32_t ControllerEmulator::Io(int32_t address) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = io_.find(address);
  return it == io_.end() ? 0 : it->second;
}

void ControllerEmulator::UpdateTouchLocked() {
  for (size_t g = 0; g < options_.grippers.size(); ++g) {
    const auto& grip = options_.grippers[g];
    const auto out = io_.find(grip.output);
    const bool closed = out != io_.end() && out->second == grip.close_value;
    io_[grip.touch_input] = closed && cloth_between_[g] ? 1 : 0;
  }
}

std::string ControllerEmulator::plant_fault() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return plant_fault_;
}

sm::Message ControllerEmulator::HandleIo(const sm::Message& m) {
  std::unique_lock<std::mutex> lock(mutex_);
  ++stats_.io_requests;
  const bool fail = fault_.kind == FaultKind::kIoFailure;
  const int32_t result = static_cast<int32_t>(fail ? sm::IoResult::kFailure : sm::IoResult::kSuccess);
  const sm::ReplyCode code = fail ? sm::ReplyCode::kFailure : sm::ReplyCode::kSuccess;
  if (const auto* r = std::get_if<sm::ReadSingleIo>(&m.body)) {
    stats_.received.push_back("MOTO_READ_SINGLE_IO " + std::to_string(r->address));
    const auto it = io_.find(r->address);
    return sm::Reply(sm::ReadSingleIoReply{fail || it == io_.end() ? 0 : it->second, result}, code);
  }
  if (const auto* w = std::get_if<sm::WriteSingleIo>(&m.body)) {
    stats_.received.push_back("MOTO_WRITE_SINGLE_IO " + std::to_string(w->address) + " = " +
                              std::to_string(w->value));
    if (!fail) {
      io_[w->address] = w->value;
      for (size_t g = 0; g < options_.grippers.size() && options_.on_gripper; ++g) {
        if (options_.grippers[g].output != w->address) continue;
        const bool closed = w->value == options_.grippers[g].close_value;
        lock.unlock();  // the plant acts with no lock held
        const bool cloth = options_.on_gripper(static_cast<int>(g), closed);
        lock.lock();
        cloth_between_[g] = cloth;
      }
      UpdateTouchLocked();
    }
    return sm::Reply(sm::WriteSingleIoReply{result}, code);
  }
  throw cb::Error("emulator I/O: " + sm::TypeName(static_cast<int32_t>(sm::TypeOf(m.body))) +
                  " is not an I/O request");
}

void ControllerEmulator::IoLoop() {
  while (!stop_) {
    net::TcpStream s = io_listener_.Accept(0.05);
    if (!s.is_open()) continue;
    sm::Link link(std::move(s));
    while (!stop_) {
      try {
        const auto m = link.Receive(0.05);
        if (m) link.Send(HandleIo(*m), 1.0);
      } catch (const cb::Error&) {
        break;  // the client left or sent something else: hang up
      }
    }
    link.Close();
  }
}

void ControllerEmulator::MotionLoop() {
  while (!stop_) {
    net::TcpStream s = motion_listener_.Accept(0.05);
    if (!s.is_open()) continue;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++stats_.motion_connections;
    }
    sm::Link link(std::move(s));
    Serve(&link);
    link.Close();
    // MotoROS stops the arms when its motion client goes away
    {
      std::lock_guard<std::mutex> lock(mutex_);
      FreezeLocked();
      traj_mode_ = false;
    }
    if (options_.on_trajectory) DeliverToPlant();
  }
}

void ControllerEmulator::Serve(sm::Link* link) {
  while (!stop_) {
    try {
      const auto m = link->Receive(0.05);
      if (!m) continue;
      bool hang_up = false, malformed = false;
      const sm::MotionReply reply = Handle(*m, &hang_up, &malformed);
      if (options_.on_trajectory) DeliverToPlant();  // a stop, before its reply
      if (hang_up) return;
      if (malformed) {
        // a reply one field short: the length field says 68 where MOTO_MOTION_REPLY has 72
        std::vector<uint8_t> b = sm::Encode(sm::Reply(reply));
        b.resize(b.size() - 4);
        const uint32_t length = static_cast<uint32_t>(b.size() - 4);
        for (int i = 0; i < 4; ++i) b[i] = static_cast<uint8_t>(length >> (8 * i));
        link->SendRaw(b, 1.0);
        continue;
      }
      link->Send(sm::Reply(reply), 1.0);
    } catch (const cb::Error&) {
      return;  // the client left or sent garbage: hang up, as MotoROS does
    }
  }
}

sm::MotionReply ControllerEmulator::Handle(const sm::Message& m, bool* hang_up, bool* malformed) {
  const auto* stop_traj = std::get_if<sm::MotionCtrl>(&m.body);
  if (stop_traj && stop_traj->command == static_cast<int32_t>(sm::Command::kStopTrajMode) &&
      options_.on_trajectory) {
    // the plant runs the trajectory with no lock held, so the state stream goes on meanwhile
    std::vector<double> times;
    std::vector<std::vector<Joints>> joints;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      for (const Point& p : trajectory_) {
        times.push_back(p.time);
        joints.push_back(p.q);
      }
      // the arms stood still at the last point until now (the client's hold): the plant holds
      // them there as long
      if (!trajectory_.empty()) {
        const double held =
            std::chrono::duration<double>(Clock::now() - trajectory_.back().end).count();
        if (held > 1e-3) {
          times.push_back(times.back() + held);
          joints.push_back(joints.back());
        }
      }
    }
    const std::string refused = times.size() >= 2 ? options_.on_trajectory(times, joints) : "";
    std::lock_guard<std::mutex> lock(mutex_);
    stats_.received.push_back("MOTO_MOTION_CTRL " + sm::CommandName(stop_traj->command));
    // the plant has the whole trajectory already: stop without handing it over again
    held_ = PositionsLocked(Clock::now());
    trajectory_.clear();
    last_sequence_ = -1;
    traj_mode_ = false;
    plant_fault_ = refused;
    if (!refused.empty()) {
      alarm_ = true;
      alarm_code_ = 9000;
      return MakeReply(stop_traj->group, stop_traj->sequence, stop_traj->command,
                       sm::Result::kAlarm);
    }
    return MakeReply(stop_traj->group, stop_traj->sequence, stop_traj->command,
                     sm::Result::kSuccess);
  }
  if (const auto* c = std::get_if<sm::MotionCtrl>(&m.body)) {
    std::lock_guard<std::mutex> lock(mutex_);
    stats_.received.push_back("MOTO_MOTION_CTRL " + sm::CommandName(c->command));
    auto ready = [&]() -> sm::MotionReply {
      if (estop_)
        return MakeReply(c->group, c->sequence, c->command, sm::Result::kNotReady,
                         sm::subcode::kNotReadyEstop);
      if (alarm_)
        return MakeReply(c->group, c->sequence, c->command, sm::Result::kNotReady,
                         sm::subcode::kNotReadyAlarm);
      return MakeReply(c->group, c->sequence, c->command, sm::Result::kSuccess);
    };
    switch (static_cast<sm::Command>(c->command)) {
      case sm::Command::kCheckMotionReady: return ready();
      case sm::Command::kStartTrajMode: {
        sm::MotionReply r = ready();
        if (r.result == 0) {
          traj_mode_ = true;
          last_sequence_ = -1;
        }
        return r;
      }
      case sm::Command::kStopMotion:
        ++stats_.stop_motion;
        FreezeLocked();
        return MakeReply(c->group, c->sequence, c->command, sm::Result::kSuccess);
      case sm::Command::kStopTrajMode:
        FreezeLocked();
        traj_mode_ = false;
        return MakeReply(c->group, c->sequence, c->command, sm::Result::kSuccess);
    }
    return MakeReply(c->group, c->sequence, c->command, sm::Result::kInvalid,
                     sm::subcode::kInvalidCommand);
  }
  if (const auto* p = std::get_if<sm::JointTrajPtFull>(&m.body))
    return HandlePoint(static_cast<int32_t>(sm::MsgType::kJointTrajPtFull), p->sequence,
                       {{p->group, p->valid_fields, p->time, p->pos, p->vel, p->acc}}, hang_up,
                       malformed);
  if (const auto* p = std::get_if<sm::JointTrajPtFullEx>(&m.body))
    return HandlePoint(static_cast<int32_t>(sm::MsgType::kJointTrajPtFullEx), p->sequence,
                       p->groups, hang_up, malformed);
  const int32_t type = static_cast<int32_t>(sm::TypeOf(m.body));
  std::lock_guard<std::mutex> lock(mutex_);
  stats_.received.push_back(sm::TypeName(type));
  return MakeReply(-1, -1, type, sm::Result::kInvalid, sm::subcode::kInvalidMsgType);
}

sm::MotionReply ControllerEmulator::HandlePoint(int32_t type, int32_t seq,
                                                const std::vector<sm::GroupPoint>& groups,
                                                bool* hang_up, bool* malformed) {
  std::lock_guard<std::mutex> lock(mutex_);
  const Clock::time_point now = Clock::now();
  ++stats_.points_received;
  stats_.received.push_back(sm::TypeName(type) + " seq " + std::to_string(seq));
  const int32_t g0 = groups.empty() ? 0 : groups[0].group;
  auto reply = [&](sm::Result r, int32_t sub = 0) { return MakeReply(g0, seq, type, r, sub); };

  if (fault_.kind != FaultKind::kNone && !fault_fired_ && accepted_in_traj_ >= fault_.after_points) {
    if (fault_.kind == FaultKind::kDropConnection) {
      fault_fired_ = true;
      FreezeLocked();
      *hang_up = true;
      return {};
    }
    if (fault_.kind == FaultKind::kMalformedReply) {
      fault_fired_ = true;
      *malformed = true;
      return reply(sm::Result::kSuccess);  // the point is not taken
    }
    MaybeFireLocked();
  }
  if (busy_left_ > 0) {
    --busy_left_;
    ++stats_.busy_replies;
    return reply(sm::Result::kBusy);
  }
  if (estop_) return reply(sm::Result::kNotReady, sm::subcode::kNotReadyEstop);
  if (alarm_) return reply(sm::Result::kNotReady, sm::subcode::kNotReadyAlarm);
  if (!traj_mode_) return reply(sm::Result::kNotReady, sm::subcode::kNotReadyNotStarted);
  for (const sm::GroupPoint& g : groups) {
    if (g.group < 0 || g.group >= options_.groups)
      return reply(sm::Result::kInvalid, sm::subcode::kInvalidGroupNo);
    if (!(g.valid_fields & sm::kValidTime) || !(g.valid_fields & sm::kValidPosition))
      return reply(sm::Result::kInvalid, sm::subcode::kInvalidDataInsufficient);
  }
  const float time = groups[0].time;

  if (seq == 0) {
    if (time != 0.0f) return reply(sm::Result::kInvalid, sm::subcode::kInvalidDataTime);
    const std::vector<Joints> here = PositionsLocked(now);
    for (const sm::GroupPoint& g : groups)
      for (int i = 0; i < sm::kMaxJoints; ++i)
        if (std::abs(g.pos[i] - here[g.group][i]) > options_.start_tolerance)
          return reply(sm::Result::kInvalid, sm::subcode::kInvalidDataStartPos);
    held_ = here;
    trajectory_.clear();
    trajectory_.push_back({0.0, here, now, now});
    last_sequence_ = 0;
    accepted_in_traj_ = 1;
    ++stats_.points_accepted;
    MaybeFireLocked();
    return reply(sm::Result::kSuccess);
  }
  if (last_sequence_ < 0 || seq != last_sequence_ + 1)
    return reply(sm::Result::kInvalid, sm::subcode::kInvalidSequence);
  const Point& last = trajectory_.back();
  if (!(time > last.time)) return reply(sm::Result::kInvalid, sm::subcode::kInvalidDataTime);
  int queued = 0;
  for (const Point& p : trajectory_) queued += p.end > now ? 1 : 0;
  if (queued >= options_.queue_capacity) {
    ++stats_.busy_replies;
    return reply(sm::Result::kBusy);
  }
  Point p;
  p.time = time;
  p.q = last.q;
  for (const sm::GroupPoint& g : groups)
    for (int i = 0; i < sm::kMaxJoints; ++i) p.q[g.group][i] = g.pos[i];
  p.start = std::max(now, last.end);
  p.end = p.start + std::chrono::duration_cast<Clock::duration>(
                        std::chrono::duration<double>(time - last.time));
  trajectory_.push_back(p);
  last_sequence_ = seq;
  ++accepted_in_traj_;
  ++stats_.points_accepted;
  MaybeFireLocked();
  return reply(sm::Result::kSuccess);
}

void ControllerEmulator::StateLoop() {
  const auto period = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(1.0 / options_.feedback_rate));
  while (!stop_) {
    net::TcpStream s = state_listener_.Accept(0.05);
    if (!s.is_open()) continue;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++stats_.state_connections;
    }
    sm::Link link(std::move(s));
    Clock::time_point next = Clock::now();
    try {
      while (!stop_) {
        std::this_thread::sleep_until(next);
        next += period;
        std::vector<std::vector<uint8_t>> frames;
        bool hang_up = false;
        {
          std::lock_guard<std::mutex> lock(mutex_);
          MaybeFireLocked();
          if (stalled_) continue;
          const Clock::time_point now = Clock::now();
          const float t = static_cast<float>(std::chrono::duration<double>(now - started_).count());
          const std::vector<Joints> q = PositionsLocked(now);
          std::vector<sm::GroupPoint> points;
          for (int g = 0; g < options_.groups; ++g) {
            sm::GroupPoint p;
            p.group = g;
            p.valid_fields = sm::kValidTime | sm::kValidPosition;
            p.time = t;
            for (int i = 0; i < sm::kMaxJoints; ++i) p.pos[i] = static_cast<float>(q[g][i]);
            points.push_back(p);
          }
          if (options_.feedback_ex) {
            frames.push_back(sm::Encode(sm::Topic(sm::JointFeedbackEx{points})));
          } else {
            for (const sm::GroupPoint& p : points)
              frames.push_back(sm::Encode(
                  sm::Topic(sm::JointFeedback{p.group, p.valid_fields, p.time, p.pos, p.vel, p.acc})));
          }
          frames.push_back(sm::Encode(sm::Topic(StatusLocked())));
          if (send_malformed_state_) {
            send_malformed_state_ = false;
            std::vector<uint8_t>& b = frames.front();
            b[0] = 0x0f;  // length field 9999 = 0x270f
            b[1] = 0x27;
            b[2] = b[3] = 0;
          } else if (send_truncated_state_) {
            send_truncated_state_ = false;
            frames.resize(1);
            frames[0].resize(20);  // length and header, the body cut short
            hang_up = true;
          }
        }
        for (const auto& f : frames) link.SendRaw(f, 1.0);
        if (hang_up) break;
      }
    } catch (const cb::Error&) {
      // the reader went away: wait for the next one
    }
    link.Close();
  }
}

}  // namespace cb::hardware::emulator
