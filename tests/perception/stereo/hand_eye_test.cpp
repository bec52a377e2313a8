// Hand-eye calibration (perception/stereo/hand_eye.h) on synthetic stations of known truth: the
// camera pose is recovered, with noise the residual grows, degenerate stations are refused.
#include "perception/stereo/hand_eye.h"

#include <gtest/gtest.h>

#include <random>

#include "cell/error.h"

namespace cb::perception::stereo {
namespace {

Eigen::Isometry3d Pose(double rx, double ry, double rz, double x, double y, double z) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = (Eigen::AngleAxisd(rz, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(ry, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rx, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  t.translation() = Eigen::Vector3d(x, y, z);
  return t;
}

// Stations of a fixed camera (base_T_camera) watching a target held by the gripper
// (gripper_T_target), for 10 gripper poses.
std::vector<HandEyeStation> EyeToHand(const Eigen::Isometry3d& base_T_camera,
                                      const Eigen::Isometry3d& gripper_T_target) {
  std::vector<HandEyeStation> s;
  for (int i = 0; i < 10; ++i) {
    HandEyeStation st;
    st.base_T_gripper = Pose(0.4 * std::sin(i), 0.3 * std::cos(1.3 * i), 0.2 * i, 0.5 + 0.03 * i,
                             -0.1 + 0.02 * i, 0.4 + 0.01 * (i % 4));
    st.camera_T_target = base_T_camera.inverse() * st.base_T_gripper * gripper_T_target;
    s.push_back(st);
  }
  return s;
}

TEST(HandEyeTest, RecoversAFixedHeadFromGripperPoses) {
  const Eigen::Isometry3d cam = Pose(3.0, 0.1, -0.2, 0.4, 0.05, 1.6);  // the head over the table
  const Eigen::Isometry3d target = Pose(0.0, 0.0, 0.3, 0.0, 0.02, 0.08);
  const HandEyeResult r = CalibrateHandEye(EyeToHand(cam, target), HandEyeSetup::kEyeToHand);
  EXPECT_LT((r.pose.translation() - cam.translation()).norm(), 1e-6);
  EXPECT_LT(Eigen::AngleAxisd(r.pose.linear().transpose() * cam.linear()).angle(), 1e-6);
  EXPECT_LT(r.residual_m, 1e-6);
}

TEST(HandEyeTest, RecoversACameraOnTheGripper) {
  const Eigen::Isometry3d gripper_T_camera = Pose(0.1, -0.2, 1.5, 0.03, -0.05, 0.1);
  const Eigen::Isometry3d base_T_target = Pose(0.0, 0.0, 0.5, 0.8, 0.1, 0.0);
  std::vector<HandEyeStation> s;
  for (int i = 0; i < 8; ++i) {
    HandEyeStation st;
    st.base_T_gripper = Pose(3.0 + 0.2 * std::sin(i), 0.3 * std::cos(i), 0.25 * i, 0.6, 0.02 * i,
                             0.5 + 0.02 * i);
    st.camera_T_target = (st.base_T_gripper * gripper_T_camera).inverse() * base_T_target;
    s.push_back(st);
  }
  const HandEyeResult r = CalibrateHandEye(s, HandEyeSetup::kEyeInHand);
  EXPECT_LT((r.pose.translation() - gripper_T_camera.translation()).norm(), 1e-6);
  EXPECT_LT(r.residual_m, 1e-6);
}

TEST(HandEyeTest, NoisyTargetViewsGiveMillimetreErrorAndAResidual) {
  const Eigen::Isometry3d cam = Pose(3.0, 0.1, -0.2, 0.4, 0.05, 1.6);
  const Eigen::Isometry3d target = Pose(0.0, 0.0, 0.3, 0.0, 0.02, 0.08);
  std::vector<HandEyeStation> s = EyeToHand(cam, target);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  for (HandEyeStation& st : s)  // 1 mm and 1 mrad of noise on every target view
    st.camera_T_target = st.camera_T_target * Pose(1e-3 * n(rng), 1e-3 * n(rng), 1e-3 * n(rng),
                                                   1e-3 * n(rng), 1e-3 * n(rng), 1e-3 * n(rng));
  const HandEyeResult r = CalibrateHandEye(s, HandEyeSetup::kEyeToHand);
  EXPECT_LT((r.pose.translation() - cam.translation()).norm(), 0.01);
  EXPECT_GT(r.residual_m, 1e-4);  // the noise shows in the residual
  EXPECT_LT(r.residual_m, 0.01);
}

TEST(HandEyeTest, DegenerateStationsAreRefused) {
  const Eigen::Isometry3d cam = Pose(3.0, 0.1, -0.2, 0.4, 0.05, 1.6);
  std::vector<HandEyeStation> s = EyeToHand(cam, Eigen::Isometry3d::Identity());
  EXPECT_THROW(CalibrateHandEye({s[0], s[1]}, HandEyeSetup::kEyeToHand), Error);
  std::vector<HandEyeStation> still(4, s[0]);  // never turned
  for (int i = 0; i < 4; ++i) still[i].base_T_gripper.translation().x() += 0.05 * i;
  EXPECT_THROW(CalibrateHandEye(still, HandEyeSetup::kEyeToHand), Error);
  s[2].base_T_gripper.matrix()(0, 0) = std::nan("");
  EXPECT_THROW(CalibrateHandEye(s, HandEyeSetup::kEyeToHand), Error);
}

}  // namespace
}  // namespace cb::perception::stereo
