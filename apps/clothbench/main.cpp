// clothbench: simulation-first benchmark harness for robotic cloth perception and manipulation.

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "apps/clothbench/commands.h"
#include "cell/error.h"
#include "perception/surface/surface.h"

namespace {

// CLI11 answers a mistyped command with "A subcommand is required" (the word itself is taken
// for an extra argument, which is checked later). Walks the leading words of the command line
// down the command tree and names the first one that is not a command where one is expected;
// "" when there is none.
std::string UnknownCommand(CLI::App& app, int argc, char** argv) {
  CLI::App* at = &app;
  std::string path = "clothbench";
  for (int i = 1; i < argc; ++i) {
    const std::string word = argv[i];
    if (word.empty() || word[0] == '-') return "";
    const std::vector<CLI::App*> commands = at->get_subcommands([](CLI::App*) { return true; });
    if (commands.empty()) return "";
    CLI::App* next = nullptr;
    std::string names;
    for (CLI::App* c : commands) {
      if (c->check_name(word)) next = c;
      names += (names.empty() ? "" : ", ") + c->get_name();
    }
    if (next == nullptr)
      return "unknown command '" + word + "' for '" + path + "' (commands: " + names + ")";
    at = next;
    path += " " + word;
  }
  return "";
}

}  // namespace

int main(int argc, char** argv) {
  // Parses allocate ~30 MB of maps per frame; keeping freed memory avoids re-faulting it on
  // every call (perception/surface/surface.h, KeepFreedMemory).
  cb::perception::KeepFreedMemory();
  CLI::App app{"clothbench: benchmark harness for robotic cloth perception and manipulation"};
  app.require_subcommand(1);
  cb::app::RegisterSimCommands(app);
  cb::app::RegisterPerceptionCommands(app);
  cb::app::RegisterCalibrationCommands(app);
  cb::app::RegisterReportCommands(app);
  cb::app::RegisterRunCommands(app, argc, argv);
  cb::app::RegisterDualArmCommands(app, argc, argv);
  cb::app::RegisterGraspCommands(app, argc, argv);
  cb::app::RegisterGarmentCommands(app);
  cb::app::RegisterClusterCommands(app);
  cb::app::RegisterRecognitionCommands(app);
  cb::app::RegisterDatasetCommands(app);
  // Logs and progress go to stderr; stdout is kept for what the user asked to print.
  spdlog::set_default_logger(spdlog::stderr_color_mt("clothbench"));
  spdlog::set_pattern("[%H:%M:%S %^%l%$] %v");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() != 0) {
      if (const std::string unknown = UnknownCommand(app, argc, argv); !unknown.empty()) {
        std::cerr << "clothbench: error: " << unknown << "\n"
                  << "Run with --help for more information.\n";
        return e.get_exit_code();
      }
    }
    return app.exit(e);
  } catch (const cb::Error& e) {
    std::cerr << "clothbench: error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "clothbench: internal error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
