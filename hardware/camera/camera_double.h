#pragma once
// A stand-in for the two cameras of the stereo head, for tests and the emulated cell: it writes
// image pairs into two folders that libgphoto2's Directory Browse driver serves on disk: ports
// (that driver lists and downloads but cannot capture). Each file appears whole (written beside
// the folder, then renamed in), after a delay like a camera's write time, or not at all when a
// fault is asked for (docs/hardware.md, "Faults").

#include <chrono>
#include <filesystem>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <opencv2/core.hpp>

namespace cb::hardware::camera {

enum class CameraFault {
  kNone,
  kNeverDelivers,  ///< neither camera writes a file
  kOnlyLeft,       ///< the right camera writes nothing
  kOnlyRight,      ///< the left camera writes nothing
  kCorruptLeft,    ///< the left file is not an image
};

class CameraDouble {
 public:
  /// Creates the two folders (and a staging folder beside them) under `root`.
  explicit CameraDouble(const std::filesystem::path& root);
  ~CameraDouble();  ///< waits for pending deliveries
  CameraDouble(const CameraDouble&) = delete;
  CameraDouble& operator=(const CameraDouble&) = delete;

  /// "disk:<root>/left" and "disk:<root>/right".
  std::string left_port() const;
  std::string right_port() const;

  /// Writes the pair as PNG after `delay` (on a thread of its own), as `fault` says.
  void Deliver(const cv::Mat& left, const cv::Mat& right,
               std::chrono::milliseconds delay = std::chrono::milliseconds(0),
               CameraFault fault = CameraFault::kNone);
  /// Blocks until every delivery asked for so far is written; throws cb::Error when one failed.
  void Flush();
  /// Pairs written so far (each fault counts as a delivery).
  int delivered() const;

 private:
  void Write(const cv::Mat& image, const std::filesystem::path& folder, const std::string& name,
             bool corrupt);

  std::filesystem::path root_, left_, right_, staging_;
  std::vector<std::thread> pending_;
  mutable std::mutex mutex_;
  int count_ = 0;
  std::string error_;  // the first failed delivery's reason
};

}  // namespace cb::hardware::camera
