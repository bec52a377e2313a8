// The cloth mask from depth alone (perception/segment/table_mask.h) on synthetic maps: a table
// plane at a known distance and tilt with a box of known footprint on it, noise-free and with
// Gaussian noise of a known sigma; maps without depth or without a plane give !ok, no crash.

#include "perception/segment/table_mask.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "cell/error.h"
#include "cell/io/depth_png.h"
#include <iostream>
#include <opencv2/imgcodecs.hpp>

namespace cb::perception {
namespace {

constexpr double kPi = 3.14159265358979323846;

CameraModel Cam() {
  CameraModel c;  // 640 x 480, fx 570.3
  return c;
}

// A table tilted by `tilt` about the camera x axis, its centre `z0` ahead; a box of `height`
// stands on it over the pixel rectangle `box` (its top parallel to the table). Returns the depth
// and, in *truth, the box's footprint.
cv::Mat TableWithBox(double z0, double tilt, const cv::Rect& box, double height, cv::Mat* truth) {
  const CameraModel c = Cam();
  const Eigen::Vector3d n(0, std::sin(tilt), -std::cos(tilt));  // towards the camera
  cv::Mat d(c.height, c.width, CV_32F);
  *truth = cv::Mat::zeros(c.height, c.width, CV_8U);
  for (int v = 0; v < c.height; ++v)
    for (int u = 0; u < c.width; ++u) {
      const Eigen::Vector3d r((u - c.cx) / c.fx, (v - c.cy) / c.fy, 1.0);
      const bool on_box = box.contains({u, v});
      // plane n . p + offset = h: offset = -n . (0, 0, z0), so s = (h - offset) / n . r
      const double offset = -n.dot(Eigen::Vector3d(0, 0, z0));
      const double h = on_box ? height : 0.0;
      d.at<float>(v, u) = static_cast<float>((h - offset) / n.dot(r));
      if (on_box) truth->at<uint8_t>(v, u) = 255;
    }
  return d;
}

double IoU(const cv::Mat& a, const cv::Mat& b) {
  const double i = cv::countNonZero(a & b), u = cv::countNonZero(a | b);
  return u > 0 ? i / u : 0;
}

TEST(TableMask, NoiseFreeBoxOnTiltedTables) {
  for (double z0 : {0.8, 1.2})
    for (double tilt_deg : {0.0, 25.0}) {
      cv::Mat truth;
      const cv::Mat d = TableWithBox(z0, tilt_deg * kPi / 180, {200, 150, 180, 140}, 0.02, &truth);
      const TableMask m = SegmentClothFromDepth(d, Cam(), DepthNoise{});
      ASSERT_TRUE(m.ok) << m.reason;
      EXPECT_GT(IoU(m.mask, truth), 0.95) << z0 << " " << tilt_deg;
      // the table plane's normal is the true one
      EXPECT_NEAR(m.plane.normal.dot(Eigen::Vector3d(0, std::sin(tilt_deg * kPi / 180),
                                                     -std::cos(tilt_deg * kPi / 180))),
                  1.0, 1e-6);
      EXPECT_LT(m.table_rms, 1e-4);
    }
}

// Gaussian noise of the Kinect model's total sigma at each depth: the mask still matches.
TEST(TableMask, NoisyBoxWithTheKinectModel) {
  const DepthNoise noise = DepthNoise::Kinect(570.3);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0, 1);
  cv::Mat truth;
  cv::Mat d = TableWithBox(1.0, 20 * kPi / 180, {220, 160, 160, 120}, 0.03, &truth);
  for (int v = 0; v < d.rows; ++v)
    for (int u = 0; u < d.cols; ++u) {
      float& z = d.at<float>(v, u);
      z += static_cast<float>(noise.TotalSigma(z) * g(rng));
    }
  const TableMask m = SegmentClothFromDepth(d, Cam(), noise);
  ASSERT_TRUE(m.ok) << m.reason;
  EXPECT_GT(IoU(m.mask, truth), 0.95);
  // and the same map treated as noise-free gives specks everywhere the open cannot hide
  const TableMask naive = SegmentClothFromDepth(d, Cam(), DepthNoise{});
  ASSERT_TRUE(naive.ok);
  EXPECT_LT(IoU(naive.mask, truth), IoU(m.mask, truth));
}

TEST(TableMask, NoDepthOrNoPlaneIsFlaggedNotCrashed) {
  const cv::Mat nan(480, 640, CV_32F, cv::Scalar(std::nanf("")));
  TableMask m = SegmentClothFromDepth(nan, Cam(), DepthNoise::Kinect(570.3));
  EXPECT_FALSE(m.ok);
  EXPECT_NE(m.reason.find("no depth"), std::string::npos) << m.reason;
  EXPECT_EQ(cv::countNonZero(m.mask), 0);
  // depth uniformly random in 0.5-3 m: no plane holds a fifth of it
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(0.5, 3.0);
  cv::Mat clutter(480, 640, CV_32F);
  for (int v = 0; v < 480; ++v)
    for (int x = 0; x < 640; ++x) clutter.at<float>(v, x) = static_cast<float>(u(rng));
  m = SegmentClothFromDepth(clutter, Cam(), DepthNoise::Kinect(570.3));
  EXPECT_FALSE(m.ok);
  EXPECT_NE(m.reason.find("no table plane"), std::string::npos) << m.reason;
  EXPECT_EQ(cv::countNonZero(m.mask), 0);
  // malformed input throws
  EXPECT_THROW(SegmentClothFromDepth(cv::Mat(10, 10, CV_32F), Cam(), {}), Error);
  EXPECT_THROW(SegmentClothFromDepth(cv::Mat(480, 640, CV_8U), Cam(), {}), Error);
}

TEST(TableMask, DeterministicFromTheSeed) {
  cv::Mat truth;
  cv::Mat d = TableWithBox(1.0, 0.2, {200, 150, 100, 100}, 0.02, &truth);
  const TableMask a = SegmentClothFromDepth(d, Cam(), DepthNoise::Kinect(570.3));
  const TableMask b = SegmentClothFromDepth(d, Cam(), DepthNoise::Kinect(570.3));
  EXPECT_EQ(cv::countNonZero(a.mask != b.mask), 0);
  EXPECT_EQ(a.plane.offset, b.plane.offset);
}

// The three real CTU Kinect maps (garments spread on a table, camera looking down; fx 570.3
// assumed, see the data README): a table is found, and the garment fills a plausible part of
// the view. Pictures in the temp folder for inspection (docs/sensors.md shows the counts).
TEST(TableMask, RealKinectMapsFindTheTableAndAGarment) {
  for (const char* name : {"cloD00023.png", "cloD01158.png", "cloD02321.png"}) {
    const cv::Mat d =
        io::ReadDepthPng16(std::string(CB_SHARED_DIR) + "/data/ctu-spread-garments/" + name);
    const TableMask m = SegmentClothFromDepth(d, Cam(), DepthNoise::Kinect(570.3));
    ASSERT_TRUE(m.ok) << name << ": " << m.reason;
    const int cloth = cv::countNonZero(m.mask);
    std::cout << name << ": table rms " << m.table_rms * 1e3 << " mm, cloth " << cloth << " px ("
              << 100.0 * cloth / m.depth_pixels << " % of the pixels with depth)\n";
    cv::imwrite((std::filesystem::temp_directory_path() / (std::string("cb_mask_") + name)).string(),
                m.mask);
    EXPECT_GT(cloth, m.depth_pixels / 20) << name;
    EXPECT_LT(cloth, m.depth_pixels / 2) << name;
    EXPECT_LT(m.table_rms, 2 * DepthNoise::Kinect(570.3).TotalSigma(1.3)) << name;
  }
}

}  // namespace
}  // namespace cb::perception
