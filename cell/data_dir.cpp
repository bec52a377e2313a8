#include "cell/data_dir.h"

#include <cstdlib>
#include <system_error>

#include "cell/error.h"

namespace cb {
namespace fs = std::filesystem;

fs::path DataDir() {
  if (const char* env = std::getenv("CLOTHBENCH_DATA_DIR"); env && *env) {
    std::error_code ec;
    if (!fs::is_directory(env, ec))
      throw Error(std::string("CLOTHBENCH_DATA_DIR=") + env + ": not a folder");
    return fs::path(env);
  }
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  const fs::path beside = ec ? fs::path() : exe.parent_path().parent_path() / "share" / "clothbench";
  if (!beside.empty() && fs::is_directory(beside, ec)) return beside;
  throw Error("clothbench data folder not found: set CLOTHBENCH_DATA_DIR to the folder holding "
              "scenes/ and urdf/ (looked at " +
              (beside.empty() ? std::string("<no program path>") : beside.string()) + ")");
}

std::string DataPath(const std::string& relative) { return (DataDir() / relative).string(); }

}  // namespace cb
