#include "hardware/motoman/state_reader.h"

#include <spdlog/spdlog.h>

#include <cstdio>

namespace cb::hardware::motoman {

bool StateReaderOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* w) {
    if (why) *why = w;
    return false;
  };
  if (port <= 0 || port > 65535) return fail("port must be in 1..65535");
  if (!(connect_timeout > 0)) return fail("connect_timeout must be positive");
  if (!(stale_after > 0)) return fail("stale_after must be positive");
  if (rate_window < 2) return fail("rate_window must be at least 2");
  return true;
}

namespace {
std::string Seconds(double s) {
  char b[32];
  std::snprintf(b, sizeof(b), "%.2f", s);
  return b;
}
}  // namespace

std::string StateProblem(const ControllerState& s, double stale_after) {
  if (!s.fault.empty()) return "state stream: " + s.fault;
  if (!s.connected) return "state stream: not connected";
  if (s.updates == 0) return "no joint feedback received yet";
  if (s.feedback_age > stale_after)
    return "state stream stale: no feedback for " + Seconds(s.feedback_age) + " s (limit " +
           Seconds(stale_after) + " s)";
  if (!s.status) return "no ROBOT_STATUS received yet";
  if (s.status_age > stale_after)
    return "state stream stale: no ROBOT_STATUS for " + Seconds(s.status_age) + " s (limit " +
           Seconds(stale_after) + " s)";
  if (s.status->e_stopped == 1) return "controller e-stop is pressed";
  if (s.status->in_error == 1)
    return "controller alarm (error code " + std::to_string(s.status->error_code) + ")";
  if (s.status->drives_powered == 0) return "servo power is off";
  if (s.status->motion_possible == 0) return "controller: motion not possible";
  return "";
}

StateReader::StateReader(StateReaderOptions options) : options_(std::move(options)) {
  std::string why;
  if (!options_.IsValid(&why)) throw cb::Error("StateReaderOptions: " + why);
}

StateReader::~StateReader() { Stop(); }

void StateReader::Start() {
  Stop();
  link_ = sm::Link(net::TcpStream::Connect(options_.host, options_.port,
                                           options_.connect_timeout, "state"));
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = false;
    state_ = ControllerState{};
    state_.connected = true;
    last_feedback_.reset();
    last_status_.reset();
    arrivals_.clear();
  }
  spdlog::info("{}: state stream connected", link_.peer());
  thread_ = std::thread([this] { Run(); });
}

void StateReader::Stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  link_.Shutdown();
  if (thread_.joinable()) thread_.join();
  link_.Close();
  std::lock_guard<std::mutex> lock(mutex_);
  state_.connected = false;
}

void StateReader::Run() {
  std::string fault;
  try {
    for (;;) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (stop_) return;
      }
      if (auto m = link_.Receive(0.05)) OnMessage(*m);
    }
  } catch (const cb::Error& e) {
    fault = e.what();
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (stop_) return;  // our own shutdown, not a fault
  state_.connected = false;
  state_.fault = fault;
  spdlog::warn("state stream stopped: {}", fault);
  updated_.notify_all();
}

void StateReader::OnMessage(const sm::Message& m) {
  const Clock::time_point now = Clock::now();
  std::lock_guard<std::mutex> lock(mutex_);
  auto store = [&](const sm::GroupPoint& g) {
    if (g.group < 0 || g.group >= 4) return;  // a group the cell does not have
    GroupState& s = state_.groups[g.group];
    s.seen = true;
    s.valid_fields = g.valid_fields;
    s.time = g.time;
    for (int i = 0; i < 10; ++i) {
      s.pos[i] = g.pos[i];
      s.vel[i] = (g.valid_fields & sm::kValidVelocity) ? g.vel[i] : 0.0;
    }
  };
  bool update = false;
  if (const auto* f = std::get_if<sm::JointFeedback>(&m.body)) {
    store({f->group, f->valid_fields, f->time, f->pos, f->vel, f->acc});
    update = f->group == 0;
  } else if (const auto* x = std::get_if<sm::JointFeedbackEx>(&m.body)) {
    for (const sm::GroupPoint& g : x->groups) store(g);
    update = true;
  } else if (const auto* st = std::get_if<sm::RobotStatus>(&m.body)) {
    state_.status = *st;
    ++state_.status_count;
    last_status_ = now;
  }
  // other types on the state port are ignored (MotoROS sends none of them there)
  if (update) {
    last_feedback_ = now;
    ++state_.updates;
    arrivals_.push_back(now);
    while (static_cast<int>(arrivals_.size()) > options_.rate_window) arrivals_.pop_front();
  }
  updated_.notify_all();
}

ControllerState StateReader::Snapshot() const {
  const Clock::time_point now = Clock::now();
  std::lock_guard<std::mutex> lock(mutex_);
  ControllerState s = state_;
  if (last_feedback_) s.feedback_age = std::chrono::duration<double>(now - *last_feedback_).count();
  if (last_status_) s.status_age = std::chrono::duration<double>(now - *last_status_).count();
  if (arrivals_.size() >= 2) {
    const double span = std::chrono::duration<double>(arrivals_.back() - arrivals_.front()).count();
    if (span > 0) s.rate_hz = static_cast<double>(arrivals_.size() - 1) / span;
  }
  return s;
}

uint64_t StateReader::WaitForUpdate(uint64_t after, double timeout) const {
  std::unique_lock<std::mutex> lock(mutex_);
  updated_.wait_for(lock, std::chrono::duration<double>(timeout),
                    [&] { return state_.updates > after || !state_.fault.empty(); });
  return state_.updates;
}

}  // namespace cb::hardware::motoman
