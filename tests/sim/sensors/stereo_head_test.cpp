// The simulated stereo head as a depth sensor (sim/sensors/stereo_head.h).
#include "sim/sensors/stereo_head.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "cell/error.h"

namespace cb::sim {
namespace {

namespace st = perception::stereo;

Eigen::Isometry3d Overhead() { return CameraModel::DefaultOverhead().world_T_camera; }

TriangleMesh Plane(double z, MeshLabel label) {
  TriangleMesh m;
  m.label = label;
  const float h = 1.5f, zf = static_cast<float>(z);
  m.vertices = {{-h, -h, zf}, {h, -h, zf}, {h, h, zf}, {-h, h, zf}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  m.color = {180, 160, 140};
  return m;
}

// A small head for tests: 320 px wide, the default head's field of view.
StereoHeadOptions SmallHead() {
  StereoHeadOptions o;
  o.geometry = StereoHeadGeometry::ClopemaHead().Scaled(320);
  return o;
}

double Median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

TEST(StereoHead, CalibrationTriangulatesExactProjectionsBack) {
  StereoHeadGeometry g = StereoHeadGeometry::ClopemaHead().Scaled(320);
  g.k1 = -0.1;
  g.k2 = 0.02;
  const st::StereoCalibration c = HeadCalibration(g);
  std::string why;
  ASSERT_TRUE(c.IsValid(&why)) << why;
  EXPECT_NEAR(c.T.norm(), g.baseline, 1e-12);
  // exact matches of a plane 0.9 m along the left axis: triangulation gives 0.9 m back
  const CameraModel L = g.Left(), R = g.Right();
  st::StereoResult m;
  m.dx = cv::Mat(g.height, g.width, CV_32F, cv::Scalar(std::nanf("")));
  m.dy = m.dx.clone();
  m.valid = cv::Mat::zeros(g.height, g.width, CV_8U);
  for (int v = 10; v < g.height; v += 20)
    for (int u = 10; u < g.width; u += 20) {
      const Eigen::Vector2d pu = UndistortPixel(L, u, v);
      const Eigen::Vector3d xr = g.RightTLeft() * L.Backproject(pu.x(), pu.y(), 0.9);
      const Eigen::Vector2d qu = R.Project(xr);
      const Eigen::Vector2d q = DistortPixel(R, qu.x(), qu.y());
      m.dx.at<float>(v, u) = static_cast<float>(u - q.x());
      m.dy.at<float>(v, u) = static_cast<float>(v - q.y());
      m.valid.at<uint8_t>(v, u) = 255;
    }
  const cv::Mat z = st::Triangulate(m, c);
  int n = 0;
  for (int v = 10; v < g.height; v += 20)
    for (int u = 10; u < g.width; u += 20) {
      EXPECT_NEAR(z.at<float>(v, u), 0.9, 1e-4);
      ++n;
    }
  EXPECT_GT(n, 100);
}

TEST(StereoHead, SearchRangeCoversTheDepthRange) {
  const StereoHeadGeometry g = StereoHeadGeometry::ClopemaHead().Scaled(640);
  st::StereoOptions o;
  SetSearchRange(g, 0.6, 1.4, &o);
  // the axes cross at 1 m: the centre's disparity is 0 there, f B (1/z - 1/1) elsewhere roughly
  const double f = g.focal, B = g.baseline;
  EXPECT_LE(o.min_dx, f * B * (1 / 1.4 - 1.0));
  EXPECT_GE(o.max_dx, f * B * (1 / 0.6 - 1.0));
  EXPECT_LT(o.max_dx - o.min_dx, 260);
  EXPECT_GE(o.max_dy, 1);  // toe-in: vertical disparity towards the corners
  EXPECT_LE(o.max_dy, 30);
}

TEST(StereoHead, TexturedPlaneAtOneMetreGivesItsDepth) {
  StereoHeadSensor sensor(SmallHead(), Overhead(), [] {
    StereoScene s;
    s.meshes.push_back(Plane(0.0, MeshLabel::kTable));
    s.time = 2.5;
    return s;
  });
  const Frame f = sensor.Capture();
  std::string why;
  ASSERT_TRUE(f.IsValid(&why)) << why;
  EXPECT_TRUE(f.fault.empty()) << f.fault;
  EXPECT_EQ(f.timestamp, 2.5);
  EXPECT_EQ(f.camera.width, 320);
  // the plane z = 0 seen from the left camera, tilted by half the vergence: its z-depth per
  // pixel by ray-plane intersection
  const CameraModel L = f.camera;
  std::vector<double> err;
  int valid = 0;
  for (int v = 0; v < f.depth.rows; ++v)
    for (int u = 0; u < f.depth.cols; ++u) {
      const float z = f.depth.at<float>(v, u);
      if (std::isnan(z)) continue;
      ++valid;
      const Eigen::Vector3d d =
          L.world_T_camera.linear() * Eigen::Vector3d((u - L.cx) / L.fx, (v - L.cy) / L.fy, 1.0);
      const double truth = -L.world_T_camera.translation().z() / d.z();
      err.push_back(std::abs(z - truth));
    }
  const double fraction = valid / static_cast<double>(f.depth.total());
  const double median = Median(err);
  std::printf("plane at 1 m: valid %.1f %%, median |dz| %.2f mm; no match:", 100 * fraction,
              1e3 * median);
  for (int k = 1; k < 6; ++k)
    std::printf(" %s %.1f %%", st::InvalidName(static_cast<st::Invalid>(k)),
                100.0 * cv::countNonZero(sensor.last_depth().match.reason == k) / f.depth.total());
  std::printf("\n");
  EXPECT_GT(fraction, 0.7);
  EXPECT_LT(median, 2e-3);  // about 0.1 px of disparity at f 390 px, B 0.2 m
  EXPECT_FALSE(f.rgb.empty());
  EXPECT_EQ(cv::countNonZero(f.mask), 0);  // no cloth in the scene
}

TEST(StereoHead, TexturelessPlaneGivesAnEmptyFlaggedFrame) {
  StereoHeadOptions o = SmallHead();
  o.render.texture.enabled = false;
  StereoHeadSensor sensor(o, Overhead(), [] {
    StereoScene s;
    s.meshes.push_back(Plane(0.0, MeshLabel::kTable));
    return s;
  });
  Frame f;
  ASSERT_NO_THROW(f = sensor.Capture());
  std::string why;
  ASSERT_TRUE(f.IsValid(&why)) << why;
  EXPECT_EQ(cv::countNonZero(f.depth == f.depth), 0);  // all NaN
  EXPECT_NE(f.fault.find("stereo head: only"), std::string::npos) << f.fault;
  EXPECT_NE(f.fault.find("textureless"), std::string::npos) << f.fault;
  EXPECT_NE(f.fault.find("the scene has no texture to match"), std::string::npos) << f.fault;
}

TEST(StereoHead, PairsOfDifferentSizesAreRefusedByName) {
  const StereoHeadGeometry g = StereoHeadGeometry::ClopemaHead().Scaled(320);
  const st::StereoCalibration c = HeadCalibration(g);
  const cv::Mat a(212, 320, CV_8UC3, cv::Scalar(1, 2, 3)), b(200, 320, CV_8UC3);
  try {
    DepthFromStereoPair(a, b, c, {}, 0.6, 1.4, 0.01);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(),
                 "stereo head: the left image is 320 x 212 px but the right one is 320 x 200 px "
                 "(a pair must have one size)");
  }
  const cv::Mat small(100, 100, CV_8UC3, cv::Scalar(0, 0, 0));
  try {
    DepthFromStereoPair(small, small, c, {}, 0.6, 1.4, 0.01);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(),
                 "stereo head: the pair is 100 x 100 px but the calibration is for 320 x 212 px");
  }
  EXPECT_THROW(DepthFromStereoPair(cv::Mat(), a, c, {}, 0.6, 1.4, 0.01), Error);
}

TEST(StereoHead, BadOptionsAreRefused) {
  StereoHeadOptions o = SmallHead();
  o.min_depth = 2.0;
  try {
    StereoHeadSensor s(o, Overhead(), [] { return StereoScene{}; });
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(),
                 "stereo head: depth range must satisfy 0 < min_depth < max_depth (finite)");
  }
  o = SmallHead();
  o.geometry.baseline = -1;
  EXPECT_THROW(StereoHeadSensor(o, Overhead(), [] { return StereoScene{}; }), Error);
}

TEST(StereoHead, SameSceneGivesTheSameDepthBitForBit) {
  auto scene = [] {
    StereoScene s;
    s.meshes.push_back(Plane(0.0, MeshLabel::kTable));
    TriangleMesh box =
        TriangleMesh::Box({0.05f, 0.0f, 0.05f}, {0.2f, 0.15f, 0.1f}, MeshLabel::kCloth);
    s.meshes.push_back(box);
    return s;
  };
  StereoHeadSensor a(SmallHead(), Overhead(), scene), b(SmallHead(), Overhead(), scene);
  const Frame fa = a.Capture(), fb = b.Capture();
  cv::Mat da = fa.depth.clone(), db = fb.depth.clone();
  cv::patchNaNs(da, -1);
  cv::patchNaNs(db, -1);
  EXPECT_EQ(cv::norm(da, db, cv::NORM_INF), 0);
  EXPECT_GT(cv::countNonZero(fa.mask), 1000);
}

TEST(StereoHead, ImageNoiseHasItsSigmaAndIsSeeded) {
  const cv::Mat flat(200, 200, CV_8UC3, cv::Scalar(128, 128, 128));
  cv::Mat a = flat.clone(), b = flat.clone(), c = flat.clone(), d = flat.clone();
  AddImageNoise(&a, 2.0, 5, 0, 0);
  AddImageNoise(&b, 2.0, 5, 0, 0);
  AddImageNoise(&c, 2.0, 5, 1, 0);  // the next capture
  AddImageNoise(&d, 2.0, 5, 0, 1);  // the other camera
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0);
  EXPECT_GT(cv::norm(a, c, cv::NORM_L1), 0);
  EXPECT_GT(cv::norm(a, d, cv::NORM_L1), 0);
  cv::Mat f;
  a.reshape(1).convertTo(f, CV_64F);
  cv::Scalar mean, sd;
  cv::meanStdDev(f, mean, sd);
  // rounding adds 1/12 grey level^2: sqrt(4 + 1/12) = 2.02; n = 120 000, sd within 5 / sqrt(2n)
  EXPECT_NEAR(mean[0], 128.0, 0.05);
  EXPECT_NEAR(sd[0], std::sqrt(4.0 + 1.0 / 12), 2.02 * 5 / std::sqrt(2 * 120000.0));
  cv::Mat grey(10, 10, CV_32F);
  EXPECT_THROW(AddImageNoise(&grey, 1.0, 0, 0, 0), Error);
}

TEST(StereoHead, NoisyImagesStillGiveThePlanesDepth) {
  StereoHeadOptions o = SmallHead();
  o.image_noise = 2.0;
  o.seed = 11;
  StereoHeadSensor sensor(o, Overhead(), [] {
    StereoScene s;
    s.meshes.push_back(Plane(0.0, MeshLabel::kTable));
    return s;
  });
  const Frame f = sensor.Capture();
  EXPECT_TRUE(f.fault.empty()) << f.fault;
  const CameraModel L = f.camera;
  std::vector<double> err;
  for (int v = 0; v < f.depth.rows; ++v)
    for (int u = 0; u < f.depth.cols; ++u) {
      const float z = f.depth.at<float>(v, u);
      if (std::isnan(z)) continue;
      const Eigen::Vector3d d =
          L.world_T_camera.linear() * Eigen::Vector3d((u - L.cx) / L.fx, (v - L.cy) / L.fy, 1.0);
      err.push_back(std::abs(z + L.world_T_camera.translation().z() / d.z()));
    }
  const double fraction = err.size() / static_cast<double>(f.depth.total());
  std::printf("plane at 1 m, 2 grey levels of noise: valid %.1f %%, median |dz| %.2f mm\n",
              100 * fraction, 1e3 * Median(err));
  EXPECT_GT(fraction, 0.6);
  EXPECT_LT(Median(err), 3e-3);
  // the noise differs between captures: the second frame's depth is not the first's
  const Frame g = sensor.Capture();
  cv::Mat da = f.depth.clone(), db = g.depth.clone();
  cv::patchNaNs(da, -1);
  cv::patchNaNs(db, -1);
  EXPECT_GT(cv::norm(da, db, cv::NORM_INF), 0);
}

}  // namespace
}  // namespace cb::sim
