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

RunnerSummary RunSuite(const SuiteRun& s, const std::string& run_dir, const RunnerOptions& runner,
                       const std::string& command_line, bool write_report) {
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
  const fs::path run_json = fs::path(run_dir) / "run.json";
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
  WriteJson(run_json, run);
  spdlog::info("{}: {} trials run ({} failed), {} skipped, {:.1f} s wall", s.suite, summary.run,
               summary.failed, summary.skipped, wall);
  if (write_report && s.report && !StopRequested()) s.report(run_dir);
  return summary;
}

}  // namespace cb::bench
