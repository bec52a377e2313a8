#include "policies/dual_arm/flattening_poses.h"

#include <gtest/gtest.h>

#include <cmath>

namespace cb::policies {
namespace {

constexpr double kPi = 3.14159265358979323846;

FlatteningParameters Params(Eigen::Vector2d g, Eigen::Vector2d f) {
  FlatteningParameters p;
  p.grasp_point = {0.1, 0.2, 0.003};
  p.grasp_dir = g.normalized();
  p.pull_dir = f.normalized();
  p.distance = 0.03;
  return p;
}

const robot::GripperGeometry kGripper;  // 2 cm wide fingers
// an arm base to the left of and behind every test grasp (the left arm's side)
const Eigen::Vector2d kLeftBase(-0.4, -0.85);

// vertical gripper, the thesis's pull (gain 1): hand-derivable positions
FlatteningPoseOptions Vertical() {
  FlatteningPoseOptions o;
  o.lean = 0;
  o.pull_gain = 1.0;
  return o;
}

void ExpectVec(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  EXPECT_NEAR((a - b).norm(), 0.0, 1e-12) << a.transpose() << " vs " << b.transpose();
}

// Hand-derived positions for a grasp on an edge facing +y (g = -y into the cloth, f = +y):
TEST(FlatteningPoses, PositionsAndGrippers) {
  FlatteningPoseOptions o = Vertical();  // touch 0, outside 2 cm, inset 1.5 cm, lift 2 cm, ...
  o.touch_height = 0.001;
  const auto w = FlatteningPoses(Params({0, -1}, {0, 1}), o, kGripper, kLeftBase);
  ExpectVec(w[1].pose.translation(), {0.1, 0.22, 0.001});    // touch-table
  ExpectVec(w[0].pose.translation(), {0.1, 0.22, 0.101});    // plan: 10 cm above
  ExpectVec(w[2].pose.translation(), {0.1, 0.185, 0.001});   // grasp
  ExpectVec(w[3].pose.translation(), {0.1, 0.215, 0.021});   // pull: +3 cm, lifted 2 cm
  ExpectVec(w[4].pose.translation(), {0.1, 0.215, 0.001});   // put-on-table
  ExpectVec(w[5].pose.translation(), {0.1, 0.245, 0.001});   // free-garment
  ExpectVec(w[6].pose.translation(), {0.1, 0.245, 0.101});   // leave-table
  EXPECT_EQ(w[0].gripper, GripperCommand::kOpen);
  EXPECT_EQ(w[2].gripper, GripperCommand::kClose);
  EXPECT_EQ(w[4].gripper, GripperCommand::kOpen);
  for (int i : {1, 3, 5, 6}) EXPECT_EQ(w[i].gripper, GripperCommand::kNone);
  // vertical gripper: approach -z, fingers close along g
  ExpectVec(w[2].pose.linear().col(2), {0, 0, -1});
  ExpectVec(w[2].pose.linear().col(0), {0, -1, 0});
}

// Fig. 4.7 caption: grasp, pull, put, free, leave coplanar (the vertical plane along f), with
// grasp and pull directions that are not aligned; the leaning gripper's axes.
TEST(FlatteningPoses, LeaningGripperAsDerived) {
  FlatteningPoseOptions o;
  o.lean = 20.0 * kPi / 180.0;
  const auto w = FlatteningPoses(Params({0.3, -1}, {-0.2, 1}), o, kGripper, kLeftBase, 0.1);
  auto coplanar = [&](std::vector<int> idx) {
    const Eigen::Vector3d a = w[idx[0]].pose.translation();
    // the plane through the first two points and the vertical
    Eigen::Vector3d n = (w[idx[1]].pose.translation() - a).cross(Eigen::Vector3d::UnitZ());
    ASSERT_GT(n.norm(), 1e-6);
    n.normalize();
    for (int i : idx) EXPECT_NEAR(n.dot(w[i].pose.translation() - a), 0.0, 1e-12) << i;
  };
  coplanar({2, 4, 3, 5, 6});
  // g rotated by the 0.1 rad offset
  const Eigen::Vector2d g0 = Eigen::Vector2d(0.3, -1).normalized();
  const Eigen::Vector3d g(std::cos(0.1) * g0.x() - std::sin(0.1) * g0.y(),
                          std::sin(0.1) * g0.x() + std::cos(0.1) * g0.y(), 0);
  for (const auto& p : w) {
    const Eigen::Matrix3d R = p.pose.linear();
    EXPECT_NEAR((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
    ExpectVec(R.col(0), g);  // the fingers close along g, horizontally
    // the approach axis 20 deg from the vertical, leaning about g
    EXPECT_NEAR(std::acos(-R(2, 2)), o.lean, 1e-12);
    EXPECT_NEAR(R.col(2).dot(g), 0.0, 1e-12);
  }
  // the wrist (back along the approach axis) leans towards the base: the tool points away
  const Eigen::Vector3d grasp = w[2].pose.translation();
  const Eigen::Vector3d wrist = grasp - 0.32 * w[2].pose.linear().col(2);
  const Eigen::Vector2d to_base = kLeftBase - grasp.head<2>();
  EXPECT_GT((wrist - grasp).head<2>().dot(to_base), 0.0);
  EXPECT_NEAR((wrist - grasp).head<2>().norm(), 0.32 * std::sin(o.lean), 1e-12);
  // the lowest fingertip edge (y = -+1 cm) is at touch_height: tool0 is raised by 1 cm sin(lean)
  EXPECT_NEAR(grasp.z(), o.touch_height + 0.01 * std::sin(o.lean), 1e-12);
  double lowest = 1;
  for (double sy : {-1.0, 1.0})
    lowest = std::min(lowest, (grasp + sy * 0.01 * w[2].pose.linear().col(1)).z());
  EXPECT_NEAR(lowest, o.touch_height, 1e-12);
}

// The right arm's base (+x) leans the same grasp the other way.
TEST(FlatteningPoses, LeanFollowsTheArmsBase) {
  const FlatteningPoseOptions o;
  const auto l = FlatteningPoses(Params({0, -1}, {0, 1}), o, kGripper, kLeftBase);
  const auto r = FlatteningPoses(Params({0, -1}, {0, 1}), o, kGripper, {0.4, -0.85});
  // grasp on an edge facing +y, g = -y: the left arm's wrist leans to -x, the right's to +x
  EXPECT_LT(-l[2].pose.linear().col(2).x(), 0.0);
  EXPECT_GT(-r[2].pose.linear().col(2).x(), 0.0);
}

TEST(FlatteningPoses, OffsetRotatesTheGraspDirection) {
  FlatteningPoseOptions o = Vertical();
  o.touch_height = 0.001;
  const auto w = FlatteningPoses(Params({0, -1}, {0, 1}), o, kGripper, kLeftBase, kPi / 2);
  ExpectVec(w[2].pose.linear().col(0), {1, 0, 0});  // g = -y rotated +90 deg about z = +x
  // positions follow the rotated g: the grasp is 1.5 cm along +x from the point
  ExpectVec(w[2].pose.translation(), {0.115, 0.2, 0.001});
}

// The default pull gain's fraction against arc lengths integrated numerically: Gaussian ridges
// of 0.5-3 cm height and 1.5-2.5 cm sigma keep 41-43 % of their excess within +-sigma.
TEST(FlatteningPoses, ExcessFractionWithinSigmaOfGaussianRidges) {
  EXPECT_NEAR(GaussianExcessWithinSigma(), 0.42759, 1e-5);
  auto excess = [](double a, double sigma, double lim) {  // midpoint rule, 20000 intervals
    const int n = 20000;
    double sum = 0;
    for (int i = 0; i < n; ++i) {
      const double x = -lim + (i + 0.5) * 2 * lim / n;
      const double d = -a * x / (sigma * sigma) * std::exp(-0.5 * x * x / (sigma * sigma));
      sum += (std::sqrt(1 + d * d) - 1) * 2 * lim / n;
    }
    return sum;
  };
  for (double a : {0.005, 0.015, 0.03}) {
    for (double sigma : {0.015, 0.025}) {
      const double ratio = excess(a, sigma, sigma) / excess(a, sigma, 8 * sigma);
      EXPECT_NEAR(ratio, GaussianExcessWithinSigma(), 0.02) << a << " " << sigma;
    }
  }
  EXPECT_NEAR(FlatteningPoseOptions().pull_gain, 1.0 / GaussianExcessWithinSigma(), 1e-12);
}

TEST(FlatteningPoses, PullGainScalesTheDistance) {
  FlatteningPoseOptions o = Vertical();
  o.touch_height = 0.001;
  o.pull_gain = 2.0;
  const auto w = FlatteningPoses(Params({0, -1}, {0, 1}), o, kGripper, kLeftBase);
  ExpectVec(w[4].pose.translation(), {0.1, 0.245, 0.001});
  o.pull_gain = 0;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "pull_gain must be positive");
}

}  // namespace
}  // namespace cb::policies
