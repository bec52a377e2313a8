// clothbench: simulation-first benchmark harness for robotic cloth perception and manipulation.

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "apps/clothbench/commands.h"
#include "cell/error.h"
#include "perception/surface/surface.h"

int main(int argc, char** argv) {
  // Parses allocate ~30 MB of maps per frame; keeping freed memory avoids re-faulting it on
  // every call (perception/surface/surface.h, KeepFreedMemory).
  cb::perception::KeepFreedMemory();
  CLI::App app{"clothbench: benchmark harness for robotic cloth perception and manipulation"};
  app.require_subcommand(1);
  cb::app::RegisterSimCommands(app);
  cb::app::RegisterPerceptionCommands(app);
  cb::app::RegisterReportCommands(app);
  cb::app::RegisterRunCommands(app, argc, argv);
  cb::app::RegisterDualArmCommands(app, argc, argv);
  cb::app::RegisterGraspCommands(app, argc, argv);
  cb::app::RegisterGarmentCommands(app);
  // Logs and progress go to stderr; stdout is kept for what the user asked to print.
  spdlog::set_default_logger(spdlog::stderr_color_mt("clothbench"));
  spdlog::set_pattern("[%H:%M:%S %^%l%$] %v");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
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
