#pragma once
// One still camera of the stereo head through libgphoto2 (thesis 2.1.4: two Nikon D5100 DSLRs
// on the CloPeMa head). A camera is chosen by its port ("usb:001,005", or "disk:/folder" for
// libgphoto2's Directory Browse driver, which the tests use) or by its serial number among the
// detected cameras. Capture is split into Trigger() and WaitForNewFile() so that the stereo
// head can trigger both cameras before waiting for either (docs/hardware.md, "Cameras").

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace cb::hardware::camera {

/// Which camera to open. Exactly one of `port` and `serial` is set.
struct CameraSelector {
  /// libgphoto2 port path, e.g. "usb:001,005" or "disk:/srv/head/left".
  std::string port;
  /// Serial number (the camera's "serialnumber" setting): the detected camera that reports it.
  std::string serial;
  /// libgphoto2 model name; empty = the model detected on the port, or "Directory Browse"
  /// for a disk: port (which nothing detects).
  std::string model;
  /// True when exactly one of port and serial is set; otherwise says why not.
  bool IsValid(std::string* why) const;
  /// "port disk:/x" or "serial 1234", for messages.
  std::string Describe() const;
};

/// A file on the camera: folder and name as libgphoto2 lists them.
struct CameraFile {
  std::string folder;
  std::string name;
  std::string Path() const;  ///< folder + "/" + name
};

/// An open camera. Every libgphoto2 failure throws cb::Error naming the camera, the operation
/// and libgphoto2's reason. Not thread-safe: one thread per camera.
class GphotoCamera {
 public:
  /// Opens the camera. `label` ("left", "right") prefixes every message.
  GphotoCamera(const CameraSelector& selector, std::string label);
  ~GphotoCamera();
  GphotoCamera(const GphotoCamera&) = delete;
  GphotoCamera& operator=(const GphotoCamera&) = delete;

  /// Whether the driver can trigger a capture (a DSLR); the Directory Browse driver cannot.
  bool CanTrigger() const;
  /// Starts a capture (gp_camera_trigger_capture) without waiting for its file. A camera that
  /// cannot trigger is left alone: its next capture is the next file it writes.
  void Trigger();
  /// Waits up to `timeout` for the capture's file: for a triggering camera the driver's
  /// FILE_ADDED event of a file that did not exist at Trigger(); otherwise a poll, every `poll`,
  /// of the folder listing (re-read from the device each time) for a file not seen before
  /// (since the camera was opened). Empty on timeout.
  std::optional<CameraFile> WaitForNewFile(std::chrono::milliseconds timeout,
                                           std::chrono::milliseconds poll =
                                               std::chrono::milliseconds(20));
  /// Downloads a file's bytes.
  std::vector<uint8_t> Download(const CameraFile& file);
  /// Deletes a file from the camera (keeps the card from filling on a long run).
  void Delete(const CameraFile& file);
  /// Every file in `folder` and its sub-folders, re-read from the device.
  std::vector<CameraFile> ListFiles(const std::string& folder = "/");

  /// "left camera (port disk:/x, Directory Browse)".
  const std::string& name() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The serial numbers and ports of the cameras libgphoto2 detects now (empty without any).
struct DetectedCamera {
  std::string model;
  std::string port;
};
std::vector<DetectedCamera> DetectCameras();

}  // namespace cb::hardware::camera
