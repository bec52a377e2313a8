// Cells, frames, camera models, actions and outcomes (docs/python.md, "Cells and frames").
// Every call that simulates or renders releases the GIL, so two threads with a cell each run
// at once (one cell per thread: a cell is not safe to share between threads).

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <chrono>

#include "benchmarks/referee/referee.h"
#include "bindings.h"
#include "cell/cell.h"
#include "cell/data_dir.h"
#include "cell/error.h"
#include "cell/io/camera_yaml.h"
#include "cell/io/cell_yaml.h"
#include "cell/io/frame_io.h"
#include "cell_factory/make_cell.h"
#include "numpy_mat.h"
#include "sim/sim_cell.h"

namespace cb::python {
namespace {

Eigen::Matrix3d Intrinsics(const CameraModel& c) {
  Eigen::Matrix3d k;
  k << c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1;
  return k;
}

void SetIntrinsics(CameraModel* c, const Eigen::Matrix3d& k) {
  if (k(0, 1) != 0 || k(1, 0) != 0 || k(2, 0) != 0 || k(2, 1) != 0 || k(2, 2) != 1)
    throw py::value_error("K: expected [[fx, 0, cx], [0, fy, cy], [0, 0, 1]] (no skew)");
  c->fx = k(0, 0);
  c->fy = k(1, 1);
  c->cx = k(0, 2);
  c->cy = k(1, 2);
}

void SetPose(CameraModel* c, const Eigen::Matrix4d& t) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.matrix() = t;
  CameraModel probe = *c;
  probe.world_T_camera = pose;
  std::string why;
  if (!probe.IsValid(&why)) throw py::value_error("world_T_camera: " + why);
  c->world_T_camera = pose;
}

FramePtr MakeFrame(py::handle depth, const CameraModel& camera, py::handle mask, py::handle rgb,
                   double timestamp) {
  auto f = std::make_shared<Frame>();
  f->depth = MatFromArray(depth, CV_32F, "depth", "metres, NaN = no data");
  if (!mask.is_none()) f->mask = MatFromArray(mask, CV_8U, "mask", "255 = cloth");
  if (!rgb.is_none()) f->rgb = BgrFromRgbArray(rgb, "rgb");
  f->camera = camera;
  f->timestamp = timestamp;
  std::string why;
  if (!f->IsValid(&why)) throw py::value_error("frame: " + why);
  return f;
}

std::string StatusName(const Outcome& o) { return ToString(o.status); }

py::object RefereeOf(const Cell& cell) {
  const GroundTruth* truth = cell.ground_truth();
  if (!truth) return py::none();
  std::optional<nlohmann::json> j;
  {
    py::gil_scoped_release release;
    if (const auto cloth = bench::RefereeClothOf(*truth))
      j = bench::RefereeToJson(bench::Judge(*cloth));
  }
  return j ? ToPython(*j) : py::none();
}

sim::SimCell& SimCellOf(Cell& cell, const char* what) {
  auto* sim = dynamic_cast<sim::SimCell*>(&cell);
  if (!sim) throw py::type_error(std::string(what) + ": only a simulated cell has snapshots");
  return *sim;
}

}  // namespace

void BindCell(py::module_& m) {
  py::class_<CameraModel>(m, "CameraModel",
                          "Pinhole camera, OpenCV conventions (x right, y down, z forward); metres")
      .def(py::init<>())
      .def_static("default_overhead", &CameraModel::DefaultOverhead, py::arg("width") = 640,
                  py::arg("height") = 480,
                  "The default cell camera: straight down on the table from 1 m")
      .def_static("look_at", &CameraModel::LookAt, py::arg("width"), py::arg("height"),
                  py::arg("hfov"), py::arg("eye"), py::arg("target"), py::arg("up"))
      .def_readwrite("width", &CameraModel::width)
      .def_readwrite("height", &CameraModel::height)
      .def_readwrite("fx", &CameraModel::fx)
      .def_readwrite("fy", &CameraModel::fy)
      .def_readwrite("cx", &CameraModel::cx)
      .def_readwrite("cy", &CameraModel::cy)
      .def_readwrite("dist", &CameraModel::dist)
      .def_property("K", &Intrinsics, &SetIntrinsics, "3 x 3 intrinsic matrix [px]")
      .def_property(
          "world_T_camera",
          [](const CameraModel& c) { return Eigen::Matrix4d(c.world_T_camera.matrix()); }, &SetPose,
          "4 x 4 pose of the camera frame in the world frame [m]")
      .def("scaled", &CameraModel::Scaled, py::arg("factor"))
      .def("backproject", &CameraModel::Backproject, py::arg("u"), py::arg("v"), py::arg("depth"))
      .def("project", &CameraModel::Project, py::arg("p_camera"))
      .def(
          "is_valid",
          [](const CameraModel& c) {
            std::string why;
            return c.IsValid(&why) ? std::string() : why;
          },
          "'' when valid, else why not")
      .def("__repr__", [](const CameraModel& c) {
        return "CameraModel(" + std::to_string(c.width) + "x" + std::to_string(c.height) +
               ", fx=" + std::to_string(c.fx) + ")";
      });

  py::class_<Frame, FramePtr>(m, "Frame",
                              "One capture: depth (float32 metres, NaN = no data), mask, rgb")
      .def(py::init(&MakeFrame), py::arg("depth"), py::arg("camera"), py::arg("mask") = py::none(),
           py::arg("rgb") = py::none(), py::arg("timestamp") = 0.0,
           "A frame from arrays (copied): depth H x W float32 [m], mask H x W uint8, rgb H x W x 3 "
           "uint8 (RGB order)")
      .def_property_readonly(
          "depth", [](const Frame& f) { return MatView(f.depth); },
          "H x W float32 [m], NaN = no data (read-only view, no copy)")
      .def_property_readonly(
          "mask", [](const Frame& f) { return MatView(f.mask); },
          "H x W uint8, 255 on the cloth; None = every pixel with depth")
      .def_property_readonly(
          "rgb", [](const Frame& f) { return MatView(f.rgb, true); },
          "H x W x 3 uint8 in RGB order (a view of the BGR pixels); or None")
      .def_readonly("camera", &Frame::camera)
      .def_readonly("timestamp", &Frame::timestamp)
      .def(
          "save",
          [](const Frame& f, const std::string& dir, bool cloud) { io::SaveFrame(dir, f, cloud); },
          py::arg("dir"), py::arg("cloud") = false,
          "Writes depth.png (16-bit mm), camera.yaml, mask.png, rgb.png (docs/formats.md)");

  m.def(
      "load_frame",
      [](const std::string& depth_png, const std::string& camera_yaml,
         const std::string& mask_png) {
        return std::make_shared<Frame>(io::LoadFrame(depth_png, camera_yaml, mask_png));
      },
      py::arg("depth_png"), py::arg("camera_yaml"), py::arg("mask_png") = "",
      "A frame from a depth PNG16 (mm, 0 = no data), a camera YAML and an optional mask PNG");
  m.def(
      "load_frame_dir",
      [](const std::string& dir) { return std::make_shared<Frame>(io::LoadFrameDir(dir)); },
      py::arg("dir"), "A frame from a folder written by Frame.save / clothbench render");
  m.def("read_camera_yaml", &io::ReadCameraYaml, py::arg("path"));

  py::class_<PullAction>(m, "PullAction", "In-plane pull (thesis 3.7.1); world frame, metres")
      .def(py::init([](const Eigen::Vector3d& grasp_point, const Eigen::Vector2d& displacement,
                       double speed, double grasp_radius) {
             return PullAction{grasp_point, displacement, speed, grasp_radius};
           }),
           py::arg("grasp_point") = Eigen::Vector3d::Zero().eval(),
           py::arg("displacement") = Eigen::Vector2d::Zero().eval(),
           py::arg("speed") = PullAction{}.speed,
           py::arg("grasp_radius") = PullAction{}.grasp_radius)
      .def_readwrite("grasp_point", &PullAction::grasp_point)
      .def_readwrite("displacement", &PullAction::displacement)
      .def_readwrite("speed", &PullAction::speed)
      .def_readwrite("grasp_radius", &PullAction::grasp_radius)
      .def("__repr__", [](const PullAction& a) {
        return "PullAction(grasp_point=[" + std::to_string(a.grasp_point.x()) + ", " +
               std::to_string(a.grasp_point.y()) + "], displacement=[" +
               std::to_string(a.displacement.x()) + ", " + std::to_string(a.displacement.y()) +
               "])";
      });
  py::class_<GraspLiftDropAction>(m, "GraspLiftDropAction")
      .def(py::init([](const Eigen::Vector3d& grasp_point, double grasp_radius, double lift_height,
                       const Eigen::Vector2d& sideways, double speed) {
             return GraspLiftDropAction{grasp_point, grasp_radius, lift_height, sideways, speed};
           }),
           py::arg("grasp_point") = Eigen::Vector3d::Zero().eval(),
           py::arg("grasp_radius") = GraspLiftDropAction{}.grasp_radius,
           py::arg("lift_height") = GraspLiftDropAction{}.lift_height,
           py::arg("sideways") = Eigen::Vector2d::Zero().eval(),
           py::arg("speed") = GraspLiftDropAction{}.speed)
      .def_readwrite("grasp_point", &GraspLiftDropAction::grasp_point)
      .def_readwrite("grasp_radius", &GraspLiftDropAction::grasp_radius)
      .def_readwrite("lift_height", &GraspLiftDropAction::lift_height)
      .def_readwrite("sideways", &GraspLiftDropAction::sideways)
      .def_readwrite("speed", &GraspLiftDropAction::speed);
  py::class_<SettleAction>(m, "SettleAction")
      .def(py::init([](double max_time) { return SettleAction{max_time}; }),
           py::arg("max_time") = SettleAction{}.max_time)
      .def_readwrite("max_time", &SettleAction::max_time);
  py::enum_<GripperCommand>(m, "GripperCommand")
      .value("none", GripperCommand::kNone)
      .value("open", GripperCommand::kOpen)
      .value("close", GripperCommand::kClose);
  py::class_<JointWaypoint>(m, "JointWaypoint")
      .def(py::init([](double time, const ArmJoints& q, GripperCommand gripper) {
             return JointWaypoint{time, q, gripper};
           }),
           py::arg("time"), py::arg("q"), py::arg("gripper") = GripperCommand::kNone)
      .def_readwrite("time", &JointWaypoint::time)
      .def_readwrite("q", &JointWaypoint::q)
      .def_readwrite("gripper", &JointWaypoint::gripper);
  py::class_<ArmTrajectory>(m, "ArmTrajectory")
      .def(py::init([](int arm, const std::vector<JointWaypoint>& points) {
             return ArmTrajectory{arm, points};
           }),
           py::arg("arm"), py::arg("points"))
      .def_readwrite("arm", &ArmTrajectory::arm)
      .def_readwrite("points", &ArmTrajectory::points);
  py::class_<RobotMotionAction>(m, "RobotMotionAction")
      .def(py::init([](const std::vector<ArmTrajectory>& arms, double hold_time, bool settle_after,
                       const std::string& label) {
             return RobotMotionAction{arms, hold_time, settle_after, label};
           }),
           py::arg("arms"), py::arg("hold_time") = 0.0, py::arg("settle_after") = false,
           py::arg("label") = "")
      .def_readwrite("arms", &RobotMotionAction::arms)
      .def_readwrite("hold_time", &RobotMotionAction::hold_time)
      .def_readwrite("settle_after", &RobotMotionAction::settle_after)
      .def_readwrite("label", &RobotMotionAction::label);
  m.def("action_kind", &ActionKind, py::arg("action"));

  py::class_<Outcome>(m, "Outcome", "What an executed action did; a refusal is an outcome")
      .def_property_readonly("status", &StatusName, "'ok', 'refused' or 'failed'")
      .def_property_readonly("ok", &Outcome::ok)
      .def_readonly("reason", &Outcome::reason)
      .def_property_readonly("settled", [](const Outcome& o) { return o.settle.settled; })
      .def_property_readonly("settle_time", [](const Outcome& o) { return o.settle.time; })
      .def_property_readonly("settle_max_speed",
                             [](const Outcome& o) { return o.settle.max_speed; })
      .def_readonly("action_time", &Outcome::action_time, "[s] simulated, settling included")
      .def_readonly("wall_time", &Outcome::wall_time, "[s] wall clock")
      .def_readonly("touch", &Outcome::touch)
      .def_readonly("slipped_nodes", &Outcome::slipped_nodes,
                    "held nodes that slipped out of a friction-limited grip")
      .def_readonly("grasp_lost", &Outcome::grasp_lost,
                    "a gripper lost every node it held (friction-limited grips)")
      .def("__repr__", [](const Outcome& o) {
        return "Outcome(" + StatusName(o) + (o.reason.empty() ? "" : ": " + o.reason) + ")";
      });

  py::class_<RobotState>(m, "RobotState")
      .def_readonly("joints", &RobotState::joints)
      .def_readonly("opening", &RobotState::opening)
      .def_readonly("touch", &RobotState::touch);

  py::class_<SimStateSpec>(m, "SimStateSpec")
      .def(py::init<>())
      .def_readwrite("snapshot", &SimStateSpec::snapshot)
      .def_readwrite("material", &SimStateSpec::material)
      .def_readwrite("drops", &SimStateSpec::drops)
      .def_readwrite("drop_seed", &SimStateSpec::drop_seed)
      .def_readwrite("perturb_seed", &SimStateSpec::perturb_seed);
  py::class_<CellSpec>(m, "CellSpec", "What cell to make (docs/formats.md, 'Cell YAML')")
      .def(py::init<>())
      .def_static(
          "from_yaml",
          [](const std::string& path) {
            CellSpec spec;
            io::ReadCellYaml(path, &spec);
            return spec;
          },
          py::arg("path"))
      .def_readwrite("backend", &CellSpec::backend)
      .def_readwrite("urdf", &CellSpec::urdf)
      .def_readwrite("camera", &CellSpec::camera)
      .def_property(
          "camera_framing", [](const CellSpec& s) { return CameraFramingName(s.camera_framing); },
          [](CellSpec& s, const std::string& name) {
            try {
              s.camera_framing = CameraFramingFromName(name);
            } catch (const Error& e) {
              throw py::value_error(e.what());
            }
          },
          "'fixed' or 'follow_cloth'")
      .def_readwrite("render_rgb", &CellSpec::render_rgb)
      .def_readwrite("freeze_speed", &CellSpec::freeze_speed)
      .def_readwrite("solver_iterations", &CellSpec::solver_iterations)
      .def_readwrite("table_size", &CellSpec::table_size)
      .def_readwrite("state", &CellSpec::state);

  py::class_<GroundTruth>(m, "GroundTruth", "What only a simulator knows (never for policies)")
      .def(
          "node_positions",
          [](const GroundTruth& g) {
            const auto p = g.NodePositions();
            Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> a(p.size(), 3);
            for (size_t i = 0; i < p.size(); ++i) a.row(i) = p[i].transpose();
            return a;
          },
          "N x 3 world positions [m]")
      .def("held_nodes", &GroundTruth::HeldNodes, py::arg("arm"))
      .def_property_readonly("flat_area", &GroundTruth::FlatArea, "[m^2]")
      .def_property_readonly("sim_time", &GroundTruth::SimTime, "[s]")
      .def_property_readonly("thickness", &GroundTruth::Thickness, "[m]")
      .def(
          "triangles",
          [](const GroundTruth& g) {
            const auto t = g.Triangles();
            Eigen::Matrix<uint32_t, Eigen::Dynamic, 3, Eigen::RowMajor> a(t.size(), 3);
            for (size_t i = 0; i < t.size(); ++i)
              for (int k = 0; k < 3; ++k) a(i, k) = t[i][k];
            return a;
          },
          "M x 3 node indices");

  py::class_<Cell>(m, "Cell", "A manipulation cell (make one with make_cell)")
      .def_property_readonly("name", &Cell::Name)
      .def(
          "capture",
          [](Cell& c) {
            Frame f;
            {
              py::gil_scoped_release release;
              f = c.Sensor().Capture();
            }
            return std::make_shared<Frame>(std::move(f));
          },
          "Captures a frame (renders, without the GIL)")
      .def_property_readonly("camera", [](Cell& c) { return c.Sensor().Camera(); })
      .def(
          "execute",
          [](Cell& c, const Action& action) {
            py::gil_scoped_release release;
            return c.Execute(action);
          },
          py::arg("action"),
          "Executes an action (simulates, without the GIL); a refusal is an Outcome")
      .def("robot", &Cell::Robot, "Joints, gripper openings and touch signals now")
      .def("ground_truth", &Cell::ground_truth, py::return_value_policy::reference_internal,
           "The simulator's view of the cloth, or None (a real cell)")
      .def("referee", &RefereeOf,
           "The referee's figures of the cloth now (docs/referee.md), or None without ground "
           "truth")
      .def(
          "save_snapshot",
          [](Cell& c, const std::string& path) {
            sim::SimCell& s = SimCellOf(c, "save_snapshot");
            py::gil_scoped_release release;
            s.SaveSnapshot(path);
          },
          py::arg("path"), "Writes the cloth state (docs/formats.md, 'Cloth snapshot')");

  m.def(
      "make_cell",
      [](const CellSpec& spec) {
        CellSpec s = spec;
        // the default cell: a flat sheet of the flattening benchmark's cloth (docs/python.md)
        if (s.state.snapshot.empty() && s.state.material.empty())
          s.state.material = DataPath("scenes/materials/cotton.yaml");
        MadeCell made;
        {
          py::gil_scoped_release release;
          made = MakeCell(s);
        }
        return std::move(made.cell);
      },
      py::arg("spec") = CellSpec{},
      "Makes a cell from a CellSpec; without a state (snapshot or material) a flat sheet of "
      "scenes/materials/cotton.yaml at rest on the table");
  m.def("data_path", &DataPath, py::arg("relative"),
        "A path inside the data folder (scenes/, urdf/; CLOTHBENCH_DATA_DIR)");

  // The same loop timed inside C++: a call's cost without the binding, for the overhead figure
  // (docs/python.md, "Overhead").
  m.def(
      "_capture_loop_seconds",
      [](Cell& c, int n) {
        py::gil_scoped_release release;
        const auto t0 = std::chrono::steady_clock::now();
        for (int k = 0; k < n; ++k) (void)c.Sensor().Capture();
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      },
      py::arg("cell"), py::arg("n"));
}

}  // namespace cb::python
