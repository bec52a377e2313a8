#include "benchmarks/report/trials.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "cell/error.h"

namespace cb::report {
namespace {

using nlohmann::json;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

[[noreturn]] void Fail(const std::string& where, const std::string& field,
                       const std::string& problem) {
  throw cb::Error(where + ": field '" + field + "': " + problem);
}

const json* Find(const json& j, const std::string& key) {
  const auto it = j.find(key);
  return it == j.end() ? nullptr : &*it;
}

std::string GetString(const json& j, const std::string& key, const std::string& where,
                      const std::string& prefix, bool required, const std::string& fallback = "") {
  const json* v = Find(j, key);
  if (v == nullptr || (!required && v->is_null())) {
    if (required) Fail(where, prefix + key, "missing (expected a string)");
    return fallback;
  }
  if (!v->is_string()) Fail(where, prefix + key, "expected a string, got " + v->dump());
  return v->get<std::string>();
}

// Every integer field is an int; a value outside its range is an error, not a wrapped number.
int GetInt(const json& j, const std::string& key, const std::string& where,
           const std::string& prefix, bool required, int fallback = 0) {
  const json* v = Find(j, key);
  if (v == nullptr || (!required && v->is_null())) {
    if (required) Fail(where, prefix + key, "missing (expected an integer)");
    return fallback;
  }
  constexpr double kLo = std::numeric_limits<int>::min(), kHi = std::numeric_limits<int>::max();
  double d = 0;
  if (v->is_number_unsigned()) {
    d = static_cast<double>(v->get<std::uint64_t>());
  } else if (v->is_number_integer()) {
    d = static_cast<double>(v->get<std::int64_t>());
  } else if (v->is_number_float()) {
    // 3.0 written by a float formatter is still an integer
    d = v->get<double>();
    if (d != std::trunc(d)) Fail(where, prefix + key, "expected an integer, got " + v->dump());
  } else {
    Fail(where, prefix + key, "expected an integer, got " + v->dump());
  }
  // the range check also keeps the cast below defined (a double beyond int is UB to convert)
  if (!(d >= kLo && d <= kHi))
    Fail(where, prefix + key, "integer " + v->dump() + " is out of range");
  return static_cast<int>(d);
}

// Numbers may be null: the runner's JSON writer turns NaN (no measurement) into null.
double GetNumber(const json& j, const std::string& key, const std::string& where,
                 const std::string& prefix, bool required, double fallback = kNaN) {
  const json* v = Find(j, key);
  if (v == nullptr) {
    if (required) Fail(where, prefix + key, "missing (expected a number)");
    return fallback;
  }
  if (v->is_null()) return kNaN;
  if (!v->is_number()) Fail(where, prefix + key, "expected a number, got " + v->dump());
  return v->get<double>();
}

void ReadTimings(const json& j, const std::string& where, const std::string& prefix,
                 IterationRecord* it) {
  const json* t = Find(j, "timings_ms");
  if (t == nullptr || t->is_null()) return;
  if (!t->is_object()) Fail(where, prefix + "timings_ms", "expected an object");
  for (const auto& [name, value] : t->items()) {
    if (name == "stages") {
      if (value.is_null()) continue;
      if (!value.is_object()) Fail(where, prefix + "timings_ms.stages", "expected an object");
      for (const auto& [stage, ms] : value.items()) {
        if (ms.is_null()) continue;
        if (!ms.is_number()) {
          Fail(where, prefix + "timings_ms.stages." + stage, "expected a number");
        }
        it->stage_timings_ms[stage] = ms.get<double>();
      }
    } else if (value.is_number()) {
      it->timings_ms[name] = value.get<double>();
    } else if (!value.is_null()) {
      Fail(where, prefix + "timings_ms." + name, "expected a number");
    }
  }
}

}  // namespace

TrialRecord ParseTrialRecord(const json& j, const std::string& where) {
  if (!j.is_object()) throw cb::Error(where + ": expected a JSON object (one trial per line)");
  TrialRecord t;
  t.suite = GetString(j, "suite", where, "", false);
  t.trial_id = GetString(j, "trial_id", where, "", true);
  t.config = GetString(j, "config", where, "", true);
  t.config_index = GetInt(j, "config_index", where, "", true);
  // seeds are unsigned 64-bit (std::mt19937_64): read them without a signed detour
  if (const json* seed = Find(j, "config_seed"); seed != nullptr && !seed->is_null()) {
    if (!seed->is_number_unsigned()) {
      Fail(where, "config_seed", "expected a non-negative integer, got " + seed->dump());
    }
    t.config_seed = seed->get<std::uint64_t>();
  }
  t.method = GetString(j, "method", where, "", true);
  t.status = GetString(j, "status", where, "", true);
  if (t.status != "ok" && t.status != "failed") {
    Fail(where, "status", "expected \"ok\" or \"failed\", got \"" + t.status + "\"");
  }
  t.failure = GetString(j, "failure", where, "", false);
  t.halt = GetString(j, "halt", where, "", true);
  t.max_iterations = GetInt(j, "max_iterations", where, "", true);
  if (t.max_iterations < 0) Fail(where, "max_iterations", "must be >= 0");
  t.flatness_target = GetNumber(j, "flatness_target", where, "", false, 100.0);
  t.wall_time_s = GetNumber(j, "wall_time_s", where, "", false);

  const json* its = Find(j, "iterations");
  if (its == nullptr) Fail(where, "iterations", "missing (expected an array)");
  if (!its->is_array()) Fail(where, "iterations", "expected an array");
  for (size_t k = 0; k < its->size(); ++k) {
    const json& ij = (*its)[k];
    const std::string prefix = "iterations[" + std::to_string(k) + "].";
    if (!ij.is_object()) Fail(where, "iterations[" + std::to_string(k) + "]", "expected an object");
    IterationRecord it;
    it.iter = GetInt(ij, "iter", where, prefix, true);
    if (it.iter < 0) Fail(where, prefix + "iter", "must be >= 0");
    it.global_flatness = GetNumber(ij, "global_flatness", where, prefix, true);
    it.local_flatness = GetNumber(ij, "local_flatness", where, prefix, true);
    it.global_flatness_raw = GetNumber(ij, "global_flatness_raw", where, prefix, false);
    it.local_flatness_raw = GetNumber(ij, "local_flatness_raw", where, prefix, false);
    it.coverage = GetNumber(ij, "coverage", where, prefix, false);
    it.wrinkle_count = GetInt(ij, "wrinkle_count", where, prefix, false, -1);
    const json* action = Find(ij, "action");
    it.has_action = action != nullptr && !action->is_null();
    const json* outcome = Find(ij, "outcome");
    if (outcome != nullptr && outcome->is_object()) {
      it.outcome_status = GetString(*outcome, "status", where, prefix + "outcome.", false);
    }
    ReadTimings(ij, where, prefix, &it);
    t.iterations.push_back(std::move(it));
  }
  std::stable_sort(
      t.iterations.begin(), t.iterations.end(),
      [](const IterationRecord& a, const IterationRecord& b) { return a.iter < b.iter; });
  for (size_t k = 1; k < t.iterations.size(); ++k) {
    if (t.iterations[k].iter == t.iterations[k - 1].iter) {
      Fail(where, "iterations", "iter " + std::to_string(t.iterations[k].iter) + " appears twice");
    }
  }
  return t;
}

TrialsFile ReadTrialsJsonl(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw cb::Error(file.string() + ": cannot open trials file");
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(std::move(line));
  }
  if (in.bad()) throw cb::Error(file.string() + ": read error");
  // index of the last non-blank line: the only one allowed to be cut short
  int last = -1;
  for (int i = 0; i < static_cast<int>(lines.size()); ++i) {
    if (lines[i].find_first_not_of(" \t") != std::string::npos) last = i;
  }

  TrialsFile out;
  out.path = file;
  std::map<std::string, size_t> index_of;  // trial_id -> position in out.trials
  for (int i = 0; i <= last; ++i) {
    const std::string& line = lines[i];
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    const std::string where = file.string() + ":" + std::to_string(i + 1);
    json j;
    try {
      j = json::parse(line);
    } catch (const json::parse_error& e) {
      if (i == last) {
        out.warnings.push_back(where + ": last line is not valid JSON (a write cut short?), " +
                               "skipped: " + e.what());
        break;
      }
      throw cb::Error(where + ": malformed trial record (not valid JSON): " + e.what());
    } catch (const json::exception& e) {
      // valid syntax the library cannot hold (a number beyond double): not a write cut short
      throw cb::Error(where + ": malformed trial record: " + e.what());
    }
    TrialRecord t = ParseTrialRecord(j, where);
    t.line = i + 1;
    const auto found = index_of.find(t.trial_id);
    if (found != index_of.end()) {
      TrialRecord& old = out.trials[found->second];
      out.warnings.push_back(where + ": trial '" + t.trial_id + "' repeats line " +
                             std::to_string(old.line) + "; the later record is used");
      old = std::move(t);
      continue;
    }
    index_of[t.trial_id] = out.trials.size();
    out.trials.push_back(std::move(t));
  }
  std::sort(out.trials.begin(), out.trials.end(),
            [](const TrialRecord& a, const TrialRecord& b) { return a.trial_id < b.trial_id; });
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
