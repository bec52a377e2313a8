#pragma once
// One grasping trial (thesis 4.6.1): a garment dropped on the table in a random configuration
// (the trial's seed), then grasp attempts until one succeeds or the cap: capture, parse
// (geometry method), plan (policies/grasping, alternating flatness- and height-priority),
// approach (home -> before -> after, gripper open), close, read the touch signal; when held,
// lift 10 cm and hold 1 s: success when the touch signal is still on and the held cloth is at
// least 10 cm above the table. A failed attempt opens, retreats home, lets the cloth settle and
// re-captures. The record is a JSON object (docs/reports.md, "Grasp trial records").

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "benchmarks/grasp/grasp_items.h"
#include "perception/parse.h"
#include "policies/grasping/grasp_planner.h"
#include "sim/crumple.h"
#include "sim/sim_cell.h"

namespace cb::bench {

/// Options of a grasp trial.
struct GraspTrialOptions {
  /// Grasp attempts at most (issue 5 item 8: "a cap, e.g. 5"; the thesis's hardest case took 4).
  int max_attempts = 5;
  /// Strategy of the first attempt; later ones alternate (thesis 4.5.1, 4.6.1).
  policies::GraspStrategy first_strategy = policies::GraspStrategy::kFlatnessPriority;
  policies::GraspPlannerOptions planner;
  perception::ParseOptions parse;  ///< method geometry (the only one with grasp candidates)
  /// The cell (SimCellOptions::urdf must name the arms' URDF).
  sim::SimCellOptions cell;
  /// The random drop (thesis 4.6.1: "initialized to an arbitrary configuration by grasping and
  /// dropping it on the table"): one grasp-lift-drop from a random node; seed set per trial.
  sim::CrumpleOptions drop;
  /// [m] the held cloth must be at least this high after the lift (issue 5 item 8).
  double success_height = 0.10;

  GraspTrialOptions();
  bool IsValid(std::string* why) const;
};

/// Which trial to run.
struct GraspTrialSpec {
  GraspItem item;
  int trial = 0;      ///< 0-based repetition of the item
  uint64_t seed = 0;  ///< drop seed
};

/// "<item>/<trial, 2 digits>", e.g. "jeans-2/07".
std::string GraspTrialId(const GraspItem& item, int trial);

/// The seed of trial `trial` of item `item_index` under the run's base seed (SplitMix64 of a
/// combination, so neighbouring trials get unrelated seeds).
uint64_t GraspTrialSeed(uint64_t base_seed, int item_index, int trial);

/// Runs the trial on its own cell. Returns the record (status "ok" whether or not a grasp
/// succeeded). Throws cb::Error when the trial cannot be carried out (material, URDF, a
/// simulation failure): the runner records that as a failed trial.
nlohmann::json RunGraspTrial(const GraspTrialSpec& spec, const GraspTrialOptions& options);

}  // namespace cb::bench
