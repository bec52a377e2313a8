// The stereo head's camera path against libgphoto2's Directory Browse driver (disk: ports),
// with the camera double writing the pairs (docs/hardware.md, "Cameras"): files are found,
// downloaded byte for byte and decoded; a camera that never delivers, delivers only one of the
// pair or a file that is not an image is a clear error naming the camera; a textured plane at
// a known distance comes back at that distance, a pair without texture is refused.

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>

#include <unistd.h>

#include "cell/error.h"
#include "hardware/camera/camera_double.h"
#include "hardware/camera/gphoto_camera.h"
#include "hardware/camera/stereo_head.h"
#include "perception/stereo/stereo_frame.h"

namespace cb::hardware::camera {
namespace {

using std::chrono::milliseconds;
namespace fs = std::filesystem;
namespace st = perception::stereo;

fs::path TempDir(const std::string& name) {
  fs::path p = fs::temp_directory_path() /
               ("cb_camera_test_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

// Smoothed noise: texture the matcher can lock on to, the same for a seed.
cv::Mat Texture(int w, int h, unsigned seed) {
  cv::Mat t(h, w, CV_8U);
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> u(0, 255);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) t.at<uint8_t>(y, x) = static_cast<uint8_t>(u(rng));
  cv::GaussianBlur(t, t, cv::Size(0, 0), 1.2);
  cv::normalize(t, t, 0, 255, cv::NORM_MINMAX);
  return t;
}

// A rectified pair of a fronto-parallel plane at disparity d: the left pixel x sees what the
// right camera sees at x - d.
void PlanePair(int w, int h, int d, cv::Mat* left, cv::Mat* right) {
  const cv::Mat wide = Texture(w + d, h, 7);
  *left = wide(cv::Rect(0, 0, w, h)).clone();
  *right = wide(cv::Rect(d, 0, w, h)).clone();
}

TEST(GphotoCamera, FindsDownloadsAndTimesOutOnADiskPort) {
  const fs::path dir = TempDir("single");
  std::ofstream(dir / "old.jpg") << "old";
  GphotoCamera camera(CameraSelector{"disk:" + dir.string(), "", ""}, "left");
  EXPECT_FALSE(camera.CanTrigger());  // Directory Browse lists and downloads only
  EXPECT_NE(camera.name().find("Directory Browse"), std::string::npos);
  camera.Trigger();
  EXPECT_FALSE(camera.WaitForNewFile(milliseconds(60)).has_value());  // old.jpg is not new
  std::ofstream(dir / "new.jpg", std::ios::binary) << std::string("\x01\x02\x03", 3);
  const auto file = camera.WaitForNewFile(milliseconds(2000));
  ASSERT_TRUE(file.has_value());
  EXPECT_EQ(file->name, "new.jpg");
  EXPECT_EQ(camera.Download(*file), (std::vector<uint8_t>{1, 2, 3}));
  camera.Delete(*file);
  EXPECT_FALSE(fs::exists(dir / "new.jpg"));
}

TEST(GphotoCamera, BadSelectorsAreClearErrors) {
  EXPECT_THROW(GphotoCamera(CameraSelector{"disk:/tmp", "123", ""}, "left"), Error);
  EXPECT_THROW(GphotoCamera(CameraSelector{"", "", ""}, "left"), Error);
  try {
    GphotoCamera camera(CameraSelector{"", "NO-SUCH-SERIAL", ""}, "right");
    FAIL() << "a serial number no camera has was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("right camera (serial NO-SUCH-SERIAL)"),
              std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no detected camera"), std::string::npos);
  }
  try {
    GphotoCamera camera(CameraSelector{"disk:/nonexistent/cb_folder", "", ""}, "left");
    camera.ListFiles();
    FAIL() << "a folder that does not exist was listed";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("disk:/nonexistent/cb_folder"), std::string::npos)
        << e.what();
  }
}

TEST(StereoCapture, DeliversBothImagesOfThePair) {
  CameraDouble cameras(TempDir("pair"));
  StereoCapture capture(CameraSelector{cameras.left_port(), "", ""},
                        CameraSelector{cameras.right_port(), "", ""}, milliseconds(3000), true);
  cv::Mat l, r;
  PlanePair(64, 48, 5, &l, &r);
  cameras.Deliver(l, r, milliseconds(30));
  const ImagePair pair = capture.Capture();
  EXPECT_EQ(cv::norm(pair.left, l, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(pair.right, r, cv::NORM_INF), 0);
  EXPECT_EQ(pair.left_file.name, "IMG_00001.png");
  // a second capture finds the second pair, not the first again (and the first was deleted)
  cameras.Deliver(r, l, milliseconds(10));
  const ImagePair second = capture.Capture();
  EXPECT_EQ(second.left_file.name, "IMG_00002.png");
  EXPECT_EQ(cv::norm(second.left, r, cv::NORM_INF), 0);
}

std::string CaptureError(CameraFault fault) {
  CameraDouble cameras(TempDir("fault"));
  StereoCapture capture(CameraSelector{cameras.left_port(), "", ""},
                        CameraSelector{cameras.right_port(), "", ""}, milliseconds(300), false);
  cv::Mat l, r;
  PlanePair(32, 24, 2, &l, &r);
  cameras.Deliver(l, r, milliseconds(40), fault);  // after the trigger, as a camera would
  try {
    capture.Capture();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(StereoCapture, ACameraThatDoesNotDeliverIsNamed) {
  const std::string only_left = CaptureError(CameraFault::kOnlyLeft);
  EXPECT_NE(only_left.find("right camera"), std::string::npos) << only_left;
  EXPECT_NE(only_left.find("delivered no file within 0.3 s"), std::string::npos) << only_left;
  EXPECT_NE(only_left.find("the left one delivered /IMG_00001.png"), std::string::npos)
      << only_left;
  const std::string only_right = CaptureError(CameraFault::kOnlyRight);
  EXPECT_NE(only_right.find("left camera"), std::string::npos) << only_right;
  EXPECT_NE(only_right.find("the right one delivered"), std::string::npos) << only_right;
  const std::string none = CaptureError(CameraFault::kNeverDelivers);
  EXPECT_NE(none.find("left camera"), std::string::npos) << none;
  EXPECT_NE(none.find("nothing either"), std::string::npos) << none;
  const std::string corrupt = CaptureError(CameraFault::kCorruptLeft);
  EXPECT_NE(corrupt.find("is not an image"), std::string::npos) << corrupt;
}

st::StereoCalibration Rectified(int w, int h, double f, double baseline) {
  return st::StereoCalibration::Rectified(w, h, f, (w - 1) / 2.0, (h - 1) / 2.0, baseline, 0.0);
}

TEST(StereoFrame, DisparityRangeOfARectifiedPairIsFBOverZ) {
  const st::StereoCalibration c = Rectified(640, 480, 800.0, 0.1);
  const st::DisparityRange r = st::DisparityRangeFor(c, 0.8, 2.0);
  EXPECT_EQ(r.min_dx, 40);   // 800 * 0.1 / 2.0
  EXPECT_EQ(r.max_dx, 100);  // 800 * 0.1 / 0.8
  EXPECT_EQ(r.max_dy, 0);
}

TEST(StereoHeadSensor, ATexturedPlaneComesBackAtItsDistance) {
  const int w = 160, h = 120, d = 16;
  const double f = 200.0, baseline = 0.08;  // Z = f B / d = 1.0 m
  CameraDouble cameras(TempDir("head"));
  StereoHeadOptions o;
  o.left = {cameras.left_port(), "", ""};
  o.right = {cameras.right_port(), "", ""};
  o.timeout = milliseconds(3000);
  o.calibration = Rectified(w, h, f, baseline);
  o.stereo.z_min = 0.6;
  o.stereo.z_max = 1.6;
  StereoHeadSensor head(o);
  cv::Mat l, r;
  PlanePair(w, h, d, &l, &r);
  cameras.Deliver(l, r, milliseconds(20));
  const Frame frame = head.Capture();
  EXPECT_EQ(frame.depth.cols, w);
  EXPECT_TRUE(frame.mask.empty());  // a real head has no simulator mask
  std::vector<float> z;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (std::isfinite(frame.depth.at<float>(y, x))) z.push_back(frame.depth.at<float>(y, x));
  ASSERT_GT(z.size(), static_cast<size_t>(0.5 * w * h));
  std::nth_element(z.begin(), z.begin() + z.size() / 2, z.end());
  EXPECT_NEAR(z[z.size() / 2], f * baseline / d, 0.005);
  // the frame's noise model: sigma_Z = Z^2 sigma_d / (f B) at 1 m
  EXPECT_NEAR(frame.noise.TotalSigma(1.0), o.stereo.disparity_sigma / (f * baseline), 1e-9);

  // a pair without texture has no depth: refused with both file names, not an empty map
  const cv::Mat grey(h, w, CV_8U, cv::Scalar(128));
  cameras.Deliver(grey, grey, milliseconds(0));
  try {
    head.Capture();
    FAIL() << "a textureless pair gave a frame";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/IMG_00002.png and /IMG_00002.png"),
              std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("pixels have depth"), std::string::npos) << e.what();
  }
}

TEST(StereoFrame, ImagesThatDoNotFitTheCalibrationAreRefused) {
  cv::Mat l, r;
  PlanePair(64, 48, 4, &l, &r);
  const st::StereoCalibration c = Rectified(640, 480, 500.0, 0.1);
  EXPECT_THROW(st::DepthFrameFromPair(l, r, c, Eigen::Isometry3d::Identity()), Error);
  EXPECT_THROW(st::DepthFrameFromPair(l, r(cv::Rect(0, 0, 60, 48)), Rectified(64, 48, 50, 0.1),
                                      Eigen::Isometry3d::Identity()),
               Error);
}

}  // namespace
}  // namespace cb::hardware::camera
