#include "cell/io/depth_png.h"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "cell/error.h"

namespace cb::io {
namespace {

void WritePng(const std::string& path, const cv::Mat& img) {
  bool ok = false;
  try {
    ok = cv::imwrite(path, img);
  } catch (const cv::Exception& e) {
    throw Error(path + ": cannot write PNG: " + e.what());
  }
  if (!ok) throw Error(path + ": cannot write PNG (does the folder exist?)");
}

cv::Mat ReadImage(const std::string& path) {
  if (!std::filesystem::exists(path)) throw Error(path + ": no such file");
  // imread hands a file to whichever decoder claims its first bytes: without the PNG check a
  // fuzzed file went to the DICOM decoder, which aborted the process (docs/fuzzing.md)
  char head[8] = {};
  std::ifstream(path, std::ios::binary).read(head, sizeof(head));
  if (std::memcmp(head, "\x89PNG\r\n\x1a\n", sizeof(head)) != 0)
    throw Error(path + ": not a PNG file (no PNG signature)");
  cv::Mat img = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (img.empty()) throw Error(path + ": not a readable image");
  return img;
}

}  // namespace

void WriteDepthPng16(const std::string& path, const cv::Mat& depth_m) {
  if (depth_m.type() != CV_32FC1) throw Error(path + ": depth to write must be CV_32F metres");
  cv::Mat mm(depth_m.size(), CV_16UC1);
  for (int r = 0; r < depth_m.rows; ++r) {
    const float* in = depth_m.ptr<float>(r);
    uint16_t* out = mm.ptr<uint16_t>(r);
    for (int c = 0; c < depth_m.cols; ++c) {
      const double v = std::round(static_cast<double>(in[c]) * 1000.0);
      out[c] = (std::isfinite(v) && v > 0 && v <= 65535) ? static_cast<uint16_t>(v) : 0;
    }
  }
  WritePng(path, mm);
}

cv::Mat ReadDepthPng16(const std::string& path) {
  const cv::Mat img = ReadImage(path);
  if (img.type() != CV_16UC1)
    throw Error(path + ": depth PNG must be single-channel 16-bit (millimetres), got " +
                std::to_string(img.channels()) + " channel(s) of depth code " +
                std::to_string(img.depth()));
  cv::Mat m(img.size(), CV_32FC1);
  for (int r = 0; r < img.rows; ++r) {
    const uint16_t* in = img.ptr<uint16_t>(r);
    float* out = m.ptr<float>(r);
    for (int c = 0; c < img.cols; ++c)
      out[c] = in[c] == 0 ? std::numeric_limits<float>::quiet_NaN() : in[c] * 0.001f;
  }
  return m;
}

void WriteMaskPng(const std::string& path, const cv::Mat& mask) {
  if (mask.type() != CV_8UC1) throw Error(path + ": mask to write must be CV_8U");
  cv::Mat out = (mask != 0);
  WritePng(path, out);
}

cv::Mat ReadMaskPng(const std::string& path) {
  cv::Mat img = ReadImage(path);
  if (img.depth() != CV_8U || img.channels() != 1)
    throw Error(path + ": mask PNG must be single-channel 8-bit");
  return img != 0;
}

}  // namespace cb::io
