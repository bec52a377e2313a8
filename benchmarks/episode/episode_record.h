#pragma once
// Typed trial records (docs/trials_format.md): one EpisodeRecord per trial, one
// IterationRecord per decision, written as one JSON object per line of trials.jsonl by
// exactly one writer (ToJson) and read back by exactly one reader (EpisodeFromJson,
// ReadEpisodesJsonl). Every record carries the schema version. Numbers that are undefined
// (NaN) are written as null and read back as NaN.

#include <cstdint>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "benchmarks/referee/referee.h"
#include "cell/outcome.h"
#include "policies/policy.h"

namespace cb::bench {

/// The version of the record format this code writes. The reader also reads version 2 (before
/// the referee and the camera position were recorded: both read back absent).
inline constexpr int kEpisodeSchema = 3;
/// The oldest version the reader accepts.
inline constexpr int kOldestEpisodeSchema = 2;

/// What perception made of the frame captured for a decision.
struct PerceptionRecord {
  int wrinkle_count = 0;
  double max_flattening_distance = 0;  ///< [m] largest Eq. 4.7 distance (0: none)
  double global_flatness_raw = 0;      ///< mean normal-histogram entropy [nats]
  double global_flatness = 0;          ///< normalised [%]
  double local_flatness_raw = 0;       ///< largest wrinkle's score [log mm^2]
  double local_flatness = 0;           ///< normalised [%]
  double coverage = 0;                 ///< visible / flat cloth area
  int grasp_candidates = 0;
  int border_pixels = 0;               ///< cloth pixels on the image border
  /// [m] world position of the camera that took the frame (a camera framing the cloth moves
  /// between captures); absent in schema 2 records.
  std::optional<Eigen::Vector3d> camera_position;
};

/// The policy's decision.
struct DecisionRecord {
  std::string kind;  ///< the policy's label ("pull", "dual", "approach", ...; "" for a halt)
  policies::HaltReason halt = policies::HaltReason::kNone;
  std::string why;
  nlohmann::json details = nlohmann::json::object();  ///< the policy's own account
};

/// How an action ended (cell/outcome.h without the wall time, which is in Timings).
struct OutcomeRecord {
  OutcomeStatus status = OutcomeStatus::kOk;
  std::string reason;
  std::vector<bool> touch;  ///< per arm
  bool settled = false;
  double settle_time = 0;   ///< [s]
  double action_time = 0;   ///< [s] simulated (or real) time of the action
  /// Friction-limited grasps (cell/outcome.h): written only when a node slipped or a grasp was
  /// lost, so records of rigid grasps are unchanged.
  int slipped_nodes = 0;
  bool grasp_lost = false;
};

/// What the ground truth said after an action (cells that have one, with arms).
struct HeldRecord {
  std::vector<int> held_nodes;      ///< per arm
  std::vector<double> held_min_z;   ///< [m] per arm, lowest held node (NaN: none held)
  std::vector<double> held_mean_z;  ///< [m] per arm, mean height of the held nodes
};

/// One executed action.
struct ActionRecord {
  std::string kind;   ///< ActionKind ("pull", "robot_motion", ...)
  std::string label;  ///< RobotMotionAction::label, else the kind
  nlohmann::json params = nlohmann::json::object();  ///< the action's parameters (summary)
  OutcomeRecord outcome;
  std::optional<HeldRecord> held;
};

/// Wall-clock times [ms]: reported, never used in a decision; excluded from comparisons.
struct Timings {
  double capture_ms = 0, parse_ms = 0, decide_ms = 0, act_ms = 0;
  std::map<std::string, double> stages_ms;  ///< per perception stage
  std::vector<double> actions_ms;           ///< per executed action
};

/// One decision of an episode.
struct IterationRecord {
  int iter = 0;  ///< decisions made before this one (for flattening: actions applied)
  std::optional<PerceptionRecord> perception;  ///< absent when no frame was captured for it
  /// The referee's figures of the cloth as the decision found it (benchmarks/referee/); absent
  /// for a cell without ground truth, and in schema 2 records.
  std::optional<RefereeFigures> referee;
  DecisionRecord decision;
  std::vector<ActionRecord> actions;
  nlohmann::json judgement = nlohmann::json::object();  ///< Policy::Judge of the outcomes
  Timings timings;
};

/// One trial.
struct EpisodeRecord {
  int schema = kEpisodeSchema;
  std::string suite;         ///< "flatten8", "grasp", "benchmark8", ...
  std::string trial_id;      ///< unique in its run
  std::string config;        ///< the cloth state (or item) of the trial
  int config_index = 0;      ///< 1-based index of the state in its suite
  std::uint64_t seed = 0;    ///< the state's seed (crumpling, drop)
  std::string method;        ///< perception method
  std::string policy;        ///< Policy::Name
  std::string cell;          ///< Cell::Name ("sim", ...)
  std::string status = "ok"; ///< "ok" or "failed"
  std::string failure;       ///< why it failed ("" when ok)
  policies::HaltReason halt = policies::HaltReason::kNone;
  std::string halt_why;
  int max_iterations = 0;    ///< the episode's action budget
  int actions = 0;           ///< decisions whose actions were all carried out
  std::vector<IterationRecord> iterations;
  nlohmann::json trial = nlohmann::json::object();   ///< suite-specific setup
  nlohmann::json result = nlohmann::json::object();  ///< suite-specific results
  double sim_time_s = 0;     ///< [s] ground truth's clock at the end (NaN: no ground truth)
  double wall_time_s = 0;    ///< [s] timing
  int line = 0;              ///< 1-based line of trials.jsonl it was read from (not written)
};

/// The one writer.
nlohmann::json ToJson(const EpisodeRecord& record);
/// The one reader of a record; throws cb::Error "<where>: field '<name>': <problem>" for a
/// missing or mistyped field, an unknown halt name, a schema other than kEpisodeSchema, or
/// iterations out of order.
EpisodeRecord EpisodeFromJson(const nlohmann::json& j, const std::string& where);

/// The records of one trials.jsonl with what the reader had to say about the file.
struct EpisodesFile {
  std::filesystem::path path;
  std::vector<EpisodeRecord> trials;  ///< sorted by trial_id
  std::vector<std::string> warnings;
};

/// Reads a trials.jsonl. Blank lines are skipped. A last line that is not valid JSON is taken
/// for a write cut short by a crash: skipped with a warning. Any other malformed line throws
/// cb::Error "<file>:<line>: ...". A trial_id seen twice keeps the later record (a resumed run
/// may retry a trial) with a warning naming both lines. A missing file throws naming it.
EpisodesFile ReadEpisodesJsonl(const std::filesystem::path& file);

/// `j` without timings: every "timings" member and "wall_time_s" removed, recursively (what
/// "the same outcome" compares).
nlohmann::json WithoutTimings(const nlohmann::json& j);

/// The first difference between two records' JSON without timings: "" when equal, else
/// "<path>: <a> vs <b>". Numbers are equal within `rel_tol` relative (and 1e-12 absolute).
std::string FirstDifference(const nlohmann::json& a, const nlohmann::json& b,
                            double rel_tol = 1e-9);

}  // namespace cb::bench
