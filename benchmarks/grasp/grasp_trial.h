#pragma once
// One grasping trial (thesis 4.6.1): a garment dropped on the table in a random configuration
// (the trial's seed; CellSpec drops), then one episode of the grasping policy
// (policies/grasping/grasping_policy.h) until a grasp holds or the attempts are spent. The
// referee: a grasp succeeds when the policy's touch signal stayed on through lift and hold and,
// when the cell has ground truth, the held cloth's lowest node is at least `success_height`
// above the table. docs/trials_format.md, "Grasping".

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "benchmarks/episode/episode_record.h"
#include "benchmarks/grasp/grasp_record.h"
#include "benchmarks/grasp/grasp_items.h"
#include "cell/cell_spec.h"
#include "perception/parse.h"
#include "policies/grasping/grasping_policy.h"

namespace cb::bench {

/// Options of a grasp trial.
struct GraspTrialOptions {
  policies::GraspingPolicyOptions policy;
  perception::ParseOptions parse;  ///< method geometry (the only one with grasp candidates)
  /// The cell (urdf must name the arms' URDF); the state is set per trial.
  CellSpec cell;
  /// Random drops of the initial state (thesis 4.6.1: "initialized to an arbitrary
  /// configuration by grasping and dropping it on the table"); seed set per trial.
  int drops = 1;
  /// [m] the held cloth must be at least this high after the lift.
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

/// The identity of a trial's record (suite, trial_id, item, category, seed, ...).
EpisodeRecord GraspTrialIdentity(const GraspTrialSpec& spec, const GraspTrialOptions& options);

/// Runs the trial on its own cell and returns its record (status "ok" whether or not a grasp
/// succeeded; `result` holds the referee's verdict, GraspResult). Throws cb::Error when the
/// trial cannot be carried out (material, URDF, a failing drop): the runner records a failure.
EpisodeRecord RunGraspTrial(const GraspTrialSpec& spec, const GraspTrialOptions& options);

}  // namespace cb::bench
