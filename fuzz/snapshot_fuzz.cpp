// Fuzzes the cloth snapshot reader (sim/snapshot.h, format in docs/formats.md). Only cb::Error
// may leave the reader; anything else (another exception, a crash, a sanitizer report) is a
// finding.

#include <cstdint>
#include <cstring>
#include <string>

#include "cell/error.h"
#include "sim/snapshot.h"

namespace {

// FNV-1a 64 over the bytes, as the snapshot checksum.
uint64_t Fnv1a(const char* p, size_t n) {
  uint64_t h = 1469598103934665603ull;
  for (size_t k = 0; k < n; ++k) h = (h ^ static_cast<unsigned char>(p[k])) * 1099511628211ull;
  return h;
}

void Parse(const std::string& bytes) {
  try {
    cb::sim::ParseSnapshot(bytes, "fuzz.snap");
  } catch (const cb::Error&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string bytes(reinterpret_cast<const char*>(data), size);
  Parse(bytes);
  // nearly every mutation breaks the length and checksum fields, so the records behind them
  // would never be reached: parse a second copy with both fixed up
  constexpr size_t kPrefix = 8 + 4 + 8, kChecksum = 8;
  if (size >= kPrefix + kChecksum && std::memcmp(data, "CBSNAP\r\n", 8) == 0) {
    const uint64_t total = size;
    std::memcpy(bytes.data() + 12, &total, sizeof(total));
    const uint64_t sum = Fnv1a(bytes.data(), size - kChecksum);
    std::memcpy(bytes.data() + size - kChecksum, &sum, sizeof(sum));
    Parse(bytes);
  }
  return 0;
}
