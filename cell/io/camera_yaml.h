#pragma once
// Camera files: OpenCV FileStorage YAML with K (3x3), D (1x5), width, height, world_T_camera
// (4x4, metres). Written with cv::FileStorage, read with yaml-cpp (YAML only, no XML or JSON).

#include <string>

#include "cell/camera_model.h"

namespace cb::io {

/// Writes the camera model. Throws cb::Error naming the file when it cannot be written.
void WriteCameraYaml(const std::string& path, const CameraModel& camera);
/// Reads a camera file. Missing fields, wrong matrix sizes or an invalid model (see
/// CameraModel::IsValid) throw cb::Error naming the file and the field. A missing D means no
/// distortion; a missing world_T_camera means identity.
CameraModel ReadCameraYaml(const std::string& path);

}  // namespace cb::io
