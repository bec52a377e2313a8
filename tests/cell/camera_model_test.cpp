#include "cell/camera_model.h"

#include <gtest/gtest.h>

namespace cb {
namespace {

TEST(CameraModelTest, DefaultOverheadLooksStraightDownFromOneMetre) {
  const CameraModel cam = CameraModel::DefaultOverhead();
  std::string why;
  ASSERT_TRUE(cam.IsValid(&why)) << why;
  EXPECT_EQ(cam.width, 640);
  EXPECT_EQ(cam.height, 480);
  const Eigen::Vector3d axis = cam.world_T_camera.linear().col(2);
  EXPECT_NEAR(axis.z(), -1.0, 1e-12);
  EXPECT_NEAR(cam.world_T_camera.translation().z(), 1.0, 1e-12);
  // Image right is world +x, image up (-y of the camera) is world +y.
  EXPECT_NEAR(cam.world_T_camera.linear().col(0).x(), 1.0, 1e-12);
  EXPECT_NEAR(cam.world_T_camera.linear().col(1).y(), -1.0, 1e-12);
}

TEST(CameraModelTest, BackprojectThenProjectIsIdentity) {
  const CameraModel cam = CameraModel::DefaultOverhead();
  const Eigen::Vector3d p = cam.Backproject(100.25, 37.5, 0.93);
  const Eigen::Vector2d uv = cam.Project(p);
  EXPECT_NEAR(uv.x(), 100.25, 1e-9);
  EXPECT_NEAR(uv.y(), 37.5, 1e-9);
  EXPECT_NEAR(p.z(), 0.93, 1e-12);
}

TEST(CameraModelTest, TableCentreProjectsToImageCentre) {
  const CameraModel cam = CameraModel::DefaultOverhead();
  const Eigen::Vector3d c = cam.world_T_camera.inverse() * Eigen::Vector3d(0, 0, 0);
  const Eigen::Vector2d uv = cam.Project(c);
  EXPECT_NEAR(uv.x(), cam.cx, 1e-9);
  EXPECT_NEAR(uv.y(), cam.cy, 1e-9);
  EXPECT_NEAR(c.z(), 1.0, 1e-12);
}

TEST(CameraModelTest, ScaledKeepsTheSameRays) {
  const CameraModel cam = CameraModel::DefaultOverhead();
  const CameraModel big = cam.Scaled(2.0);
  EXPECT_EQ(big.width, 1280);
  EXPECT_EQ(big.height, 960);
  // The top-left corner of the image (continuous -0.5, -0.5) maps to the same ray.
  const Eigen::Vector3d a = cam.Backproject(-0.5, -0.5, 1.0);
  const Eigen::Vector3d b = big.Backproject(-0.5, -0.5, 1.0);
  EXPECT_NEAR((a - b).norm(), 0.0, 1e-12);
}

TEST(CameraModelTest, InvalidModelsSayWhy) {
  CameraModel cam;
  cam.fx = 0;
  std::string why;
  EXPECT_FALSE(cam.IsValid(&why));
  EXPECT_EQ(why, "focal lengths fx, fy must be positive and finite");
  cam = CameraModel{};
  cam.world_T_camera.linear() *= 2.0;
  EXPECT_FALSE(cam.IsValid(&why));
  EXPECT_EQ(why, "world_T_camera rotation must be orthonormal with determinant +1");
}

}  // namespace
}  // namespace cb
