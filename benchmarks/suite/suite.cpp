#include "benchmarks/suite/suite.h"

#include <spdlog/spdlog.h>
#include <sys/utsname.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <thread>

#include "cb_revision.h"  // CB_GIT_REVISION, written at build time (cmake/write_revision.cmake)
#include "cell/error.h"

namespace cb::bench {
namespace fs = std::filesystem;
namespace {

// The identity fields of `id` over `r` (the trial's own `trial` members are kept).
void Stamp(const EpisodeRecord& id, EpisodeRecord* r) {
  r->suite = id.suite;
  r->trial_id = id.trial_id;
  r->config = id.config;
  r->config_index = id.config_index;
  r->seed = id.seed;
  r->method = id.method;
  if (!id.policy.empty()) r->policy = id.policy;
  nlohmann::json trial = id.trial;
  for (const auto& [k, v] : r->trial.items()) trial[k] = v;
  r->trial = trial;
}

void WriteJson(const fs::path& file, const nlohmann::json& j) {
  std::ofstream out(file);
  out << j.dump(2) << "\n";
  if (!out) throw Error(file.string() + ": cannot write");
}

}  // namespace

std::string SourceRevision() { return CB_GIT_REVISION; }

std::string MachineDescription() {
  std::string cpu = "unknown CPU";
  std::ifstream info("/proc/cpuinfo");
  std::string line;
  while (std::getline(info, line))
    if (line.rfind("model name", 0) == 0) {
      cpu = line.substr(line.find(':') + 2);
      break;
    }
  long mem_kb = 0;
  std::ifstream mem("/proc/meminfo");
  while (std::getline(mem, line))
    if (line.rfind("MemTotal:", 0) == 0) mem_kb = std::stol(line.substr(9));
  utsname u{};
  uname(&u);
  char text[512];
  std::snprintf(text, sizeof(text), "%s, %u cores, %.0f GiB, %s %s", cpu.c_str(),
                std::thread::hardware_concurrency(), mem_kb / 1048576.0, u.sysname, u.release);
  return text;
}

std::string UtcNow() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

nlohmann::json RunJsonDefinition(const nlohmann::json& run) {
  nlohmann::json d = run;
  for (const char* key : {"command", "date", "machine", "wall_time_s", "trials_run",
                          "trials_skipped", "trials_failed", "trials_unfinished", "shard",
                          "merged"})
    d.erase(key);
  if (d.contains("options") && d["options"].is_object()) d["options"].erase("jobs");
  return d;
}

std::string RunDefinitionDifference(const nlohmann::json& a, const nlohmann::json& b) {
  return FirstDifference(RunJsonDefinition(a), RunJsonDefinition(b), 0.0);
}

namespace {

// A resumed run must be the run it resumes: the same trial list, options and shard, or the
// records in the file and the ones added now would answer different questions.
void CheckResumedRun(const fs::path& run_json, const nlohmann::json& now) {
  std::ifstream in(run_json);
  if (!in) return;  // a run killed before it wrote run.json: nothing to compare with
  const nlohmann::json before = nlohmann::json::parse(in, nullptr, false);
  if (!before.is_object()) throw Error(run_json.string() + ": not a JSON object");
  const nlohmann::json whole = {{"index", 0}, {"count", 1}};
  const nlohmann::json& s0 = before.contains("shard") ? before["shard"] : whole;
  const nlohmann::json& s1 = now.contains("shard") ? now["shard"] : whole;
  if (s0.value("index", -1) != s1.value("index", -1) ||
      s0.value("count", -1) != s1.value("count", -1)) {
    auto name = [](const nlohmann::json& s) {
      return s.value("count", 1) == 1 ? std::string("the whole suite (no --shard)")
                                      : "shard " + std::to_string(s.value("index", 0)) + "/" +
                                            std::to_string(s.value("count", 1));
    };
    throw Error(run_json.string() + ": this folder holds " + name(s0) + ", the command asks for " +
                name(s1) + ": resume with the --shard of the run");
  }
  const std::string rev0 = before.value("git_revision", std::string("unknown"));
  const std::string rev1 = now.value("git_revision", std::string("unknown"));
  if (rev0 != rev1)
    throw Error(run_json.string() + ": the run was made by revision '" + rev0 +
                "', this program is '" + rev1 + "': resume with the build that made the run");
  const std::string diff = RunDefinitionDifference(before, now);
  if (!diff.empty())
    throw Error(run_json.string() + ": the run differs from this command's (" + diff +
                "): resume with the options of the run");
}

}  // namespace

RunnerSummary RunSuite(const SuiteRun& s, const std::string& run_dir, const RunnerOptions& runner,
                       const std::string& command_line, bool write_report) {
  if (runner.list_only) {
    std::vector<TrialJob> ids;
    for (const auto& t : s.trials) ids.push_back({t.identity.trial_id, nullptr});
    return RunTrials(ids, "", runner);
  }
  CreateRunFolder(run_dir);
  nlohmann::json run = {{"suite", s.suite},
                        {"kind", s.kind},
                        {"schema", kEpisodeSchema},
                        {"git_revision", SourceRevision()},
                        {"date", UtcNow()},
                        {"machine", MachineDescription()},
                        {"command", command_line},
                        {"options", s.options}};
  for (const auto& [k, v] : s.extra.items()) run[k] = v;
  nlohmann::json ids = nlohmann::json::array();
  for (const auto& t : s.trials) ids.push_back(t.identity.trial_id);
  run["trial_ids"] = ids;
  if (!runner.shard.IsWhole())
    run["shard"] = {{"index", runner.shard.index},
                    {"count", runner.shard.count},
                    {"rule", kShardRule},
                    {"trial_ids", ShardOf(ids.get<std::vector<std::string>>(), runner.shard)}};
  const fs::path run_json = fs::path(run_dir) / "run.json";
  if (runner.resume) CheckResumedRun(run_json, run);
  WriteJson(run_json, run);

  std::vector<TrialJob> jobs;
  for (const auto& t : s.trials) {
    TrialJob job;
    job.trial_id = t.identity.trial_id;
    EpisodeRecord failed = t.identity;
    failed.status = "failed";
    failed.halt = policies::HaltReason::kError;
    job.failure_fields = ToJson(failed);
    job.run = [&t]() {
      EpisodeRecord r = t.run();
      Stamp(t.identity, &r);
      return ToJson(r);
    };
    jobs.push_back(std::move(job));
  }
  RunnerOptions ropt = runner;
  ropt.label = s.suite;
  const auto t0 = std::chrono::steady_clock::now();
  const RunnerSummary summary =
      RunTrials(jobs, (fs::path(run_dir) / "trials.jsonl").string(), ropt);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // wall time of this invocation (a resumed run counts only its own part)
  run["wall_time_s"] = wall;
  run["trials_run"] = summary.run;
  run["trials_skipped"] = summary.skipped;
  run["trials_failed"] = summary.failed;
  if (summary.unfinished > 0) run["trials_unfinished"] = summary.unfinished;
  WriteJson(run_json, run);
  spdlog::info("{}{}: {} trials run ({} failed), {} skipped, {:.1f} s wall", s.suite,
               runner.shard.IsWhole() ? "" : " shard " + runner.shard.Name(), summary.run,
               summary.failed, summary.skipped, wall);
  // A shard's tables would describe a part of the study: clothbench merge writes them.
  if (!runner.shard.IsWhole() && write_report && s.report)
    spdlog::info("shard {}: no report (clothbench merge writes it for the merged run)",
                 runner.shard.Name());
  else if (write_report && s.report && !StopRequested())
    s.report(run_dir);
  return summary;
}

}  // namespace cb::bench
