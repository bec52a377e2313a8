#include "cell/io/ply.h"

#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "cell/error.h"

namespace cb::io {

PointCloud FrameToWorldCloud(const Frame& frame) {
  PointCloud cloud;
  const bool has_rgb = !frame.rgb.empty();
  const Eigen::Isometry3d& w_T_c = frame.camera.world_T_camera;
  for (int v = 0; v < frame.depth.rows; ++v) {
    const float* d = frame.depth.ptr<float>(v);
    const uint8_t* m = frame.mask.empty() ? nullptr : frame.mask.ptr<uint8_t>(v);
    for (int u = 0; u < frame.depth.cols; ++u) {
      if (!std::isfinite(d[u]) || (m && m[u] == 0)) continue;
      const Eigen::Vector3d p = w_T_c * frame.camera.Backproject(u, v, d[u]);
      cloud.points.push_back(p.cast<float>());
      if (has_rgb) {
        const cv::Vec3b bgr = frame.rgb.at<cv::Vec3b>(v, u);
        cloud.colors.push_back({bgr[2], bgr[1], bgr[0]});
      }
    }
  }
  return cloud;
}

void WritePly(const std::string& path, const PointCloud& cloud) {
  const bool rgb = !cloud.colors.empty();
  if (rgb && cloud.colors.size() != cloud.points.size())
    throw Error(path + ": point cloud has " + std::to_string(cloud.colors.size()) +
                " colours for " + std::to_string(cloud.points.size()) + " points");
  std::ofstream out(path, std::ios::binary);
  if (!out) throw Error(path + ": cannot open for writing");
  out << "ply\nformat binary_little_endian 1.0\ncomment clothbench point cloud, metres\n"
      << "element vertex " << cloud.points.size() << "\n"
      << "property float x\nproperty float y\nproperty float z\n";
  if (rgb) out << "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  out << "end_header\n";
  // x86-64 and every target we build for is little endian, so raw floats are the wire format.
  for (size_t i = 0; i < cloud.points.size(); ++i) {
    out.write(reinterpret_cast<const char*>(cloud.points[i].data()), 3 * sizeof(float));
    if (rgb) out.write(reinterpret_cast<const char*>(cloud.colors[i].data()), 3);
  }
  if (!out) throw Error(path + ": write failed");
}

PointCloud ReadPly(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open PLY file");
  std::string line;
  if (!std::getline(in, line) || line != "ply") throw Error(path + ": not a PLY file");
  size_t count = 0;
  std::vector<std::string> props;
  bool have_format = false;
  while (std::getline(in, line)) {
    if (line == "end_header") break;
    std::istringstream ls(line);
    std::string word;
    ls >> word;
    if (word == "format") {
      std::string fmt;
      ls >> fmt;
      if (fmt != "binary_little_endian")
        throw Error(path + ": unsupported PLY format '" + fmt + "' (binary_little_endian only)");
      have_format = true;
    } else if (word == "element") {
      std::string name;
      ls >> name >> count;
      if (name != "vertex") throw Error(path + ": unsupported PLY element '" + name + "'");
    } else if (word == "property") {
      std::string type, name;
      ls >> type >> name;
      props.push_back(type + " " + name);
    }
  }
  if (line != "end_header") throw Error(path + ": PLY header has no end_header");
  if (!have_format) throw Error(path + ": PLY header has no format line");
  const std::vector<std::string> xyz = {"float x", "float y", "float z"};
  const std::vector<std::string> xyzrgb = {"float x", "float y", "float z",
                                           "uchar red", "uchar green", "uchar blue"};
  const bool rgb = props == xyzrgb;
  if (!rgb && props != xyz)
    throw Error(path + ": unsupported PLY properties (expected float x y z [uchar red green blue])");
  PointCloud cloud;
  cloud.points.resize(count);
  if (rgb) cloud.colors.resize(count);
  for (size_t i = 0; i < count; ++i) {
    in.read(reinterpret_cast<char*>(cloud.points[i].data()), 3 * sizeof(float));
    if (rgb) in.read(reinterpret_cast<char*>(cloud.colors[i].data()), 3);
    if (!in)
      throw Error(path + ": truncated PLY: " + std::to_string(i) + " of " + std::to_string(count) +
                  " vertices read");
  }
  return cloud;
}

}  // namespace cb::io
