// RobotModel: the URDF loads, FK agrees with an independent DH computation of the MA1400
// (docs/robot.md) plus our base mounting, and bad URDFs give errors naming the element.

#include "robot/robot_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "cell/camera_model.h"
#include "cell/error.h"

namespace cb::robot {
namespace {

constexpr double kPi = 3.14159265358979323846;
const std::string kUrdf = std::string(CB_SOURCE_DIR) + "/urdf/clopema.urdf";

double Deg(double d) { return d * kPi / 180.0; }

/// Standard DH of the MA1400 (docs/robot.md), written from the table, not from the URDF:
/// theta_i = sign_i q_i + offset_i (offsets make q = 0 the Yaskawa zero, B's sign bends the tool
/// down), mounted at (x, -0.85, -0.10) facing world +y, then the gripper's 0.12 m to tool0.
Eigen::Isometry3d DhTool(double base_x, const ArmJoints& q) {
  const double a[6] = {0.150, 0.614, 0.200, 0, 0.030, 0};
  const double d[6] = {0.450, 0, 0, -0.640, 0, 0.200};
  const double alpha[6] = {-kPi / 2, kPi, -kPi / 2, kPi / 2, kPi / 2, 0};
  const double offset[6] = {0, -kPi / 2, 0, 0, 0, 0};
  const double sign[6] = {1, 1, 1, 1, -1, 1};
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translate(Eigen::Vector3d(base_x, -0.85, -0.10));
  t.rotate(Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitZ()));
  for (int i = 0; i < 6; ++i) {
    const double theta = sign[i] * q[i] + offset[i];
    Eigen::Matrix4d m;
    const double ct = std::cos(theta), st = std::sin(theta);
    const double ca = std::cos(alpha[i]), sa = std::sin(alpha[i]);
    m << ct, -st * ca, st * sa, a[i] * ct,  //
        st, ct * ca, -ct * sa, a[i] * st,   //
        0, sa, ca, d[i],                    //
        0, 0, 0, 1;
    t = t * Eigen::Isometry3d(m);
  }
  t.translate(Eigen::Vector3d(0, 0, 0.12));  // gripper body 0.07 + fingers 0.05
  return t;
}

ArmJoints RandomIn(const ArmModel& arm, std::mt19937_64* rng) {
  ArmJoints q;
  for (int i = 0; i < 6; ++i) {
    std::uniform_real_distribution<double> u(arm.limits[i].lower, arm.limits[i].upper);
    q[i] = u(*rng);
  }
  return q;
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Writes `text` to a fresh temporary URDF and returns its path.
std::string WriteTemp(const std::string& name, const std::string& text) {
  auto dir = std::filesystem::temp_directory_path() / "cb_robot_model_test";
  std::filesystem::create_directories(dir);
  auto path = (dir / name).string();
  std::ofstream(path) << text;
  return path;
}

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  size_t p = s.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  if (p != std::string::npos) s.replace(p, from.size(), to);
  return s;
}

/// The message of the cb::Error that loading `path` throws ("" if none).
std::string LoadError(const std::string& path) {
  try {
    RobotModel::LoadUrdf(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(RobotModel, CheckUrdfAcceptsTheCell) {
  const std::string cmd = "check_urdf '" + kUrdf + "' > /dev/null 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
}

TEST(RobotModel, CommittedUrdfIsTheGeneratorsOutput) {
  // urdf/clopema.urdf is written by urdf/make_clopema_urdf.py: the two must not drift apart
  const std::string out =
      (std::filesystem::temp_directory_path() / "cb_robot_model_test_generated.urdf").string();
  const std::string cmd = "python3 '" + std::string(CB_SOURCE_DIR) +
                          "/urdf/make_clopema_urdf.py' --output '" + out + "'";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  EXPECT_TRUE(ReadText(out) == ReadText(kUrdf)) << "rerun " << cmd << " without --output";
}

TEST(RobotModel, LoadsTwoArmsWithTheDataSheetLimits) {
  const RobotModel m = RobotModel::LoadDefault();
  ASSERT_EQ(m.ArmCount(), 2);
  EXPECT_EQ(m.arm(0).name, "left");
  EXPECT_EQ(m.arm(1).name, "right");
  const std::vector<std::string> joints = {"left_joint_s", "left_joint_l", "left_joint_u",
                                           "left_joint_r", "left_joint_b", "left_joint_t"};
  EXPECT_EQ(m.arm(0).joint_names, joints);
  const double lower[6] = {-170, -90, -83, -150, -45, -200};
  const double upper[6] = {170, 155, 92, 150, 180, 200};
  const double speed[6] = {220, 200, 220, 185, 164, 610};
  for (int a = 0; a < 2; ++a) {
    for (int i = 0; i < 6; ++i) {
      EXPECT_NEAR(m.arm(a).limits[i].lower, Deg(lower[i]), 1e-8);
      EXPECT_NEAR(m.arm(a).limits[i].upper, Deg(upper[i]), 1e-8);
      EXPECT_NEAR(m.arm(a).limits[i].velocity, Deg(speed[i]), 1e-8);
      EXPECT_GT(m.arm(a).limits[i].effort, 0);
    }
  }
  EXPECT_DOUBLE_EQ(m.gripper().max_opening, 0.05);  // thesis 6.5.2
  EXPECT_DOUBLE_EQ(m.gripper().finger_length, 0.05);
  const std::vector<std::string> links = {"left_base_link", "left_link_s",  "left_link_l",
                                          "left_link_u",    "left_link_r",  "left_link_b",
                                          "left_link_t",    "left_gripper", "left_tool0"};
  EXPECT_EQ(m.arm(0).link_names, links);
}

TEST(RobotModel, ForwardKinematicsMatchesIndependentDh) {
  const RobotModel m = RobotModel::LoadDefault();
  std::mt19937_64 rng(7);
  double worst = 0, worst_rot = 0;
  for (int arm = 0; arm < 2; ++arm) {
    const double base_x = arm == 0 ? -0.40 : 0.40;  // arm 0 is the robot's left: world -x
    for (int n = 0; n < 500; ++n) {
      const ArmJoints q = RandomIn(m.arm(arm), &rng);
      const Eigen::Isometry3d fk = m.ForwardKinematics(arm, q), dh = DhTool(base_x, q);
      worst = std::max(worst, (fk.translation() - dh.translation()).norm());
      worst_rot =
          std::max(worst_rot, Eigen::AngleAxisd(fk.linear() * dh.linear().transpose()).angle());
      // LinkPoses ends at tool0 too
      ASSERT_LT((m.LinkPoses(arm, q).back().translation() - fk.translation()).norm(), 1e-12);
    }
  }
  EXPECT_LT(worst, 1e-4);  // 0.1 mm
  EXPECT_LT(worst_rot, 1e-6);
}

TEST(RobotModel, ZeroPoseIsTheYaskawaZero) {
  // q = 0: upper arm vertical, forearm horizontal forward (world +y for our mounting), tool
  // along the forearm: wrist centre at 0.15 + 0.64 m ahead and 0.45 + 0.614 + 0.2 m up.
  const RobotModel m = RobotModel::LoadDefault();
  const Eigen::Isometry3d t = m.ForwardKinematics(0, ArmJoints{});
  EXPECT_NEAR(t.translation().x(), -0.40, 1e-9);
  EXPECT_NEAR(t.translation().y(), -0.85 + 0.15 + 0.64 + 0.20 + 0.12, 1e-9);
  EXPECT_NEAR(t.translation().z(), -0.10 + 0.45 + 0.614 + 0.20 + 0.03, 1e-9);
  EXPECT_NEAR(t.linear().col(2).y(), 1.0, 1e-9);  // approach along the forearm
}

TEST(RobotModel, JacobianMatchesFiniteDifferences) {
  const RobotModel m = RobotModel::LoadDefault();
  std::mt19937_64 rng(3);
  for (int n = 0; n < 20; ++n) {
    const ArmJoints q = RandomIn(m.arm(1), &rng);
    Eigen::Isometry3d tool;
    const Eigen::Matrix<double, 6, 6> j = m.Jacobian(1, q, &tool);
    EXPECT_LT((tool.translation() - m.ForwardKinematics(1, q).translation()).norm(), 1e-12);
    for (int i = 0; i < 6; ++i) {
      ArmJoints qp = q, qm = q;
      const double h = 1e-6;
      qp[i] += h;
      qm[i] -= h;
      const Eigen::Isometry3d tp = m.ForwardKinematics(1, qp), tm = m.ForwardKinematics(1, qm);
      const Eigen::Vector3d v = (tp.translation() - tm.translation()) / (2 * h);
      const Eigen::AngleAxisd w(tp.linear() * tm.linear().transpose());
      EXPECT_LT((v - j.block<3, 1>(0, i)).norm(), 1e-6);
      EXPECT_LT((w.angle() / (2 * h) * w.axis() - j.block<3, 1>(3, i)).norm(), 1e-6);
    }
  }
}

TEST(RobotModel, HeadIsTheOverheadCamera) {
  const RobotModel m = RobotModel::LoadDefault();
  const Eigen::Isometry3d cam = CameraModel::DefaultOverhead().world_T_camera;
  EXPECT_LT((m.HeadPose().matrix() - cam.matrix()).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(RobotModel, HomesAreWithinLimitsAndOutOfTheCameraView) {
  const RobotModel m = RobotModel::LoadDefault();
  for (int arm = 0; arm < 2; ++arm) {
    std::string why;
    EXPECT_TRUE(m.WithinLimits(arm, m.arm(arm).home, &why)) << why;
    // the camera sees |x| < 0.58, |y| < 0.43 of the table (DefaultOverhead, 1 m up); every
    // capsule of the arm stays behind y = -0.43 (and so out of the view at any height)
    for (const Capsule& c : m.CollisionCapsules(arm, m.arm(arm).home)) {
      EXPECT_LT(std::max(c.a.y(), c.b.y()) + c.radius, -0.43) << c.link;
    }
    // gripper pointing down
    EXPECT_NEAR(m.ForwardKinematics(arm, m.arm(arm).home).linear()(2, 2), -1.0, 1e-9);
  }
}

TEST(RobotModel, CapsulesBoundTheirShapes) {
  const RobotModel m = RobotModel::LoadDefault();
  std::mt19937_64 rng(5);
  const ArmJoints q = RandomIn(m.arm(0), &rng);
  const auto shapes = m.CollisionShapes(0, q);
  const auto caps = m.CollisionCapsules(0, q);
  ASSERT_EQ(shapes.size(), caps.size());
  for (size_t k = 0; k < shapes.size(); ++k) {
    const VisualShape& s = shapes[k];
    EXPECT_EQ(s.link, caps[k].link);
    if (s.type != VisualShape::Type::kBox) continue;
    // every corner of a box lies inside its capsule
    for (int c = 0; c < 8; ++c) {
      Eigen::Vector3d local(((c & 1) ? 0.5 : -0.5) * s.size.x(),
                            ((c & 2) ? 0.5 : -0.5) * s.size.y(),
                            ((c & 4) ? 0.5 : -0.5) * s.size.z());
      const Eigen::Vector3d p = s.pose * local;
      const Eigen::Vector3d ab = caps[k].b - caps[k].a;
      const double t = std::clamp((p - caps[k].a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
      EXPECT_LE((caps[k].a + t * ab - p).norm(), caps[k].radius + 1e-12) << s.link;
    }
  }
  // fingers open by `opening`: their inner faces are that far apart
  const auto vis = m.VisualShapes(0, q, 0.03);
  std::vector<Eigen::Vector3d> fingers;
  for (const VisualShape& s : vis)
    if (s.link.find("finger") != std::string::npos) fingers.push_back(s.pose.translation());
  ASSERT_EQ(fingers.size(), 2u);
  EXPECT_NEAR((fingers[0] - fingers[1]).norm(), 0.03 + m.gripper().finger_thickness, 1e-9);
  EXPECT_FALSE(m.FixedVisualShapes().empty());
}

TEST(RobotModel, WithinLimitsNamesTheJoint) {
  const RobotModel m = RobotModel::LoadDefault();
  ArmJoints q = m.arm(1).home;
  q[4] = Deg(-60);  // B below -45 deg
  std::string why;
  EXPECT_FALSE(m.WithinLimits(1, q, &why));
  EXPECT_NE(why.find("right_joint_b"), std::string::npos) << why;
}

TEST(RobotModel, DefaultConstructedIsEmpty) {
  const RobotModel m;
  EXPECT_EQ(m.ArmCount(), 0);
  EXPECT_THROW(m.arm(0), Error);
  EXPECT_THROW(m.HeadPose(), Error);
}

TEST(RobotModel, MissingFile) {
  EXPECT_EQ(LoadError("/nonexistent/cell.urdf"),
            "/nonexistent/cell.urdf: cannot open the URDF file");
}

TEST(RobotModel, MalformedXml) {
  const std::string text = ReadText(kUrdf);
  const std::string path = WriteTemp("malformed.urdf", text.substr(0, text.size() / 2));
  const std::string e = LoadError(path);
  EXPECT_EQ(e.rfind(path + ": malformed XML at line", 0), 0u) << e;
}

TEST(RobotModel, JointWithoutLimit) {
  std::string text = ReadText(kUrdf);
  const size_t j = text.find("<joint name=\"left_joint_b\"");
  ASSERT_NE(j, std::string::npos);
  const size_t l = text.find("<limit", j), e = text.find("/>", l);
  text.erase(l, e + 2 - l);
  const std::string path = WriteTemp("nolimit.urdf", text);
  EXPECT_EQ(LoadError(path), path + ": joint 'left_joint_b': missing <limit>");
}

TEST(RobotModel, ChainNotSixRevolute) {
  std::string text = Replace(ReadText(kUrdf), "<joint name=\"right_joint_r\" type=\"revolute\"",
                             "<joint name=\"right_joint_r\" type=\"fixed\"");
  std::string path = WriteTemp("fixed_r.urdf", text);
  EXPECT_EQ(LoadError(path), path +
                                 ": arm 'right': chain 'right_base_link' -> 'right_tool0' has 5 "
                                 "revolute joints, expected 6");
  text = Replace(ReadText(kUrdf), "<joint name=\"left_joint_u\" type=\"revolute\"",
                 "<joint name=\"left_joint_u\" type=\"prismatic\"");
  path = WriteTemp("prismatic_u.urdf", text);
  EXPECT_EQ(LoadError(path), path +
                                 ": arm 'left': joint 'left_joint_u' is not revolute (the arm "
                                 "chain must be six revolute joints)");
}

TEST(RobotModel, MissingMesh) {
  const std::string text = Replace(ReadText(kUrdf),
                                   "<collision><origin xyz=\"0 0 0.035\" rpy=\"0 0 "
                                   "0\"/><geometry><box size=\"0.09 0.06 0.07\"/>",
                                   "<collision><origin xyz=\"0 0 0.035\" rpy=\"0 0 "
                                   "0\"/><geometry><mesh filename=\"meshes/nope.stl\"/>");
  const std::string path = WriteTemp("mesh.urdf", text);
  const std::string mesh = (std::filesystem::path(path).parent_path() / "meshes/nope.stl").string();
  EXPECT_EQ(LoadError(path), path + ": link 'left_gripper': mesh file '" + mesh + "' not found");
}

TEST(RobotModel, ExistingMeshIsBoundedByItsBox) {
  // a 0.2 x 0.1 x 0.4 box as an OBJ, offset by (1, 0, 0) in its own frame, scaled by 0.5
  const auto dir = std::filesystem::temp_directory_path() / "cb_robot_model_test";
  std::filesystem::create_directories(dir);
  {
    std::ofstream obj(dir / "block.obj");
    for (int c = 0; c < 8; ++c)
      obj << "v " << 1 + ((c & 1) ? 0.1 : -0.1) << " " << ((c & 2) ? 0.05 : -0.05) << " "
          << ((c & 4) ? 0.2 : -0.2) << "\n";
    obj << "f 1 2 4\nf 1 4 3\nf 5 6 8\nf 5 8 7\nf 1 2 6\nf 1 6 5\n";
  }
  const std::string text = Replace(
      ReadText(kUrdf),
      "<collision><origin xyz=\"0 0 0.035\" rpy=\"0 0 0\"/><geometry><box size=\"0.09 0.06 "
      "0.07\"/>",
      "<collision><origin xyz=\"0 0 0.035\" rpy=\"0 0 0\"/><geometry><mesh filename=\"block.obj\" "
      "scale=\"0.5 0.5 0.5\"/>");
  const RobotModel m = RobotModel::LoadUrdf(WriteTemp("mesh_ok.urdf", text));
  const ArmJoints q = m.arm(0).home;
  bool found = false;
  for (const VisualShape& s : m.CollisionShapes(0, q)) {
    if (s.link != "left_gripper") continue;
    found = true;
    EXPECT_LT((s.size - Eigen::Vector3d(0.1, 0.05, 0.2)).norm(), 1e-6);
    // centre: 0.5 m along the gripper's x from the 0.035 m origin
    const auto poses = m.LinkPoses(0, q);
    const Eigen::Vector3d expect = poses[7] * Eigen::Vector3d(0.5, 0, 0.035);
    EXPECT_LT((s.pose.translation() - expect).norm(), 1e-6);
  }
  EXPECT_TRUE(found);
}

}  // namespace
}  // namespace cb::robot
