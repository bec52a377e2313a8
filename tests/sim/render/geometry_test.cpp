// TriangleMesh builders and the reference ray caster against analytic geometry.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/render/ray_cast.h"
#include "sim/render/triangle_mesh.h"
#include "tests/sim/render/render_test_util.h"

namespace cb::sim {
namespace {

using testing::AnalyticPlaneDepth;
using testing::AwkwardOverhead;
using testing::Quad;

TEST(TriangleMeshTest, BoxHasOutwardFacesOfTheRightSize) {
  const Eigen::Vector3f centre(0.1f, -0.2f, 0.3f), size(0.4f, 0.2f, 0.1f);
  const TriangleMesh box = TriangleMesh::Box(centre, size, MeshLabel::kTable);
  EXPECT_EQ(box.label, MeshLabel::kTable);
  ASSERT_EQ(box.triangles.size(), 12u);
  ASSERT_EQ(box.vertices.size(), 24u);
  Eigen::Vector3f lo = box.vertices[0], hi = box.vertices[0];
  for (const auto& v : box.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  EXPECT_TRUE(((hi - lo) - size).norm() < 1e-6f);
  EXPECT_TRUE((0.5f * (hi + lo) - centre).norm() < 1e-6f);
  double area = 0;
  for (const auto& t : box.triangles) {
    const Eigen::Vector3f a = box.vertices[t[0]], b = box.vertices[t[1]], c = box.vertices[t[2]];
    const Eigen::Vector3f n = (b - a).cross(c - a);
    area += 0.5 * n.norm();
    // Outward: the normal points away from the centre (counter-clockwise seen from outside).
    EXPECT_GT(n.dot((a + b + c) / 3.0f - centre), 0.0f);
  }
  EXPECT_NEAR(area, 2 * (0.4 * 0.2 + 0.4 * 0.1 + 0.2 * 0.1), 1e-6);
}

TEST(TriangleMeshTest, GridHasTheThesisClothTopology) {
  const TriangleMesh g = TriangleMesh::Grid(54, 45, 0.6f, 0.5f, MeshLabel::kCloth);
  EXPECT_EQ(g.vertices.size(), 54u * 45u);
  EXPECT_EQ(g.triangles.size(), 2u * 53u * 44u);  // 4664
  EXPECT_FLOAT_EQ(g.vertices.front().x(), -0.3f);
  EXPECT_FLOAT_EQ(g.vertices.back().y(), 0.25f);
  for (const auto& t : g.triangles) {
    const Eigen::Vector3f n =
        (g.vertices[t[1]] - g.vertices[t[0]]).cross(g.vertices[t[2]] - g.vertices[t[0]]);
    EXPECT_GT(n.z(), 0.0f);
  }
  EXPECT_TRUE(TriangleMesh::Grid(1, 5, 1, 1, MeshLabel::kCloth).vertices.empty());
}

TEST(RayCastTest, TiltedPlaneMatchesRayPlaneIntersection) {
  CameraModel cam = CameraModel::LookAt(160, 120, 1.0, {0.3, -0.5, 0.8}, {0, 0, 0}, {0, 0, 1});
  cam.fx = 150;
  cam.fy = 141;
  cam.cx = 71.3;
  cam.cy = 66.6;
  const TriangleMesh plane = Quad(0.0, 5.0, MeshLabel::kTable);
  const RayCastResult r = RayCastDepth(cam, {&plane});
  for (int v = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u)
      ASSERT_NEAR(r.depth.at<float>(v, u), AnalyticPlaneDepth(cam, u, v, 0.0), 1e-5)
          << "pixel " << u << "," << v;
  EXPECT_EQ(cv::countNonZero(r.mask), 0);  // a table is not cloth
  EXPECT_EQ(r.mesh_index.at<int>(5, 5), 0);
}

TEST(RayCastTest, NearestSurfaceWinsAndClipsApply) {
  const CameraModel cam = AwkwardOverhead(64, 48);
  const TriangleMesh table = Quad(0.0, 5.0, MeshLabel::kTable);
  const TriangleMesh cloth = Quad(0.2, 0.05, MeshLabel::kCloth);  // 0.8 m from the camera
  const RayCastResult r = RayCastDepth(cam, {&table, &cloth});
  const int uc = static_cast<int>(std::lround(cam.cx)), vc = static_cast<int>(std::lround(cam.cy));
  EXPECT_NEAR(r.depth.at<float>(vc, uc), 0.8, 1e-6);
  EXPECT_EQ(r.mask.at<uint8_t>(vc, uc), 255);
  EXPECT_EQ(r.mesh_index.at<int>(vc, uc), 1);
  EXPECT_NEAR(r.depth.at<float>(0, 0), AnalyticPlaneDepth(cam, 0, 0, 0.0), 1e-6);
  EXPECT_EQ(r.mask.at<uint8_t>(0, 0), 0);
  // A far clip before the table leaves only the cloth.
  const RayCastResult clipped = RayCastDepth(cam, {&table, &cloth}, 0.05, 0.9);
  EXPECT_TRUE(std::isnan(clipped.depth.at<float>(0, 0)));
  EXPECT_EQ(clipped.mesh_index.at<int>(0, 0), -1);
  EXPECT_NEAR(clipped.depth.at<float>(vc, uc), 0.8, 1e-6);
}

TEST(RayCastTest, SkipsNonFiniteAndOutOfRangeTriangles) {
  const CameraModel cam = AwkwardOverhead(32, 24);
  TriangleMesh bad = Quad(0.0, 5.0, MeshLabel::kCloth);
  bad.vertices[3].x() = std::nanf("");
  bad.triangles.push_back({0, 1, 99});
  const RayCastResult r = RayCastDepth(cam, {&bad, nullptr});
  // Only triangle {0, 1, 2}, one half of the square, remains.
  int hits = 0;
  for (int v = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u) hits += std::isfinite(r.depth.at<float>(v, u));
  EXPECT_GT(hits, 0);
  EXPECT_LT(hits, cam.width * cam.height);
}

}  // namespace
}  // namespace cb::sim
