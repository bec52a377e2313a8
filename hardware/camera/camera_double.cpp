#include "hardware/camera/camera_double.h"

#include <opencv2/imgcodecs.hpp>

#include <cstdio>
#include <fstream>

#include "cell/error.h"

namespace cb::hardware::camera {

CameraDouble::CameraDouble(const std::filesystem::path& root)
    : root_(root), left_(root / "left"), right_(root / "right"), staging_(root / "staging") {
  std::error_code ec;
  for (const auto& p : {left_, right_, staging_}) {
    std::filesystem::create_directories(p, ec);
    if (ec) throw Error("camera double: cannot create " + p.string() + ": " + ec.message());
  }
}

CameraDouble::~CameraDouble() {
  try {
    Flush();
  } catch (const Error&) {
    // A destructor must not throw; a test that cares calls Flush() itself.
  }
}

std::string CameraDouble::left_port() const { return "disk:" + left_.string(); }
std::string CameraDouble::right_port() const { return "disk:" + right_.string(); }

void CameraDouble::Write(const cv::Mat& image, const std::filesystem::path& folder,
                         const std::string& name, bool corrupt) {
  const std::filesystem::path staged = staging_ / name;
  if (corrupt) {
    std::ofstream(staged, std::ios::binary) << "not an image";
  } else if (!cv::imwrite(staged.string(), image)) {
    throw Error("camera double: cannot write " + staged.string());
  }
  std::filesystem::rename(staged, folder / name);  // appears whole to a lister
}

void CameraDouble::Deliver(const cv::Mat& left, const cv::Mat& right,
                           std::chrono::milliseconds delay, CameraFault fault) {
  int index = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    index = ++count_;
  }
  char name[32];
  std::snprintf(name, sizeof name, "IMG_%05d.png", index);
  // Copies: the caller may reuse its images before the delivery runs.
  pending_.emplace_back([this, l = left.clone(), r = right.clone(), delay, fault,
                         n = std::string(name)] {
    std::this_thread::sleep_for(delay);
    if (fault == CameraFault::kNeverDelivers) return;
    try {
      if (fault != CameraFault::kOnlyRight)
        Write(l, left_, n, fault == CameraFault::kCorruptLeft);
      if (fault != CameraFault::kOnlyLeft) Write(r, right_, n, false);
    } catch (const std::exception& e) {  // reported by Flush(), not lost in the thread
      std::lock_guard<std::mutex> lock(mutex_);
      if (error_.empty()) error_ = e.what();
    }
  });
}

void CameraDouble::Flush() {
  for (std::thread& t : pending_)
    if (t.joinable()) t.join();
  pending_.clear();
  std::lock_guard<std::mutex> lock(mutex_);
  if (!error_.empty()) {
    const std::string e = error_;
    error_.clear();
    throw Error(e);
  }
}

int CameraDouble::delivered() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return count_;
}

}  // namespace cb::hardware::camera
