// Metric derivatives, curvatures (Eq. 3.2-3.4) and shape types (Eq. 3.6) against analytic
// surfaces rendered through real cameras.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "perception/surface/surface.h"
#include "tests/support/synthetic_depth.h"

namespace cb::perception {
namespace {

constexpr double kPi = 3.14159265358979323846;

CameraModel Camera(int w, int h, double hfov_deg, const Eigen::Vector3d& eye) {
  return CameraModel::LookAt(w, h, hfov_deg * kPi / 180, eye, {0, 0, 0}, {0, 1, 0});
}

Eigen::Vector3d WorldPoint(const Frame& f, int u, int v) {
  return f.camera.world_T_camera * f.camera.Backproject(u, v, f.depth.at<float>(v, u));
}

bool Everywhere(double, double) { return true; }

SurfaceOptions UpTo(SurfaceStage s, DerivativeMethod m = DerivativeMethod::kBSpline) {
  SurfaceOptions o;
  o.stop_after = s;
  o.derivatives = m;
  return o;
}

struct SphereCase {
  double radius;  // [m]
  DerivativeMethod method;
  double tilt_deg;  // camera tilt from straight down
  double view;      // the image's half-height sees view * rho at the cap's top
  double inner;     // pixels with r < inner * rho are checked
};

class SphereCurvatureTest : public ::testing::TestWithParam<SphereCase> {};

// A spherical cap of radius R has k_max = k_min = 1/R, mean 1/R and Gaussian 1/R^2 (convex
// towards the camera: positive) wherever it is seen, also through a tilted camera. The cap
// reaches a 40 degree slope at its rim (radius rho = R sin 40); the camera, 0.6 m away, sees
// 2.5 rho across its height, so a 22 px patch is 0.23 rho and "away from the rim" (r < rho / 2)
// is more than two patches from the crease where the cap meets its base plane (the B-spline's
// blending reaches about two patches). The Gaussian-derivative cases use a coarser view (3 rho):
// at sub-millimetre pixels the float depth's rounding (6e-8 m at 0.6 m) divided by the pixel
// area exceeds 1 % of 1/R for its 7 x 7 kernel. The tilted view foreshortens the far side of the
// cap, so its view is finer (1 rho) and its check stays within 0.35 rho.
TEST_P(SphereCurvatureTest, CurvatureIsOneOverRadiusWithinTwoPercent) {
  const SphereCase c = GetParam();
  const double r = c.radius, base = 0.005, rho = r * std::sin(40 * kPi / 180);
  const double top = base + r * (1 - std::cos(40 * kPi / 180));
  const double tilt = c.tilt_deg * kPi / 180, dist = 0.6;
  const double vfov = 2 * std::atan(c.view * rho / dist),
               hfov = 2 * std::atan(std::tan(vfov / 2) * 4 / 3);
  const Eigen::Vector3d target(0, 0, top);
  const CameraModel cam = CameraModel::LookAt(
      320, 240, hfov, target + dist * Eigen::Vector3d(std::sin(tilt), 0, std::cos(tilt)), target,
      {0, 1, 0});
  testing::SyntheticOptions so;
  so.z_max = top + 1e-3;
  so.march_step = 2e-4;
  const Frame f =
      testing::RenderHeightField(cam, testing::SphereCap(r, top, 0, 0, base), Everywhere, so);
  const SurfaceMaps m = ComputeSurfaceMaps(f, UpTo(SurfaceStage::kCurvatures, c.method));
  std::vector<double> err;
  double worst = 0;
  for (int v = 0; v < f.depth.rows; ++v) {
    for (int u = 0; u < f.depth.cols; ++u) {
      const Eigen::Vector3d p = WorldPoint(f, u, v);
      if (std::hypot(p.x(), p.y()) > c.inner * rho || !m.valid.at<uint8_t>(v, u)) continue;
      for (const cv::Mat* k : {&m.k_max, &m.k_min, &m.mean_curvature}) {
        const double e = std::abs(k->at<float>(v, u) * r - 1.0);
        err.push_back(e);
        worst = std::max(worst, e);
      }
      worst = std::max(worst, std::abs(std::sqrt(m.gaussian_curvature.at<float>(v, u)) * r - 1.0));
    }
  }
  ASSERT_GT(err.size(), 1500u);
  std::nth_element(err.begin(), err.begin() + err.size() / 2, err.end());
  EXPECT_LT(worst, 0.02) << "R = " << r;
  EXPECT_LT(err[err.size() / 2], 0.005) << "median relative error, R = " << r;
}

INSTANTIATE_TEST_SUITE_P(
    Radii, SphereCurvatureTest,
    ::testing::Values(SphereCase{0.05, DerivativeMethod::kBSpline, 0, 1.25, 0.5},
                      SphereCase{0.10, DerivativeMethod::kBSpline, 0, 1.25, 0.5},
                      SphereCase{0.20, DerivativeMethod::kBSpline, 0, 1.25, 0.5},
                      SphereCase{0.05, DerivativeMethod::kGaussian, 0, 3.0, 0.5},
                      SphereCase{0.10, DerivativeMethod::kGaussian, 0, 3.0, 0.5},
                      SphereCase{0.10, DerivativeMethod::kBSpline, 30, 1.0, 0.35}));

// The benchmark camera (640 x 480, 60 deg, 1 m: ~1.8 mm per pixel) over a 10 cm hemisphere,
// checked across the interior (r < R / 2, out to 30 degrees of slope), not only near the axis.
// The cubic patch's bias on second derivatives grows with the patch side over R, and the
// blending reaches about two patches, so patches that span the steep rim (slope 90 degrees at
// r = R) carry its error inwards. With patches of 0.2 R (11 px here) every interior pixel is
// within 2 %; the default 22 px (0.4 R, the thesis author's 23 x 23 pixels) holds 2 % only in
// the median near the axis (docs/perception.md, "Curvature accuracy", has the figures).
TEST(SphereCurvatureTest, BenchmarkCameraOffAxisAccuracyFollowsPatchSize) {
  const double r = 0.10, base = 0.005, top = base + r;
  const CameraModel cam = CameraModel::DefaultOverhead(640, 480);
  testing::SyntheticOptions so;
  so.z_max = top + 1e-3;
  so.march_step = 2e-4;
  const Frame f =
      testing::RenderHeightField(cam, testing::SphereCap(r, top, 0, 0, base), Everywhere, so);
  for (const int patch : {11, 22}) {
    SurfaceOptions o = UpTo(SurfaceStage::kCurvatures);
    o.bspline.patch_size = patch;
    const SurfaceMaps m = ComputeSurfaceMaps(f, o);
    std::vector<double> axis, interior;  // r < 0.2 R, r < 0.5 R
    for (int v = 0; v < f.depth.rows; ++v)
      for (int u = 0; u < f.depth.cols; ++u) {
        const Eigen::Vector3d p = WorldPoint(f, u, v);
        const double d = std::hypot(p.x(), p.y());
        if (d > 0.5 * r || !m.valid.at<uint8_t>(v, u)) continue;
        const double e = std::abs(m.k_max.at<float>(v, u) * r - 1.0);
        interior.push_back(e);
        if (d < 0.2 * r) axis.push_back(e);
      }
    ASSERT_GT(axis.size(), 300u);
    ASSERT_GT(interior.size(), 2000u);
    std::sort(axis.begin(), axis.end());
    std::sort(interior.begin(), interior.end());
    std::printf("patch %d px: |k_max| error r < 0.2 R: median %.3f %%, worst %.3f %%; r < 0.5 R: "
                "median %.3f %%, p90 %.3f %%, worst %.3f %%\n",
                patch, 100 * axis[axis.size() / 2], 100 * axis.back(),
                100 * interior[interior.size() / 2], 100 * interior[interior.size() * 9 / 10],
                100 * interior.back());
    if (patch == 11) {
      EXPECT_LT(interior.back(), 0.02);
    } else {
      EXPECT_LT(axis[axis.size() / 2], 0.02);  // near the axis the default holds in the median
    }
  }
}

// A plane seen by a tilted camera: h = -Z is a plane in camera coordinates whose slopes are
// known from the camera pose; curvature is zero.
TEST(MetricDerivativesTest, TiltedPlaneHasTheAnalyticSlopeAndNoCurvature) {
  const CameraModel cam = Camera(160, 120, 40, {0.4, -0.2, 0.7});
  testing::SyntheticOptions so;
  so.z_max = 0.011;
  const Frame f = testing::RenderHeightField(
      cam, [](double, double) { return 0.01; }, Everywhere, so);
  const SurfaceMaps m = ComputeSurfaceMaps(f, UpTo(SurfaceStage::kCurvatures));
  const Eigen::Vector3d n = cam.world_T_camera.linear().transpose() * Eigen::Vector3d::UnitZ();
  const double hx = n.x() / n.z(), hy = n.y() / n.z();
  ASSERT_GT(std::abs(hx), 0.3);  // the test is not trivially flat
  // Z(u, v) of a tilted plane is not linear in the pixels (perspective), so its second pixel
  // derivatives are not zero; the metric chain rule must cancel them. Curvature is checked one
  // patch away from the image border, where the odd-reflection padding keeps slopes but not
  // second derivatives.
  double e_slope = 0, e_curv = 0, e_curv_border = 0;
  for (int v = 0; v < 120; ++v) {
    for (int u = 0; u < 160; ++u) {
      ASSERT_TRUE(m.valid.at<uint8_t>(v, u));
      e_slope = std::max(
          {e_slope, std::abs(m.fx.at<float>(v, u) - hx), std::abs(m.fy.at<float>(v, u) - hy)});
      const double k = std::max(std::abs(double(m.k_max.at<float>(v, u))),
                                std::abs(double(m.k_min.at<float>(v, u))));
      const bool interior = u >= 22 && v >= 22 && u < 160 - 22 && v < 120 - 22;
      (interior ? e_curv : e_curv_border) = std::max(interior ? e_curv : e_curv_border, k);
    }
  }
  EXPECT_LT(e_slope, 5e-3);
  EXPECT_LT(e_curv, 0.05);        // [1/m]; a 5 cm sphere has 20
  EXPECT_LT(e_curv_border, 1.5);  // [1/m]; a 1.5 mm high, 3 cm wide wrinkle has 7
}

struct ShapeCase {
  const char* name;
  testing::HeightField h;
  double z_max;
  ShapeType expected;
};

// Shape types after the majority filter in the middle of analytic patches (R = 10 cm).
TEST(ShapeIndexTest, AnalyticPatchesGetTheirTypes) {
  const double r = 0.10;
  auto cyl = [r](double y) { return std::sqrt(std::max(0.0, r * r - y * y)); };
  const std::vector<ShapeCase> cases = {
      {"cap (sphere)", testing::SphereCap(r, 0.03, 0, 0, 0.005), 0.031, ShapeType::kCap},
      {"cup (bowl)",
       [r](double x, double y) {
         return 0.005 + r - std::sqrt(std::max(0.0, r * r - x * x - y * y));
       },
       0.06, ShapeType::kCup},
      {"ridge (cylinder)", [&](double, double y) { return 0.03 - r + cyl(y); }, 0.031,
       ShapeType::kRidge},
      {"rut (cylindrical trough)", [&](double, double y) { return 0.005 + r - cyl(y); }, 0.04,
       ShapeType::kRut},
      {"saddle", [r](double x, double y) { return 0.03 + (x * x - y * y) / (2 * r); }, 0.05,
       ShapeType::kSaddle},
      {"plane", [](double, double) { return 0.01; }, 0.011, ShapeType::kNone},
  };
  const CameraModel cam = Camera(200, 160, 30, {0, 0, 0.6});
  for (const auto& c : cases) {
    testing::SyntheticOptions so;
    so.z_max = c.z_max;
    const Frame f = testing::RenderHeightField(cam, c.h, Everywhere, so);
    const SurfaceMaps m = ComputeSurfaceMaps(f, UpTo(SurfaceStage::kShapeIndex));
    int n = 0, hits = 0;
    for (int v = 0; v < f.depth.rows; ++v) {
      for (int u = 0; u < f.depth.cols; ++u) {
        const Eigen::Vector3d p = WorldPoint(f, u, v);
        if (std::hypot(p.x(), p.y()) > 0.03) continue;
        ++n;
        hits += m.shape_type.at<uint8_t>(v, u) == static_cast<uint8_t>(c.expected);
      }
    }
    ASSERT_GT(n, 500) << c.name;
    EXPECT_EQ(hits, n) << c.name << ": " << hits << " of " << n << " pixels";
  }
}

TEST(ShapeIndexTest, ClassEdges) {
  EXPECT_EQ(ShapeTypeOf(-1.0), ShapeType::kCup);
  EXPECT_EQ(ShapeTypeOf(-0.876), ShapeType::kCup);
  EXPECT_EQ(ShapeTypeOf(-0.875), ShapeType::kTrough);
  EXPECT_EQ(ShapeTypeOf(-0.5), ShapeType::kRut);
  EXPECT_EQ(ShapeTypeOf(-0.25), ShapeType::kSaddleRut);
  EXPECT_EQ(ShapeTypeOf(0.0), ShapeType::kSaddle);
  EXPECT_EQ(ShapeTypeOf(0.25), ShapeType::kSaddleRidge);
  EXPECT_EQ(ShapeTypeOf(0.5), ShapeType::kRidge);
  EXPECT_EQ(ShapeTypeOf(0.75), ShapeType::kDome);
  EXPECT_EQ(ShapeTypeOf(0.875), ShapeType::kCap);
  EXPECT_EQ(ShapeTypeOf(1.0), ShapeType::kCap);
  EXPECT_TRUE(IsConvex(ShapeType::kSaddleRidge));
  EXPECT_FALSE(IsConvex(ShapeType::kSaddle));
  EXPECT_TRUE(IsConcave(ShapeType::kSaddle));
  EXPECT_FALSE(IsConcave(ShapeType::kNone));
}

// Majority filter on a small label image: an isolated outlier disappears, a region boundary
// stays put, invalid pixels neither vote nor receive a label.
//   labels          valid (x = invalid)
//   1 1 1 1 2 2 2   . . . . . . .
//   1 1 1 1 2 2 2   . . . . . . .
//   1 1 3 1 2 2 2   . . . . . . x
//   1 1 1 1 2 2 2   . . . . . . .
TEST(MajorityFilterTest, RemovesOutliersKeepsBoundaries) {
  cv::Mat labels = (cv::Mat_<uint8_t>(4, 7) << 1, 1, 1, 1, 2, 2, 2,  //
                    1, 1, 1, 1, 2, 2, 2,                             //
                    1, 1, 3, 1, 2, 2, 2,                             //
                    1, 1, 1, 1, 2, 2, 2);
  cv::Mat valid(4, 7, CV_8U, cv::Scalar(255));
  valid.at<uint8_t>(2, 6) = 0;
  const cv::Mat out = MajorityFilter(labels, valid, 1, 255);
  EXPECT_EQ(out.at<uint8_t>(2, 2), 1);  // outlier replaced
  EXPECT_EQ(out.at<uint8_t>(0, 0), 1);
  EXPECT_EQ(out.at<uint8_t>(1, 5), 2);
  EXPECT_EQ(out.at<uint8_t>(2, 6), 255);  // invalid
  for (int v = 0; v < 4; ++v) {
    EXPECT_EQ(out.at<uint8_t>(v, 1), 1);
    EXPECT_EQ(out.at<uint8_t>(v, 5), 2);
  }
  EXPECT_EQ(cv::countNonZero(MajorityFilter(labels, valid, 0, 255) != labels),
            1);  // only the invalid
}

}  // namespace
}  // namespace cb::perception
