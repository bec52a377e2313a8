#pragma once
// The physical stereo head as a DepthSensor (thesis 2.1.4-2.1.5): trigger both cameras, wait
// for both files with a timeout, download and decode them, then the stereo pipeline of
// perception/stereo/stereo_frame.h turns the pair into a Frame in the left camera.
// docs/hardware.md, "Cameras", lists what each failure looks like.

#include <chrono>
#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "cell/cell.h"
#include "hardware/camera/gphoto_camera.h"
#include "perception/stereo/stereo_frame.h"

namespace cb::hardware::camera {

struct StereoHeadOptions {
  CameraSelector left, right;
  /// Both files must arrive within this long of the trigger (a D5100 at 16 MP takes ~1 s to
  /// write a JPEG; the default leaves room for both).
  std::chrono::milliseconds timeout{5000};
  /// Delete each file from the camera once downloaded.
  bool delete_after_download = false;
  perception::stereo::StereoCalibration calibration;
  Eigen::Isometry3d world_T_left = Eigen::Isometry3d::Identity();
  perception::stereo::StereoFrameOptions stereo;
  bool IsValid(std::string* why) const;
};

/// One decoded pair and where it came from.
struct ImagePair {
  cv::Mat left, right;  ///< as decoded (BGR or grey, 8-bit)
  CameraFile left_file, right_file;
  double stamp = 0;  ///< [s] since the epoch, when the second file arrived
};

/// Triggers both cameras, then waits for both. Throws cb::Error naming the camera and what it
/// did: "right camera (port disk:/x, Directory Browse) delivered no file within 5.0 s of the
/// trigger (the left one delivered /L0001.JPG)", or a file that does not decode.
class StereoCapture {
 public:
  StereoCapture(const CameraSelector& left, const CameraSelector& right,
                std::chrono::milliseconds timeout, bool delete_after_download);
  ImagePair Capture();
  GphotoCamera& left() { return *left_; }
  GphotoCamera& right() { return *right_; }

 private:
  std::unique_ptr<GphotoCamera> left_, right_;
  std::chrono::milliseconds timeout_;
  bool delete_after_download_;
};

/// The head as the cell's depth sensor. A pair without usable depth (no texture, cameras not
/// overlapping) is a cb::Error naming both files and the reason, so a trial fails with it
/// instead of planning on an empty map.
class StereoHeadSensor : public DepthSensor {
 public:
  explicit StereoHeadSensor(const StereoHeadOptions& options);
  CameraModel Camera() const override;
  /// The last pair, as captured (for logs and for looking at).
  const ImagePair& last_pair() const { return last_; }

 protected:
  Frame DoCapture() override;

 private:
  StereoHeadOptions options_;
  StereoCapture capture_;
  ImagePair last_;
};

}  // namespace cb::hardware::camera
