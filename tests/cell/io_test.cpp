#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "cell/error.h"
#include "cell/io/camera_yaml.h"
#include "cell/io/depth_png.h"
#include "cell/io/frame_io.h"
#include "cell/io/ply.h"

namespace cb::io {
namespace {

namespace fs = std::filesystem;

class IoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("cb_io_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
            "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

Frame MakeFrame() {
  Frame f;
  f.camera = CameraModel::DefaultOverhead(64, 48);
  f.depth = cv::Mat(48, 64, CV_32F, cv::Scalar(0.9876f));
  f.depth.at<float>(3, 5) = std::numeric_limits<float>::quiet_NaN();
  f.mask = cv::Mat::zeros(48, 64, CV_8U);
  f.mask(cv::Rect(10, 10, 20, 15)).setTo(255);
  return f;
}

TEST_F(IoTest, DepthPngRoundTripIsMillimetreExactAndKeepsHoles) {
  const Frame f = MakeFrame();
  WriteDepthPng16(Path("d.png"), f.depth);
  const cv::Mat back = ReadDepthPng16(Path("d.png"));
  ASSERT_EQ(back.size(), f.depth.size());
  EXPECT_TRUE(std::isnan(back.at<float>(3, 5)));
  EXPECT_FLOAT_EQ(back.at<float>(0, 0), 0.988f);  // rounded to the millimetre
}

TEST_F(IoTest, CameraYamlRoundTrip) {
  CameraModel cam = CameraModel::LookAt(800, 600, 1.0, {0.1, -0.2, 1.1}, {0, 0, 0}, {0, 1, 0});
  cam.dist = {0.1, -0.01, 0.001, 0.002, 0.0};
  WriteCameraYaml(Path("cam.yaml"), cam);
  const CameraModel back = ReadCameraYaml(Path("cam.yaml"));
  EXPECT_EQ(back.width, 800);
  EXPECT_EQ(back.height, 600);
  EXPECT_DOUBLE_EQ(back.fx, cam.fx);
  EXPECT_DOUBLE_EQ(back.cy, cam.cy);
  EXPECT_DOUBLE_EQ(back.dist[1], -0.01);
  EXPECT_TRUE(back.world_T_camera.isApprox(cam.world_T_camera, 1e-12));
}

TEST_F(IoTest, CameraYamlMissingFieldIsNamed) {
  std::ofstream(Path("bad.yaml")) << "%YAML:1.0\n---\nwidth: 640\nheight: 480\n";
  try {
    ReadCameraYaml(Path("bad.yaml"));
    FAIL() << "expected cb::Error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), Path("bad.yaml") + ": missing field 'K'");
  }
}

// Inputs found by fuzz/camera_yaml_fuzz.cpp (docs/fuzzing.md) on which the OpenCV FileStorage
// parser asked for tens of GB (a bad `cols`), threw std::length_error, or never returned.
TEST_F(IoTest, CameraYamlFuzzFindingsAreErrors) {
  const std::string good = R"(%YAML:1.0
---
width: 640
height: 480
K: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 554.25, 0., 319.5, 0., 554.25, 239.5, 0., 0., 1. ]
)";
  auto error_of = [&](const std::string& name, const std::string& text) {
    std::ofstream(Path(name), std::ios::binary) << text;
    try {
      ReadCameraYaml(Path(name));
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(error_of("good.yaml", good), "(no error)");
  std::string cols = good;
  cols.replace(cols.find("cols: 3"), 7, "cols: )");
  EXPECT_EQ(error_of("cols.yaml", cols),
            Path("cols.yaml") + ": field 'K': 'rows' and 'cols' must be integers");
  std::string big = good;
  big.replace(big.find("cols: 3"), 7, "cols: 300000000");
  EXPECT_EQ(error_of("big.yaml", big),
            Path("big.yaml") + ": field 'K' must have 9 elements (3x3), got 9");
  // the std::length_error input, as found
  const std::string length_error =
      "%YAML:1.0\n---\nwdtih: 604\nheight: 480\nK: !!openc-matrix\n   ro w:s36\n   cols: 3\n"
      "   dt: d\n   data: [ 5.2712812921102039e+02, 0., 3.1950000000000000e+02, 0.,\n"
      "       0.5425625842204079e+02, 2.3950000080000000e+02, 0., 0., 1. ]\nD: !!opencv-matrix\n"
      "   rows: 1\n   cols: 5\n   : tdd\n   data: [ 0., 0., 0.,.0 , 0. ]\n"
      "wo'ld_T_camera: !!opencv-matrix\n   rows: 4\n   cols: 4\n   dt: d\n"
      "   data: [ 1., 0., 0., 0., 0., -1.,  5.,\n       1. ]\n";
  EXPECT_EQ(error_of("length.yaml", length_error),
            Path("length.yaml") +
                ": not an OpenCV FileStorage YAML file: line 7: illegal map value");
  // the smallest input found on which cv::FileStorage loops forever
  EXPECT_EQ(error_of("loop.yaml", "%YAML:1.0\n a: 3\n!---\n"),
            Path("loop.yaml") + ": missing field 'width'");
}

// The input of fuzz/depth_png_fuzz.cpp (docs/fuzzing.md) that cv::imread handed to its DICOM
// decoder ("DICM" at byte 128), which failed an assertion and aborted the process.
TEST_F(IoTest, NonPngBytesAreRefusedBeforeDecoding) {
  const std::string dicom(
      "\x89\x50\x4e\xb3\xb3\xb3\xb3\xb3\xb3\xb3\xb3\xb3\xb3\xb3\xb3\xb3"
      "\xb3\xb3\xb3\xb3\xb3\xb3\xb3\xb3\xb3\xb3\xb3\xb3\xb3\xb3\xb3\xb3"
      "\xb3\xb3\xb3\xb3\xb3\xb3\xb3\x47\x0d\x0a\x1a\x0a\x00\x00\x00\x0d"
      "\x49\x48\x44\x52\x00\x00\x00\x28\x00\x00\x00\x1e\x10\x00\x00\x00"
      "\x00\x2b\x26\xdf\x42\x00\x00\x02\x92\x49\x44\x41\x54\x48\x0d\x4d"
      "\xc1\xa1\x8e\x5d\xd7\x19\x80\xd1\x75\x34\xdf\x96\xcf\x95\x5d\x35"
      "\x52\x5f\x2e\xac\xdc\xb0\x2c\xc0\x8f\x50\x18\x10\x50\x50\x50\x10"
      "\x50\x12\x50\x98\xa7\xaa\xe4\xb1\xce\x6f\xa9\xb3\x7b\x74\x35\x59"
      "\x44\x49\x43\x4d\xeb\x0f\x83",
      135);
  std::ofstream(Path("dicom.png"), std::ios::binary) << dicom;
  for (const auto& read : {ReadDepthPng16, ReadMaskPng}) {
    try {
      read(Path("dicom.png"));
      FAIL() << "expected cb::Error";
    } catch (const Error& e) {
      EXPECT_EQ(std::string(e.what()), Path("dicom.png") + ": not a PNG file (no PNG signature)");
    }
  }
}

TEST_F(IoTest, MissingFileIsNamed) {
  EXPECT_THROW(
      {
        try {
          ReadDepthPng16(Path("nope.png"));
        } catch (const Error& e) {
          EXPECT_EQ(std::string(e.what()), Path("nope.png") + ": no such file");
          throw;
        }
      },
      Error);
}

TEST_F(IoTest, EightBitImageIsNotADepthMap) {
  cv::imwrite(Path("rgb.png"), cv::Mat(4, 4, CV_8UC3, cv::Scalar(1, 2, 3)));
  EXPECT_THROW(ReadDepthPng16(Path("rgb.png")), Error);
}

TEST_F(IoTest, FrameDirRoundTripAndSizeMismatch) {
  const Frame f = MakeFrame();
  SaveFrame(dir_.string(), f);
  const Frame back = LoadFrameDir(dir_.string());
  EXPECT_EQ(back.depth.size(), f.depth.size());
  EXPECT_EQ(cv::countNonZero(back.mask), 20 * 15);
  // A camera file that disagrees with the depth map's size is an error naming both files.
  CameraModel other = f.camera;
  other.width = 32;
  WriteCameraYaml(Path("other.yaml"), other);
  try {
    LoadFrame(Path("depth.png"), Path("other.yaml"));
    FAIL() << "expected cb::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("depth is 64x48 but camera file"), std::string::npos)
        << e.what();
  }
}

TEST_F(IoTest, PlyRoundTripAndTruncation) {
  Frame f = MakeFrame();
  f.rgb = cv::Mat(48, 64, CV_8UC3, cv::Scalar(10, 20, 30));
  const PointCloud cloud = FrameToWorldCloud(f);
  ASSERT_EQ(cloud.points.size(), 20u * 15u);
  // Points on a plane 0.9876 m below a camera at 1 m: world z = 0.0124.
  EXPECT_NEAR(cloud.points[0].z(), 1.0 - 0.9876, 1e-6);
  EXPECT_EQ(cloud.colors[0][0], 30);  // red from BGR
  WritePly(Path("c.ply"), cloud);
  const PointCloud back = ReadPly(Path("c.ply"));
  ASSERT_EQ(back.points.size(), cloud.points.size());
  EXPECT_EQ(back.points[17], cloud.points[17]);
  EXPECT_EQ(back.colors[17], cloud.colors[17]);
  fs::resize_file(Path("c.ply"), fs::file_size(Path("c.ply")) - 7);
  EXPECT_THROW(ReadPly(Path("c.ply")), Error);
}

}  // namespace
}  // namespace cb::io
