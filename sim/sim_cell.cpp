#include "sim/sim_cell.h"

#include "cell/error.h"

#include <limits>

namespace cb::sim {

bool SimCellOptions::IsValid(std::string* why) const {
  if (!(world.IsValid(why) && action.IsValid(why) && camera.IsValid(why) && render.IsValid(why)))
    return false;
#ifdef CB_WITH_SIM_ROBOT
  if (!urdf.empty() && !robot.IsValid(why)) return false;
#endif
  if (sensor != SensorKind::kIdeal && sensor != SensorKind::kXtion &&
      sensor != SensorKind::kStereoHead) {
    if (why) *why = "sensor: not a sensor kind the simulated cell knows";
    return false;
  }
  if (sensor == SensorKind::kXtion && !xtion.IsValid(why)) return false;
  if (sensor == SensorKind::kStereoHead && !stereo.IsValid(why)) {
    if (why) *why = "stereo head: " + *why;
    return false;
  }
  return true;
}

// Renders the world's cloth and table, and the arms when there are any; the renderer (OSMesa
// context) is created lazily.
class SimCell::Sensor_ : public DepthSensor {
 public:
  Sensor_(const ClothWorld* world, const SimArms* arms, const SimCellOptions* options)
      : world_(world), arms_(arms), options_(options) {}
  /// The camera of the last capture (before the first: `options.camera`).
  CameraModel Camera() const override { return renderer_ ? renderer_->camera() : options_->camera; }

 protected:
  Frame DoCapture() override {
    if (!renderer_) renderer_ = std::make_unique<DepthRenderer>(options_->camera, options_->render);
    const TriangleMesh cloth = world_->ClothMesh();
    if (options_->framing == CameraFraming::kFollowCloth) renderer_->SetCameraPose(OverCloth(cloth));
    const TriangleMesh table = world_->TableMesh();
    std::vector<const TriangleMesh*> meshes = {&table, &cloth};
#ifdef CB_WITH_SIM_ROBOT
    TriangleMesh robot;
    if (arms_ && options_->robot.render) {
      // shapes within the near clip of the camera centre are its own housing (the URDF head)
      robot =
          arms_->Mesh(renderer_->camera().world_T_camera.translation(), options_->render.near_clip);
      meshes.push_back(&robot);
    }
#endif
    return renderer_->Render(meshes, world_->Time());
  }

 public:
  // What the stereo head sees now: table, cloth (and the arms, without the shapes within
  // `housing` of the head's centre: its own housing), and the head's pose over the cloth when
  // the framing follows it.
  StereoScene StereoSceneNow(double housing) const {
    StereoScene s;
    s.time = world_->Time();
    TriangleMesh cloth = world_->ClothMesh();
    Eigen::Isometry3d pose = options_->camera.world_T_camera;
    if (options_->framing == CameraFraming::kFollowCloth) {
      pose = OverCloth(cloth);
      s.world_T_head = pose;
    }
    s.meshes.push_back(world_->TableMesh());
    s.meshes.push_back(std::move(cloth));
#ifdef CB_WITH_SIM_ROBOT
    if (arms_ && options_->robot.render)
      s.meshes.push_back(arms_->Mesh(pose.translation(), housing));
#else
    (void)housing;
#endif
    return s;
  }

 private:
  // The configured pose moved in x, y to the centre of the cloth's bounding box.
  Eigen::Isometry3d OverCloth(const TriangleMesh& cloth) const {
    Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::infinity());
    Eigen::Vector3f hi = -lo;
    for (const auto& v : cloth.vertices) {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
    Eigen::Isometry3d pose = options_->camera.world_T_camera;
    if (!(lo.allFinite() && hi.allFinite())) return pose;  // an exploded cloth: stay put
    const Eigen::Vector3d centre = (0.5f * (lo + hi)).cast<double>();
    pose.translation().x() = centre.x();
    pose.translation().y() = centre.y();
    return pose;
  }

 private:
  const ClothWorld* world_;
  const SimArms* arms_;
  const SimCellOptions* options_;
  std::unique_ptr<DepthRenderer> renderer_;
};

// The world's nodes, holds, flat area and clock, read when asked (nothing is cached).
class SimCell::GroundTruth_ : public GroundTruth {
 public:
  explicit GroundTruth_(const ClothWorld* world) : world_(world) {}
  std::vector<Eigen::Vector3d> NodePositions() const override {
    const std::vector<Eigen::Vector3f> p = world_->NodePositions();
    std::vector<Eigen::Vector3d> out(p.size());
    for (size_t i = 0; i < p.size(); ++i) out[i] = p[i].cast<double>();
    return out;
  }
  std::vector<int> HeldNodes(int arm) const override {
    if (arm < 0 || arm > 1) return {};
    return world_->HeldNodes(arm);
  }
  double FlatArea() const override { return world_->material().FlatArea(); }
  double SimTime() const override { return world_->Time(); }
  std::vector<std::array<uint32_t, 3>> Triangles() const override { return world_->Triangles(); }
  double Thickness() const override { return world_->material().TotalThickness(); }

 private:
  const ClothWorld* world_;
};

namespace {
SimCellOptions Checked(const SimCellOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw Error("sim cell: " + why);
  return o;
}

std::unique_ptr<SimArms> MakeArms(const SimCellOptions& o) {
  if (o.urdf.empty()) return nullptr;
#ifdef CB_WITH_SIM_ROBOT
  return std::make_unique<SimArms>(robot::RobotModel::LoadUrdf(o.urdf), o.robot, o.world);
#else
  throw Error("sim cell: " + o.urdf + ": this build has no robot support (cb_sim_robot)");
#endif
}
}  // namespace

SimCell::SimCell(const ClothMaterial& material, const SimCellOptions& options)
    : options_(Checked(options)),
      world_(std::make_unique<ClothWorld>(material, options_.world, 0.0)),
      arms_(MakeArms(options_)),
      sensor_(std::make_unique<Sensor_>(world_.get(), arms_.get(), &options_)),
      truth_(std::make_unique<GroundTruth_>(world_.get())) {
  MakeSensor();
}

SimCell::SimCell(const Snapshot& snapshot, const SimCellOptions& options)
    : options_(Checked(options)),
      world_(WorldFromSnapshot(snapshot, options_.world)),
      arms_(MakeArms(options_)),
      sensor_(std::make_unique<Sensor_>(world_.get(), arms_.get(), &options_)),
      truth_(std::make_unique<GroundTruth_>(world_.get())) {
  MakeSensor();
}

SimCell::~SimCell() = default;

void SimCell::MakeSensor() {
  if (options_.sensor == SensorKind::kXtion)
    xtion_ = std::make_unique<XtionSensor>(sensor_.get(), options_.xtion, options_.sensor_seed);
  if (options_.sensor == SensorKind::kStereoHead) {
    const Sensor_* scene = sensor_.get();
    const double housing =
        options_.stereo.render.near_clip + 0.5 * options_.stereo.geometry.baseline;
    stereo_ = std::make_unique<StereoHeadSensor>(options_.stereo, options_.camera.world_T_camera,
                                                 [scene, housing] {
                                                   return scene->StereoSceneNow(housing);
                                                 });
  }
}

// The chosen sensor's frames without the simulator's mask.
class SimCell::WithoutMask_ : public DepthSensor {
 public:
  explicit WithoutMask_(DepthSensor* inner) : inner_(inner) {}
  CameraModel Camera() const override { return inner_->Camera(); }

 protected:
  Frame DoCapture() override {
    Frame f = inner_->Capture();
    f.mask.release();
    return f;
  }

 private:
  DepthSensor* inner_;
};

DepthSensor& SimCell::Sensor() {
  DepthSensor* chosen = sensor_.get();
  if (xtion_) chosen = xtion_.get();
  if (stereo_) chosen = stereo_.get();
  if (options_.simulator_mask) return *chosen;
  if (!without_mask_) without_mask_ = std::make_unique<WithoutMask_>(chosen);
  return *without_mask_;
}

const GroundTruth* SimCell::ground_truth() const { return truth_.get(); }

void SimCell::SaveSnapshot(const std::string& path) const { sim::SaveSnapshot(path, *world_); }

const robot::RobotModel* SimCell::robot_model() const { return arms_ ? &arms_->model() : nullptr; }

void SimCell::PlaceArm(int arm, const ArmJoints& q) {
#ifdef CB_WITH_SIM_ROBOT
  if (arms_) {
    arms_->Place(world_.get(), arm, q);
    return;
  }
#endif
  (void)arm;
  (void)q;
  throw Error("sim cell: PlaceArm: this cell has no arms (SimCellOptions::urdf is empty)");
}

RobotState SimCell::Robot() const {
#ifdef CB_WITH_SIM_ROBOT
  if (arms_) {
    arms_->Sync(*world_);
    return arms_->State();
  }
#endif
  return {};
}

Outcome SimCell::DoExecute(const Action& action) {
#ifdef CB_WITH_SIM_ROBOT
  if (arms_) {
    arms_->Sync(*world_);  // world().SetState / Release drop every hold
    if (const auto* m = std::get_if<RobotMotionAction>(&action))
      return arms_->Execute(world_.get(), *m, options_.action.settle);
    Outcome out;
    if (arms_->Holding() && (std::holds_alternative<PullAction>(action) ||
                             std::holds_alternative<GraspLiftDropAction>(action)))
      out = Outcome::Refused(ActionKind(action) + ": a gripper holds the cloth (open it first)");
    else
      out = ExecuteAction(world_.get(), action, options_.action);
    out.touch = arms_->Touch();
    return out;
  }
#endif
  if (std::holds_alternative<RobotMotionAction>(action))
    return Outcome::Refused("robot_motion: this cell has no arms (SimCellOptions::urdf is empty)");
  return ExecuteAction(world_.get(), action, options_.action);
}

}  // namespace cb::sim
