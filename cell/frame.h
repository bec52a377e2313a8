#pragma once
// Frame: one capture of the cell's depth sensor.

#include <opencv2/core.hpp>
#include <string>

#include "cell/camera_model.h"
#include "cell/depth_noise.h"

namespace cb {

/// One capture. `depth` is CV_32F z-depth along the optical axis in metres (not the range along
/// the ray), NaN where there is no data. `mask` is CV_8U, 255 on the cloth, 0 elsewhere; it may be
/// empty, meaning "every pixel with depth". `rgb` is optional CV_8UC3 (BGR, as OpenCV).
struct Frame {
  cv::Mat depth;
  cv::Mat mask;
  CameraModel camera;
  cv::Mat rgb;
  double timestamp = 0.0;  ///< seconds: simulated time in the sim, capture time on hardware
  /// The sensor's depth error model (cell/depth_noise.h); zero for the ideal renderer.
  DepthNoise noise;
  /// Empty when the sensor produced depth; otherwise why this frame has none (its depth is all
  /// NaN), e.g. a stereo pair without texture to match (sim/sensors/stereo_head.h).
  std::string fault;

  /// Checks types and sizes (depth, mask, rgb agree with the camera) without touching pixels.
  bool IsValid(std::string* why) const;
};

}  // namespace cb
