#include "hardware/emulated/emulated_cell.h"

#include <chrono>

#include "cell/error.h"
#include "hardware/camera/stereo_head.h"
#include "sim/sensors/stereo_head.h"

namespace cb::hardware {
namespace {

// A gripper command on its own, for the plant: the arm holds still for this long [s] and the
// gripper acts at the end (the simulated cell applies gripper commands at waypoints).
constexpr double kGripperStep = 0.05;
// [ms] the camera double's write time: the files appear after the trigger, as a camera's do
constexpr int kCameraWriteMs = 20;

}  // namespace

// The stereo head of the emulated cell: the simulated head renders the pair, the camera double
// writes it where the disk: driver serves it, and the hardware head captures it.
class EmulatedCell::Head : public DepthSensor {
 public:
  Head(sim::StereoHeadSensor* rendered, camera::CameraDouble* cameras,
       const camera::StereoHeadOptions& options)
      : rendered_(rendered), cameras_(cameras), head_(options) {}
  CameraModel Camera() const override { return head_.Camera(); }

 protected:
  Frame DoCapture() override {
    const sim::StereoPair pair = rendered_->RenderPair();
    cameras_->Deliver(pair.left.rgb, pair.right.rgb, std::chrono::milliseconds(kCameraWriteMs));
    Frame f = head_.Capture();
    cameras_->Flush();
    return f;
  }

 private:
  sim::StereoHeadSensor* rendered_;
  camera::CameraDouble* cameras_;
  camera::StereoHeadSensor head_;
};

EmulatedCell::EmulatedCell(std::unique_ptr<sim::SimCell> sim, const HardwareSpec& spec,
                           const std::string& urdf, const std::filesystem::path& work_dir)
    : sim_(std::move(sim)), work_dir_(work_dir) {
  if (!sim_ || !sim_->robot_model()) throw Error("emulated cell: the simulated cell has no arms");
  sim::StereoHeadSensor* rendered = sim_->StereoHead();
  if (!rendered)
    throw Error("emulated cell: needs the simulated cell's sensor to be 'stereo-head' (the "
                "cameras serve its rendered pairs)");
  const RobotState start = sim_->Robot();
  const int arms = static_cast<int>(start.joints.size());
  if (!spec.grippers.empty() && static_cast<int>(spec.grippers.size()) != arms)
    throw Error("emulated cell: " + std::to_string(spec.grippers.size()) +
                " gripper channels for " + std::to_string(arms) + " arms");

  emulator::EmulatorOptions eo;
  eo.groups = arms;
  for (const ArmJoints& q : start.joints) {
    emulator::Joints j{};
    for (int i = 0; i < 6; ++i) j[i] = q[i];
    eo.initial.push_back(j);
  }
  for (const HardwareSpec::Gripper& g : spec.grippers)
    eo.grippers.push_back({g.output, g.touch_input, g.close_value});
  // the plant: each trajectory the controller played, then each gripper command, happens in
  // the simulation (on the emulator's threads, which the clients wait for)
  eo.on_trajectory = [this, arms](const std::vector<double>& times,
                                  const std::vector<std::vector<emulator::Joints>>& joints) {
    RobotMotionAction m;
    m.label = "emulated";
    for (int a = 0; a < arms; ++a) {
      ArmTrajectory t;
      t.arm = a;
      for (size_t k = 0; k < times.size(); ++k) {
        JointWaypoint w;
        w.time = times[k];
        for (int i = 0; i < 6; ++i) w.q[i] = joints[k][a][i];
        t.points.push_back(w);
      }
      bool moves = false;
      for (const JointWaypoint& w : t.points) moves = moves || w.q != t.points.front().q;
      if (moves) m.arms.push_back(std::move(t));
    }
    if (m.arms.empty()) return std::string();
    const Outcome o = sim_->Execute(m);
    if (o.ok()) return std::string();
    std::lock_guard<std::mutex> lock(plant_mutex_);
    plant_reason_ = o.reason;
    return "the simulated plant: " + o.reason;
  };
  eo.on_gripper = [this](int arm, bool closed) {
    const RobotState now = sim_->Robot();
    RobotMotionAction m;
    m.label = closed ? "emulated close" : "emulated open";
    ArmTrajectory t;
    t.arm = arm;
    t.points = {{0.0, now.joints[arm], GripperCommand::kNone},
                {kGripperStep, now.joints[arm],
                 closed ? GripperCommand::kClose : GripperCommand::kOpen}};
    m.arms = {t};
    const Outcome o = sim_->Execute(m);
    if (!o.ok()) {
      std::lock_guard<std::mutex> lock(plant_mutex_);
      plant_reason_ = o.reason;
    }
    return o.ok() && arm < static_cast<int>(o.touch.size()) && o.touch[arm];
  };
  emulator_ = std::make_unique<emulator::ControllerEmulator>(eo);
  cameras_ = std::make_unique<camera::CameraDouble>(work_dir / "cameras");

  HardwareSpec hs = spec;
  hs.host = "127.0.0.1";
  hs.motion_port = emulator_->motion_port();
  hs.state_port = emulator_->state_port();
  hs.io_port = emulator_->io_port();
  hs.dry_run = false;
  camera::StereoHeadOptions ho;
  ho.left = {cameras_->left_port(), "", ""};
  ho.right = {cameras_->right_port(), "", ""};
  ho.timeout = std::chrono::milliseconds(static_cast<int>(1000 * spec.capture_timeout));
  // a perfect calibration of the simulated head, and its matcher settings: both heads then
  // turn one pair into the same depth (the hardware one has no simulator mask)
  ho.calibration = sim::HeadCalibration(rendered->geometry());
  ho.world_T_left = rendered->geometry().Left().world_T_camera;
  ho.delete_after_download = true;
  ho.stereo.matcher = rendered->options().matcher;
  ho.stereo.z_min = rendered->options().min_depth;
  ho.stereo.z_max = rendered->options().max_depth;
  ho.stereo.disparity_sigma = rendered->options().disparity_sigma;
  ho.stereo.min_valid_fraction = rendered->options().min_valid_fraction;
  hardware_ = std::make_unique<HardwareCell>(
      hs, urdf, std::make_unique<Head>(rendered, cameras_.get(), ho));
}

EmulatedCell::~EmulatedCell() {
  hardware_.reset();  // the clients go before the servers they talk to
  if (emulator_) emulator_->Stop();
  cameras_.reset();
  std::error_code ec;
  std::filesystem::remove_all(work_dir_, ec);  // the camera double's folders
}

DepthSensor& EmulatedCell::Sensor() { return hardware_->Sensor(); }

Outcome EmulatedCell::DoExecute(const Action& action) {
  {
    std::lock_guard<std::mutex> lock(plant_mutex_);
    plant_reason_.clear();
  }
  Outcome o = hardware_->Execute(action);
  {
    std::lock_guard<std::mutex> lock(plant_mutex_);
    if (!o.ok() && !plant_reason_.empty())
      o.reason += " (the simulated plant: " + plant_reason_ + ")";
  }
  const auto* motion = std::get_if<RobotMotionAction>(&action);
  if (o.ok() && motion && motion->settle_after) {
    // a real cloth comes to rest by itself after a release; the simulated one is stepped
    const Outcome settled = sim_->Execute(SettleAction{});
    o.settle = settled.settle;
  }
  return o;
}

}  // namespace cb::hardware
