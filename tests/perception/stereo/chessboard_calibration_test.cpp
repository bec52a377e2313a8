// Stereo calibration from chessboards (perception/stereo/chessboard_calibration.h): a synthetic
// head of known intrinsics and pose recovered from projected boards; OpenCV's 13 sample pairs
// (Debian opencv-doc) calibrated with a small reprojection error; the file round trip.
#include "perception/stereo/chessboard_calibration.h"

#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "cell/error.h"

namespace cb::perception::stereo {
namespace {

namespace fs = std::filesystem;

// Board corners as ChessboardOptions orders them, seen by a camera at (rvec, tvec).
std::vector<cv::Point2f> Project(const ChessboardOptions& o, const cv::Mat& K,
                                 const cv::Vec3d& rvec, const cv::Vec3d& tvec) {
  std::vector<cv::Point3f> board;
  for (int r = 0; r < o.inner_corners.height; ++r)
    for (int c = 0; c < o.inner_corners.width; ++c)
      board.emplace_back(static_cast<float>(c * o.square), static_cast<float>(r * o.square), 0.f);
  std::vector<cv::Point2f> px;
  cv::projectPoints(board, rvec, tvec, K, cv::Mat(), px);
  return px;
}

TEST(StereoChessboardTest, RecoversAKnownHeadFromProjectedBoards) {
  const ChessboardOptions o;  // 9 x 6, 25 mm
  const cv::Mat K = (cv::Mat_<double>(3, 3) << 800, 0, 320, 0, 810, 240, 0, 0, 1);
  // right camera: X_r = R X_l + T, 0.12 m to the right, turned 3 degrees inwards
  const cv::Vec3d r_lr(0.0, -0.0524, 0.01), T(-0.12, 0.003, 0.002);
  cv::Mat R;
  cv::Rodrigues(r_lr, R);
  std::vector<CornerPair> pairs;
  for (int v = 0; v < 8; ++v) {
    const cv::Vec3d rv(0.3 * std::sin(v), 0.3 * std::cos(1.7 * v), 0.1 * v);
    const cv::Vec3d tv(-0.1 + 0.02 * v, -0.06 + 0.01 * (v % 3), 0.7 + 0.05 * v);
    // the board in the right camera: R (R_b X + t_b) + T
    cv::Mat Rb;
    cv::Rodrigues(rv, Rb);
    cv::Mat Rr = R * Rb, rr;
    cv::Rodrigues(Rr, rr);
    const cv::Mat tr = R * cv::Mat(tv) + cv::Mat(T);
    CornerPair p;
    p.name = "view " + std::to_string(v);
    p.left = Project(o, K, rv, tv);
    p.right = Project(o, K, cv::Vec3d(rr), cv::Vec3d(tr));
    pairs.push_back(p);
  }
  const StereoCalibrationResult r = CalibrateStereo(pairs, cv::Size(640, 480), o);
  EXPECT_LT(r.rms_px, 0.01);
  EXPECT_EQ(r.pairs_used, 8);
  EXPECT_NEAR(r.calibration.K_left(0, 0), 800, 1.0);
  EXPECT_NEAR(r.calibration.K_left(1, 1), 810, 1.0);
  EXPECT_NEAR(r.calibration.K_right(0, 2), 320, 1.0);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(r.calibration.T(i), T[i], 5e-4) << i;  // 0.5 mm
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) EXPECT_NEAR(r.calibration.R(a, b), R.at<double>(a, b), 1e-3);
}

TEST(StereoChessboardTest, TooFewOrWrongSizedPairsAreRefused) {
  const ChessboardOptions o;
  CornerPair p{"pair 1", std::vector<cv::Point2f>(54), std::vector<cv::Point2f>(54)};
  try {
    CalibrateStereo({p, p}, cv::Size(640, 480), o);
    FAIL() << "two pairs accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("at least 3"), std::string::npos) << e.what();
  }
  CornerPair q{"pair 2", std::vector<cv::Point2f>(40), std::vector<cv::Point2f>(54)};
  try {
    CalibrateStereo({p, q, p}, cv::Size(640, 480), o);
    FAIL() << "a pair with 40 corners accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("pair 2: 40 and 54 corners"), std::string::npos)
        << e.what();
  }
}

const std::string kSamples = "/usr/share/doc/opencv-doc/examples/data/";

std::vector<std::string> Samples(const char* side) {
  std::vector<std::string> f;
  for (int i : {1, 2, 3, 4, 5, 6, 7, 8, 9, 11, 12, 13, 14}) {
    char name[32];
    std::snprintf(name, sizeof name, "%s%02d.jpg", side, i);
    f.push_back(kSamples + name);
  }
  return f;
}

TEST(StereoChessboardTest, OpenCvSamplePairsCalibrateWithSubPixelError) {
  if (!fs::exists(kSamples + "left01.jpg")) GTEST_SKIP() << "opencv-doc is not installed";
  const StereoCalibrationResult r =
      CalibrateStereoFromFiles(Samples("left"), Samples("right"), ChessboardOptions{});
  EXPECT_GE(r.pairs_used, 10);
  EXPECT_LT(r.rms_px, 1.0);
  EXPECT_LT(r.rms_left_px, 0.5);
  EXPECT_LT(r.rms_right_px, 0.5);
  // the right camera is to the right of the left one: X_r = R X_l + T has T.x < 0
  EXPECT_LT(r.calibration.T.x(), 0);
  EXPECT_GT(std::abs(r.calibration.T.x()), 5 * std::abs(r.calibration.T.y()));
}

TEST(StereoChessboardTest, FileRoundTripAndBadFiles) {
  StereoCalibrationResult r;
  r.calibration = StereoCalibration::Rectified(640, 480, 570, 320, 240, 0.1, 0);
  r.calibration.dist_left = {0.1, -0.01, 0.001, 0.002, 0.0};
  r.rms_px = 0.3;
  const fs::path dir = fs::temp_directory_path() / "cb_stereo_calib_test";
  fs::create_directories(dir);
  const std::string path = (dir / "head.yaml").string();
  SaveStereoCalibration(path, r);
  const StereoCalibration c = LoadStereoCalibration(path);
  EXPECT_EQ(c.width, 640);
  EXPECT_EQ(c.K_left, r.calibration.K_left);
  EXPECT_EQ(c.dist_left, r.calibration.dist_left);
  EXPECT_EQ(c.T, r.calibration.T);
  EXPECT_EQ(c.R, r.calibration.R);

  const std::string other = (dir / "other.yaml").string();
  std::ofstream(other) << "%YAML:1.0\n---\nimage_width: 640\n";
  EXPECT_THROW(LoadStereoCalibration(other), Error);
  std::ofstream(other) << "not yaml at all: [";
  EXPECT_THROW(LoadStereoCalibration(other), Error);
  EXPECT_THROW(LoadStereoCalibration((dir / "missing.yaml").string()), Error);
  EXPECT_THROW(CalibrateStereoFromFiles({(dir / "missing.png").string()},
                                        {(dir / "missing.png").string()}, ChessboardOptions{}),
               Error);
  EXPECT_THROW(CalibrateStereoFromFiles({"a", "b"}, {"c"}, ChessboardOptions{}), Error);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace cb::perception::stereo
