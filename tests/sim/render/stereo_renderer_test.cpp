// The simulated stereo head: geometry, textured pairs, distortion (sim/render/stereo_renderer.h).
#include "sim/render/stereo_renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "cell/error.h"
#include "render_test_util.h"

namespace cb::sim {
namespace {

// A head 1 m above the table centre looking straight down (the overhead camera's pose).
StereoHeadGeometry DownHead(int width, int height, double focal, double baseline, double vergence) {
  StereoHeadGeometry g;
  g.width = width;
  g.height = height;
  g.focal = focal;
  g.baseline = baseline;
  g.vergence = vergence;
  g.world_T_head = CameraModel::DefaultOverhead().world_T_camera;
  return g;
}

TriangleMesh Table(double z = 0.0) {
  TriangleMesh t = testing::Quad(z, 1.5, MeshLabel::kTable);
  t.color = {180, 160, 140};
  return t;
}

double MeanAbsDiff(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat d;
  cv::absdiff(a, b, d);
  const cv::Scalar s = cv::mean(d);
  return (s[0] + s[1] + s[2]) / 3.0;
}

TEST(StereoRenderer, GeometryPlacesTheCamerasWithToeIn) {
  StereoHeadGeometry g = DownHead(640, 480, 800, 0.2, 2 * std::atan(0.1));
  g.world_T_head = Eigen::Isometry3d::Identity();
  const Eigen::Isometry3d l = g.HeadTLeft(), r = g.HeadTRight();
  EXPECT_NEAR((r.translation() - l.translation()).norm(), 0.2, 1e-12);
  // both optical axes pass through (0, 0, 1) in the head frame: the point projects to the
  // principal point of either camera
  const Eigen::Vector3d p(0, 0, 1.0);
  const Eigen::Vector3d pl = l.inverse() * p, pr = r.inverse() * p;
  EXPECT_NEAR(pl.x(), 0, 1e-12);
  EXPECT_NEAR(pr.x(), 0, 1e-12);
  EXPECT_NEAR(pl.z(), std::hypot(0.1, 1.0), 1e-12);
  // X_r = R X_l + T
  const Eigen::Isometry3d rl = g.RightTLeft();
  EXPECT_NEAR((rl * pl - pr).norm(), 0, 1e-12);
}

TEST(StereoRenderer, TexturedPlaneAtKnownDistanceShiftsByTheExpectedDisparity) {
  // parallel cameras, f B / Z = 800 x 0.05 / 1 = 40 px exactly: the right image is the left one
  // moved 40 px to the left (up to the headlight's shading, which differs by a few grey levels)
  const StereoHeadGeometry g = DownHead(320, 240, 800, 0.05, 0.0);
  StereoRenderer renderer(g);
  const TriangleMesh table = Table();
  const StereoPair pair = renderer.Render({&table});
  ASSERT_FALSE(pair.left.rgb.empty());
  // depth: exactly 1 m in both
  double lo, hi;
  cv::minMaxLoc(pair.left.depth, &lo, &hi);
  EXPECT_NEAR(lo, 1.0, 1e-5);
  EXPECT_NEAR(hi, 1.0, 1e-5);
  const cv::Rect lroi(60, 20, 200, 200);
  auto diff_at = [&](int d) {
    return MeanAbsDiff(pair.left.rgb(lroi), pair.right.rgb(lroi - cv::Point(d, 0)));
  };
  const double at = diff_at(40), before = diff_at(39), after = diff_at(41), far = diff_at(30);
  std::printf("mean |L - R shifted|: d=30 %.2f, 39 %.2f, 40 %.2f, 41 %.2f\n", far, before, at,
              after);
  EXPECT_LT(at, 2.5);
  EXPECT_GT(before, 10 * at);
  EXPECT_GT(after, 10 * at);
  EXPECT_GT(far, 10 * at);
  // the texture has contrast to match on: grey sigma of the table well above the matcher's 1
  cv::Mat grey;
  cv::cvtColor(pair.left.rgb(lroi), grey, cv::COLOR_BGR2GRAY);
  cv::Scalar mean, sd;
  cv::meanStdDev(grey, mean, sd);
  EXPECT_GT(sd[0], 8.0);
}

// For every 7th pixel of the left camera with depth, the point it sees projects into the right
// camera where the right depth map has the depth of that point (in the right frame).
void ExpectDepthMapsAgree(const StereoHeadGeometry& g, const StereoPair& pair, double tol,
                          double fraction = 0.99) {
  const CameraModel L = g.Left(), R = g.Right();
  const Eigen::Isometry3d right_T_left = g.RightTLeft();
  int checked = 0, agree = 0;
  for (int v = 3; v < g.height; v += 7)
    for (int u = 3; u < g.width; u += 7) {
      const float zl = pair.left.depth.at<float>(v, u);
      if (std::isnan(zl)) continue;
      const Eigen::Vector2d pu = UndistortPixel(L, u, v);
      const Eigen::Vector3d xl = L.Backproject(pu.x(), pu.y(), zl);
      const Eigen::Vector3d xr = right_T_left * xl;
      const Eigen::Vector2d qu = R.Project(xr);
      const Eigen::Vector2d q = DistortPixel(R, qu.x(), qu.y());
      const int qx = static_cast<int>(std::lround(q.x())),
                qy = static_cast<int>(std::lround(q.y()));
      if (qx < 1 || qy < 1 || qx >= g.width - 1 || qy >= g.height - 1) continue;
      ++checked;
      // the nearest right pixel's depth differs from the point's by the surface's slope over
      // half a pixel at most
      const float zr = pair.right.depth.at<float>(qy, qx);
      if (std::abs(zr - xr.z()) < tol) ++agree;
    }
  ASSERT_GT(checked, 500);
  EXPECT_GT(agree, fraction * checked) << agree << " of " << checked;
}

TEST(StereoRenderer, BothGroundTruthDepthMapsAgreeThroughTheHeadGeometry) {
  const StereoHeadGeometry g = DownHead(320, 240, 390, 0.2, 2 * std::atan(0.1));
  StereoRenderer renderer(g);
  const TriangleMesh table = Table(), cloth = testing::WavyCloth(3);
  const StereoPair pair = renderer.Render({&table, &cloth});
  ExpectDepthMapsAgree(g, pair, 2e-3);
  // the cloth is in both masks
  EXPECT_GT(cv::countNonZero(pair.left.mask), 0.2 * g.width * g.height);
  EXPECT_GT(cv::countNonZero(pair.right.mask), 0.2 * g.width * g.height);
}

TEST(StereoRenderer, DistortedHeadDepthMapsAgreeThroughTheDistortionModel) {
  StereoHeadGeometry g = DownHead(320, 240, 390, 0.2, 2 * std::atan(0.1));
  g.k1 = -0.12;
  g.k2 = 0.03;
  StereoRenderer renderer(g);
  // a plane sloping 31 deg (z = 0.2 + 0.6 x): a pixel's error shows as a depth error
  TriangleMesh ramp = testing::Quad(0.0, 1.2, MeshLabel::kTable);
  for (auto& v : ramp.vertices) v.z() = 0.2f + 0.6f * v.x();
  const StereoPair pair = renderer.Render({&ramp});
  ExpectDepthMapsAgree(g, pair, 3e-3);
  EXPECT_EQ(pair.left.camera.dist[0], -0.12);
  // against the analytic ramp: the depth of distorted pixel p is that of the ray through
  // UndistortPixel(p); through p itself (the pinhole ray) it is not
  const CameraModel L = g.Left();
  auto ramp_depth = [&](double u, double v) {
    const Eigen::Vector3d d =
        L.world_T_camera.linear() * Eigen::Vector3d((u - L.cx) / L.fx, (v - L.cy) / L.fy, 1.0);
    const Eigen::Vector3d o = L.world_T_camera.translation();
    return (0.2 - o.z() + 0.6 * o.x()) / (d.z() - 0.6 * d.x());
  };
  int n = 0, right_model = 0, pinhole = 0;
  for (int v = 2; v < g.height; v += 6)
    for (int u = 2; u < g.width; u += 6) {
      const float z = pair.left.depth.at<float>(v, u);
      if (std::isnan(z)) continue;
      ++n;
      const Eigen::Vector2d p = UndistortPixel(L, u, v);
      if (std::abs(z - ramp_depth(p.x(), p.y())) < 1.5e-3) ++right_model;
      if (std::abs(z - ramp_depth(u, v)) < 1.5e-3) ++pinhole;
    }
  ASSERT_GT(n, 1500);
  EXPECT_EQ(right_model, n);
  EXPECT_LT(pinhole, 0.85 * n) << pinhole << " of " << n;
}

TEST(StereoRenderer, DistortionRoundTripsAndMatchesThePinholeImage) {
  StereoHeadGeometry g = DownHead(320, 240, 390, 0.2, 0.1);
  g.k1 = -0.15;
  g.k2 = 0.02;
  const CameraModel c = g.Left();
  for (double u : {0.0, 17.3, 160.0, 319.0})
    for (double v : {0.0, 100.5, 239.0}) {
      const Eigen::Vector2d p = UndistortPixel(c, u, v);
      const Eigen::Vector2d q = DistortPixel(c, p.x(), p.y());
      EXPECT_NEAR(q.x(), u, 1e-9);
      EXPECT_NEAR(q.y(), v, 1e-9);
    }
  // barrel distortion (k1 < 0) pulls the corner inwards: its undistorted pixel lies outside
  EXPECT_LT(UndistortPixel(c, 0, 0).x(), -1.0);
  // the distorted colour at p equals the pinhole colour where p's ray lands (bilinear)
  StereoHeadGeometry pin = g;
  pin.k1 = pin.k2 = 0;
  StereoRenderer rd(g), rp(pin);
  const TriangleMesh table = Table();
  const cv::Mat a = rd.Render({&table}).left.rgb, b = rp.Render({&table}).left.rgb;
  cv::Mat grey_b;
  cv::cvtColor(b, grey_b, cv::COLOR_BGR2GRAY);
  cv::Mat grey_a;
  cv::cvtColor(a, grey_a, cv::COLOR_BGR2GRAY);
  double err = 0, err_flat = 0;
  int n = 0;
  for (int v = 20; v < 220; v += 5)
    for (int u = 20; u < 300; u += 5) {
      const Eigen::Vector2d p = UndistortPixel(c, u, v);
      if (p.x() < 1 || p.y() < 1 || p.x() > 318 || p.y() > 238) continue;
      cv::Mat patch;
      cv::getRectSubPix(grey_b, cv::Size(1, 1), cv::Point2f(p.x(), p.y()), patch, CV_32F);
      err += std::abs(patch.at<float>(0, 0) - grey_a.at<uint8_t>(v, u));
      err_flat +=
          std::abs(static_cast<double>(grey_b.at<uint8_t>(v, u)) - grey_a.at<uint8_t>(v, u));
      ++n;
    }
  ASSERT_GT(n, 1000);
  err /= n;
  err_flat /= n;
  std::printf(
      "distorted vs pinhole at the undistorted pixel: %.2f grey levels (same pixel: %.2f)\n", err,
      err_flat);
  EXPECT_LT(err, 4.0);
  EXPECT_GT(err_flat, 2 * err);
}

TEST(StereoRenderer, SameInputsGiveTheSameImagesBitForBit) {
  StereoHeadGeometry g = DownHead(256, 192, 300, 0.2, 0.2);
  g.k1 = -0.05;
  const TriangleMesh table = Table(), cloth = testing::WavyCloth(5);
  StereoRenderer a(g), b(g);
  const StereoPair pa = a.Render({&table, &cloth}), pb = b.Render({&table, &cloth});
  const StereoPair pa2 = a.Render({&table, &cloth});
  for (const auto* p : {&pb, &pa2}) {
    EXPECT_EQ(cv::norm(pa.left.rgb, p->left.rgb, cv::NORM_INF), 0);
    EXPECT_EQ(cv::norm(pa.right.rgb, p->right.rgb, cv::NORM_INF), 0);
    EXPECT_EQ(cv::countNonZero(pa.left.mask != p->left.mask), 0);
    cv::Mat da = pa.left.depth.clone(), db = p->left.depth.clone();
    cv::patchNaNs(da, -1);
    cv::patchNaNs(db, -1);
    EXPECT_EQ(cv::norm(da, db, cv::NORM_INF), 0);
  }
  // another texture seed gives another pattern
  StereoRendererOptions o;
  o.texture.seed = 99;
  StereoRenderer c(g, o);
  EXPECT_GT(cv::norm(pa.left.rgb, c.Render({&table, &cloth}).left.rgb, cv::NORM_L1), 0);
}

TEST(StereoRenderer, TextureOffGivesThePlainShading) {
  StereoRendererOptions o;
  o.texture.enabled = false;
  const StereoHeadGeometry g = DownHead(160, 120, 200, 0.2, 0.0);
  StereoRenderer r(g, o);
  const TriangleMesh table = Table();
  cv::Mat grey;
  cv::cvtColor(r.Render({&table}).left.rgb, grey, cv::COLOR_BGR2GRAY);
  cv::Scalar mean, sd;
  cv::meanStdDev(grey, mean, sd);
  EXPECT_LT(sd[0], 3.0);  // a smooth headlight falloff only
}

TEST(StereoRenderer, RefusesBadGeometryAndOptions) {
  auto message = [](const StereoHeadGeometry& g, const StereoRendererOptions& o = {}) {
    try {
      StereoRenderer r(g, o);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  StereoHeadGeometry g = DownHead(320, 240, 390, 0.2, 0.1);
  StereoHeadGeometry bad = g;
  bad.baseline = 0;
  EXPECT_EQ(message(bad),
            "StereoRenderer: invalid head geometry: baseline must be positive and finite");
  bad = g;
  bad.width = 10000;
  EXPECT_EQ(message(bad),
            "StereoRenderer: invalid head geometry: resolution must be in [16, 8192] px each way");
  bad = g;
  bad.k1 = -2.0;
  EXPECT_NE(message(bad).find("folds the image over"), std::string::npos);
  bad = g;
  bad.vergence = 2.0;
  EXPECT_NE(message(bad).find("vergence"), std::string::npos);
  StereoRendererOptions o;
  o.texture.contrast = 2;
  EXPECT_EQ(message(g, o), "StereoRenderer: invalid options: texture contrast must be in [0, 1]");
}

}  // namespace
}  // namespace cb::sim
