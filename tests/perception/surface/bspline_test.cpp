// Piecewise B-spline fit (thesis appendix A): basis, exactness, accuracy, C1 continuity.
#include "perception/surface/bspline.h"

#include <gtest/gtest.h>

#include <cmath>

#include "cell/error.h"
#include "perception/surface/surface.h"
#include "tests/support/synthetic_depth.h"

namespace cb::perception {
namespace {

TEST(CubicOpenBasisTest, PartitionOfUnityAndDerivativesMatchFiniteDifferences) {
  for (double t = 0.0; t <= 2.0; t += 0.05) {
    const Eigen::Matrix<double, 5, 1> b = CubicOpenBasis(t, 0);
    EXPECT_NEAR(b.sum(), 1.0, 1e-12) << "t = " << t;
    EXPECT_GE(b.minCoeff(), -1e-15);
    EXPECT_NEAR(CubicOpenBasis(t, 1).sum(), 0.0, 1e-12);
    EXPECT_NEAR(CubicOpenBasis(t, 2).sum(), 0.0, 1e-12);
    const double h = 1e-5;
    if (t > 2 * h && t < 2.0 - 2 * h && std::abs(t - 1.0) > 2 * h) {
      const Eigen::Matrix<double, 5, 1> fd1 =
          (CubicOpenBasis(t + h, 0) - CubicOpenBasis(t - h, 0)) / (2 * h);
      const Eigen::Matrix<double, 5, 1> fd2 =
          (CubicOpenBasis(t + h, 1) - CubicOpenBasis(t - h, 1)) / (2 * h);
      EXPECT_LT((fd1 - CubicOpenBasis(t, 1)).cwiseAbs().maxCoeff(), 1e-6) << "t = " << t;
      EXPECT_LT((fd2 - CubicOpenBasis(t, 2)).cwiseAbs().maxCoeff(), 1e-5) << "t = " << t;
    }
  }
  // Open knot vector: the curve interpolates its end control points.
  EXPECT_NEAR(CubicOpenBasis(0.0, 0)(0), 1.0, 1e-15);
  EXPECT_NEAR(CubicOpenBasis(2.0, 0)(4), 1.0, 1e-15);
}

// A bicubic polynomial lies in the spline space of every patch and of the C1 blend, so the fit
// must reproduce it and its derivatives (up to float rounding) wherever the patches see only
// the polynomial: two patches (44 px) away from the image border, where padding begins.
TEST(FitBSplineSurfaceTest, ReproducesABicubicPolynomialExactly) {
  const int rows = 157, cols = 181, margin = 44;
  auto f = [](double u, double v) {
    const double x = u / 100.0, y = v / 100.0;
    return 0.9 + 0.02 * x - 0.01 * y + 0.03 * x * x - 0.02 * x * y + 0.015 * y * y +
           0.01 * x * x * x - 0.004 * x * x * y + 0.006 * x * y * y * y;
  };
  cv::Mat depth(rows, cols, CV_32F);
  for (int v = 0; v < rows; ++v)
    for (int u = 0; u < cols; ++u) depth.at<float>(v, u) = static_cast<float>(f(u, v));
  const PixelDerivatives d = FitBSplineSurface(depth, BSplineFitOptions{});
  double max_err = 0, max_fu = 0, max_fuu = 0, max_fuv = 0;
  for (int v = margin; v < rows - margin; ++v) {
    for (int u = margin; u < cols - margin; ++u) {
      const double x = u / 100.0, y = v / 100.0;
      const double fu =
          (0.02 + 0.06 * x - 0.02 * y + 0.03 * x * x - 0.008 * x * y + 0.006 * y * y * y) / 100.0;
      const double fuu = (0.06 + 0.06 * x - 0.008 * y) / 1e4;
      const double fuv = (-0.02 - 0.008 * x + 0.018 * y * y) / 1e4;
      max_err = std::max(max_err, std::abs(d.z.at<float>(v, u) - f(u, v)));
      max_fu = std::max(max_fu, std::abs(d.zu.at<float>(v, u) - fu));
      max_fuu = std::max(max_fuu, std::abs(d.zuu.at<float>(v, u) - fuu));
      max_fuv = std::max(max_fuv, std::abs(d.zuv.at<float>(v, u) - fuv));
    }
  }
  EXPECT_LT(max_err, 2e-6);  // [m]: float rounding of a ~1 m value
  EXPECT_LT(max_fu, 1e-7);   // [m/px]
  EXPECT_LT(max_fuu, 1e-8);  // [m/px^2] (the exact values are ~6e-6)
  EXPECT_LT(max_fuv, 1e-8);
}

// A plane is reproduced everywhere, up to the image border (odd-reflection padding).
TEST(FitBSplineSurfaceTest, ReproducesAPlaneUpToTheImageBorder) {
  cv::Mat depth(50, 70, CV_32F);
  for (int v = 0; v < 50; ++v)
    for (int u = 0; u < 70; ++u)
      depth.at<float>(v, u) = static_cast<float>(0.8 + 1e-3 * u - 2e-3 * v);
  const PixelDerivatives d = FitBSplineSurface(depth, BSplineFitOptions{});
  double e = 0;
  for (int v = 0; v < 50; ++v) {
    for (int u = 0; u < 70; ++u) {
      e = std::max({e, std::abs(d.z.at<float>(v, u) - depth.at<float>(v, u)) / 10.0,
                    std::abs(d.zu.at<float>(v, u) - 1e-3), std::abs(d.zv.at<float>(v, u) + 2e-3),
                    std::abs(double(d.zuu.at<float>(v, u))),
                    std::abs(double(d.zuv.at<float>(v, u)))});
    }
  }
  EXPECT_LT(e, 1e-6);
}

// The seam between adjacent patches: value and first derivatives agree from both sides (C1),
// checked for a smooth non-polynomial surface where each patch's own fit differs.
TEST(BSplineTilingTest, IsC1AcrossPatchBorders) {
  const int rows = 120, cols = 150;
  cv::Mat depth(rows, cols, CV_32F);
  for (int v = 0; v < rows; ++v)
    for (int u = 0; u < cols; ++u)
      depth.at<float>(v, u) =
          static_cast<float>(0.95 + 0.01 * std::sin(u / 9.0) * std::cos(v / 13.0));
  const BSplineTiling t = FitBSplineTiling(depth, 22, 7, /*c1=*/true);
  const BSplineTiling c0 = FitBSplineTiling(depth, 22, 7, /*c1=*/false);
  double jump_c1 = 0, jump_c0_fu = 0, jump_c1_value = 0;
  for (int pi = 1; pi < t.patches_u; ++pi) {  // vertical borders at u = origin + pi * s
    const double u = t.origin_u + pi * t.patch_size;
    for (int pj = 0; pj < t.patches_v; ++pj) {
      for (double dv : {0.0, 3.5, 11.0, 17.25}) {
        const double v = t.origin_v + pj * t.patch_size + dv;
        jump_c1_value = std::max(jump_c1_value, std::abs(t.Evaluate(u, v, 0, 0, pi - 1, pj) -
                                                         t.Evaluate(u, v, 0, 0, pi, pj)));
        for (auto [a, b] : {std::pair{1, 0}, std::pair{0, 1}})
          jump_c1 = std::max(jump_c1, std::abs(t.Evaluate(u, v, a, b, pi - 1, pj) -
                                               t.Evaluate(u, v, a, b, pi, pj)));
        jump_c0_fu = std::max(jump_c0_fu, std::abs(c0.Evaluate(u, v, 1, 0, pi - 1, pj) -
                                                   c0.Evaluate(u, v, 1, 0, pi, pj)));
      }
    }
  }
  for (int pj = 1; pj < t.patches_v; ++pj) {  // horizontal borders
    const double v = t.origin_v + pj * t.patch_size;
    for (int pi = 0; pi < t.patches_u; ++pi) {
      for (double du : {0.0, 5.0, 12.5, 21.0}) {
        const double u = t.origin_u + pi * t.patch_size + du;
        for (auto [a, b] : {std::pair{0, 0}, std::pair{1, 0}, std::pair{0, 1}})
          jump_c1 = std::max(jump_c1, std::abs(t.Evaluate(u, v, a, b, pi, pj - 1) -
                                               t.Evaluate(u, v, a, b, pi, pj)));
      }
    }
  }
  EXPECT_LT(jump_c1_value, 1e-12);
  EXPECT_LT(jump_c1, 1e-12);  // [m/px]: exact up to double rounding
  // Without the C1 step the slopes do jump: the test can tell the difference.
  EXPECT_GT(jump_c0_fu, 1e-6);
}

TEST(FitBSplineSurfaceTest, FitsASmoothRenderedSurfaceWithinTwoTenthsOfAMillimetre) {
  // A Gaussian bump (height 2 cm, sigma 3 cm) seen from 0.6 m, 0.66 mm per pixel.
  const CameraModel cam =
      CameraModel::LookAt(240, 200, 20 * 3.14159265358979 / 180, {0, 0, 0.6}, {0, 0, 0}, {0, 1, 0});
  auto h = [](double x, double y) {
    return 0.01 + 0.02 * std::exp(-(x * x + y * y) / (2 * 0.03 * 0.03));
  };
  testing::SyntheticOptions so;
  so.z_max = 0.031;
  const Frame f = testing::RenderHeightField(
      cam, h, [](double, double) { return true; }, so);
  const PixelDerivatives d = FitBSplineSurface(f.depth, BSplineFitOptions{});
  double max_err = 0;
  for (int v = 0; v < f.depth.rows; ++v)
    for (int u = 0; u < f.depth.cols; ++u)
      max_err = std::max(max_err, double(std::abs(d.z.at<float>(v, u) - f.depth.at<float>(v, u))));
  EXPECT_LT(max_err, 2e-4);  // [m]
  EXPECT_LT(max_err, 5e-5) << "informative: the fit is much better than required";
}

TEST(FitBSplineSurfaceTest, RejectsBadInput) {
  EXPECT_THROW(FitBSplineSurface(cv::Mat(), BSplineFitOptions{}), Error);
  EXPECT_THROW(FitBSplineSurface(cv::Mat::zeros(10, 10, CV_64F), BSplineFitOptions{}), Error);
  BSplineFitOptions bad;
  bad.patch_size = 2;
  std::string why;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_EQ(why, "BSplineFitOptions: patch_size must be in [4, 256] px");
  EXPECT_THROW(FitBSplineSurface(cv::Mat::zeros(10, 10, CV_32F), bad), Error);
  // Tiny images work (the border is replicated into full patches).
  const PixelDerivatives one =
      FitBSplineSurface(cv::Mat(1, 1, CV_32F, cv::Scalar(0.8)), BSplineFitOptions{});
  EXPECT_NEAR(one.z.at<float>(0, 0), 0.8f, 1e-6);
  EXPECT_NEAR(one.zuu.at<float>(0, 0), 0.0f, 1e-6);
}

}  // namespace
}  // namespace cb::perception
