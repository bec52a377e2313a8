// `clothbench parse` end to end: good input writes JSON and pictures; bad input exits with 1 and
// a one-line message naming the file and the problem; degenerate maps give an empty parse.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cell/io/camera_yaml.h"
#include "cell/io/depth_png.h"

namespace cb {
namespace {

namespace fs = std::filesystem;

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("cb_cli_test_" + std::string(::testing::UnitTest::GetInstance()
                                             ->current_test_info()
                                             ->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  // Runs clothbench with `args`; returns the exit code, stderr in *err.
  int Run(const std::string& args, std::string* err) {
    const std::string cmd = std::string(CB_CLOTHBENCH) + " " + args + " > " + Path("out.txt") +
                            " 2> " + Path("err.txt");
    const int rc = std::system(cmd.c_str());
    std::ifstream in(Path("err.txt"));
    std::stringstream ss;
    ss << in.rdbuf();
    *err = ss.str();
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  }
  // A 160 x 120 camera and a flat cloth 1 m away with a bump in the middle.
  void WriteInputs(int width = 160, int height = 120) {
    CameraModel cam = CameraModel::DefaultOverhead(width, height);
    io::WriteCameraYaml(Path("cam.yaml"), cam);
    cv::Mat d(height, width, CV_32F, cv::Scalar(0.995f));
    for (int v = 0; v < height; ++v)
      for (int u = 0; u < width; ++u) {
        const double r2 = (u - width / 2.0) * (u - width / 2.0) + (v - height / 2.0) * (v - height / 2.0);
        d.at<float>(v, u) -= float(0.02 * std::exp(-r2 / (2 * 8.0 * 8.0)));
      }
    io::WriteDepthPng16(Path("depth.png"), d);
  }
  fs::path dir_;
};

TEST_F(CliTest, GoodInputWritesJsonAndPictures) {
  WriteInputs();
  std::string err;
  for (const char* method : {"geometry", "clustering"}) {
    EXPECT_EQ(Run("parse " + Path("depth.png") + " --camera " + Path("cam.yaml") +
                      " --method " + method + " --json " + Path("p.json") + " --viz " +
                      Path("viz"),
                  &err),
              0)
        << err;
    EXPECT_TRUE(fs::exists(Path("p.json")));
    EXPECT_TRUE(fs::exists(Path("viz/depth.png")));
    EXPECT_TRUE(fs::exists(Path("viz/global_flatness.png")));
  }
}

TEST_F(CliTest, CameraSizeMismatchIsAClearError) {
  WriteInputs();
  io::WriteCameraYaml(Path("cam.yaml"), CameraModel::DefaultOverhead(320, 240));
  std::string err;
  EXPECT_EQ(Run("parse " + Path("depth.png") + " --camera " + Path("cam.yaml"), &err), 1);
  EXPECT_NE(err.find("depth is 160x120 but camera file " + Path("cam.yaml") + " says 320x240"),
            std::string::npos)
      << err;
}

TEST_F(CliTest, MissingFilesAndBadMethodAreClearErrors) {
  WriteInputs();
  std::string err;
  EXPECT_EQ(Run("parse " + Path("nope.png") + " --camera " + Path("cam.yaml"), &err), 1);
  EXPECT_NE(err.find(Path("nope.png")), std::string::npos) << err;
  EXPECT_EQ(Run("parse " + Path("depth.png"), &err), 1);
  EXPECT_NE(err.find("--camera CAM.yaml is required"), std::string::npos) << err;
  EXPECT_EQ(Run("parse " + Path("depth.png") + " --camera " + Path("cam.yaml") + " --method svm",
                &err),
            1);
  EXPECT_NE(err.find("unknown perception method 'svm'"), std::string::npos) << err;
  std::ofstream(Path("bad.yaml")) << "%YAML:1.0\nwidth: [\n";
  EXPECT_EQ(Run("parse " + Path("depth.png") + " --camera " + Path("bad.yaml"), &err), 1);
  EXPECT_NE(err.find(Path("bad.yaml")), std::string::npos) << err;
}

TEST_F(CliTest, EmptyMaskAllNanAndTinyMapsGiveAnEmptyParse) {
  WriteInputs();
  cv::Mat mask = cv::Mat::zeros(120, 160, CV_8U);
  io::WriteMaskPng(Path("mask.png"), mask);
  std::string err;
  EXPECT_EQ(Run("parse " + Path("depth.png") + " --camera " + Path("cam.yaml") + " --mask " +
                    Path("mask.png") + " --json " + Path("e.json") + " --viz " + Path("v"),
                &err),
            0)
      << err;
  std::ifstream in(Path("e.json"));
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_NE(ss.str().find("\"wrinkles\": []"), std::string::npos) << ss.str();
  EXPECT_NE(ss.str().find("\"global_percent\": null"), std::string::npos) << ss.str();
  // All "no data" (0 mm everywhere).
  io::WriteDepthPng16(Path("depth.png"), cv::Mat(120, 160, CV_32F, cv::Scalar(0.0f)));
  EXPECT_EQ(Run("parse " + Path("depth.png") + " --camera " + Path("cam.yaml") +
                    " --method clustering --json " + Path("n.json"),
                &err),
            0)
      << err;
  // 1 x 1.
  io::WriteCameraYaml(Path("one.yaml"), CameraModel::DefaultOverhead(1, 1));
  io::WriteDepthPng16(Path("one.png"), cv::Mat(1, 1, CV_32F, cv::Scalar(1.0f)));
  for (const char* method : {"geometry", "clustering"})
    EXPECT_EQ(Run("parse " + Path("one.png") + " --camera " + Path("one.yaml") + " --method " +
                      method + " --viz " + Path("v1"),
                  &err),
              0)
        << err;
}

}  // namespace
}  // namespace cb
