// Fuzzes the garment flat-pattern reader (sim/garment_pattern.h) on OBJ text: assimp parses,
// our code merges vertices, orients triangles and checks the pattern. Only cb::Error may
// leave LoadGarmentPattern.

#include <cstdint>
#include <string>

#include "cell/error.h"
#include "fuzz/fuzz_support.h"
#include "sim/garment_pattern.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = cb::fuzz::WriteTemp("pattern.obj", data, size);
  try {
    cb::sim::LoadGarmentPattern(path);
  } catch (const cb::Error&) {
  }
  return 0;
}
