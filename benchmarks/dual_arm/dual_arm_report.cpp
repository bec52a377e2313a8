#include "benchmarks/dual_arm/dual_arm_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "benchmarks/report/svg.h"
#include "benchmarks/stats/stats.h"
#include "cell/error.h"

namespace cb::bench {
namespace fs = std::filesystem;

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

// Thesis Table 4.3 (robot head, 8 single-wrinkle states x 5 repeats).
const std::vector<double> kThesis43Rni = {1, 1, 1, 1, 1, 1, 1, 1};
const std::vector<double> kThesis43Dual = {100, 100, 80, 100, 0, 100, 100, 100};  // avg 85 %
const std::vector<double> kThesis43Grasp = {100, 100, 100, 100, 100, 100, 100, 100};
// Thesis Table 4.4, robot head rows: RNI (dual-planned iterations).
const std::vector<double> kThesis44Dual = {4, 5, 6, 5, 4, 5, 4, 5, 3, 6};  // 4.7, SD 0.95
const std::vector<double> kThesis44DualPlanned = {4, 4, 4, 4, 3, 3, 2, 2, 2, 3};  // 3.1
const std::vector<double> kThesis44Single = {7, 12, 5, 8, 7, 7, 12, 14, 8, 6};  // 8.6, SD 2.99
// Thesis Table 4.5.
const std::map<std::string, std::vector<double>> kThesis45 = {
    {"towel", {4, 5, 6, 5, 4, 5, 4, 5, 3, 6}},      // 4.7, SD 0.95
    {"tshirt", {5, 7, 12, 11, 7, 8, 12, 9, 12, 6}},  // 8.9, SD 2.68
    {"shorts", {11, 10, 5, 14, 4, 3, 4, 3, 2, 7}}};  // 6.3, SD 4.05

std::string Fmt(const char* f, double x) {
  if (!std::isfinite(x)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof(buf), f, x);
  return buf;
}

nlohmann::json Num(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); }
double Get(const nlohmann::json& j, const char* k) {
  return j.contains(k) && j[k].is_number() ? j[k].get<double>() : kNaN;
}

double Rate(int num, int den) { return den > 0 ? 100.0 * num / den : kNaN; }

std::string CsvEscape(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string o = "\"";
  for (char c : s) o += c == '"' ? std::string("\"\"") : std::string(1, c);
  return o + "\"";
}

}  // namespace

DualArmTrialFigures ComputeDualArmFigures(const EpisodeRecord& t) {
  DualArmTrialFigures f;
  f.trial_id = t.trial_id;
  f.config = t.config;
  f.status = t.status;
  f.failure = t.failure;
  f.halt = policies::HaltName(t.halt);
  f.group = t.trial.value("group", "");
  f.policy = t.trial.value("mode", "");
  f.config_index = t.config_index;
  f.repeat = t.trial.value("repeat", 1);
  f.angle_deg = t.trial.value("angle_deg", 0.0);
  f.wall_time_s = t.wall_time_s;
  f.flattened = f.status == "ok" && (f.halt == "flat" || f.halt == "no_wrinkle");
  f.final_global_flatness = kNaN;
  for (const IterationRecord& it : t.iterations) {
    if (it.perception) f.final_global_flatness = it.perception->global_flatness;
    const nlohmann::json& d = it.decision.details;
    if (!d.empty()) {  // the policy planned (it was asked and the task was not done)
      ++f.decisions;
      if (d.value("dual_planned", false)) ++f.dual_planned;
      if (d.value("halt", "") == "no_plan") ++f.no_plan;
    }
    if (it.actions.empty() || it.actions[0].outcome.status != OutcomeStatus::kOk) continue;
    ++f.actions;
    ++f.grasps;
    if (it.judgement.value("grasp_success", false)) ++f.grasp_successes;
    if (it.decision.kind == "single") ++f.single_actions;
    const Timings& tm = it.timings;
    const double ms = tm.capture_ms + tm.parse_ms + tm.decide_ms + tm.act_ms;
    f.iteration_ms.push_back(ms);
    if (it.decision.kind == "dual") f.dual_iteration_ms.push_back(ms);
  }
  return f;
}

nlohmann::json DualArmSummary(const std::vector<DualArmTrialFigures>& trials,
                              const nlohmann::json& run) {
  nlohmann::json s;
  std::string suite = run.value("suite", "");
  if (suite.empty() && !trials.empty()) suite = trials.front().group == "benchmark8"
                                                    ? "benchmark8"
                                                    : (trials.front().group == "towel"
                                                           ? "towels"
                                                           : "garments");
  s["suite"] = suite;
  // groups: (group, policy) -> states -> trials
  std::map<std::pair<std::string, std::string>, std::map<int, std::vector<const DualArmTrialFigures*>>>
      by;
  for (const auto& t : trials) by[{t.group, t.policy}][t.config_index].push_back(&t);
  nlohmann::json groups = nlohmann::json::array();
  std::vector<double> all_ms, dual_ms;
  for (const auto& t : trials) {
    all_ms.insert(all_ms.end(), t.iteration_ms.begin(), t.iteration_ms.end());
    dual_ms.insert(dual_ms.end(), t.dual_iteration_ms.begin(), t.dual_iteration_ms.end());
  }
  for (const auto& [key, states] : by) {
    nlohmann::json g = {{"group", key.first}, {"policy", key.second}};
    nlohmann::json st = nlohmann::json::array();
    std::vector<double> rni_flat, rni_lower;
    int decisions = 0, planned = 0, grasps = 0, gok = 0, censored = 0, failed = 0, n = 0;
    for (const auto& [index, ts] : states) {
      nlohmann::json e = {{"index", index}, {"config", ts.front()->config},
                          {"angle_deg", ts.front()->angle_deg}};
      std::vector<double> r_flat, r_lower;
      int sd = 0, sp = 0, sg = 0, sgo = 0, sc = 0, dual_actions = 0;
      nlohmann::json tj = nlohmann::json::array();
      for (const auto* t : ts) {
        ++n;
        if (t->status != "ok") ++failed;
        sd += t->decisions;
        sp += t->dual_planned;
        sg += t->grasps;
        sgo += t->grasp_successes;
        dual_actions += t->actions - t->single_actions;
        if (t->flattened) r_flat.push_back(t->actions);
        else ++sc;
        if (t->status == "ok") r_lower.push_back(t->actions);
        tj.push_back({{"trial_id", t->trial_id}, {"repeat", t->repeat}, {"halt", t->halt},
                      {"status", t->status}, {"flattened", t->flattened},
                      {"actions", t->actions}, {"dual_actions", t->actions - t->single_actions},
                      {"decisions", t->decisions}, {"dual_planned", t->dual_planned},
                      {"grasps", t->grasps}, {"grasp_successes", t->grasp_successes},
                      {"final_global_flatness", Num(t->final_global_flatness)},
                      {"wall_time_s", t->wall_time_s}});
      }
      e["trials"] = tj;
      e["rni_mean"] = Num(stats::Mean(r_flat));
      e["rni_values"] = r_flat;
      e["censored"] = sc;
      e["dual_actions"] = dual_actions;
      e["dual_success_rate"] = Num(Rate(sp, sd));
      e["grasp_success_rate"] = Num(Rate(sgo, sg));
      st.push_back(e);
      rni_flat.insert(rni_flat.end(), r_flat.begin(), r_flat.end());
      rni_lower.insert(rni_lower.end(), r_lower.begin(), r_lower.end());
      decisions += sd;
      planned += sp;
      grasps += sg;
      gok += sgo;
      censored += sc;
    }
    g["states"] = st;
    g["trials"] = n;
    g["failed"] = failed;
    g["censored"] = censored;
    g["rni_mean"] = Num(stats::Mean(rni_flat));
    g["rni_sd"] = Num(stats::SampleSd(rni_flat));
    g["rni_mean_incl_censored"] = Num(stats::Mean(rni_lower));
    g["dual_success_rate"] = key.second == "dual" ? Num(Rate(planned, decisions)) : nlohmann::json();
    g["grasp_success_rate"] = Num(Rate(gok, grasps));
    g["decisions"] = decisions;
    g["dual_planned"] = planned;
    groups.push_back(g);
  }
  s["groups"] = groups;
  s["timings"] = {{"iterations", all_ms.size()},
                  {"median_iteration_ms", Num(stats::Median(all_ms))},
                  {"dual_iterations", dual_ms.size()},
                  {"median_dual_iteration_ms", Num(stats::Median(dual_ms))}};
  s["thesis"] = {{"table_4_3", {{"rni", kThesis43Rni}, {"dual_success", kThesis43Dual},
                                {"grasp_success", kThesis43Grasp}, {"dual_success_avg", 85.0}}},
                 {"table_4_4", {{"dual_rni", kThesis44Dual}, {"dual_planned", kThesis44DualPlanned},
                                {"dual_mean", 4.7}, {"dual_sd", 0.95}, {"dual_success", 65.9},
                                {"single_rni", kThesis44Single}, {"single_mean", 8.6},
                                {"single_sd", 2.99}}},
                 {"table_4_5", {{"towel", kThesis45.at("towel")}, {"tshirt", kThesis45.at("tshirt")},
                                {"shorts", kThesis45.at("shorts")}, {"means", {4.7, 8.9, 6.3}},
                                {"sds", {0.95, 2.68, 4.05}}}}};
  return s;
}

namespace {

const nlohmann::json* FindGroup(const nlohmann::json& s, const std::string& group,
                                const std::string& policy) {
  for (const auto& g : s["groups"])
    if (g["group"] == group && g["policy"] == policy) return &g;
  return nullptr;
}

// A trial's RNI cell: "2" when flattened, "3+ (no_plan)" when censored.
std::string TrialCell(const nlohmann::json& t, bool with_dual) {
  std::string c = std::to_string(t["actions"].get<int>());
  if (with_dual) c += "(" + std::to_string(t["dual_actions"].get<int>()) + ")";
  if (!t["flattened"].get<bool>()) c += "+ (" + t["halt"].get<std::string>() + ")";
  return c;
}

std::string StateRni(const nlohmann::json& e) {
  std::string c = Fmt("%.2g", e["rni_mean"].is_number() ? e["rni_mean"].get<double>() : kNaN);
  const int cens = e["censored"];
  if (cens > 0) c += " (" + std::to_string(cens) + " of " + std::to_string(e["trials"].size()) +
                     " not flat)";
  return c;
}

double D(const nlohmann::json& j) { return j.is_number() ? j.get<double>() : kNaN; }

}  // namespace

std::string DualArmTablesMarkdown(const nlohmann::json& s, const nlohmann::json& run) {
  std::ostringstream md;
  const std::string suite = s.value("suite", "");
  md << "# Dual-arm flattening: " << suite << "\n\n";
  md << "Produced by `clothbench report` from `trials.jsonl` alone (run.json for provenance). "
     << "Suite `" << suite << "`, git revision `" << run.value("git_revision", "unknown")
     << "`, run date " << run.value("date", "unknown") << ", machine: "
     << run.value("machine", "unknown") << ".\n";
  md << "Command: `" << run.value("command", "") << "`.\n";
  if (run.contains("options")) md << "Options: `" << run["options"].dump() << "`.\n";
  md << "\nSimulation: Bullet cloth on the table, the URDF dual-arm cell (kinematic arms, "
        "grippers holding the nodes between the fingers), the virtual depth camera; the "
        "thesis's numbers are from the real CloPeMa robot with its stereo head. Repeats of a "
        "state differ by a seeded rigid perturbation (rotation within +-3 deg, shift within "
        "+-1 cm; seed = state index x 1000 + repeat). RNI: actions until every detected "
        "wrinkle's flattening distance (Eq. 4.7) is below 0.5 cm; a trial that stopped "
        "otherwise is censored and shown as `N+ (reason)`; means are over flattened trials "
        "(`incl. censored` counts censored trials' actions, a lower bound). Dual-arm success: "
        "decisions where Alg. 7 found a planable pair / all decisions of dual-mode trials. "
        "Grasp success: executed actions where every arm used felt cloth after closing.\n\n";
  if (suite == "benchmark8") {
    const nlohmann::json* g = FindGroup(s, "benchmark8", "dual");
    if (g) {
      md << "## Table 4.3: single-wrinkle benchmark (dual-arm policy)\n\n| |";
      for (const auto& e : (*g)["states"]) md << " " << e["config"].get<std::string>() << " |";
      md << " average |\n|---|";
      for (size_t k = 0; k <= (*g)["states"].size(); ++k) md << "---|";
      md << "\n| wrinkle angle [deg] |";
      for (const auto& e : (*g)["states"]) md << " " << Fmt("%.1f", D(e["angle_deg"])) << " |";
      md << " |\n| RNI, ours |";
      for (const auto& e : (*g)["states"]) md << " " << StateRni(e) << " |";
      md << " " << Fmt("%.2f", D((*g)["rni_mean"])) << " |\n| RNI, thesis |";
      for (size_t k = 0; k < (*g)["states"].size(); ++k) md << " 1 |";
      md << " 1 |\n| dual-arm success, ours |";
      for (const auto& e : (*g)["states"]) md << " " << Fmt("%.0f %%", D(e["dual_success_rate"])) << " |";
      md << " " << Fmt("%.1f %%", D((*g)["dual_success_rate"])) << " |\n| dual-arm success, thesis |";
      for (size_t k = 0; k < (*g)["states"].size() && k < 8; ++k)
        md << " " << Fmt("%.0f %%", kThesis43Dual[k]) << " |";
      md << " 85 % |\n| grasp success, ours |";
      for (const auto& e : (*g)["states"]) md << " " << Fmt("%.0f %%", D(e["grasp_success_rate"])) << " |";
      md << " " << Fmt("%.1f %%", D((*g)["grasp_success_rate"])) << " |\n| grasp success, thesis |";
      for (size_t k = 0; k < (*g)["states"].size(); ++k) md << " 100 % |";
      md << " 100 % |\n\n";
      md << "Per trial (actions(dual-arm actions), `+ (reason)` when not flattened):\n\n";
      for (const auto& e : (*g)["states"]) {
        md << "- " << e["config"].get<std::string>() << ":";
        for (const auto& t : e["trials"]) md << " " << TrialCell(t, true) << ";";
        md << "\n";
      }
      md << "\n";
    }
  } else if (suite == "towels") {
    md << "## Table 4.4 (simulated part): highly wrinkled towels\n\n| |";
    const nlohmann::json* gd = FindGroup(s, "towel", "dual");
    const nlohmann::json* gs = FindGroup(s, "towel", "single");
    const nlohmann::json* any = gd ? gd : gs;
    if (any) {
      for (const auto& e : (*any)["states"]) md << " " << e["config"].get<std::string>() << " |";
      md << " AVE | STD | dual-arm success |\n|---|";
      for (size_t k = 0; k < (*any)["states"].size() + 3; ++k) md << "---|";
      md << "\n";
      auto row = [&](const nlohmann::json* g, const std::string& label, bool dual) {
        if (!g) return;
        md << "| " << label << " |";
        for (const auto& e : (*g)["states"]) {
          std::string cell;
          for (const auto& t : e["trials"]) cell += (cell.empty() ? "" : ", ") + TrialCell(t, dual);
          md << " " << cell << " |";
        }
        md << " " << Fmt("%.2f", D((*g)["rni_mean"])) << " | " << Fmt("%.2f", D((*g)["rni_sd"]))
           << " | " << (dual ? Fmt("%.1f %%", D((*g)["dual_success_rate"])) : "-") << " |\n";
      };
      row(gd, "Dual-arm, ours", true);
      md << "| Dual-arm (RH), thesis |";
      for (size_t k = 0; k < 10; ++k)
        md << " " << kThesis44Dual[k] << "(" << kThesis44DualPlanned[k] << ") |";
      md << " 4.7(3.1) | 0.95 | 65.9 % |\n";
      row(gs, "Single-arm, ours", false);
      md << "| Single-arm (RH), thesis |";
      for (double v : kThesis44Single) md << " " << v << " |";
      md << " 8.6 | 2.99 | - |\n\n";
      md << "Values in parentheses: actions where dual-arm planning succeeded. Means including "
            "censored trials (lower bounds): dual "
         << (gd ? Fmt("%.2f", D((*gd)["rni_mean_incl_censored"])) : "-") << ", single "
         << (gs ? Fmt("%.2f", D((*gs)["rni_mean_incl_censored"])) : "-")
         << ". The thesis's Xtion rows (9.5 and 13.1) have no simulated counterpart here.\n\n";
    }
  } else {
    md << "## Table 4.5: different garments (dual-arm policy)\n\n| | exp1..exp10 | AVE | STD "
          "| thesis AVE | thesis STD |\n|---|---|---|---|---|---|\n";
    const std::vector<std::pair<std::string, std::pair<double, double>>> th = {
        {"towel", {4.7, 0.95}}, {"tshirt", {8.9, 2.68}}, {"shorts", {6.3, 4.05}}};
    for (const auto& [group, ms] : th) {
      const nlohmann::json* g = FindGroup(s, group, "dual");
      md << "| " << group << " |";
      if (g) {
        std::string cell;
        for (const auto& e : (*g)["states"])
          for (const auto& t : e["trials"]) cell += (cell.empty() ? "" : ", ") + TrialCell(t, false);
        md << " " << cell << " | " << Fmt("%.2f", D((*g)["rni_mean"])) << " | "
           << Fmt("%.2f", D((*g)["rni_sd"]));
      } else {
        md << " (not run) | - | -";
      }
      md << " | " << ms.first << " | " << ms.second << " |\n";
    }
    md << "\nThesis per-experiment RNIs: towel 4 5 6 5 4 5 4 5 3 6; t-shirt 5 7 12 11 7 8 12 9 "
          "12 6; shorts 11 10 5 14 4 3 4 3 2 7.\n\n";
  }
  const auto& tm = s["timings"];
  md << "## Timings\n\nMedian wall time of one iteration with an action (capture + parse + "
        "decide/plan + execute in simulation): "
     << Fmt("%.0f ms", D(tm["median_iteration_ms"])) << " over " << tm["iterations"].get<size_t>()
     << " iterations; of a dual-arm iteration: " << Fmt("%.0f ms", D(tm["median_dual_iteration_ms"]))
     << " over " << tm["dual_iterations"].get<size_t>() << ".\n";
  return md.str();
}

std::string DualArmTrialsCsv(const std::vector<DualArmTrialFigures>& trials) {
  std::ostringstream c;
  c << "trial_id,config,config_index,group,policy,repeat,angle_deg,status,halt,flattened,"
       "actions,single_actions,decisions,dual_planned,no_plan,grasps,grasp_successes,"
       "final_global_flatness,wall_time_s,failure\n";
  for (const auto& t : trials)
    c << CsvEscape(t.trial_id) << "," << t.config << "," << t.config_index << "," << t.group
      << "," << t.policy << "," << t.repeat << "," << t.angle_deg << "," << t.status << ","
      << t.halt << "," << (t.flattened ? 1 : 0) << "," << t.actions << "," << t.single_actions
      << "," << t.decisions << "," << t.dual_planned << "," << t.no_plan << "," << t.grasps << ","
      << t.grasp_successes << "," << Fmt("%.3f", t.final_global_flatness) << ","
      << Fmt("%.2f", t.wall_time_s) << "," << CsvEscape(t.failure) << "\n";
  return c.str();
}

std::string DualArmIterationsCsv(const std::vector<EpisodeRecord>& trials) {
  std::ostringstream c;
  c << "trial_id,iter,wrinkle_count,max_flattening_distance,global_flatness,kind,halt,arms,"
       "offsets_deg,wrinkle_volume,wrinkle_distance,wrinkle_angle_deg,dual_planned,"
       "refusals,grasp_success,capture_ms,parse_ms,decide_ms,act_ms\n";
  for (const auto& t : trials) {
    for (const auto& it : t.iterations) {
      const nlohmann::json& d = it.decision.details;
      const nlohmann::json w = d.contains("wrinkle") ? d["wrinkle"] : nlohmann::json::object();
      std::string arms, offs;
      if (d.contains("arms"))
        for (const auto& a : d["arms"]) {
          if (!arms.empty()) arms.push_back(' ');
          arms.append(std::to_string(a.get<int>()));
        }
      if (d.contains("offsets_deg"))
        for (const auto& o : d["offsets_deg"]) {
          if (!offs.empty()) offs.push_back(' ');
          offs.append(Fmt("%.0f", o.get<double>()));
        }
      const bool last = &it == &t.iterations.back();
      std::string halt = policies::HaltName(it.decision.halt);
      if (halt.empty() && last) halt = policies::HaltName(t.halt);
      const PerceptionRecord p = it.perception.value_or(PerceptionRecord{});
      c << CsvEscape(t.trial_id) << "," << it.iter << "," << p.wrinkle_count << ","
        << Fmt("%.5f", p.max_flattening_distance) << "," << Fmt("%.3f", p.global_flatness) << ","
        << it.decision.kind << "," << halt << "," << arms << "," << offs << ","
        << Fmt("%.3g", Get(w, "volume")) << "," << Fmt("%.5f", Get(w, "flattening_distance"))
        << "," << Fmt("%.1f", Get(w, "angle_deg")) << "," << (d.value("dual_planned", false) ? 1 : 0)
        << "," << (d.contains("refusals") ? d["refusals"].size() : 0) << ","
        << (it.judgement.value("grasp_success", false) ? 1 : 0) << ","
        << Fmt("%.1f", it.timings.capture_ms) << "," << Fmt("%.1f", it.timings.parse_ms) << ","
        << Fmt("%.1f", it.timings.decide_ms) << "," << Fmt("%.1f", it.timings.act_ms) << "\n";
    }
  }
  return c.str();
}

std::string DualArmRniSvg(const nlohmann::json& s) {
  const std::string suite = s.value("suite", "");
  report::SvgDocument doc(720, 380);
  struct Row {
    std::string label, colour;
    std::vector<double> ours_mean;
    std::vector<std::vector<double>> ours_trials;
    std::vector<double> thesis;
  };
  std::vector<Row> rows;
  for (const auto& g : s["groups"]) {
    Row r;
    r.label = g["group"].get<std::string>() + " " + g["policy"].get<std::string>();
    r.colour = g["policy"] == "single" ? "#d62728" : (g["group"] == "tshirt" ? "#2ca02c"
                                                      : g["group"] == "shorts" ? "#9467bd"
                                                                               : "#1f77b4");
    for (const auto& e : g["states"]) {
      r.ours_mean.push_back(D(e["rni_mean"]));
      std::vector<double> v;
      for (const auto& t : e["trials"]) v.push_back(t["actions"].get<int>());
      r.ours_trials.push_back(v);
    }
    if (suite == "benchmark8") r.thesis = kThesis43Rni;
    else if (suite == "towels") r.thesis = g["policy"] == "single" ? kThesis44Single : kThesis44Dual;
    else if (kThesis45.count(g["group"])) r.thesis = kThesis45.at(g["group"]);
    rows.push_back(r);
  }
  size_t n = 1;
  double ymax = 2;
  for (const auto& r : rows) {
    n = std::max({n, r.ours_mean.size(), r.thesis.size()});
    for (const auto& v : r.ours_trials)
      for (double x : v) ymax = std::max(ymax, x);
    for (double x : r.thesis) ymax = std::max(ymax, x);
  }
  report::PlotFrame plot(&doc, 60, 40, 480, 290, 0.5, n + 0.5, 0, ymax + 1);
  plot.SetMinXTickStep(1);
  plot.DrawAxes("experiment", "RNI (actions)",
                "RNI per experiment: ours (filled: mean of flattened trials; dots: every trial) "
                "and thesis (open)");
  double ly = 60;
  for (const auto& r : rows) {
    std::vector<double> xs;
    for (size_t k = 0; k < r.ours_mean.size(); ++k) xs.push_back(k + 1.0);
    plot.Series(xs, r.ours_mean, {r.colour, 2.0, ""}, report::Marker::kCircle, 7, true);
    for (size_t k = 0; k < r.ours_trials.size(); ++k)
      for (double v : r.ours_trials[k])
        doc.Circle(plot.X(k + 1.0 + 0.12), plot.Y(v), 2.0, r.colour, {r.colour, 0.5, ""});
    std::vector<double> tx;
    for (size_t k = 0; k < r.thesis.size(); ++k) tx.push_back(k + 1.0);
    plot.Series(tx, r.thesis, {r.colour, 1.0, "5,3"}, report::Marker::kTriangle, 7, false);
    doc.Line(555, ly, 580, ly, {r.colour, 2.0, ""});
    doc.Text(585, ly + 4, r.label + " (ours)", 11);
    doc.Line(555, ly + 16, 580, ly + 16, {r.colour, 1.0, "5,3"});
    doc.Text(585, ly + 20, r.label + " (thesis)", 11);
    ly += 44;
  }
  return doc.str();
}

bool IsDualArmRun(const fs::path& run_dir) {
  const fs::path rj = run_dir / "run.json";
  if (fs::exists(rj)) {
    std::ifstream in(rj);
    const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
    if (j.is_object() && j.value("kind", "") == "dual_arm") return true;
    if (j.is_object() && j.contains("suite")) {
      const std::string s = j.value("suite", "");
      return s == "benchmark8" || s == "towels" || s == "garments";
    }
  }
  const fs::path tj = run_dir / "trials.jsonl";
  std::ifstream in(tj);
  std::string line;
  if (in && std::getline(in, line)) {
    const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_object()) {
      const std::string s = j.value("suite", "");
      return s == "benchmark8" || s == "towels" || s == "garments";
    }
  }
  return false;
}

std::vector<fs::path> WriteDualArmReport(const fs::path& run_dir) {
  const EpisodesFile file = ReadEpisodesJsonl(run_dir / "trials.jsonl");
  const std::vector<EpisodeRecord>& records = file.trials;
  const std::vector<std::string>& warnings = file.warnings;
  if (records.empty()) throw Error((run_dir / "trials.jsonl").string() + ": no trial");
  nlohmann::json run = nlohmann::json::object();
  if (fs::exists(run_dir / "run.json")) {
    std::ifstream in(run_dir / "run.json");
    run = nlohmann::json::parse(in, nullptr, false);
    if (!run.is_object()) throw Error((run_dir / "run.json").string() + ": not a JSON object");
  }
  std::vector<DualArmTrialFigures> figures;
  for (const auto& r : records) figures.push_back(ComputeDualArmFigures(r));
  std::stable_sort(figures.begin(), figures.end(), [](const auto& a, const auto& b) {
    return std::tie(a.group, a.policy, a.config_index, a.repeat) <
           std::tie(b.group, b.policy, b.config_index, b.repeat);
  });
  nlohmann::json summary = DualArmSummary(figures, run);
  summary["warnings"] = warnings;
  std::vector<fs::path> files;
  auto write = [&](const std::string& name, const std::string& text) {
    const fs::path p = run_dir / name;
    std::ofstream out(p);
    out << text;
    if (!out) throw Error(p.string() + ": cannot write");
    files.push_back(p);
  };
  write("summary.json", summary.dump(2) + "\n");
  write("tables.md", DualArmTablesMarkdown(summary, run));
  write("trials.csv", DualArmTrialsCsv(figures));
  write("iterations.csv", DualArmIterationsCsv(records));
  write("rni.svg", DualArmRniSvg(summary));
  const fs::path rsvg = report::FindOnPath("rsvg-convert");
  std::string why;
  if (!rsvg.empty() && report::RasteriseSvg(rsvg, run_dir / "rni.svg", run_dir / "rni.png", &why))
    files.push_back(run_dir / "rni.png");
  return files;
}

}  // namespace cb::bench
