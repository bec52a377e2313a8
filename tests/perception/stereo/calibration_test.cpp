// Triangulation (perception/stereo/calibration.h): known 3-D points projected with a known
// calibration, then triangulated back from the resulting disparity maps.
#include "perception/stereo/calibration.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <opencv2/calib3d.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "cell/error.h"

namespace cb::perception::stereo {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

StereoResult EmptyMatch(int w, int h) {
  StereoResult r;
  r.dx = cv::Mat(h, w, CV_32F, cv::Scalar(kNaN));
  r.dy = cv::Mat(h, w, CV_32F, cv::Scalar(kNaN));
  return r;
}

cv::Mat CvK(const Eigen::Matrix3d& K) {
  cv::Mat m(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m.at<double>(r, c) = K(r, c);
  return m;
}

TEST(StereoCalibrationTest, RectifiedDepthIsFocalTimesBaselineOverDisparity) {
  // Middlebury 2014 Motorcycle (quarter size): f = 994.978 px, B = 193.001 mm, doffs = 31.086
  cv::Mat d(1, 3, CV_32F);
  d.at<float>(0, 0) = 40.0f;
  d.at<float>(0, 1) = kNaN;
  d.at<float>(0, 2) = -40.0f;  // d + doffs < 0: no depth
  const cv::Mat z = DepthFromDisparity(d, 994.978, 0.193001, 31.086);
  EXPECT_NEAR(z.at<float>(0, 0), 994.978 * 0.193001 / 71.086, 1e-6);
  EXPECT_TRUE(std::isnan(z.at<float>(0, 1)));
  EXPECT_TRUE(std::isnan(z.at<float>(0, 2)));
}

TEST(StereoCalibrationTest, TriangulationOfARectifiedPairMatchesTheFormula) {
  const StereoCalibration c = StereoCalibration::Rectified(64, 48, 500.0, 31.5, 23.5, 0.12, 3.0);
  StereoResult m = EmptyMatch(64, 48);
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 64; ++x) {
      m.dx.at<float>(y, x) = 10.0f + 0.25f * x;
      m.dy.at<float>(y, x) = 0.0f;
    }
  cv::Mat points;
  const cv::Mat z = Triangulate(m, c, &points);
  const cv::Mat expected = DepthFromDisparity(m.dx, 500.0, 0.12, 3.0);
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 64; ++x) {
      ASSERT_NEAR(z.at<float>(y, x), expected.at<float>(y, x), 1e-5) << x << "," << y;
      const cv::Vec3f p = points.at<cv::Vec3f>(y, x);
      EXPECT_NEAR(p[0], (x - 31.5) / 500.0 * p[2], 1e-5);
      EXPECT_NEAR(p[1], (y - 23.5) / 500.0 * p[2], 1e-5);
    }
}

TEST(StereoCalibrationTest, RoundTripThroughAGeneralCalibrationWithDistortion) {
  StereoCalibration c;
  c.width = 320;
  c.height = 240;
  c.K_left << 400, 0, 161, 0, 402, 118, 0, 0, 1;
  c.K_right << 410, 0, 158, 0, 409, 123, 0, 0, 1;
  c.dist_left = {-0.12, 0.03, 0.001, -0.0005, 0};
  c.dist_right = {-0.1, 0.02, -0.001, 0.0007, 0};
  c.R = Eigen::AngleAxisd(0.06, Eigen::Vector3d(0.1, 1, 0.05).normalized()).toRotationMatrix();
  c.T = Eigen::Vector3d(-0.2, 0.004, 0.01);
  // points: the ray of each left pixel (distortion removed) at a known depth
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> depth(0.6, 2.5);
  StereoResult m = EmptyMatch(c.width, c.height);
  cv::Mat truth(c.height, c.width, CV_64F, cv::Scalar(0));
  int n = 0;
  for (int y = 10; y < 230; y += 7)
    for (int x = 10; x < 310; x += 7) {
      std::vector<cv::Point2d> px{cv::Point2d(x, y)}, ray;
      cv::undistortPoints(px, ray, CvK(c.K_left), cv::Mat(1, 5, CV_64F, c.dist_left.data()));
      const double z = depth(rng);
      const Eigen::Vector3d X(ray[0].x * z, ray[0].y * z, z);
      const Eigen::Vector3d Xr = c.R * X + c.T;
      std::vector<cv::Point3d> obj{cv::Point3d(Xr.x(), Xr.y(), Xr.z())};
      std::vector<cv::Point2d> img;
      cv::projectPoints(obj, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), CvK(c.K_right),
                        cv::Mat(1, 5, CV_64F, c.dist_right.data()), img);
      m.dx.at<float>(y, x) = static_cast<float>(x - img[0].x);
      m.dy.at<float>(y, x) = static_cast<float>(y - img[0].y);
      truth.at<double>(y, x) = z;
      ++n;
    }
  const cv::Mat z = Triangulate(m, c);
  int checked = 0;
  for (int y = 0; y < c.height; ++y)
    for (int x = 0; x < c.width; ++x) {
      const double t = truth.at<double>(y, x);
      if (t == 0) {
        EXPECT_TRUE(std::isnan(z.at<float>(y, x)));
        continue;
      }
      // float disparities (~1e-5 px) and undistortion's iterations bound the error
      EXPECT_NEAR(z.at<float>(y, x), t, 2e-4 * t * t) << x << "," << y;
      ++checked;
    }
  EXPECT_EQ(checked, n);
}

TEST(StereoCalibrationTest, BadCalibrationIsAnError) {
  auto message = [](auto&& f) {
    try {
      f();
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const StereoCalibration c = StereoCalibration::Rectified(64, 48, 500.0, 31.5, 23.5, 0.12, 0);
  EXPECT_EQ(message([&] { Triangulate(EmptyMatch(32, 24), c); }),
            "stereo: the calibration's image size 64x48 does not match the disparity map's "
            "32x24");
  StereoCalibration bad = c;
  bad.R(0, 0) = 2;
  EXPECT_EQ(message([&] { Triangulate(EmptyMatch(64, 48), bad); }),
            "stereo: invalid calibration: R is not a rotation");
  bad = c;
  bad.T.setZero();
  EXPECT_EQ(message([&] { Triangulate(EmptyMatch(64, 48), bad); }),
            "stereo: invalid calibration: T must be finite and non-zero (baseline)");
  bad = c;
  bad.K_left(0, 0) = std::nan("");
  std::string why;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_EQ(why, "K_left is not a finite camera matrix with f > 0");
}

}  // namespace
}  // namespace cb::perception::stereo
