#include "benchmarks/runner/trial_runner.h"

#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <sstream>
#include <thread>

#include "cell/error.h"

namespace cb::bench {
namespace {

std::atomic<bool> g_stop{false};

void OnSignal(int sig) {
  if (g_stop.exchange(true)) {
    std::signal(sig, SIG_DFL);
    std::raise(sig);
  }
}

// A run killed while writing a record leaves that record's line cut short as the file's last
// line. Appending after it would bury it in the middle of the file, where every reader refuses
// it, so the file is cut back to the end of its last complete line. Only the last non-blank line
// is looked at (the readers' rule, benchmarks/report/trials.h): a malformed line before it was
// not left by a crash of ours, and the readers report it with its line number.
void RepairTornTail(const std::string& trials_path) {
  std::error_code ec;
  if (!std::filesystem::exists(trials_path, ec)) return;
  std::string text;
  {
    std::ifstream in(trials_path, std::ios::binary);
    if (!in) throw Error(trials_path + ": cannot open for reading");
    std::ostringstream s;
    s << in.rdbuf();
    text = s.str();
  }
  // [begin, end) of the last line holding anything but blanks
  size_t end = text.find_last_not_of(" \t\r\n");
  if (end == std::string::npos) return;  // empty or blank lines only
  ++end;
  const size_t nl = text.rfind('\n', end - 1);
  const size_t begin = nl == std::string::npos ? 0 : nl + 1;
  bool complete = false;
  try {
    complete = nlohmann::json::parse(text.substr(begin, end - begin)).is_object();
  } catch (const nlohmann::json::exception&) {
  }
  if (complete) {
    // A whole record whose newline did not make it: end the line, so the next record starts
    // on its own.
    if (text.back() != '\n') {
      std::ofstream out(trials_path, std::ios::binary | std::ios::app);
      out << "\n";
      if (!out.flush()) throw Error(trials_path + ": cannot append a newline");
    }
    return;
  }
  std::filesystem::resize_file(trials_path, begin, ec);
  if (ec) throw Error(trials_path + ": cannot cut the incomplete last line: " + ec.message());
  spdlog::warn("{}: last line is not a complete trial record (a write cut short?): dropped {} "
               "bytes",
               trials_path, text.size() - begin);
}

}  // namespace

void InstallStopHandler() {
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
}

bool StopRequested() { return g_stop.load(); }

void RequestStopForTesting() { g_stop.store(true); }

void ResetStop() { g_stop.store(false); }

std::set<std::string> FinishedTrialIds(const std::string& trials_path) {
  std::set<std::string> ids;
  std::ifstream in(trials_path);
  if (!in) return ids;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    try {
      const auto j = nlohmann::json::parse(line);
      if (j.contains("trial_id")) ids.insert(j["trial_id"].get<std::string>());
    } catch (const nlohmann::json::exception&) {
      // A line cut by a crash mid-write: that trial did not finish, so it runs again.
    }
  }
  return ids;
}

RunnerSummary RunTrials(const std::vector<TrialJob>& jobs, const std::string& trials_path,
                        const RunnerOptions& options) {
  std::set<std::string> ids;
  for (const auto& j : jobs)
    if (!ids.insert(j.trial_id).second) throw Error("duplicate trial id '" + j.trial_id + "'");

  std::string why;
  if (!options.shard.IsValid(&why)) throw Error("trial runner: " + why);
  std::vector<std::string> all_ids;
  for (const auto& j : jobs) all_ids.push_back(j.trial_id);
  const std::vector<size_t> positions = ShardPositions(all_ids, options.shard);
  if (options.list_only) {
    RunnerSummary listed;
    for (size_t i : positions) {
      std::cout << jobs[i].trial_id << "\n";
      ++listed.skipped;
    }
    std::cout.flush();
    return listed;
  }
  const std::set<std::string> done =
      options.resume ? FinishedTrialIds(trials_path) : std::set<std::string>{};
  std::vector<const TrialJob*> todo;
  RunnerSummary summary;
  for (size_t i : positions) {
    const TrialJob& j = jobs[i];
    if (done.count(j.trial_id)) {
      ++summary.skipped;
    } else {
      todo.push_back(&j);
    }
  }
  if (!options.resume) {
    // A fresh run starts a fresh file: never mix two runs' trials.
    std::ofstream truncate(trials_path, std::ios::trunc);
    if (!truncate) throw Error(trials_path + ": cannot open for writing");
  } else {
    RepairTornTail(trials_path);
  }
  std::ofstream out(trials_path, std::ios::app);
  if (!out) throw Error(trials_path + ": cannot open for appending");

  std::mutex mu;  // guards out, summary, progress
  std::atomic<size_t> next{0};
  int finished = 0;
  const auto t0 = std::chrono::steady_clock::now();
  auto worker = [&]() {
    for (;;) {
      if (StopRequested()) return;
      const size_t k = next.fetch_add(1);
      if (k >= todo.size()) return;
      const TrialJob& job = *todo[k];
      nlohmann::json rec;
      bool failed = false;
      try {
        rec = job.run();
        if (!rec.contains("trial_id")) rec["trial_id"] = job.trial_id;
        failed = rec.value("status", "ok") != "ok";
      } catch (const std::exception& e) {
        rec = job.failure_fields;
        rec["trial_id"] = job.trial_id;
        rec["status"] = "failed";
        rec["halt"] = "error";
        rec["failure"] = e.what();
        rec["iterations"] = nlohmann::json::array();
        failed = true;
      }
      std::lock_guard<std::mutex> lock(mu);
      out << rec.dump() << "\n";
      out.flush();
      ++summary.run;
      if (failed) ++summary.failed;
      ++finished;
      const double el =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double eta = el / finished * static_cast<double>(todo.size() - finished);
      spdlog::info("{} {}/{} {} done{} ({:.0f} s, ETA {:.0f} s)", options.label, finished,
                   todo.size(), job.trial_id, failed ? " [FAILED]" : "", el, eta);
      if (options.on_trial_done)
        options.on_trial_done(finished, static_cast<int>(todo.size()), job.trial_id, failed);
    }
  };
  const int n = std::max(1, std::min<int>(options.jobs, static_cast<int>(todo.size())));
  std::vector<std::thread> threads;
  for (int i = 1; i < n; ++i) threads.emplace_back(worker);
  worker();
  for (auto& t : threads) t.join();
  summary.unfinished = static_cast<int>(todo.size()) - finished;
  if (StopRequested())
    spdlog::warn("stopped on request: {} of {} trials finished; rerun with --resume", finished,
                 todo.size());
  return summary;
}

void CreateRunFolder(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw Error(dir + ": cannot create run folder: " + ec.message());
}

}  // namespace cb::bench
