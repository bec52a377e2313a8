// A stereo-head frame through the perception parse (perception/parse.h): a flagged, empty frame
// (a texture-less scene) parses to nothing without an exception.
#include <gtest/gtest.h>

#include "perception/parse.h"
#include "sim/sensors/stereo_head.h"

namespace cb::sim {
namespace {

TEST(StereoHeadParse, AnEmptyFlaggedFrameParsesToNothing) {
  StereoHeadOptions o;
  o.geometry = StereoHeadGeometry::ClopemaHead().Scaled(320);
  o.render.texture.enabled = false;
  StereoHeadSensor sensor(o, CameraModel::DefaultOverhead().world_T_camera, [] {
    StereoScene s;
    TriangleMesh table = TriangleMesh::Box({0, 0, -0.01f}, {2, 2, 0.02f}, MeshLabel::kTable);
    TriangleMesh cloth = TriangleMesh::Grid(20, 16, 0.5f, 0.4f, MeshLabel::kCloth);
    for (auto& v : cloth.vertices) v.z() = 0.005f;
    s.meshes = {table, cloth};
    return s;
  });
  const Frame f = sensor.Capture();
  ASSERT_FALSE(f.fault.empty());
  EXPECT_GT(cv::countNonZero(f.mask), 1000);  // the simulator's mask is there, the depth is not
  perception::Parse p;
  ASSERT_NO_THROW(p = perception::ParseFrame(f));
  EXPECT_TRUE(p.wrinkles.empty());
}

}  // namespace
}  // namespace cb::sim
