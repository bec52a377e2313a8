#pragma once
// Where clothbench's data (scenes/, urdf/, the material presets) is found at run time; no
// library has a source-tree path compiled in (docs/architecture.md, "Data folder"):
//   1. the folder named by the environment variable CLOTHBENCH_DATA_DIR, else
//   2. <folder of the running program>/../share/clothbench (an installed program, and the build
//      tree, whose build/share/clothbench links to the source folders).

#include <filesystem>
#include <string>

namespace cb {

/// The data folder. Throws cb::Error naming every place looked at when none exists.
std::filesystem::path DataDir();

/// DataDir() / relative, as a string (the file need not exist).
std::string DataPath(const std::string& relative);

}  // namespace cb
