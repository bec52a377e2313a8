#pragma once
// Each command group registers its sub-commands on the top-level app. Handlers throw cb::Error
// for bad input; main() turns that into a one-line message and exit code 1.

#include <CLI/CLI.hpp>
#include <string>

#include "benchmarks/report/flatten_report.h"

namespace cb::app {

// Add one line per command group here and in main.cpp.
// void RegisterSimCommands(CLI::App& app);
/// clothbench crumple, render, scene check, scenes flatten8 (sim_commands.cpp).
void RegisterSimCommands(CLI::App& app);
/// clothbench parse (perception_commands.cpp).
void RegisterPerceptionCommands(CLI::App& app);

/// clothbench calibrate stereo (calibration_commands.cpp); call after
/// RegisterPerceptionCommands, which makes `calibrate`.
void RegisterCalibrationCommands(CLI::App& app);

/// clothbench report (report_commands.cpp).
void RegisterReportCommands(CLI::App& app);
/// The report of the run in `run_dir` by its kind (grasp, dual arm, else flattening, whose
/// options `options` are), as clothbench report writes it; the files written go to stdout.
void WriteRunReport(const std::string& run_dir, const cb::report::FlattenReportOptions& options);

/// clothbench recognition features (recognition_commands.cpp; docs/recognition.md).
void RegisterRecognitionCommands(CLI::App& app);

/// clothbench dataset make (dataset_commands.cpp; docs/recognition.md).
void RegisterDatasetCommands(CLI::App& app);

/// clothbench merge, clothbench slurm (cluster_commands.cpp; docs/cluster.md).
void RegisterClusterCommands(CLI::App& app);

/// clothbench run flatten8, regress flatten (run_commands.cpp); argv is recorded in run.json.
void RegisterRunCommands(CLI::App& app, int argc, char** argv);

/// clothbench run grasp (grasp_commands.cpp); call after RegisterRunCommands.
void RegisterGraspCommands(CLI::App& app, int argc, char** argv);
/// Writes the grasp report when run_dir holds a grasp run (clothbench report dispatches on the
/// run's suite); false, doing nothing, otherwise.
bool GraspReportIfGraspRun(const std::string& run_dir, bool write_png);

/// clothbench garments make (garment_commands.cpp).
void RegisterGarmentCommands(CLI::App& app);

/// clothbench run dual-arm, run garments, scenes dual-arm (dual_arm_commands.cpp); call after
/// RegisterRunCommands and RegisterSimCommands.
void RegisterDualArmCommands(CLI::App& app, int argc, char** argv);
/// Writes the dual-arm report when run_dir holds a dual-arm run (clothbench report dispatches
/// on the run's kind); false, doing nothing, otherwise.
bool DualArmReportIfDualArmRun(const std::string& run_dir);

}  // namespace cb::app
