#include "benchmarks/suite/merge.h"

#include <algorithm>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "benchmarks/episode/episode_record.h"
#include "benchmarks/runner/shard.h"
#include "benchmarks/suite/suite.h"
#include "cell/error.h"

namespace cb::bench {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr size_t kMaxNamed = 50;  // missing trials named per shard; the rest are counted

struct ShardFolder {
  fs::path dir;
  json run;
  Shard shard;
  std::vector<std::string> trial_ids;  // the shard's, in list order
};

std::string Quote(const std::string& s) { return "'" + s + "'"; }

json ReadRunJson(const fs::path& dir) {
  const fs::path file = dir / "run.json";
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw Error(dir.string() + ": not a folder");
  std::ifstream in(file);
  if (!in)
    throw Error(file.string() +
                ": missing: not a run folder (clothbench run SUITE --shard K/N writes one)");
  const json j = json::parse(in, nullptr, false);
  if (j.is_discarded()) throw Error(file.string() + ": not valid JSON");
  if (!j.is_object()) throw Error(file.string() + ": not a JSON object");
  return j;
}

std::vector<std::string> StringList(const json& j, const fs::path& file, const std::string& key) {
  if (!j.is_array()) throw Error(file.string() + ": '" + key + "' is not an array of trial ids");
  std::vector<std::string> out;
  for (const auto& v : j) {
    if (!v.is_string()) throw Error(file.string() + ": '" + key + "' holds a non-string");
    out.push_back(v.get<std::string>());
  }
  return out;
}

ShardFolder ReadShardFolder(const fs::path& dir) {
  ShardFolder f;
  f.dir = dir;
  f.run = ReadRunJson(dir);
  const fs::path file = dir / "run.json";
  if (!f.run.contains("trial_ids"))
    throw Error(file.string() + ": no 'trial_ids': not written by clothbench run");
  const std::vector<std::string> all = StringList(f.run["trial_ids"], file, "trial_ids");
  if (!f.run.contains("shard"))
    throw Error(file.string() +
                ": no 'shard' member: the folder holds a whole run, not a shard (made without "
                "--shard K/N)");
  const json& s = f.run["shard"];
  if (!s.is_object() || !s.value("index", json()).is_number_integer() ||
      !s.value("count", json()).is_number_integer() || !s.contains("trial_ids"))
    throw Error(file.string() + ": 'shard' needs an integer 'index' and 'count' and 'trial_ids'");
  f.shard = {s["index"].get<int>(), s["count"].get<int>()};
  std::string why;
  if (!f.shard.IsValid(&why)) throw Error(file.string() + ": shard: " + why);
  f.trial_ids = StringList(s["trial_ids"], file, "shard.trial_ids");
  if (f.trial_ids != ShardOf(all, f.shard))
    throw Error(file.string() + ": shard.trial_ids is not shard " + f.shard.Name() +
                " of trial_ids (" + kShardRule + ")");
  return f;
}

// "YYYY-MM-DDTHH:MM:SSZ" (UtcNow) as seconds since the epoch; -1 when unreadable.
double ParseUtc(const json& j) {
  if (!j.is_string()) return -1;
  std::tm tm{};
  std::istringstream in(j.get<std::string>());
  in >> std::get_time(&tm, "%Y-%m-%dT%H:%M:%SZ");
  if (in.fail()) return -1;
  return static_cast<double>(timegm(&tm));
}

std::string ReadBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Every regular file below `dir` but its run.json and trials.jsonl, as paths relative to it.
std::vector<fs::path> OtherFiles(const fs::path& dir) {
  std::vector<fs::path> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    const fs::path rel = fs::relative(e.path(), dir);
    if (rel == "run.json" || rel == "trials.jsonl") continue;
    out.push_back(rel);
  }
  std::sort(out.begin(), out.end());
  return out;
}

void WriteText(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out << text;
  if (!out.flush()) throw Error(file.string() + ": cannot write");
}

}  // namespace

MergeSummary MergeShards(const std::string& out_dir, const std::vector<std::string>& shard_dirs,
                         const std::string& command_line) {
  if (shard_dirs.empty()) throw Error("merge: no shard folder given");
  std::vector<ShardFolder> shards;
  for (const auto& d : shard_dirs) shards.push_back(ReadShardFolder(d));

  // one study: one build, one suite, one shard count, one run definition
  const ShardFolder& first = shards.front();
  const fs::path first_json = first.dir / "run.json";
  for (const ShardFolder& s : shards) {
    const fs::path file = s.dir / "run.json";
    const std::string rev = s.run.value("git_revision", std::string("unknown"));
    const std::string rev0 = first.run.value("git_revision", std::string("unknown"));
    if (rev != rev0)
      throw Error(file.string() + ": git revision " + Quote(rev) + " differs from " + Quote(rev0) +
                  " of " + first_json.string() +
                  ": the shards of one study must come from one build");
    if (s.run.value("suite", std::string()) != first.run.value("suite", std::string()))
      throw Error(file.string() + ": suite " + Quote(s.run.value("suite", std::string())) +
                  " differs from " + Quote(first.run.value("suite", std::string())) + " of " +
                  first_json.string());
    if (s.shard.count != first.shard.count)
      throw Error(file.string() + ": shard " + s.shard.Name() + " is one of " +
                  std::to_string(s.shard.count) + ", " + first_json.string() + " one of " +
                  std::to_string(first.shard.count));
    const std::string diff = RunDefinitionDifference(first.run, s.run);
    if (!diff.empty())
      throw Error(file.string() + ": the run differs from " + first_json.string() + " (" + diff +
                  "): the shards were made with different options");
  }
  const int count = first.shard.count;
  std::map<int, const ShardFolder*> by_index;
  for (const ShardFolder& s : shards) {
    const auto [at, fresh] = by_index.emplace(s.shard.index, &s);
    if (!fresh)
      throw Error(s.dir.string() + ": shard " + s.shard.Name() + " given twice (also " +
                  at->second->dir.string() + ")");
  }

  // the records, each in its own shard
  MergeSummary summary;
  std::map<std::string, json> records;
  for (const auto& [index, s] : by_index) {
    const EpisodesFile file = ReadEpisodesJsonl(s->dir / "trials.jsonl");
    const std::set<std::string> mine(s->trial_ids.begin(), s->trial_ids.end());
    for (const std::string& w : file.warnings) summary.warnings.push_back(w);
    for (const EpisodeRecord& r : file.trials) {
      if (!mine.count(r.trial_id))
        throw Error(file.path.string() + ":" + std::to_string(r.line) + ": trial " +
                    Quote(r.trial_id) + " is not in shard " + s->shard.Name());
      records[r.trial_id] = ToJson(r);
    }
  }

  // every trial of the list, or the missing ones named
  const std::vector<std::string> all = first.run["trial_ids"].get<std::vector<std::string>>();
  std::ostringstream missing;
  size_t n_missing = 0;
  for (int k = 0; k < count; ++k) {
    const Shard shard{k, count};
    const auto it = by_index.find(k);
    const std::vector<std::string> ids =
        it == by_index.end() ? ShardOf(all, shard) : it->second->trial_ids;
    std::vector<std::string> absent;
    for (const auto& id : ids)
      if (!records.count(id)) absent.push_back(id);
    if (absent.empty()) continue;
    n_missing += absent.size();
    missing << "\n  ";
    if (it == by_index.end())
      missing << "shard " << shard.Name() << ": no folder given, its " << absent.size()
              << " trials: ";
    else
      missing << it->second->dir.string() << " (shard " << shard.Name() << "): " << absent.size()
              << " of " << ids.size() << " trials: ";
    for (size_t i = 0; i < absent.size() && i < kMaxNamed; ++i)
      missing << (i ? ", " : "") << absent[i];
    if (absent.size() > kMaxNamed) missing << " and " << absent.size() - kMaxNamed << " more";
    if (it != by_index.end())
      missing << " (finish them with the shard's command and --resume " << it->second->dir.string()
              << ")";
  }
  if (n_missing > 0)
    throw Error("merge: " + std::to_string(n_missing) + " of " + std::to_string(all.size()) +
                " trials have no record:" + missing.str());

  // the output folder: new, or an earlier merge's
  const fs::path out(out_dir);
  std::error_code ec;
  for (const ShardFolder& s : shards)
    if (fs::exists(out, ec) && fs::equivalent(out, s.dir, ec))
      throw Error(out_dir + ": is the folder of shard " + s.shard.Name() +
                  ": merge into a new folder");
  if (fs::exists(out / "trials.jsonl")) {
    const json before = ReadRunJson(out);
    if (!before.contains("merged"))
      throw Error(out_dir +
                  ": holds a run that is not a merge (trials.jsonl without a merged "
                  "run.json): merge into a new folder");
  }

  // other files (strips, pictures, states made on demand) at their relative paths; a path that
  // two shards both wrote (a state shared by trials of two shards) must hold the same bytes
  std::map<fs::path, fs::path> copies;  // relative path -> the shard file it comes from
  for (const auto& [index, s] : by_index) {
    for (const fs::path& rel : OtherFiles(s->dir)) {
      const fs::path src = s->dir / rel;
      const auto seen = copies.find(rel);
      if (seen == copies.end()) {
        copies[rel] = src;
      } else if (ReadBytes(src) != ReadBytes(seen->second)) {
        throw Error(src.string() + ": differs from " + seen->second.string() + " (both would be " +
                    (out / rel).string() + ")");
      }
    }
  }
  CreateRunFolder(out_dir);
  for (const auto& [rel, src] : copies) {
    fs::create_directories((out / rel).parent_path());
    fs::copy_file(src, out / rel, fs::copy_options::overwrite_existing, ec);
    if (ec)
      throw Error(src.string() + ": cannot copy to " + (out / rel).string() + ": " + ec.message());
  }
  summary.files_copied = static_cast<int>(copies.size());

  // the records in the order of the suite's trial list
  std::string lines;
  for (const auto& id : all) {
    const json& r = records.at(id);
    lines += r.dump() + "\n";
    if (r.value("status", std::string("ok")) != "ok") ++summary.failed;
  }
  summary.trials = static_cast<int>(all.size());
  summary.shards = count;

  // run.json: the definition of shard 0, this merge's provenance
  json run = by_index.begin()->second->run;
  run.erase("shard");
  run.erase("trials_unfinished");
  run["command"] = command_line;
  double start = -1, end = -1, wall_sum = 0;
  std::set<std::string> machines;
  json from = json::array();
  for (const auto& [index, s] : by_index) {
    const double t0 = ParseUtc(s->run.value("date", json()));
    const double wall = s->run.value("wall_time_s", 0.0);
    wall_sum += wall;
    if (t0 >= 0) {
      if (start < 0 || t0 < start) start = t0;
      end = std::max(end, t0 + wall);
    }
    machines.insert(s->run.value("machine", std::string("unknown")));
    from.push_back({{"folder", s->dir.string()},
                    {"shard", s->shard.Name()},
                    {"command", s->run.value("command", std::string())},
                    {"date", s->run.value("date", std::string())},
                    {"machine", s->run.value("machine", std::string())},
                    {"wall_time_s", wall},
                    {"trials_run", s->run.value("trials_run", 0)},
                    {"trials_skipped", s->run.value("trials_skipped", 0)},
                    {"trials", s->trial_ids.size()}});
  }
  json earliest = json(nullptr);
  for (const auto& [index, s] : by_index)
    if (ParseUtc(s->run.value("date", json())) == start) earliest = s->run["date"];
  run["date"] = earliest;
  std::string machine;
  for (const auto& m : machines) machine += (machine.empty() ? "" : "; ") + m;
  run["machine"] = machine;
  // elapsed from the first shard's start to the last one's end (dates to the second); a
  // resumed shard counts from its last start
  run["wall_time_s"] = start >= 0 ? end - start : wall_sum;
  run["trials_run"] = summary.trials;
  run["trials_skipped"] = 0;
  run["trials_failed"] = summary.failed;
  run["merged"] = {
      {"shards", count}, {"rule", kShardRule}, {"shard_wall_time_s_sum", wall_sum}, {"from", from}};
  WriteText(out / "trials.jsonl", lines);
  WriteText(out / "run.json", run.dump(2) + "\n");
  return summary;
}

}  // namespace cb::bench
