// Fuzzes the camera file reader (cell/io/camera_yaml.h: OpenCV FileStorage YAML). Only
// cb::Error may leave ReadCameraYaml.

#include <cstdint>
#include <string>

#include "cell/error.h"
#include "cell/io/camera_yaml.h"
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = cb::fuzz::WriteTemp("camera.yaml", data, size);
  try {
    cb::io::ReadCameraYaml(path);
  } catch (const cb::Error&) {
  }
  return 0;
}
