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

void ExpectVec(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  EXPECT_NEAR((a - b).norm(), 0.0, 1e-12) << a.transpose() << " vs " << b.transpose();
}

// Hand-derived positions for a grasp on an edge facing +y (g = -y into the cloth, f = +y):
TEST(FlatteningPoses, PositionsAndGrippers) {
  FlatteningPoseOptions o;  // tilt 0, touch 1 mm, outside 2 cm, inset 1.5 cm, lift 2 cm, ...
  const auto w = FlatteningPoses(Params({0, -1}, {0, 1}), o);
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

// Fig. 4.7 caption: plan, touch-table, grasp coplanar; grasp, pull, put, free, leave coplanar;
// with a tilted gripper and grasp and pull directions that are not aligned.
TEST(FlatteningPoses, CoplanarAsTheCaptionSays) {
  FlatteningPoseOptions o;
  o.tilt = 40.0 * kPi / 180.0;
  const auto w = FlatteningPoses(Params({0.3, -1}, {-0.2, 1}), o, 0.1);
  auto coplanar = [&](std::vector<int> idx) {
    const Eigen::Vector3d a = w[idx[0]].pose.translation();
    // the plane through the first two points and the vertical
    Eigen::Vector3d n = (w[idx[1]].pose.translation() - a).cross(Eigen::Vector3d::UnitZ());
    ASSERT_GT(n.norm(), 1e-6);
    n.normalize();
    for (int i : idx) EXPECT_NEAR(n.dot(w[i].pose.translation() - a), 0.0, 1e-12) << i;
  };
  coplanar({1, 2, 0});
  coplanar({2, 4, 3, 5, 6});
  for (const auto& p : w) {
    const Eigen::Matrix3d R = p.pose.linear();
    EXPECT_NEAR((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
    // approach 40 deg from the vertical
    EXPECT_NEAR(std::acos(-R(2, 2)), o.tilt, 1e-12);
  }
}

TEST(FlatteningPoses, OffsetRotatesTheGraspDirection) {
  FlatteningPoseOptions o;
  const auto w = FlatteningPoses(Params({0, -1}, {0, 1}), o, kPi / 2);
  ExpectVec(w[2].pose.linear().col(0), {1, 0, 0});  // g = -y rotated +90 deg about z = +x
  // positions follow the rotated g: the grasp is 1.5 cm along +x from the point
  ExpectVec(w[2].pose.translation(), {0.115, 0.2, 0.001});
}

TEST(FlatteningPoses, PullGainScalesTheDistance) {
  FlatteningPoseOptions o;
  o.pull_gain = 2.0;
  const auto w = FlatteningPoses(Params({0, -1}, {0, 1}), o);
  ExpectVec(w[4].pose.translation(), {0.1, 0.245, 0.001});
  o.pull_gain = 0;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "pull_gain must be positive");
}

}  // namespace
}  // namespace cb::policies
