#include "cell/io/camera_yaml.h"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <sstream>
#include <vector>

#include "cell/error.h"

namespace cb::io {

void WriteCameraYaml(const std::string& path, const CameraModel& cam) {
  cv::FileStorage fs;
  try {
    if (!fs.open(path, cv::FileStorage::WRITE)) throw Error(path + ": cannot open for writing");
  } catch (const cv::Exception& e) {
    throw Error(path + ": cannot open for writing: " + e.what());
  }
  cv::Mat k = (cv::Mat_<double>(3, 3) << cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1);
  cv::Mat d(1, 5, CV_64F);
  for (int i = 0; i < 5; ++i) d.at<double>(0, i) = cam.dist[i];
  cv::Mat t(4, 4, CV_64F);
  const Eigen::Matrix4d m = cam.world_T_camera.matrix();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) t.at<double>(r, c) = m(r, c);
  fs << "width" << cam.width << "height" << cam.height << "K" << k << "D" << d
     << "world_T_camera" << t;
  fs.release();
}

namespace {

// The reader parses the file with yaml-cpp, not cv::FileStorage: OpenCV 4.6's YAML parser loops
// forever on some malformed files, throws std::length_error on others and allocates whatever
// rows x cols a matrix header claims (docs/fuzzing.md). The format is unchanged.

// A matrix written by cv::FileStorage: a map with rows, cols, dt and data (row-major).
std::vector<double> ReadMatrix(const YAML::Node& root, const std::string& path, const char* name,
                               int rows, int cols, bool required) {
  const YAML::Node node = root[name];
  if (!node) {
    if (required) throw Error(path + ": missing field '" + name + "'");
    return {};
  }
  const std::string field = path + ": field '" + name + "'";
  if (!node.IsMap() || !node["rows"] || !node["cols"] || !node["data"])
    throw Error(field + " is not an OpenCV matrix (rows, cols, dt, data)");
  int r = 0, c = 0;
  try {
    r = node["rows"].as<int>();
    c = node["cols"].as<int>();
  } catch (const YAML::Exception&) {
    throw Error(field + ": 'rows' and 'cols' must be integers");
  }
  const YAML::Node data = node["data"];
  const long long total = static_cast<long long>(r) * c;
  if (r < 1 || c < 1 || total != static_cast<long long>(rows) * cols || !data.IsSequence() ||
      data.size() != static_cast<size_t>(total))
    throw Error(field + " must have " + std::to_string(rows * cols) + " elements (" +
                std::to_string(rows) + "x" + std::to_string(cols) + "), got " +
                (data.IsSequence() ? std::to_string(data.size()) : std::string("no data list")));
  std::vector<double> m;
  m.reserve(data.size());
  for (size_t i = 0; i < data.size(); ++i) {
    try {
      m.push_back(data[i].as<double>());
    } catch (const YAML::Exception&) {
      throw Error(field + ": element " + std::to_string(i) + " is not a number");
    }
  }
  return m;
}

int ReadInt(const YAML::Node& root, const std::string& path, const char* name) {
  const YAML::Node node = root[name];
  if (!node) throw Error(path + ": missing field '" + name + "'");
  try {
    return node.as<int>();
  } catch (const YAML::Exception&) {
    throw Error(path + ": field '" + name + "' must be an integer");
  }
}

}  // namespace

CameraModel ReadCameraYaml(const std::string& path) {
  if (!std::filesystem::exists(path)) throw Error(path + ": no such file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open camera file");
  std::stringstream buf;
  buf << in.rdbuf();
  std::string text = buf.str();
  // OpenCV's header "%YAML:1.0" is not a YAML directive: blank it (line numbers stay)
  if (text.rfind("%YAML:", 0) == 0) {
    const size_t eol = text.find('\n');
    text = eol == std::string::npos ? std::string() : text.substr(eol);
  }
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw Error(path + ": not an OpenCV FileStorage YAML file: line " +
                std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (!root.IsMap()) throw Error(path + ": not an OpenCV FileStorage YAML file (no mapping)");
  CameraModel cam;
  cam.width = ReadInt(root, path, "width");
  cam.height = ReadInt(root, path, "height");
  const std::vector<double> k = ReadMatrix(root, path, "K", 3, 3, true);
  cam.fx = k[0];
  cam.fy = k[4];
  cam.cx = k[2];
  cam.cy = k[5];
  const std::vector<double> d = ReadMatrix(root, path, "D", 1, 5, false);
  for (size_t i = 0; i < d.size(); ++i) cam.dist[i] = d[i];
  const std::vector<double> t = ReadMatrix(root, path, "world_T_camera", 4, 4, false);
  if (!t.empty()) {
    Eigen::Matrix4d m;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) m(r, c) = t[4 * r + c];
    cam.world_T_camera.matrix() = m;
  }
  std::string why;
  if (!cam.IsValid(&why)) throw Error(path + ": invalid camera: " + why);
  return cam;
}

}  // namespace cb::io
