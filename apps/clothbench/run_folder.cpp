#include "apps/clothbench/run_folder.h"

#include <filesystem>
#include <iostream>
#include <sstream>

#include "cell/error.h"

namespace cb::app {

namespace fs = std::filesystem;

std::string CommandLine(int argc, char** argv) {
  std::ostringstream s;
  for (int i = 0; i < argc; ++i) s << (i ? " " : "") << argv[i];
  return s.str();
}

std::string ResolveRunFolder(const std::string& out, const std::string& resume,
                             bench::RunnerOptions* runner) {
  if (resume.empty()) return out;
  if (!fs::exists(fs::path(resume) / "trials.jsonl"))
    throw Error(resume + ": no trials.jsonl to resume");
  runner->resume = true;
  return resume;
}

void PrintRunSummary(const std::string& dir, const bench::RunnerSummary& s) {
  std::cout << "run folder: " << dir << "\n"
            << s.run << " trials run, " << s.failed << " failed, " << s.skipped << " skipped\n";
  if (fs::exists(fs::path(dir) / "tables.md")) std::cout << "tables: " << dir << "/tables.md\n";
}

}  // namespace cb::app
