// The OSMesa depth camera against ground truth: analytic planes and boxes, and a CPU ray cast of
// the same triangles.
#include "sim/render/depth_renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <thread>

#include "cell/error.h"
#include "cell/io/frame_io.h"
#include "sim/render/ray_cast.h"
#include "tests/sim/render/render_test_util.h"

namespace cb::sim {
namespace {

using testing::AnalyticPlaneDepth;
using testing::AwkwardOverhead;
using testing::Quad;
using testing::WavyCloth;

DepthRendererOptions NoRgb() {
  DepthRendererOptions o;
  o.render_rgb = false;
  return o;
}

// Largest |rendered - analytic plane depth| over all pixels; fails on any pixel without data.
// `shift_u`, `shift_v` [px] move the reference's pixel centres (to show what a slip would cost).
double MaxPlaneError(const Frame& f, double plane_z, double shift_u = 0.0, double shift_v = 0.0) {
  double worst = 0;
  for (int v = 0; v < f.depth.rows; ++v) {
    for (int u = 0; u < f.depth.cols; ++u) {
      const double expected = AnalyticPlaneDepth(f.camera, u + shift_u, v + shift_v, plane_z);
      const float got = f.depth.at<float>(v, u);
      if (!std::isfinite(got)) return std::numeric_limits<double>::infinity();
      worst = std::max(worst, std::abs(got - expected));
    }
  }
  return worst;
}

bool SameBytes(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && a.isContinuous() && b.isContinuous() &&
         std::memcmp(a.data, b.data, a.total() * a.elemSize()) == 0;
}

TEST(DepthRendererTest, FlatTableAtKnownDistanceEveryPixelWithinHalfMillimetre) {
  DepthRenderer r(AwkwardOverhead(), NoRgb());
  for (double z : {0.0, 0.4, -0.5}) {  // planes 1.0, 0.6 and 1.5 m from the camera
    const TriangleMesh table = Quad(z, 4.0, MeshLabel::kTable);
    const Frame f = r.Render({&table}, 1.25);
    std::string why;
    ASSERT_TRUE(f.IsValid(&why)) << why;
    EXPECT_EQ(f.timestamp, 1.25);
    EXPECT_TRUE(f.rgb.empty());
    const double err = MaxPlaneError(f, z);
    EXPECT_LT(err, 0.5e-3) << "plane at distance " << 1 - z;
    EXPECT_LT(err, 1e-5) << "float eye-z should be far better than the requirement";
    EXPECT_EQ(cv::countNonZero(f.mask), 0);
  }
}

// Any half-pixel slip in the projection moves the depth of a steeply tilted plane by half a
// pixel's worth of slope (~1 mm here), 100x the tolerance used.
TEST(DepthRendererTest, TiltedPlaneMatchesRayPlaneIntersectionAndCatchesHalfPixelShifts) {
  // Rolled 35 deg about the optical axis so that depth changes along both u and v.
  CameraModel cam = CameraModel::LookAt(640, 480, 1.0, {0.35, -0.6, 0.7}, {0, 0, 0}, {0, 0, 1});
  cam.world_T_camera.rotate(
      Eigen::AngleAxisd(35.0 * std::numbers::pi / 180.0, Eigen::Vector3d::UnitZ()));
  cam.fx = 601.0;
  cam.fy = 566.0;
  cam.cx = 301.7;
  cam.cy = 262.2;
  DepthRenderer r(cam, NoRgb());
  const TriangleMesh plane = Quad(0.0, 6.0, MeshLabel::kTable);
  const Frame f = r.Render({&plane});
  const double tolerance = 1e-5;  // 10 um
  EXPECT_LT(MaxPlaneError(f, 0.0), tolerance);
  // The same comparison against a reference shifted by half a pixel fails by far: the test
  // would catch a renderer with pixel centres at (u + 0.5, v + 0.5).
  for (double shift : {-0.5, 0.5}) {
    EXPECT_GT(MaxPlaneError(f, 0.0, shift, 0.0), 50 * tolerance);
    EXPECT_GT(MaxPlaneError(f, 0.0, 0.0, shift), 50 * tolerance);
  }
}

// A low camera looking over the table towards the horizon: the plane reaches behind the camera
// (GL must clip it at the near plane), the far part lies beyond far_clip, the sky is empty.
TEST(DepthRendererTest, PlaneReachingBehindTheCameraAndBeyondFarClip) {
  CameraModel cam =
      CameraModel::LookAt(320, 240, 1.4, {0.1, -0.2, 0.3}, {0.4, 1.0, 0.0}, {0, 0, 1});
  cam.cx += 3.3;
  DepthRenderer r(cam, NoRgb());
  const TriangleMesh plane = Quad(0.0, 6.0, MeshLabel::kTable);
  const Frame f = r.Render({&plane});
  int compared = 0, empty = 0;
  double worst = 0;
  for (int v = 0; v < cam.height; ++v) {
    for (int u = 0; u < cam.width; ++u) {
      const double expected = AnalyticPlaneDepth(cam, u, v, 0.0);
      const float got = f.depth.at<float>(v, u);
      if (std::isnan(expected) || expected > 5.01) {  // sky, or beyond far_clip = 5 m
        EXPECT_TRUE(std::isnan(got)) << u << "," << v;
        ++empty;
      } else if (expected < 4.0) {  // well inside the clip range and the 12 m square
        ASSERT_TRUE(std::isfinite(got)) << u << "," << v;
        worst = std::max(worst, std::abs(got - expected) / expected);
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 20000);
  EXPECT_GT(empty, 5000);
  EXPECT_LT(worst, 2e-5) << "relative error";
}

// A flat cloth rectangle whose edges project to known fractional pixel coordinates must cover
// exactly the pixels whose centres (integer coordinates) lie inside it.
TEST(DepthRendererTest, EdgesAtFractionalPixelsCoverExactlyThePixelCentresInside) {
  const CameraModel cam = AwkwardOverhead();
  DepthRenderer r(cam, NoRgb());
  const double u0 = 100.25, u1 = 300.75, v0 = 80.75, v1 = 250.25;
  TriangleMesh rect;
  rect.label = MeshLabel::kCloth;
  for (auto [u, v] : {std::pair{u0, v0}, {u1, v0}, {u1, v1}, {u0, v1}}) {
    const Eigen::Vector3d p = cam.world_T_camera * cam.Backproject(u, v, 0.9);
    rect.vertices.push_back(p.cast<float>());
  }
  rect.triangles = {{0, 1, 2}, {0, 2, 3}};
  const TriangleMesh table = Quad(0.0, 4.0, MeshLabel::kTable);
  const Frame f = r.Render({&table, &rect});
  int wrong = 0;
  for (int v = 0; v < cam.height; ++v) {
    for (int u = 0; u < cam.width; ++u) {
      const bool inside = u > u0 && u < u1 && v > v0 && v < v1;
      const bool cloth = f.mask.at<uint8_t>(v, u) == 255;
      wrong += inside != cloth;
      if (inside) {
        ASSERT_NEAR(f.depth.at<float>(v, u), 0.9, 1e-5);
      } else {
        ASSERT_NEAR(f.depth.at<float>(v, u), AnalyticPlaneDepth(cam, u, v, 0.0), 1e-5);
      }
    }
  }
  EXPECT_EQ(wrong, 0);
  // Columns 101..300 and rows 81..250: the first and last covered ones, stated explicitly.
  EXPECT_EQ(f.mask.at<uint8_t>(100, 100), 0);
  EXPECT_EQ(f.mask.at<uint8_t>(100, 101), 255);
  EXPECT_EQ(f.mask.at<uint8_t>(100, 300), 255);
  EXPECT_EQ(f.mask.at<uint8_t>(100, 301), 0);
  EXPECT_EQ(f.mask.at<uint8_t>(80, 200), 0);
  EXPECT_EQ(f.mask.at<uint8_t>(81, 200), 255);
  EXPECT_EQ(f.mask.at<uint8_t>(250, 200), 255);
  EXPECT_EQ(f.mask.at<uint8_t>(251, 200), 0);
}

// Analytic projected area of a convex box: the convex hull of its 8 projected corners.
double ProjectedBoxArea(const CameraModel& cam, const Eigen::Vector3d& centre,
                        const Eigen::Vector3d& size) {
  std::vector<cv::Point2f> pts;
  const Eigen::Isometry3d camera_T_world = cam.world_T_camera.inverse();
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d s((k & 1) ? 0.5 : -0.5, (k & 2) ? 0.5 : -0.5, (k & 4) ? 0.5 : -0.5);
    const Eigen::Vector2d px = cam.Project(camera_T_world * (centre + s.cwiseProduct(size)));
    pts.emplace_back(static_cast<float>(px.x()), static_cast<float>(px.y()));
  }
  std::vector<cv::Point2f> hull;
  cv::convexHull(pts, hull);
  return cv::contourArea(hull);
}

class ResolutionTest : public ::testing::TestWithParam<std::pair<int, int>> {};

TEST_P(ResolutionTest, PlaneDepthAndBoxMaskAreaAreRight) {
  const auto [w, h] = GetParam();
  const CameraModel cam = AwkwardOverhead(w, h);
  DepthRenderer r(cam);
  const TriangleMesh table = TriangleMesh::Box({0, 0, -0.05f}, {3, 3, 0.1f}, MeshLabel::kTable);
  const Eigen::Vector3d centre(0.17, -0.11, 0.06), size(0.21, 0.13, 0.12);
  const TriangleMesh box =
      TriangleMesh::Box(centre.cast<float>(), size.cast<float>(), MeshLabel::kCloth);
  const Frame empty_table = r.Render({&table});
  EXPECT_LT(MaxPlaneError(empty_table, 0.0), 0.5e-3);
  const Frame f = r.Render({&table, &box});
  std::string why;
  ASSERT_TRUE(f.IsValid(&why)) << why;
  ASSERT_EQ(f.rgb.size(), cv::Size(w, h));
  const double area = ProjectedBoxArea(cam, centre, size);
  const double pixels = cv::countNonZero(f.mask);
  EXPECT_NEAR(pixels / area, 1.0, 0.01) << "mask " << pixels << " px, analytic " << area;
  // The box top (0.12 m high) is 0.88 m from the camera; +x of the world is image right.
  const Eigen::Vector2d top =
      cam.Project(cam.world_T_camera.inverse() * Eigen::Vector3d(centre.x(), centre.y(), 0.12));
  const int ut = static_cast<int>(std::lround(top.x())),
            vt = static_cast<int>(std::lround(top.y()));
  EXPECT_GT(ut, cam.cx);
  EXPECT_NEAR(f.depth.at<float>(vt, ut), 0.88, 1e-5);
  EXPECT_EQ(f.mask.at<uint8_t>(vt, ut), 255);
}

INSTANTIATE_TEST_SUITE_P(Sizes, ResolutionTest,
                         ::testing::Values(std::pair{640, 480}, std::pair{1280, 960},
                                           std::pair{2048, 1536}),
                         [](const auto& info) {
                           return std::to_string(info.param.first) + "x" +
                                  std::to_string(info.param.second);
                         });

struct ClothComparison {
  double max_error = 0;  // [m] over pixels where both hit the same kind of surface
  int both = 0;          // such pixels
  int disagree = 0;      // pixels where only one hits, or they hit different labels
};

ClothComparison CompareWithRayCast(const Frame& f, const RayCastResult& ref) {
  ClothComparison c;
  for (int v = 0; v < f.depth.rows; ++v) {
    for (int u = 0; u < f.depth.cols; ++u) {
      const float a = f.depth.at<float>(v, u), b = ref.depth.at<float>(v, u);
      const bool ha = std::isfinite(a), hb = std::isfinite(b);
      if (ha != hb || f.mask.at<uint8_t>(v, u) != ref.mask.at<uint8_t>(v, u)) {
        ++c.disagree;
        continue;
      }
      if (!ha) continue;
      ++c.both;
      c.max_error = std::max(c.max_error, static_cast<double>(std::abs(a - b)));
    }
  }
  return c;
}

TEST(DepthRendererTest, WavyClothAgreesWithCpuRayCast) {
  const TriangleMesh cloth = WavyCloth(7);
  ASSERT_EQ(cloth.triangles.size(), 4664u);
  // Straight down, and oblique (22 deg off vertical) with awkward intrinsics.
  CameraModel oblique =
      CameraModel::LookAt(640, 480, 1.0, {0.25, -0.3, 0.95}, {0, 0, 0}, {0, 1, 0});
  oblique.fy = 0.93 * oblique.fx;
  oblique.cx += 17.3;
  oblique.cy -= 9.8;
  for (const CameraModel& cam : {AwkwardOverhead(), oblique}) {
    DepthRenderer r(cam, NoRgb());
    const Frame f = r.Render({&cloth});
    const ClothComparison c = CompareWithRayCast(f, RayCastDepth(cam, {&cloth}, 0.05, 5.0));
    EXPECT_GT(c.both, 50000);
    EXPECT_LT(c.max_error, 1e-3);
    EXPECT_LT(c.max_error, 2e-5) << "expected about float precision";
    // Only pixel centres within a rasteriser sub-pixel step of the outline may differ.
    EXPECT_LT(c.disagree, 0.002 * c.both) << c.disagree << " of " << c.both;
  }
}

TEST(DepthRendererTest, ClothOnTableMaskAndDepthAgreeWithCpuRayCast) {
  const CameraModel cam = AwkwardOverhead();
  DepthRenderer r(cam);
  const TriangleMesh table =
      TriangleMesh::Box({0, 0, -0.05f}, {1.6f, 1.2f, 0.1f}, MeshLabel::kTable);
  const TriangleMesh cloth = WavyCloth(11, 0.02);
  const Frame f = r.Render({&table, &cloth});
  const RayCastResult ref = RayCastDepth(cam, {&table, &cloth}, 0.05, 5.0);
  const ClothComparison c = CompareWithRayCast(f, ref);
  EXPECT_GT(cv::countNonZero(f.mask), 50000);
  EXPECT_LT(c.max_error, 1e-3);
  EXPECT_LT(c.disagree, 0.001 * c.both) << c.disagree << " of " << c.both;
}

// The mask is the nearest visible surface: cloth under a robot arm is not in it, whatever order
// the meshes come in.
TEST(DepthRendererTest, RobotOverTheClothHidesItFromTheMask) {
  const CameraModel cam = AwkwardOverhead();
  DepthRenderer r(cam, NoRgb());
  const TriangleMesh table = Quad(0.0, 4.0, MeshLabel::kTable);
  const TriangleMesh cloth = Quad(0.01, 0.2, MeshLabel::kCloth);
  const TriangleMesh arm = TriangleMesh::Box({0.1f, 0, 0.3f}, {0.06f, 0.6f, 0.06f},
                                             MeshLabel::kRobot);  // crosses the cloth
  const Frame a = r.Render({&table, &cloth, &arm});
  const Frame b = r.Render({&arm, &cloth, &table});
  EXPECT_TRUE(SameBytes(a.mask, b.mask));
  EXPECT_TRUE(SameBytes(a.depth, b.depth));
  const RayCastResult ref = RayCastDepth(cam, {&table, &cloth, &arm}, 0.05, 5.0);
  const ClothComparison c = CompareWithRayCast(a, ref);
  EXPECT_LT(c.max_error, 1e-5);
  EXPECT_LT(c.disagree, 20);
  // The arm's top (z = 0.33 m) is 0.67 m from the camera and not cloth; the cloth beside the
  // arm (x = -0.1 m) is.
  const Eigen::Isometry3d camera_T_world = cam.world_T_camera.inverse();
  const Eigen::Vector2d on_arm = cam.Project(camera_T_world * Eigen::Vector3d(0.1, 0.05, 0.33));
  const Eigen::Vector2d on_cloth = cam.Project(camera_T_world * Eigen::Vector3d(-0.1, 0.05, 0.01));
  const cv::Point pa(static_cast<int>(std::lround(on_arm.x())),
                     static_cast<int>(std::lround(on_arm.y())));
  const cv::Point pc(static_cast<int>(std::lround(on_cloth.x())),
                     static_cast<int>(std::lround(on_cloth.y())));
  EXPECT_EQ(a.mask.at<uint8_t>(pa), 0);
  EXPECT_NEAR(a.depth.at<float>(pa), 0.67, 1e-5);
  EXPECT_EQ(a.mask.at<uint8_t>(pc), 255);
  EXPECT_NEAR(a.depth.at<float>(pc), 0.99, 1e-5);
}

TEST(DepthRendererTest, LambertShadingInBgrOrder) {
  const CameraModel cam = AwkwardOverhead();
  DepthRenderer r(cam);
  TriangleMesh table = Quad(0.0, 4.0, MeshLabel::kTable);
  table.color = {250, 100, 20};  // RGB
  const Frame f = r.Render({&table});
  ASSERT_EQ(f.rgb.type(), CV_8UC3);
  // Headlight Lambert: shade = 0.25 + 0.75 cos(angle between the normal and the viewing ray).
  for (auto [u, v] : {std::pair{320, 240}, {0, 0}, {639, 479}, {17, 400}}) {
    const Eigen::Vector3d ray((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1.0);
    const double shade = 0.25 + 0.75 / ray.norm();
    const cv::Vec3b bgr = f.rgb.at<cv::Vec3b>(v, u);
    EXPECT_NEAR(bgr[2], 250 * shade, 1.01) << u << "," << v;
    EXPECT_NEAR(bgr[1], 100 * shade, 1.01) << u << "," << v;
    EXPECT_NEAR(bgr[0], 20 * shade, 1.01) << u << "," << v;
  }
  // No surface: black and NaN.
  const Frame none = r.Render({});
  EXPECT_EQ(cv::countNonZero(none.rgb.reshape(1)), 0);
  EXPECT_EQ(cv::countNonZero(none.depth == none.depth), 0);  // NaN != NaN everywhere
}

TEST(DepthRendererTest, SurfacesBeyondTheClipPlanesReadAsNoData) {
  DepthRendererOptions o = NoRgb();
  o.near_clip = 0.3;
  o.far_clip = 0.9;
  DepthRenderer r(AwkwardOverhead(), o);
  const TriangleMesh table = Quad(0.0, 4.0, MeshLabel::kTable);  // 1.0 m: beyond far
  const TriangleMesh close = Quad(0.8, 4.0, MeshLabel::kCloth);  // 0.2 m: before near
  const TriangleMesh mid = Quad(0.5, 0.05, MeshLabel::kCloth);   // 0.5 m: seen
  const Frame f = r.Render({&table, &close, &mid});
  const int n_finite = cv::countNonZero(f.depth == f.depth);
  EXPECT_EQ(n_finite, cv::countNonZero(f.mask));
  EXPECT_GT(n_finite, 1000);
  double lo, hi;
  cv::minMaxIdx(f.depth, &lo, &hi, nullptr, nullptr, f.mask);
  EXPECT_NEAR(lo, 0.5, 1e-5);
  EXPECT_NEAR(hi, 0.5, 1e-5);
}

TEST(DepthRendererTest, DepthSourcesAllMeetTheRequirementEyeZIsTheMostPrecise) {
  CameraModel cam = CameraModel::LookAt(320, 240, 1.0, {0.3, -0.9, 1.6}, {0, 0, 0}, {0, 0, 1});
  const TriangleMesh plane = Quad(0.0, 6.0, MeshLabel::kTable);
  double err[3];
  for (int s = 0; s < 3; ++s) {
    DepthRendererOptions o = NoRgb();
    o.depth_source = static_cast<DepthSource>(s);
    DepthRenderer r(cam, o);
    err[s] = MaxPlaneError(r.Render({&plane}), 0.0);
    EXPECT_LT(err[s], 0.5e-3) << "source " << s;
  }
  EXPECT_LE(err[0], err[1]);
  EXPECT_LE(err[0], err[2]);
}

TEST(DepthRendererTest, RenderersInTwoThreadsGiveTheSameImagesAsOne) {
  const CameraModel cam = AwkwardOverhead();
  const TriangleMesh table =
      TriangleMesh::Box({0, 0, -0.05f}, {1.6f, 1.2f, 0.1f}, MeshLabel::kTable);
  const TriangleMesh cloth = WavyCloth(3);
  Frame reference;
  {
    DepthRenderer single(cam);
    reference = single.Render({&table, &cloth});
  }
  DepthRenderer a(cam), b(cam), c(cam);  // several alive at once
  const Frame fc = c.Render({&table, &cloth});
  EXPECT_TRUE(SameBytes(fc.depth, reference.depth));
  int mismatches[2] = {0, 0};
  auto work = [&](DepthRenderer* r, int* bad) {
    for (int i = 0; i < 8; ++i) {
      const Frame f = r->Render({&table, &cloth});
      *bad += !SameBytes(f.depth, reference.depth) || !SameBytes(f.mask, reference.mask) ||
              !SameBytes(f.rgb, reference.rgb);
    }
  };
  std::thread ta(work, &a, &mismatches[0]), tb(work, &b, &mismatches[1]);
  ta.join();
  tb.join();
  EXPECT_EQ(mismatches[0], 0);
  EXPECT_EQ(mismatches[1], 0);
  // The renderers keep working from this thread afterwards.
  EXPECT_TRUE(SameBytes(a.Render({&table, &cloth}).mask, reference.mask));
}

TEST(DepthRendererTest, InvalidCameraOrOptionsThrow) {
  auto message = [](auto&& make) -> std::string {
    try {
      make();
    } catch (const Error& e) {
      return e.what();
    }
    return "no error";
  };
  CameraModel cam = CameraModel::DefaultOverhead();
  cam.width = 0;
  EXPECT_EQ(message([&] { DepthRenderer r(cam); }),
            "DepthRenderer: invalid camera: image size must be positive");
  cam = CameraModel::DefaultOverhead();
  cam.fy = -1;
  EXPECT_EQ(message([&] { DepthRenderer r(cam); }),
            "DepthRenderer: invalid camera: focal lengths fx, fy must be positive and finite");
  cam = CameraModel::DefaultOverhead();
  cam.dist[0] = 0.1;
  EXPECT_NE(message([&] { DepthRenderer r(cam); }).find("lens distortion"), std::string::npos);
  DepthRendererOptions o;
  o.near_clip = 0;
  EXPECT_EQ(message([&] { DepthRenderer r(CameraModel::DefaultOverhead(), o); }),
            "DepthRenderer: invalid options: near_clip must be positive and finite");
  o = {};
  o.far_clip = 0.01;
  EXPECT_EQ(message([&] { DepthRenderer r(CameraModel::DefaultOverhead(), o); }),
            "DepthRenderer: invalid options: far_clip must be finite and greater than near_clip");
  cam = CameraModel::DefaultOverhead(100000, 20);
  EXPECT_NE(message([&] { DepthRenderer r(cam); }).find("exceeds the GL limit"), std::string::npos);
}

TEST(DepthRendererTest, BadIndicesThrowNonFiniteVerticesAreSkipped) {
  const CameraModel cam = AwkwardOverhead();
  DepthRenderer r(cam, NoRgb());
  TriangleMesh broken = Quad(0.0, 1.0, MeshLabel::kCloth);
  broken.triangles.push_back({0, 1, 4});
  try {
    r.Render({&broken});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(),
                 "DepthRenderer: mesh 0 triangle 2 refers to vertex 4 but the mesh has 4 vertices");
  }
  // A cloth with a NaN node and an infinite one: their triangles vanish, the rest is right.
  TriangleMesh cloth = WavyCloth(5);
  cloth.vertices[54 * 20 + 30].z() = std::nanf("");
  cloth.vertices[54 * 30 + 10].x() = std::numeric_limits<float>::infinity();
  const Frame f = r.Render({&cloth});
  EXPECT_EQ(r.last_stats().triangles_skipped, 12);  // 6 triangles around each interior node
  EXPECT_EQ(r.last_stats().triangles_drawn, 4664 - 12);
  const ClothComparison c = CompareWithRayCast(f, RayCastDepth(cam, {&cloth}, 0.05, 5.0));
  EXPECT_GT(c.both, 50000);
  EXPECT_LT(c.max_error, 1e-3);
  EXPECT_LT(c.disagree, 0.002 * c.both);
  // All vertices NaN: nothing drawn, no crash.
  for (auto& v : cloth.vertices) v.x() = std::nanf("");
  const Frame none = r.Render({&cloth});
  EXPECT_EQ(cv::countNonZero(none.depth == none.depth), 0);
  EXPECT_EQ(r.last_stats().triangles_drawn, 0);
}

TEST(DepthRendererTest, OnlyChangedVerticesAreUploaded) {
  const CameraModel cam = AwkwardOverhead();
  DepthRenderer r(cam, NoRgb());
  const TriangleMesh table =
      TriangleMesh::Box({0, 0, -0.05f}, {1.6f, 1.2f, 0.1f}, MeshLabel::kTable);
  TriangleMesh cloth = WavyCloth(9);
  r.Render({&table, &cloth});
  const int64_t first = r.last_stats().bytes_uploaded;
  EXPECT_EQ(first, static_cast<int64_t>((24 + 2430) * 12 + (12 + 4664) * 12));
  r.Render({&table, &cloth});
  EXPECT_EQ(r.last_stats().bytes_uploaded, 0);
  // Lift two nodes 15 vertices apart: one contiguous span of floats goes up, from the z of
  // vertex 1000 to the z of vertex 1015 (15 * 3 + 1 floats).
  cloth.vertices[1000].z() += 0.05f;
  cloth.vertices[1015].z() += 0.05f;
  const Frame f = r.Render({&table, &cloth});
  EXPECT_EQ(r.last_stats().bytes_uploaded, (15 * 3 + 1) * 4);
  const ClothComparison c = CompareWithRayCast(f, RayCastDepth(cam, {&table, &cloth}, 0.05, 5.0));
  EXPECT_LT(c.max_error, 1e-3);
  EXPECT_LT(c.disagree, 0.001 * c.both);
  // A different mesh in the same slot replaces the buffers.
  const TriangleMesh small = Quad(0.1, 0.05, MeshLabel::kCloth);
  const Frame g = r.Render({&table, &small});
  EXPECT_EQ(r.last_stats().bytes_uploaded, 4 * 12 + 6 * 4);
  const ClothComparison d = CompareWithRayCast(g, RayCastDepth(cam, {&table, &small}, 0.05, 5));
  EXPECT_LT(d.max_error, 1e-3);
  EXPECT_LT(d.disagree, 10);
}

// The renderer recycles its output images only once the caller has let go of them.
TEST(DepthRendererTest, FramesKeptByTheCallerAreNotOverwritten) {
  DepthRenderer r(AwkwardOverhead());
  const TriangleMesh near_plane = Quad(0.3, 4.0, MeshLabel::kCloth);
  const TriangleMesh far_plane = Quad(-0.2, 4.0, MeshLabel::kTable);
  const Frame a = r.Render({&near_plane});
  const cv::Mat a_depth = a.depth.clone(), a_mask = a.mask.clone(), a_rgb = a.rgb.clone();
  const Frame b = r.Render({&far_plane});
  EXPECT_TRUE(SameBytes(a.depth, a_depth));
  EXPECT_TRUE(SameBytes(a.mask, a_mask));
  EXPECT_TRUE(SameBytes(a.rgb, a_rgb));
  EXPECT_NEAR(b.depth.at<float>(10, 10), AnalyticPlaneDepth(b.camera, 10, 10, -0.2), 1e-5);
  EXPECT_EQ(cv::countNonZero(b.mask), 0);
  // Dropped frames are recycled: the next frame is right whatever memory it reuses.
  for (int i = 0; i < 3; ++i) {
    const Frame c = r.Render({i % 2 ? &near_plane : &far_plane});
    EXPECT_NEAR(c.depth.at<float>(10, 10), i % 2 ? 0.7 : 1.2, 1e-5);
  }
  EXPECT_TRUE(SameBytes(a.depth, a_depth));
}

TEST(DepthRendererTest, SaveFrameLoadFrameDirRoundTrip) {
  const CameraModel cam = AwkwardOverhead();
  DepthRenderer r(cam);
  const TriangleMesh table = TriangleMesh::Box({0, 0, -0.05f}, {0.9f, 0.7f, 0.1f},
                                               MeshLabel::kTable);  // leaves some NaN
  const TriangleMesh cloth = WavyCloth(13);
  const Frame f = r.Render({&table, &cloth}, 2.5);
  ASSERT_GT(f.depth.total() - cv::countNonZero(f.depth == f.depth), 1000u);
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() /
      ("cb_render_roundtrip_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  io::SaveFrame(dir.string(), f, /*write_cloud=*/false);
  const Frame g = io::LoadFrameDir(dir.string());
  std::filesystem::remove_all(dir);
  ASSERT_EQ(g.depth.size(), f.depth.size());
  int nan_mismatch = 0;
  double worst = 0;
  for (int v = 0; v < f.depth.rows; ++v) {
    for (int u = 0; u < f.depth.cols; ++u) {
      const float a = f.depth.at<float>(v, u), b = g.depth.at<float>(v, u);
      if (std::isfinite(a) != std::isfinite(b)) {
        ++nan_mismatch;
      } else if (std::isfinite(a)) {
        worst = std::max(worst, static_cast<double>(std::abs(a - b)));
      }
    }
  }
  EXPECT_EQ(nan_mismatch, 0);
  EXPECT_LT(worst, 1e-3);
  EXPECT_TRUE(SameBytes(f.mask, g.mask));
  EXPECT_TRUE(SameBytes(f.rgb, g.rgb));
  EXPECT_NEAR(g.camera.fx, cam.fx, 1e-9);
  EXPECT_NEAR(g.camera.cy, cam.cy, 1e-9);
}

}  // namespace
}  // namespace cb::sim
