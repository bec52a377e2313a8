#pragma once
// Helpers shared by the libFuzzer targets of fuzz/ (docs/fuzzing.md): the readers under test
// take file paths, so each input is written to a file in a folder of this process first.

#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace cb::fuzz {

/// A fresh folder of this process under $TMPDIR (or /tmp), made on first use and removed at a
/// normal exit (a crash leaves it for inspection).
inline const std::string& TempDir() {
  // never destroyed: the exit handler below runs after the destructors of later statics
  static const std::string* dir = [] {
    const char* base = std::getenv("TMPDIR");
    auto* t = new std::string(std::string(base && *base ? base : "/tmp") + "/cb_fuzz_XXXXXX");
    if (mkdtemp(t->data()) == nullptr) std::abort();
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(TempDir(), ec);
    });
    return t;
  }();
  return *dir;
}

/// Writes `size` bytes to TempDir()/name (replacing it) and returns the path.
inline std::string WriteTemp(const std::string& name, const uint8_t* data, size_t size) {
  const std::string path = TempDir() + "/" + name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!out) std::abort();  // the harness itself failed, not the reader
  return path;
}

inline std::string WriteTemp(const std::string& name, const std::string& text) {
  return WriteTemp(name, reinterpret_cast<const uint8_t*>(text.data()), text.size());
}

}  // namespace cb::fuzz
