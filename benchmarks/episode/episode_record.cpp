#include "benchmarks/episode/episode_record.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>

#include "cell/error.h"

namespace cb::bench {
namespace {

using nlohmann::json;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

json Num(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

json NumList(const std::vector<double>& v) {
  json a = json::array();
  for (double x : v) a.push_back(Num(x));
  return a;
}

// Field readers: "<where>: field '<name>': <problem>".
[[noreturn]] void Bad(const std::string& where, const std::string& name, const std::string& what) {
  throw Error(where + ": field '" + name + "': " + what);
}

const json& Field(const json& j, const std::string& name, const std::string& where) {
  if (!j.is_object()) throw Error(where + ": not a JSON object");
  const auto it = j.find(name);
  if (it == j.end()) Bad(where, name, "missing");
  return *it;
}

std::string Str(const json& j, const std::string& name, const std::string& where) {
  const json& v = Field(j, name, where);
  if (!v.is_string()) Bad(where, name, "expected a string, got " + v.dump());
  return v.get<std::string>();
}

double Dbl(const json& j, const std::string& name, const std::string& where) {
  const json& v = Field(j, name, where);
  if (v.is_null()) return kNaN;
  if (!v.is_number()) Bad(where, name, "expected a number or null, got " + v.dump());
  return v.get<double>();
}

int Int(const json& j, const std::string& name, const std::string& where) {
  const json& v = Field(j, name, where);
  if (!v.is_number_integer()) Bad(where, name, "expected an integer, got " + v.dump());
  if (v.is_number_unsigned() && v.get<uint64_t>() > uint64_t{std::numeric_limits<int>::max()})
    Bad(where, name, "integer " + v.dump() + " is out of range");
  const auto x = v.get<int64_t>();
  if (x < std::numeric_limits<int>::min() || x > std::numeric_limits<int>::max())
    Bad(where, name, "integer " + v.dump() + " is out of range");
  return static_cast<int>(x);
}

bool Bool(const json& j, const std::string& name, const std::string& where) {
  const json& v = Field(j, name, where);
  if (!v.is_boolean()) Bad(where, name, "expected true or false, got " + v.dump());
  return v.get<bool>();
}

const json& Obj(const json& j, const std::string& name, const std::string& where) {
  const json& v = Field(j, name, where);
  if (!v.is_object()) Bad(where, name, "expected an object");
  return v;
}

const json& Arr(const json& j, const std::string& name, const std::string& where) {
  const json& v = Field(j, name, where);
  if (!v.is_array()) Bad(where, name, "expected an array");
  return v;
}

std::vector<double> DblList(const json& j, const std::string& name, const std::string& where) {
  std::vector<double> out;
  for (const json& v : Arr(j, name, where)) {
    if (v.is_null()) out.push_back(kNaN);
    else if (v.is_number()) out.push_back(v.get<double>());
    else Bad(where, name, "expected numbers or null");
  }
  return out;
}

policies::HaltReason Halt(const json& j, const std::string& name, const std::string& where) {
  const std::string s = Str(j, name, where);
  try {
    return policies::HaltFromName(s);
  } catch (const Error& e) {
    Bad(where, name, e.what());
  }
}

OutcomeStatus Status(const std::string& s, const std::string& where) {
  if (s == "ok") return OutcomeStatus::kOk;
  if (s == "refused") return OutcomeStatus::kRefused;
  if (s == "failed") return OutcomeStatus::kFailed;
  Bad(where, "status", "expected ok, refused or failed, got '" + s + "'");
}

json PerceptionJson(const PerceptionRecord& p) {
  return {{"wrinkle_count", p.wrinkle_count},
          {"max_flattening_distance", Num(p.max_flattening_distance)},
          {"global_flatness_raw", Num(p.global_flatness_raw)},
          {"global_flatness", Num(p.global_flatness)},
          {"local_flatness_raw", Num(p.local_flatness_raw)},
          {"local_flatness", Num(p.local_flatness)},
          {"coverage", Num(p.coverage)},
          {"grasp_candidates", p.grasp_candidates},
          {"border_pixels", p.border_pixels},
          {"camera_position", p.camera_position ? json{p.camera_position->x(),
                                                       p.camera_position->y(),
                                                       p.camera_position->z()}
                                                : json(nullptr)}};
}

PerceptionRecord PerceptionFrom(const json& j, const std::string& w, int schema) {
  PerceptionRecord p;
  p.wrinkle_count = Int(j, "wrinkle_count", w);
  p.max_flattening_distance = Dbl(j, "max_flattening_distance", w);
  p.global_flatness_raw = Dbl(j, "global_flatness_raw", w);
  p.global_flatness = Dbl(j, "global_flatness", w);
  p.local_flatness_raw = Dbl(j, "local_flatness_raw", w);
  p.local_flatness = Dbl(j, "local_flatness", w);
  p.coverage = Dbl(j, "coverage", w);
  p.grasp_candidates = Int(j, "grasp_candidates", w);
  p.border_pixels = Int(j, "border_pixels", w);
  // schema 3 added it: required there, absent before
  if (schema >= 3 && !Field(j, "camera_position", w).is_null()) {
    const std::vector<double> c = DblList(j, "camera_position", w);
    if (c.size() != 3) Bad(w, "camera_position", "expected 3 numbers");
    p.camera_position = Eigen::Vector3d(c[0], c[1], c[2]);
  }
  return p;
}

json ActionJson(const ActionRecord& a) {
  const OutcomeRecord& o = a.outcome;
  json touch = json::array();
  for (bool b : o.touch) touch.push_back(b);
  json j = {{"kind", a.kind},
            {"label", a.label},
            {"params", a.params},
            {"outcome",
             {{"status", ToString(o.status)},
              {"reason", o.reason},
              {"touch", touch},
              {"settled", o.settled},
              {"settle_time", Num(o.settle_time)},
              {"action_time", Num(o.action_time)}}}};
  if (o.slipped_nodes > 0 || o.grasp_lost) {
    j["outcome"]["slipped_nodes"] = o.slipped_nodes;
    j["outcome"]["grasp_lost"] = o.grasp_lost;
  }
  if (a.held)
    j["held"] = {{"held_nodes", a.held->held_nodes},
                 {"held_min_z", NumList(a.held->held_min_z)},
                 {"held_mean_z", NumList(a.held->held_mean_z)}};
  else
    j["held"] = nullptr;
  return j;
}

ActionRecord ActionFrom(const json& j, const std::string& w) {
  ActionRecord a;
  a.kind = Str(j, "kind", w);
  a.label = Str(j, "label", w);
  a.params = Obj(j, "params", w);
  const json& o = Obj(j, "outcome", w + ": outcome");
  const std::string ow = w + ": outcome";
  a.outcome.status = Status(Str(o, "status", ow), ow);
  a.outcome.reason = Str(o, "reason", ow);
  for (const json& t : Arr(o, "touch", ow)) {
    if (!t.is_boolean()) Bad(ow, "touch", "expected booleans");
    a.outcome.touch.push_back(t.get<bool>());
  }
  a.outcome.settled = Bool(o, "settled", ow);
  a.outcome.settle_time = Dbl(o, "settle_time", ow);
  a.outcome.action_time = Dbl(o, "action_time", ow);
  if (o.contains("slipped_nodes")) {
    if (!o["slipped_nodes"].is_number_integer() || o["slipped_nodes"].get<int>() < 0)
      Bad(ow, "slipped_nodes", "expected a whole number >= 0");
    a.outcome.slipped_nodes = o["slipped_nodes"].get<int>();
  }
  if (o.contains("grasp_lost")) a.outcome.grasp_lost = Bool(o, "grasp_lost", ow);
  const json& h = Field(j, "held", w);
  if (!h.is_null()) {
    const std::string hw = w + ": held";
    HeldRecord r;
    for (const json& n : Arr(h, "held_nodes", hw)) {
      if (!n.is_number_integer()) Bad(hw, "held_nodes", "expected integers");
      r.held_nodes.push_back(n.get<int>());
    }
    r.held_min_z = DblList(h, "held_min_z", hw);
    r.held_mean_z = DblList(h, "held_mean_z", hw);
    a.held = r;
  }
  return a;
}

json TimingsJson(const Timings& t) {
  return {{"capture_ms", t.capture_ms}, {"parse_ms", t.parse_ms},   {"decide_ms", t.decide_ms},
          {"act_ms", t.act_ms},         {"stages_ms", t.stages_ms}, {"actions_ms", t.actions_ms}};
}

Timings TimingsFrom(const json& j, const std::string& w) {
  Timings t;
  t.capture_ms = Dbl(j, "capture_ms", w);
  t.parse_ms = Dbl(j, "parse_ms", w);
  t.decide_ms = Dbl(j, "decide_ms", w);
  t.act_ms = Dbl(j, "act_ms", w);
  for (const auto& [k, v] : Obj(j, "stages_ms", w).items()) {
    if (!v.is_number()) Bad(w, "stages_ms", "expected numbers");
    t.stages_ms[k] = v.get<double>();
  }
  t.actions_ms = DblList(j, "actions_ms", w);
  return t;
}

json IterationJson(const IterationRecord& it) {
  json actions = json::array();
  for (const auto& a : it.actions) actions.push_back(ActionJson(a));
  return {{"iter", it.iter},
          {"perception", it.perception ? PerceptionJson(*it.perception) : json(nullptr)},
          {"referee", it.referee ? RefereeToJson(*it.referee) : json(nullptr)},
          {"decision",
           {{"kind", it.decision.kind},
            {"halt", policies::HaltName(it.decision.halt)},
            {"why", it.decision.why},
            {"details", it.decision.details}}},
          {"actions", actions},
          {"judgement", it.judgement},
          {"timings", TimingsJson(it.timings)}};
}

IterationRecord IterationFrom(const json& j, const std::string& w, int schema) {
  IterationRecord it;
  it.iter = Int(j, "iter", w);
  const json& p = Field(j, "perception", w);
  if (!p.is_null()) it.perception = PerceptionFrom(p, w + ": perception", schema);
  if (schema >= 3 && !Field(j, "referee", w).is_null())
    it.referee = RefereeFromJson(j.at("referee"), w + ": referee");
  const std::string dw = w + ": decision";
  const json& d = Obj(j, "decision", w);
  it.decision.kind = Str(d, "kind", dw);
  it.decision.halt = Halt(d, "halt", dw);
  it.decision.why = Str(d, "why", dw);
  it.decision.details = Obj(d, "details", dw);
  const json& actions = Arr(j, "actions", w);
  for (size_t k = 0; k < actions.size(); ++k)
    it.actions.push_back(ActionFrom(actions[k], w + ": action " + std::to_string(k)));
  it.judgement = Obj(j, "judgement", w);
  it.timings = TimingsFrom(Obj(j, "timings", w), w + ": timings");
  return it;
}

bool Close(double a, double b, double rel) {
  if (a == b) return true;
  if (std::isnan(a) && std::isnan(b)) return true;
  return std::abs(a - b) <= std::max(1e-12, rel * std::max(std::abs(a), std::abs(b)));
}

std::string Diff(const json& a, const json& b, const std::string& path, double rel) {
  if (a.is_number() && b.is_number()) {
    if (Close(a.get<double>(), b.get<double>(), rel)) return "";
    return path + ": " + a.dump() + " vs " + b.dump();
  }
  if (a.type() != b.type()) return path + ": " + a.dump() + " vs " + b.dump();
  if (a.is_object()) {
    for (const auto& [k, v] : a.items()) {
      if (!b.contains(k)) return path + "/" + k + ": present vs absent";
      const std::string d = Diff(v, b[k], path + "/" + k, rel);
      if (!d.empty()) return d;
    }
    for (const auto& [k, v] : b.items())
      if (!a.contains(k)) return path + "/" + k + ": absent vs present";
    return "";
  }
  if (a.is_array()) {
    if (a.size() != b.size())
      return path + ": " + std::to_string(a.size()) + " vs " + std::to_string(b.size()) +
             " entries";
    for (size_t i = 0; i < a.size(); ++i) {
      const std::string d = Diff(a[i], b[i], path + "/" + std::to_string(i), rel);
      if (!d.empty()) return d;
    }
    return "";
  }
  return a == b ? "" : path + ": " + a.dump() + " vs " + b.dump();
}

}  // namespace

json ToJson(const EpisodeRecord& r) {
  json its = json::array();
  for (const auto& it : r.iterations) its.push_back(IterationJson(it));
  return {{"schema", r.schema},
          {"suite", r.suite},
          {"trial_id", r.trial_id},
          {"config", r.config},
          {"config_index", r.config_index},
          {"seed", r.seed},
          {"method", r.method},
          {"policy", r.policy},
          {"cell", r.cell},
          {"status", r.status},
          {"failure", r.failure},
          {"halt", policies::HaltName(r.halt)},
          {"halt_why", r.halt_why},
          {"max_iterations", r.max_iterations},
          {"actions", r.actions},
          {"iterations", its},
          {"trial", r.trial},
          {"result", r.result},
          {"sim_time_s", Num(r.sim_time_s)},
          {"timings", {{"wall_time_s", r.wall_time_s}}}};
}

EpisodeRecord EpisodeFromJson(const json& j, const std::string& where) {
  EpisodeRecord r;
  r.schema = Int(j, "schema", where);
  if (r.schema < kOldestEpisodeSchema || r.schema > kEpisodeSchema)
    Bad(where, "schema", "version " + std::to_string(r.schema) + ", this reader reads " +
                             std::to_string(kOldestEpisodeSchema) + " to " +
                             std::to_string(kEpisodeSchema) + " (docs/trials_format.md)");
  r.suite = Str(j, "suite", where);
  r.trial_id = Str(j, "trial_id", where);
  r.config = Str(j, "config", where);
  r.config_index = Int(j, "config_index", where);
  const json& seed = Field(j, "seed", where);
  if (!seed.is_number_unsigned() && !(seed.is_number_integer() && seed.get<int64_t>() >= 0))
    Bad(where, "seed", "expected a non-negative integer, got " + seed.dump());
  r.seed = seed.get<std::uint64_t>();
  r.method = Str(j, "method", where);
  r.policy = Str(j, "policy", where);
  r.cell = Str(j, "cell", where);
  r.status = Str(j, "status", where);
  if (r.status != "ok" && r.status != "failed")
    Bad(where, "status", "expected ok or failed, got '" + r.status + "'");
  r.failure = Str(j, "failure", where);
  r.halt = Halt(j, "halt", where);
  r.halt_why = Str(j, "halt_why", where);
  r.max_iterations = Int(j, "max_iterations", where);
  r.actions = Int(j, "actions", where);
  const json& its = Arr(j, "iterations", where);
  for (size_t k = 0; k < its.size(); ++k) {
    r.iterations.push_back(IterationFrom(its[k], where + ": iteration " + std::to_string(k), r.schema));
    if (r.iterations.back().iter != static_cast<int>(k))
      Bad(where, "iterations", "iteration " + std::to_string(k) + " has iter " +
                                   std::to_string(r.iterations.back().iter));
  }
  r.trial = Obj(j, "trial", where);
  r.result = Obj(j, "result", where);
  r.sim_time_s = Dbl(j, "sim_time_s", where);
  r.wall_time_s = Dbl(Obj(j, "timings", where), "wall_time_s", where + ": timings");
  return r;
}

EpisodesFile ReadEpisodesJsonl(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw Error(file.string() + ": cannot open trials file");
  EpisodesFile out;
  out.path = file;
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  size_t last = lines.size();
  while (last > 0 && lines[last - 1].find_first_not_of(" \t\r") == std::string::npos) --last;
  std::map<std::string, size_t> by_id;
  for (size_t i = 0; i < last; ++i) {
    const std::string& line = lines[i];
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string where = file.string() + ":" + std::to_string(i + 1);
    json j;
    try {
      j = json::parse(line);
    } catch (const json::parse_error&) {
      if (i + 1 == last) {
        out.warnings.push_back(where + ": last line is not valid JSON (a write cut short?), skipped");
        continue;
      }
      throw Error(where + ": malformed trial record (not valid JSON)");
    } catch (const json::exception& e) {
      // valid syntax that is no record (a number beyond a double): not a cut write
      throw Error(where + ": malformed trial record: " + e.what());
    }
    EpisodeRecord r = EpisodeFromJson(j, where);
    r.line = static_cast<int>(i + 1);
    const auto found = by_id.find(r.trial_id);
    if (found != by_id.end()) {
      EpisodeRecord& old = out.trials[found->second];
      out.warnings.push_back(file.string() + ": trial '" + r.trial_id + "' on lines " +
                             std::to_string(old.line) + " and " + std::to_string(r.line) +
                             ": the later one is used");
      old = std::move(r);
    } else {
      by_id[r.trial_id] = out.trials.size();
      out.trials.push_back(std::move(r));
    }
  }
  std::sort(out.trials.begin(), out.trials.end(),
            [](const EpisodeRecord& a, const EpisodeRecord& b) { return a.trial_id < b.trial_id; });
  return out;
}

json WithoutTimings(const json& j) {
  if (j.is_object()) {
    json out = json::object();
    for (const auto& [k, v] : j.items())
      if (k != "timings" && k != "wall_time_s") out[k] = WithoutTimings(v);
    return out;
  }
  if (j.is_array()) {
    json out = json::array();
    for (const auto& v : j) out.push_back(WithoutTimings(v));
    return out;
  }
  return j;
}

std::string FirstDifference(const json& a, const json& b, double rel_tol) {
  return Diff(WithoutTimings(a), WithoutTimings(b), "", rel_tol);
}

}  // namespace cb::bench
