#include "cell/io/camera_yaml.h"

#include <filesystem>
#include <opencv2/core.hpp>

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

cv::Mat ReadMatrix(const cv::FileStorage& fs, const std::string& path, const char* name, int rows,
                   int cols, bool required) {
  const cv::FileNode node = fs[name];
  if (node.empty()) {
    if (required) throw Error(path + ": missing field '" + name + "'");
    return {};
  }
  cv::Mat m;
  try {
    node >> m;
  } catch (const cv::Exception&) {
    throw Error(path + ": field '" + name + "' is not an OpenCV matrix");
  }
  if (m.total() != static_cast<size_t>(rows * cols))
    throw Error(path + ": field '" + name + "' must have " + std::to_string(rows * cols) +
                " elements (" + std::to_string(rows) + "x" + std::to_string(cols) + "), got " +
                std::to_string(m.total()));
  m = m.reshape(1, rows);
  m.convertTo(m, CV_64F);
  return m;
}

int ReadInt(const cv::FileStorage& fs, const std::string& path, const char* name) {
  const cv::FileNode node = fs[name];
  if (node.empty()) throw Error(path + ": missing field '" + name + "'");
  if (!node.isInt()) throw Error(path + ": field '" + name + "' must be an integer");
  return static_cast<int>(node);
}

}  // namespace

CameraModel ReadCameraYaml(const std::string& path) {
  if (!std::filesystem::exists(path)) throw Error(path + ": no such file");
  cv::FileStorage fs;
  try {
    if (!fs.open(path, cv::FileStorage::READ)) throw Error(path + ": cannot open camera file");
  } catch (const cv::Exception& e) {
    throw Error(path + ": not an OpenCV FileStorage file: " + e.what());
  }
  CameraModel cam;
  cam.width = ReadInt(fs, path, "width");
  cam.height = ReadInt(fs, path, "height");
  const cv::Mat k = ReadMatrix(fs, path, "K", 3, 3, true);
  cam.fx = k.at<double>(0, 0);
  cam.fy = k.at<double>(1, 1);
  cam.cx = k.at<double>(0, 2);
  cam.cy = k.at<double>(1, 2);
  const cv::Mat d = ReadMatrix(fs, path, "D", 1, 5, false);
  if (!d.empty())
    for (int i = 0; i < 5; ++i) cam.dist[i] = d.at<double>(0, i);
  const cv::Mat t = ReadMatrix(fs, path, "world_T_camera", 4, 4, false);
  if (!t.empty()) {
    Eigen::Matrix4d m;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) m(r, c) = t.at<double>(r, c);
    cam.world_T_camera.matrix() = m;
  }
  std::string why;
  if (!cam.IsValid(&why)) throw Error(path + ": invalid camera: " + why);
  return cam;
}

}  // namespace cb::io
