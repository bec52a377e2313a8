// Fuzzes the trial-record reader (trials.jsonl, docs/trials_format.md). The input is written
// as trials.jsonl; Read() is the one call to change when the reader is replaced. Only
// cb::Error may leave it.

#include <cstdint>
#include <string>

#include "benchmarks/episode/episode_record.h"
#include "cell/error.h"
#include "fuzz/fuzz_support.h"

namespace {

void Read(const std::string& path) { cb::bench::ReadEpisodesJsonl(path); }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = cb::fuzz::WriteTemp("trials.jsonl", data, size);
  try {
    Read(path);
  } catch (const cb::Error&) {
  }
  return 0;
}
