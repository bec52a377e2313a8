#include "hardware/camera/stereo_head.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdio>

#include "cell/error.h"

namespace cb::hardware::camera {
namespace {

double Seconds(std::chrono::milliseconds ms) { return ms.count() / 1000.0; }

cv::Mat Decode(const std::vector<uint8_t>& bytes, const GphotoCamera& camera,
               const CameraFile& file) {
  cv::Mat image;
  if (!bytes.empty()) image = cv::imdecode(bytes, cv::IMREAD_UNCHANGED);
  if (image.empty())
    throw Error(camera.name() + ": " + file.Path() + " (" + std::to_string(bytes.size()) +
                " bytes) is not an image OpenCV can decode");
  if (image.depth() != CV_8U)
    throw Error(camera.name() + ": " + file.Path() + " is not an 8-bit image");
  if (image.channels() == 4) cv::cvtColor(image, image, cv::COLOR_BGRA2BGR);
  return image;
}

// The options, after checking them (before any camera is opened).
const StereoHeadOptions& Checked(const StereoHeadOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw Error("stereo head: " + why);
  return options;
}

}  // namespace

bool StereoHeadOptions::IsValid(std::string* why) const {
  if (!left.IsValid(why) || !right.IsValid(why)) return false;
  if (timeout.count() <= 0) {
    if (why) *why = "stereo head: the capture timeout must be positive";
    return false;
  }
  if (!calibration.IsValid(why)) return false;
  return stereo.IsValid(why);
}

StereoCapture::StereoCapture(const CameraSelector& left, const CameraSelector& right,
                             std::chrono::milliseconds timeout, bool delete_after_download)
    : left_(std::make_unique<GphotoCamera>(left, "left")),
      right_(std::make_unique<GphotoCamera>(right, "right")),
      timeout_(timeout),
      delete_after_download_(delete_after_download) {}

ImagePair StereoCapture::Capture() {
  // Trigger both before waiting for either: the two exposures are as close as the cameras allow.
  left_->Trigger();
  right_->Trigger();
  const auto start = std::chrono::steady_clock::now();
  const auto left_file = left_->WaitForNewFile(timeout_);
  const auto spent = std::chrono::duration_cast<std::chrono::milliseconds>(
      std::chrono::steady_clock::now() - start);
  const auto right_file =
      right_->WaitForNewFile(std::max(std::chrono::milliseconds(1), timeout_ - spent));
  char limit[32];
  std::snprintf(limit, sizeof limit, "%.1f s", Seconds(timeout_));
  if (!left_file || !right_file) {
    const GphotoCamera& silent = left_file ? *right_ : *left_;
    std::string other = "the other one delivered nothing either";
    if (left_file) other = "the left one delivered " + left_file->Path();
    if (right_file) other = "the right one delivered " + right_file->Path();
    throw Error(silent.name() + " delivered no file within " + limit + " of the trigger (" +
                other + ")");
  }
  ImagePair pair;
  pair.left_file = *left_file;
  pair.right_file = *right_file;
  pair.left = Decode(left_->Download(*left_file), *left_, *left_file);
  pair.right = Decode(right_->Download(*right_file), *right_, *right_file);
  pair.stamp = std::chrono::duration<double>(
                   std::chrono::system_clock::now().time_since_epoch()).count();
  if (delete_after_download_) {
    left_->Delete(*left_file);
    right_->Delete(*right_file);
  }
  return pair;
}

StereoHeadSensor::StereoHeadSensor(const StereoHeadOptions& options)
    : options_(Checked(options)),
      capture_(options.left, options.right, options.timeout, options.delete_after_download) {}

CameraModel StereoHeadSensor::Camera() const {
  return perception::stereo::LeftFrameCamera(options_.calibration, options_.world_T_left);
}

Frame StereoHeadSensor::DoCapture() {
  last_ = capture_.Capture();
  const std::string files = last_.left_file.Path() + " and " + last_.right_file.Path();
  perception::stereo::StereoFrame sf;
  try {
    sf = perception::stereo::DepthFrameFromPair(last_.left, last_.right, options_.calibration,
                                                options_.world_T_left, options_.stereo,
                                                last_.stamp);
  } catch (const Error& e) {
    throw Error("stereo head: " + files + ": " + e.what());
  }
  // a pair without depth is a flagged, empty frame naming both files (the episode fails the
  // trial with it rather than planning on nothing)
  if (!sf.frame.fault.empty()) sf.frame.fault = "stereo head: " + files + ": " + sf.frame.fault;
  return std::move(sf.frame);
}

}  // namespace cb::hardware::camera
