#include "benchmarks/report/trials.h"

#include <fstream>
#include <sstream>

#include "cell/error.h"

namespace cb::report {

using nlohmann::json;

TrialRecord FlattenTrialFromEpisode(const bench::EpisodeRecord& r) {
  TrialRecord t;
  t.suite = r.suite;
  t.trial_id = r.trial_id;
  t.config = r.config;
  t.config_index = r.config_index;
  t.config_seed = r.seed;
  t.method = r.method;
  t.status = r.status;
  t.failure = r.failure;
  t.halt = policies::HaltName(r.halt);
  t.max_iterations = r.max_iterations;
  t.flatness_target = r.trial.value("flatness_target", 100.0);
  t.wall_time_s = r.wall_time_s;
  t.line = r.line;
  for (const bench::IterationRecord& it : r.iterations) {
    if (!it.perception) continue;  // flattening decisions all see a fresh frame
    IterationRecord i;
    i.iter = it.iter;
    i.global_flatness_raw = it.perception->global_flatness_raw;
    i.global_flatness = it.perception->global_flatness;
    i.local_flatness_raw = it.perception->local_flatness_raw;
    i.local_flatness = it.perception->local_flatness;
    i.coverage = it.perception->coverage;
    i.wrinkle_count = it.perception->wrinkle_count;
    i.referee = it.referee;
    i.has_action = !it.actions.empty();
    if (i.has_action) i.outcome_status = ToString(it.actions.front().outcome.status);
    // "parse" without the flatness stage, which the report shows on its own
    const auto f = it.timings.stages_ms.find("flatness");
    const double flatness_ms = f != it.timings.stages_ms.end() ? f->second : 0.0;
    i.timings_ms = {{"capture", it.timings.capture_ms},
                    {"parse", it.timings.parse_ms - flatness_ms},
                    {"flatness", flatness_ms},
                    {"decide", it.timings.decide_ms},
                    {"act", it.timings.act_ms}};
    i.stage_timings_ms = it.timings.stages_ms;
    i.stage_timings_ms.erase("flatness");  // a column of its own
    t.iterations.push_back(std::move(i));
  }
  return t;
}

TrialsFile ReadTrialsJsonl(const std::filesystem::path& file) {
  const bench::EpisodesFile f = bench::ReadEpisodesJsonl(file);
  TrialsFile out;
  out.path = file;
  out.warnings = f.warnings;
  for (const auto& r : f.trials) out.trials.push_back(FlattenTrialFromEpisode(r));
  return out;
}

nlohmann::json ReadRunJson(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) return json::object();
  std::ifstream in(file, std::ios::binary);
  if (!in) throw cb::Error(file.string() + ": cannot open run metadata");
  std::stringstream ss;
  ss << in.rdbuf();
  json j;
  try {
    j = json::parse(ss.str());
  } catch (const json::parse_error& e) {
    throw cb::Error(file.string() + ": not valid JSON: " + e.what());
  }
  if (!j.is_object()) throw cb::Error(file.string() + ": expected a JSON object");
  return j;
}

}  // namespace cb::report
