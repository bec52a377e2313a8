// The clothes-dataset loader (thesis 5.4.1 layout; see dataset.h).
#include "perception/recognition/features/dataset.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <regex>
#include <tuple>

#include <opencv2/imgcodecs.hpp>

#include "cell/error.h"
#include "cell/io/depth_png.h"

namespace cb::perception::recognition {

namespace fs = std::filesystem;

std::vector<DatasetSample> ListDataset(const std::string& dir) {
  if (!fs::is_directory(dir)) throw Error("dataset " + dir + ": not a directory");
  static const std::regex kFolder("[0-9]+");
  static const std::regex kFile("clothes_([0-9]+)_capture_([0-9]+)_(rgb|depth|mask)\\.png");
  struct Parts {
    std::string depth, mask, rgb;
  };
  std::map<std::tuple<int, int, int>, std::pair<std::string, Parts>> found;
  int folders = 0;
  std::vector<fs::path> subdirs;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_directory() && std::regex_match(e.path().filename().string(), kFolder))
      subdirs.push_back(e.path());
  std::sort(subdirs.begin(), subdirs.end());
  for (const fs::path& sub : subdirs) {
    ++folders;
    const int category = std::stoi(sub.filename().string());
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(sub))
      if (e.is_regular_file()) files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (const fs::path& p : files) {
      const std::string name = p.filename().string();
      std::smatch m;
      if (!std::regex_match(name, m, kFile)) {
        if (name.rfind("clothes_", 0) == 0)
          throw Error("dataset file " + p.string() +
                      ": does not match clothes_N_capture_M_{rgb,depth,mask}.png");
        continue;  // unrelated files (README etc.)
      }
      auto& slot = found[{category, std::stoi(m[1]), std::stoi(m[2])}];
      slot.first = sub.filename().string();
      std::string& target = m[3] == "depth" ? slot.second.depth
                            : m[3] == "mask" ? slot.second.mask
                                             : slot.second.rgb;
      target = p.string();
    }
  }
  if (folders == 0) throw Error("dataset " + dir + ": no category folder (NN/) found");
  std::vector<DatasetSample> out;
  for (const auto& [key, value] : found) {
    const Parts& parts = value.second;
    const std::string stem = (fs::path(dir) / value.first /
                              ("clothes_" + std::to_string(std::get<1>(key)) + "_capture_" +
                               std::to_string(std::get<2>(key)) + "_"))
                                 .string();
    if (parts.depth.empty())
      throw Error("dataset " + dir + ": missing depth map " + stem + "depth.png (" +
                  (parts.mask.empty() ? parts.rgb : parts.mask) + " exists)");
    if (parts.mask.empty())
      throw Error("dataset " + dir + ": missing mask " + stem + "mask.png for " + parts.depth);
    DatasetSample s;
    s.folder = value.first;
    s.category = std::get<0>(key);
    s.item = std::get<1>(key);
    s.configuration = std::get<2>(key);
    s.depth_path = parts.depth;
    s.mask_path = parts.mask;
    s.rgb_path = parts.rgb;
    out.push_back(s);
  }
  if (out.empty()) throw Error("dataset " + dir + ": no clothes_N_capture_M_depth.png found");
  return out;
}

cv::Mat ReadDatasetDepth(const std::string& path) {
  if (!fs::exists(path)) throw Error("depth map " + path + ": file not found");
  const cv::Mat raw = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (raw.empty()) throw Error("depth map " + path + ": not a readable image");
  if (raw.type() != CV_16UC1)
    throw Error("depth map " + path + ": expected a single-channel 16-bit PNG (0.1 mm units)");
  cv::Mat depth(raw.size(), CV_32F);
  for (int v = 0; v < raw.rows; ++v) {
    const uint16_t* r = raw.ptr<uint16_t>(v);
    float* d = depth.ptr<float>(v);
    for (int u = 0; u < raw.cols; ++u)
      d[u] = r[u] == 0 ? std::numeric_limits<float>::quiet_NaN() : 1e-4f * float(r[u]);
  }
  return depth;
}

CameraModel NominalCamera(int width, int height) {
  CameraModel c;
  c.width = width;
  c.height = height;
  c.fx = c.fy = 570.3 * width / 640.0;
  c.cx = 0.5 * (width - 1);
  c.cy = 0.5 * (height - 1);
  return c;
}

Frame LoadDatasetFrame(const std::string& depth_path, const std::string& mask_path) {
  Frame f;
  f.depth = ReadDatasetDepth(depth_path);
  f.mask = io::ReadMaskPng(mask_path);
  if (f.mask.size() != f.depth.size())
    throw Error("mask " + mask_path + " is " + std::to_string(f.mask.cols) + " x " +
                std::to_string(f.mask.rows) + " but depth map " + depth_path + " is " +
                std::to_string(f.depth.cols) + " x " + std::to_string(f.depth.rows));
  if (cv::countNonZero(f.mask) == 0)
    throw Error("mask " + mask_path + ": empty (no garment pixel)");
  f.camera = NominalCamera(f.depth.cols, f.depth.rows);
  return f;
}

}  // namespace cb::perception::recognition
