#include "hardware/cell/hardware_cell.h"

#include <chrono>
#include <thread>

#include "cell/error.h"

namespace cb::hardware {

motoman::StateReaderOptions StateOptions(const HardwareSpec& spec) {
  motoman::StateReaderOptions o;
  o.host = spec.host;
  o.port = spec.state_port;
  o.connect_timeout = spec.connect_timeout;
  o.stale_after = spec.stale_after;
  return o;
}

motoman::MotionClientOptions MotionOptions(const HardwareSpec& spec) {
  motoman::MotionClientOptions o;
  o.host = spec.host;
  o.port = spec.motion_port;
  o.connect_timeout = spec.connect_timeout;
  o.reply_timeout = spec.reply_timeout;
  o.stale_after = spec.stale_after;
  o.dry_run = spec.dry_run;
  for (const HardwareSpec::KeepOut& k : spec.keep_out)
    o.collision.keep_out.push_back({k.name, Eigen::Vector3d(k.min[0], k.min[1], k.min[2]),
                                    Eigen::Vector3d(k.max[0], k.max[1], k.max[2])});
  return o;
}

motoman::IoClientOptions IoOptions(const HardwareSpec& spec) {
  motoman::IoClientOptions o;
  o.host = spec.host;
  o.port = spec.io_port;
  o.connect_timeout = spec.connect_timeout;
  o.reply_timeout = spec.reply_timeout;
  return o;
}

std::vector<motoman::GripperChannel> GripperChannels(const HardwareSpec& spec) {
  std::vector<motoman::GripperChannel> out;
  for (const HardwareSpec::Gripper& g : spec.grippers) {
    motoman::GripperChannel c;
    c.output = g.output;
    c.close_value = g.close_value;
    c.open_value = g.open_value;
    c.touch_input = g.touch_input;
    c.touch_value = g.touch_value;
    c.actuation_time = g.actuation_time;
    out.push_back(c);
  }
  return out;
}

HardwareCell::HardwareCell(const HardwareSpec& spec, const std::string& urdf,
                           std::unique_ptr<DepthSensor> sensor)
    : spec_(spec),
      model_(urdf.empty() ? robot::RobotModel::LoadDefault() : robot::RobotModel::LoadUrdf(urdf)),
      sensor_(std::move(sensor)) {
  std::string why;
  if (!spec_.IsValid(&why)) throw Error("hardware cell: " + why);
  if (!sensor_) throw Error("hardware cell: no depth sensor");
  const std::string controller = spec_.host + ":" + std::to_string(spec_.state_port);
  if (!spec_.dry_run) {
    reader_ = std::make_unique<motoman::StateReader>(StateOptions(spec_));
    try {
      reader_->Start();
    } catch (const Error& e) {
      throw Error("hardware cell: controller " + controller + ": " + e.what());
    }
    // every arm's feedback and a status before the cell is handed over
    const auto deadline = std::chrono::steady_clock::now() +
                          std::chrono::duration<double>(spec_.connect_timeout);
    std::string problem = "no state yet";
    while (std::chrono::steady_clock::now() < deadline) {
      const motoman::ControllerState s = reader_->Snapshot();
      problem = motoman::StateProblem(s, spec_.stale_after);
      for (int a = 0; a < model_.ArmCount() && problem.empty(); ++a)
        if (!s.groups[a].seen) problem = "no feedback from group " + std::to_string(a);
      if (problem.empty()) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    if (!problem.empty())
      throw Error("hardware cell: controller " + controller + ": " + problem);
  }
  if (!spec_.grippers.empty()) {
    if (static_cast<int>(spec_.grippers.size()) != model_.ArmCount())
      throw Error("hardware cell: " + std::to_string(spec_.grippers.size()) +
                  " gripper channels for " + std::to_string(model_.ArmCount()) + " arms");
    io_ = std::make_unique<motoman::IoClient>(IoOptions(spec_));
    grippers_ = std::make_unique<motoman::GripperIo>(io_.get(), GripperChannels(spec_));
  }
  client_ = std::make_unique<motoman::MotionClient>(model_, MotionOptions(spec_), reader_.get(),
                                                    grippers_.get());
  // the gripper state is unknown until commanded: reported open, as the cell starts
  opening_.assign(model_.ArmCount(), model_.gripper().max_opening);
  touch_.assign(model_.ArmCount(), false);
}

HardwareCell::~HardwareCell() {
  if (reader_) reader_->Stop();
}

RobotState HardwareCell::Robot() const {
  RobotState r;
  const motoman::ControllerState s =
      reader_ ? reader_->Snapshot() : motoman::ControllerState{};
  for (int a = 0; a < model_.ArmCount(); ++a) {
    ArmJoints q = model_.arm(a).home;  // a dry run has no feedback: the arm is taken at home
    if (s.groups[a].seen)
      for (int i = 0; i < 6; ++i) q[i] = s.groups[a].pos[i];
    r.joints.push_back(q);
  }
  r.opening = opening_;
  r.touch = touch_;
  return r;
}

Outcome HardwareCell::DoExecute(const Action& action) {
  const auto* motion = std::get_if<RobotMotionAction>(&action);
  if (!motion)
    return Outcome::Refused("the hardware cell executes robot motions only; a '" +
                            ActionKind(action) + "' action needs the simulator");
  last_ = client_->Execute(*motion);
  Outcome o = last_.ToOutcome();
  o.action_time = last_.duration;  // real time: the motion as the controller played it
  if (last_.state == motoman::MotionState::kDone) {
    for (const ArmTrajectory& a : motion->arms)
      for (const JointWaypoint& w : a.points) {
        if (w.gripper == GripperCommand::kClose) opening_[a.arm] = 0.0;
        if (w.gripper == GripperCommand::kOpen) opening_[a.arm] = model_.gripper().max_opening;
      }
  }
  if (!last_.touch.empty()) touch_ = last_.touch;
  o.touch = touch_;
  return o;
}

}  // namespace cb::hardware
