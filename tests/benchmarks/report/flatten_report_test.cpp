// Tests of the flattening report on hand-made trials.jsonl files whose figures are worked out
// by hand in the comments (RNI, censoring, SD of differences, quality, paired tests).

#include "benchmarks/report/flatten_report.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cell/error.h"

namespace cb::report {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using ::testing::HasSubstr;
using ::testing::Not;

// One trial line as the flatten suite writes it (the one writer, docs/trials_format.md);
// flatness lists give iter 0, 1, ...
std::string TrialLine(const std::string& config, int index, const std::string& method,
                      const std::vector<double>& global, const std::vector<double>& local,
                      const std::string& halt, int max_iterations = 5,
                      const std::string& failure = "") {
  bench::EpisodeRecord t;
  t.suite = "flatten8";
  t.trial_id = config + "/" + method;
  t.config = config;
  t.config_index = index;
  t.seed = 1000 + index;
  t.method = method;
  t.policy = "single-arm-pull";
  t.cell = "sim";
  t.status = failure.empty() ? "ok" : "failed";
  t.failure = failure;
  t.halt = policies::HaltFromName(halt);
  t.max_iterations = max_iterations;
  t.trial = {{"flatness_target", 100.0}};
  t.wall_time_s = 12.5;
  for (size_t i = 0; i < global.size(); ++i) {
    const bool last = i + 1 == global.size();
    bench::IterationRecord it;
    it.iter = static_cast<int>(i);
    bench::PerceptionRecord p;
    p.global_flatness_raw = 3.0 - 0.02 * global[i];
    p.global_flatness = global[i];
    p.local_flatness_raw = 10.0 - 0.05 * local[i];
    p.local_flatness = local[i];
    p.coverage = 0.5 + 0.004 * global[i];
    p.wrinkle_count = last ? 0 : 3;
    it.perception = p;
    it.timings.capture_ms = 4.0 + i;
    it.timings.parse_ms = 22.0;  // 20 ms without the 2 ms flatness stage
    it.timings.stages_ms = {{"fit", 8.0}, {"ridges", 5.0}, {"flatness", 2.0}};
    // as the loop: act = 0 where it halted without acting
    it.timings.decide_ms = last ? 0.0 : 0.5 + 0.1 * i;
    it.timings.act_ms = last ? 0.0 : 3000.0 + 100.0 * i;
    if (!last) {
      it.decision.kind = "pull";
      bench::ActionRecord a;
      a.kind = "pull";
      a.label = "pull";
      it.actions.push_back(a);
    } else {
      it.decision.halt = t.halt;
    }
    t.iterations.push_back(it);
  }
  return bench::ToJson(t).dump();
}

// A fresh folder per test under the system temp dir.
fs::path TestDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir = fs::temp_directory_path() / "cb_report_test" /
                       (std::string(info->test_suite_name()) + "." + info->name());
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void Write(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary);
  out << text;
}

std::string Read(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

// The small hand-made run (max_iterations 5):
//   exp1/geometry   global 20 45 55 70        local 10 30 60 100      halt no_wrinkle
//     RNI global 2 (55 >= 50 at iter 2), RNI local 2; differences 25 10 15: mean 16.667,
//     squared deviations 69.444 + 44.444 + 2.778 = 116.667, / 2 -> SD 7.6376; best 70, 100
//   exp1/clustering global 20 30 25 40 45 48  local 10 20 40 45 50 30  halt max_iterations
//     RNI global censored (never 50): ">5", counted 6; RNI local 4; differences 10 -5 15 5 3:
//     mean 5.6, squared deviations 19.36 + 112.36 + 88.36 + 0.36 + 6.76 = 227.2, / 4 -> SD
//     7.5366; best 48, 50
//   exp2/geometry   global 30 50  local 40 100  halt no_wrinkle: RNI 1 and 1, one difference
//     (SD n/a); best 50, 100
//   exp2/clustering failed (simulation exploded), global 30 35, local 40 45: left out.
std::string SmallRun() {
  return TrialLine("exp1", 1, "geometry", {20, 45, 55, 70}, {10, 30, 60, 100}, "no_wrinkle") +
         "\n" +
         TrialLine("exp2", 2, "clustering", {30, 35}, {40, 45}, "error", 5,
                   "simulation exploded: max node speed 1000 m/s") +
         "\n" +
         TrialLine("exp1", 1, "clustering", {20, 30, 25, 40, 45, 48}, {10, 20, 40, 45, 50, 30},
                   "max_iterations") +
         "\n" + TrialLine("exp2", 2, "geometry", {30, 50}, {40, 100}, "no_wrinkle") + "\n";
}

const char* kRunJson =
    R"json({"suite": "flatten8", "git_revision": "abc1234", "seeds": [1001, 1002],
  "date": "2026-12-13T23:00:00Z", "machine": "test-host (2 cores)",
  "options": {"max_iterations": 5, "methods": ["geometry", "clustering"]}})json";

TEST(TrialFiguresTest, RniCensoringAndSdOfDifferences) {
  const fs::path dir = TestDir();
  Write(dir / "trials.jsonl", SmallRun());
  const TrialsFile file = ReadTrialsJsonl(dir / "trials.jsonl");
  ASSERT_EQ(file.trials.size(), 4u);
  EXPECT_TRUE(file.warnings.empty());
  // sorted by trial_id
  EXPECT_EQ(file.trials[0].trial_id, "exp1/clustering");
  EXPECT_EQ(file.trials[3].trial_id, "exp2/geometry");
  EXPECT_EQ(file.trials[0].line, 3);

  const FlattenReportOptions options;
  const TrialFigures geo = ComputeTrialFigures(file.trials[1], options);
  EXPECT_EQ(geo.trial_id, "exp1/geometry");
  EXPECT_EQ(geo.rni_global, 2);
  EXPECT_FALSE(geo.rni_global_censored);
  EXPECT_EQ(geo.rni_local, 2);
  EXPECT_EQ(geo.n_differences, 3);
  EXPECT_NEAR(geo.sd_differences, std::sqrt(116.6666666667 / 2), 1e-9);
  EXPECT_DOUBLE_EQ(geo.best_global, 70);
  EXPECT_DOUBLE_EQ(geo.best_local, 100);

  const TrialFigures clu = ComputeTrialFigures(file.trials[0], options);
  EXPECT_TRUE(clu.rni_global_censored);
  EXPECT_EQ(clu.rni_global, 6);  // max_iterations + 1
  EXPECT_FALSE(clu.rni_local_censored);
  EXPECT_EQ(clu.rni_local, 4);
  EXPECT_EQ(clu.n_differences, 5);
  EXPECT_NEAR(clu.sd_differences, std::sqrt(227.2 / 4), 1e-9);
  EXPECT_DOUBLE_EQ(clu.best_global, 48);
  EXPECT_DOUBLE_EQ(clu.best_local, 50);
  EXPECT_DOUBLE_EQ(clu.final_local, 30);

  const TrialFigures short_trial = ComputeTrialFigures(file.trials[3], options);
  EXPECT_EQ(short_trial.n_differences, 1);
  EXPECT_TRUE(std::isnan(short_trial.sd_differences));
  // a lower threshold moves the RNI: 45 >= 40 at iter 1
  FlattenReportOptions low;
  low.rni_threshold = 40;
  EXPECT_EQ(ComputeTrialFigures(file.trials[1], low).rni_global, 1);
}

TEST(TrialsReaderTest, TruncatedLastLineIsSkippedWithAWarning) {
  const fs::path dir = TestDir();
  const std::string a = TrialLine("exp1", 1, "geometry", {20, 60}, {10, 100}, "no_wrinkle");
  const std::string b = TrialLine("exp1", 1, "clustering", {20, 40}, {10, 55}, "no_wrinkle");
  // a crash in the middle of writing the third record
  Write(dir / "trials.jsonl", a + "\n" + b + "\n" + b.substr(0, b.size() / 2));
  const TrialsFile file = ReadTrialsJsonl(dir / "trials.jsonl");
  ASSERT_EQ(file.trials.size(), 2u);
  ASSERT_EQ(file.warnings.size(), 1u);
  EXPECT_THAT(file.warnings[0], HasSubstr((dir / "trials.jsonl").string() + ":3: last line"));
  EXPECT_THAT(file.warnings[0], HasSubstr("cut short"));
  // the warning reaches tables.md
  FlattenReportOptions options;
  options.write_png = false;
  WriteFlattenReport(dir, options);
  EXPECT_THAT(Read(dir / "tables.md"), HasSubstr("trials.jsonl:3: last line is not valid JSON"));
}

TEST(TrialsReaderTest, MalformedLineNamesFileAndLine) {
  const fs::path dir = TestDir();
  const fs::path file = dir / "trials.jsonl";
  const std::string ok = TrialLine("exp1", 1, "geometry", {20, 60}, {10, 100}, "no_wrinkle");
  // not JSON, and not the last line: an error, not a warning
  Write(file, ok + "\n{\"trial_id\": oops}\n" + ok + "\n");
  try {
    ReadTrialsJsonl(file);
    FAIL() << "expected cb::Error";
  } catch (const cb::Error& e) {
    EXPECT_THAT(e.what(), HasSubstr(file.string() + ":2: malformed trial record (not valid JSON)"));
  }
  // valid JSON missing a field
  json missing = json::parse(ok);
  missing.erase("method");
  Write(file, ok + "\n" + missing.dump() + "\n");
  try {
    ReadTrialsJsonl(file);
    FAIL() << "expected cb::Error";
  } catch (const cb::Error& e) {
    EXPECT_EQ(std::string(e.what()),
              file.string() + ":2: field 'method': missing");
  }
  // a wrong type deep inside; being the last line does not excuse a complete, wrong record
  json wrong = json::parse(ok);
  wrong["iterations"][1]["perception"]["global_flatness"] = "high";
  Write(file, wrong.dump() + "\n");
  try {
    ReadTrialsJsonl(file);
    FAIL() << "expected cb::Error";
  } catch (const cb::Error& e) {
    EXPECT_EQ(std::string(e.what()), file.string() +
                                         ":1: iteration 1: perception: field 'global_flatness': "
                                         "expected a number or null, got \"high\"");
  }
  // a repeated iteration number
  json twice = json::parse(ok);
  twice["iterations"][1]["iter"] = 0;
  Write(file, twice.dump() + "\n");
  EXPECT_THROW(ReadTrialsJsonl(file), cb::Error);
  // unknown status value
  json status = json::parse(ok);
  status["status"] = "maybe";
  Write(file, status.dump() + "\n");
  EXPECT_THROW(ReadTrialsJsonl(file), cb::Error);
  // seeds are unsigned 64-bit: the largest one survives, a negative one is refused
  json seed = json::parse(ok);
  seed["seed"] = 18446744073709551615ull;
  Write(file, seed.dump() + "\n");
  EXPECT_EQ(ReadTrialsJsonl(file).trials[0].config_seed, 18446744073709551615ull);
  seed["seed"] = -3;
  Write(file, seed.dump() + "\n");
  try {
    ReadTrialsJsonl(file);
    FAIL() << "expected cb::Error";
  } catch (const cb::Error& e) {
    EXPECT_EQ(std::string(e.what()),
              file.string() + ":1: field 'seed': expected a non-negative integer, got -3");
  }
  // no file at all
  try {
    ReadTrialsJsonl(dir / "absent.jsonl");
    FAIL() << "expected cb::Error";
  } catch (const cb::Error& e) {
    EXPECT_EQ(std::string(e.what()), (dir / "absent.jsonl").string() + ": cannot open trials file");
  }
  // empty file: no trials, and the report refuses with a clear message
  Write(file, "\n\n");
  EXPECT_TRUE(ReadTrialsJsonl(file).trials.empty());
  try {
    WriteFlattenReport(dir);
    FAIL() << "expected cb::Error";
  } catch (const cb::Error& e) {
    EXPECT_EQ(std::string(e.what()), file.string() + ": no trial records");
  }
}

TEST(TrialsReaderTest, RepeatedTrialKeepsTheLaterRecordWithAWarning) {
  const fs::path dir = TestDir();
  const std::string failed =
      TrialLine("exp1", 1, "geometry", {20}, {10}, "error", 5, "renderer lost its context");
  const std::string rerun = TrialLine("exp1", 1, "geometry", {20, 60}, {10, 100}, "no_wrinkle");
  Write(dir / "trials.jsonl", failed + "\n" + rerun + "\n");
  const TrialsFile file = ReadTrialsJsonl(dir / "trials.jsonl");
  ASSERT_EQ(file.trials.size(), 1u);
  EXPECT_EQ(file.trials[0].status, "ok");
  EXPECT_EQ(file.trials[0].line, 2);
  ASSERT_EQ(file.warnings.size(), 1u);
  EXPECT_THAT(file.warnings[0], HasSubstr("trial 'exp1/geometry' on lines 1 and 2: the later one is used"));
}

// Inputs of fuzz/trials_reader_fuzz.cpp (docs/fuzzing.md): a float integer beyond long long was
// converted anyway (undefined behaviour), a number beyond double escaped as nlohmann's
// out_of_range instead of cb::Error, and an integer beyond int wrapped around silently.
TEST(TrialsReaderTest, OutOfRangeNumbersAreErrors) {
  const fs::path dir = TestDir();
  const fs::path file = dir / "trials.jsonl";
  const std::string ok = TrialLine("exp1", 1, "geometry", {20, 60}, {10, 100}, "no_wrinkle");
  auto error_of = [&](const std::string& text) {
    Write(file, text);
    try {
      ReadTrialsJsonl(file);
    } catch (const cb::Error& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  json j = json::parse(ok);
  j["config_index"] = 1e300;
  EXPECT_EQ(error_of(j.dump() + "\n"),
            file.string() + ":1: field 'config_index': expected an integer, got 1e+300");
  j = json::parse(ok);
  j["iterations"][0]["iter"] = 3000000000ull;
  EXPECT_EQ(error_of(j.dump() + "\n"),
            file.string() + ":1: iteration 0: field 'iter': integer 3000000000 is out of range");
  j = json::parse(ok);
  j["max_iterations"] = -2147483649ll;
  EXPECT_EQ(error_of(j.dump() + "\n"),
            file.string() + ":1: field 'max_iterations': integer -2147483649 is out of range");
  // valid JSON syntax but no double (the number as the fuzzer wrote it): an error even on the
  // last line, where a parse error would be taken for a write cut short
  const std::string number = "0.001500e104904174805";
  std::string big = ok;
  big.replace(big.find("\"config_index\":1"), 16, "\"config_index\":" + number);
  EXPECT_EQ(error_of(ok + "\n" + big + "\n"),
            file.string() +
                ":2: malformed trial record: [json.exception.out_of_range.406] number overflow "
                "parsing '" + number + "'");
  // the largest int still reads
  j = json::parse(ok);
  j["config_index"] = 2147483647;
  Write(file, j.dump() + "\n");
  const TrialsFile back = ReadTrialsJsonl(file);
  ASSERT_EQ(back.trials.size(), 1u);
  EXPECT_EQ(back.trials[0].config_index, 2147483647);
}

TEST(FlattenReportTest, WritesEveryFileWithTheExpectedNumbers) {
  const fs::path dir = TestDir();
  Write(dir / "trials.jsonl", SmallRun());
  Write(dir / "run.json", kRunJson);
  FlattenReportOptions options;
  options.write_png = false;  // keeps the test independent of rsvg-convert being installed
  const WrittenReport w = WriteFlattenReport(dir, options);
  EXPECT_EQ(w.n_trials, 4);
  EXPECT_EQ(w.n_failed, 1);
  for (const char* name :
       {"tables.md", "summary.json", "rni.csv", "sd_differences.csv", "quality.csv",
        "iterations.csv", "flatness_curves.svg", "quality.svg", "timings.svg"}) {
    EXPECT_TRUE(fs::exists(dir / name)) << name;
    EXPECT_GT(fs::file_size(dir / name), 100u) << name;
  }
  EXPECT_EQ(w.files.size(), 9u);

  const std::string md = Read(dir / "tables.md");
  // provenance from run.json
  EXPECT_THAT(md, HasSubstr("| git_revision | `abc1234` |"));
  EXPECT_THAT(md, HasSubstr("| machine | `test-host (2 cores)` |"));
  EXPECT_THAT(md, HasSubstr("| seeds | `[1001,1002]` |"));
  EXPECT_THAT(md, HasSubstr("| date | `2026-12-13T23:00:00Z` |"));
  EXPECT_THAT(md, HasSubstr("| options.max_iterations | `5` |"));
  EXPECT_THAT(md, HasSubstr("| options.methods | `[\"geometry\",\"clustering\"]` |"));
  EXPECT_THAT(md, HasSubstr("4 trials (3 ok, 1 failed), 2 cloth states"));
  // Table 3.1: geometry global RNIs 2 and 1 -> mean 1.5, SD sqrt(0.5) = 0.707; clustering
  // exp1 censored (6 in the average), exp2 failed (left out)
  EXPECT_THAT(md, HasSubstr("| RNI | exp1 | exp2 | average | SD |"));
  EXPECT_THAT(md, HasSubstr("| Geometry (global) | 2 | 1 | 1.500 | 0.707 |"));
  EXPECT_THAT(md, HasSubstr("| Clustering (global) | >5 | failed | 6.000 | n/a |"));
  EXPECT_THAT(md, HasSubstr("| Geometry (local) | 2 | 1 | 1.500 | 0.707 |"));
  EXPECT_THAT(md, HasSubstr("| Clustering (local) | 4 | failed | 4.000 | n/a |"));
  // Table 3.2: 7.6376 and n/a (one difference) for geometry, 7.5366 for clustering
  EXPECT_THAT(md, HasSubstr("| Geometry | 7.64 | n/a | 7.64 | n/a |"));
  EXPECT_THAT(md, HasSubstr("| Clustering | 7.54 | failed | 7.54 | n/a |"));
  // quality: geometry best global 70 and 50 -> 60, SD sqrt(200) = 14.142
  EXPECT_THAT(md, HasSubstr("| Geometry (global) | 70.00 | 50.00 | 60.00 | 14.142 |"));
  EXPECT_THAT(md, HasSubstr("| Geometry (local) | 100.00 | 100.00 | 100.00 | 0.000 |"));
  EXPECT_THAT(md, HasSubstr("| Clustering (local) | 50.00 | failed | 50.00 | n/a |"));
  // thesis references beside ours
  EXPECT_THAT(md, HasSubstr("| Clustering (global) | 27 | 8 | 7 | 13 | 10 | 13 | 7 | 8 | 11.625 "
                            "| 6.675 |"));
  EXPECT_THAT(md, HasSubstr("| Geometry | 4.26 | 4.97 | 5.67 | 4.18 | 5.71 | 3.87 | 6.07 | 7.10 "
                            "| 5.230 | 1.108 |"));
  EXPECT_THAT(md, HasSubstr("global 64.03 % geometry vs 62.72 % clustering; local 94.92 % "
                            "geometry vs 62.69 % clustering"));
  // halting reasons (columns sorted: error, max_iterations, no_wrinkle) and the failed trial
  EXPECT_THAT(md, HasSubstr("| method | error | max_iterations | no_wrinkle | total |"));
  EXPECT_THAT(md, HasSubstr("| geometry | 0 | 0 | 2 | 2 |"));
  EXPECT_THAT(md, HasSubstr("| clustering | 1 | 1 | 0 | 2 |"));
  EXPECT_THAT(md, HasSubstr("- `exp2/clustering` (halt: error, after 2 iteration records): "
                            "simulation exploded: max node speed 1000 m/s"));
  // paired test over the one state where both methods are ok: d = 2 - 6 = -4, n = 1,
  // W- = 1, exact p = 2 * P(W <= 0) = 2 * 1/2 = 1
  EXPECT_THAT(md, HasSubstr("| RNI to global threshold | 1 | 0 | 0.0 | 1.0 | 1.0000 | exact |"));
  // median timings: capture 4 + i over 4 + 2 iterations of geometry (4 5 6 7 4 5) -> 5;
  // act only where an action was taken: geometry 3000 3100 3200 | 3000 -> 3050 (the zeros
  // of the halting iterations would make it 3000); clustering 3000..3400 | 3000 -> 3150
  EXPECT_THAT(md, HasSubstr("| capture | 5.00 |"));
  EXPECT_THAT(md, HasSubstr("| act | 3050.00 | 3150.00 |"));
  // decide likewise: geometry 0.5 0.6 0.7 | 0.5 -> 0.55 (with the zeros it would be 0.5)
  EXPECT_THAT(md, HasSubstr("| decide | 0.55 |"));
  EXPECT_THAT(md, HasSubstr("| stage:fit | 8.00 | 8.00 |"));
  EXPECT_THAT(md, HasSubstr("PNG copies of the plots: not requested."));

  const json summary = json::parse(Read(dir / "summary.json"));
  EXPECT_EQ(summary["run"]["git_revision"], "abc1234");
  EXPECT_EQ(summary["source"]["failed"], 1);
  EXPECT_DOUBLE_EQ(summary["per_method"]["geometry"]["rni_global"]["mean"].get<double>(), 1.5);
  EXPECT_EQ(summary["per_method"]["clustering"]["censored_global"], 1);
  EXPECT_DOUBLE_EQ(summary["per_method"]["clustering"]["rni_global"]["mean"].get<double>(), 6.0);
  EXPECT_TRUE(summary["trials"][0]["sd_differences"].is_number());
  EXPECT_TRUE(summary["trials"][2]["sd_differences"].is_null());  // exp2/geometry: n/a
  EXPECT_EQ(summary["failed"][0]["trial_id"], "exp2/clustering");

  const std::string rni = Read(dir / "rni.csv");
  EXPECT_THAT(rni, HasSubstr("exp1/clustering,exp1,1,clustering,ok,5,6,1,4,0\n"));
  EXPECT_THAT(rni, HasSubstr("exp1/geometry,exp1,1,geometry,ok,5,2,0,2,0\n"));
  EXPECT_THAT(Read(dir / "sd_differences.csv"), HasSubstr("exp2/geometry,exp2,2,geometry,ok,1,\n"));
  EXPECT_THAT(Read(dir / "quality.csv"), HasSubstr("exp1/clustering,exp1,1,clustering,ok,6,48,50,"
                                                   "48,30\n"));
  const std::string its = Read(dir / "iterations.csv");
  EXPECT_EQ(Count(its, "\n"), 1 + 4 + 6 + 2 + 2);  // header + one row per iteration
  EXPECT_THAT(its, HasSubstr(",capture_ms,parse_ms,flatness_ms,decide_ms,act_ms,stage_fit_ms,"
                             "stage_ridges_ms\n"));
  // exp1/geometry iter 2: raw 3 - 0.02 * 55 = 1.9, local raw 10 - 0.05 * 60 = 7, coverage 0.72
  EXPECT_THAT(its, HasSubstr("exp1/geometry,exp1,1,geometry,ok,2,1.9,55,7,60,0.72,3,6,20,2,0.7,"
                             "3200,8,5\n"));

  // plots: one panel per state, 4 curves per state (the failed trial's partial curves too),
  // clustering dashed
  const std::string curves = Read(dir / "flatness_curves.svg");
  EXPECT_THAT(curves, HasSubstr(">exp1</text>"));
  EXPECT_THAT(curves, HasSubstr(">exp2 (clustering failed)</text>"));
  EXPECT_EQ(Count(curves, "<polyline"), 8);
  EXPECT_EQ(Count(curves, "<polyline fill=\"none\" points=") -
                Count(curves, "stroke-dasharray=\"6,4\" stroke-linejoin"),
            4);
  const std::string quality = Read(dir / "quality.svg");
  // 3 ok trials as markers + 2 hollow mean markers + 4 legend markers; geometry = circles
  EXPECT_EQ(Count(quality, "<circle"), 2 + 1 + 2);
  EXPECT_THAT(Read(dir / "timings.svg"), HasSubstr(">stage fit</text>"));

  // regenerating gives the same bytes
  const std::string md_before = md;
  const std::string curves_before = curves;
  WriteFlattenReport(dir, options);
  EXPECT_EQ(Read(dir / "tables.md"), md_before);
  EXPECT_EQ(Read(dir / "flatness_curves.svg"), curves_before);
}

TEST(FlattenReportTest, ManyStatesGetSummaryColumnsAndPairedTests) {
  // 10 states: geometry reaches 50 % global at iter k (k = 1..10), clustering at k + 2.
  // geometry RNI global 1..10: mean 5.5, SD sqrt(82.5 / 9) = 3.02765, 95 % CI
  // 5.5 -+ t_{0.975,9} (2.262157) * 3.02765 / sqrt(10) = 5.5 -+ 2.16586 -> [3.334, 7.666].
  // Paired: d = -2 for all ten states: one tie group of 10, W+ = 0, W- = 55, normal approx:
  // sigma^2 = 10 * 11 * 21 / 24 - (1000 - 10) / 48 = 75.625, z = (0 - 27.5 + 0.5) / 8.69626
  // = -3.10478, p = 2 Phi(-3.10478) = 0.001904.
  const fs::path dir = TestDir();
  std::string lines;
  for (int k = 1; k <= 10; ++k) {
    char name[32];
    std::snprintf(name, sizeof(name), "random-%04d", k);
    for (int method = 0; method < 2; ++method) {
      const int reach = k + 2 * method;
      std::vector<double> g;
      for (int i = 0; i <= reach; ++i) g.push_back(i < reach ? 40 : 60);
      lines += TrialLine(name, k, method == 0 ? "geometry" : "clustering", g, g, "no_wrinkle", 15) +
               "\n";
    }
  }
  Write(dir / "trials.jsonl", lines);
  FlattenReportOptions options;
  options.write_png = false;
  WriteFlattenReport(dir, options);
  const std::string md = Read(dir / "tables.md");
  EXPECT_THAT(md, Not(HasSubstr("| RNI | random-0001")));
  EXPECT_THAT(md, HasSubstr("| geometry | RNI to global threshold | 10 | 5.500 | 3.028 | 5.500 | "
                            "[3.334, 7.666] | 0 |"));
  EXPECT_THAT(md, HasSubstr("| clustering | RNI to global threshold | 10 | 7.500 | 3.028 |"));
  EXPECT_THAT(md, HasSubstr("| RNI to global threshold | 10 | 0 | 0.0 | 55.0 | 0.0019 | "
                            "normal approx. |"));
  EXPECT_THAT(md, HasSubstr("No `run.json` beside the records"));
  const json summary = json::parse(Read(dir / "summary.json"));
  const json& p = summary["paired"][0];
  EXPECT_EQ(p["figure"], "rni_global");
  EXPECT_TRUE(p["ties"].get<bool>());
  EXPECT_NEAR(p["z"].get<double>(), -27.0 / std::sqrt(75.625), 1e-12);
  EXPECT_NEAR(p["p_value"].get<double>(), 0.001904, 2e-6);
  // 8 single panels and a mean panel
  const std::string curves = Read(dir / "flatness_curves.svg");
  EXPECT_THAT(curves, HasSubstr(">random-0008</text>"));
  EXPECT_THAT(curves, Not(HasSubstr(">random-0009</text>")));
  EXPECT_THAT(curves, HasSubstr(">mean of 10 states (ok trials)</text>"));
}

// Runs `body` with $PATH set to `path`, restoring it afterwards.
template <typename F>
void WithPath(const std::string& path, F body) {
  const char* old = std::getenv("PATH");
  const std::string saved = old ? old : "";
  setenv("PATH", path.c_str(), 1);
  body();
  setenv("PATH", saved.c_str(), 1);
}

TEST(FlattenReportTest, PngCopiesOnlyWhenRsvgConvertIsOnPath) {
  const fs::path dir = TestDir();
  Write(dir / "trials.jsonl", SmallRun());
  // no converter: SVGs only, and tables.md says so
  const fs::path empty_bin = dir / "empty_bin";
  fs::create_directories(empty_bin);
  WithPath(empty_bin.string(), [&] {
    const WrittenReport w = WriteFlattenReport(dir);
    EXPECT_FALSE(w.png_written);
    EXPECT_EQ(w.files.size(), 9u);
  });
  EXPECT_FALSE(fs::exists(dir / "quality.png"));
  EXPECT_THAT(Read(dir / "tables.md"),
              HasSubstr("PNG copies of the plots: not written (rsvg-convert, Debian package "
                        "librsvg2-bin, is not installed)"));
  // a stand-in converter called as `rsvg-convert -o OUT IN` (copies IN to OUT)
  const fs::path fake_bin = dir / "fake_bin";
  fs::create_directories(fake_bin);
  Write(fake_bin / "rsvg-convert", "#!/bin/sh\n[ \"$1\" = -o ] && cp \"$3\" \"$2\"\n");
  fs::permissions(fake_bin / "rsvg-convert", fs::perms::owner_all);
  WithPath(fake_bin.string() + ":/bin:/usr/bin", [&] {
    const WrittenReport w = WriteFlattenReport(dir);
    EXPECT_TRUE(w.png_written);
    EXPECT_EQ(w.files.size(), 12u);
  });
  EXPECT_EQ(Read(dir / "quality.png"), Read(dir / "quality.svg"));
  EXPECT_THAT(Read(dir / "tables.md"),
              HasSubstr("PNG copies of the plots written with rsvg-convert."));
  // a converter that fails: the report still completes and says why
  Write(fake_bin / "rsvg-convert", "#!/bin/sh\nexit 3\n");
  WithPath(fake_bin.string() + ":/bin:/usr/bin",
           [&] { EXPECT_FALSE(WriteFlattenReport(dir).png_written); });
  EXPECT_THAT(Read(dir / "tables.md"), HasSubstr("rsvg-convert failed on "));
}

TEST(FlattenReportTest, OneMethodAndInconsistentStateNames) {
  const fs::path dir = TestDir();
  // one method only: tables without a paired test
  Write(dir / "trials.jsonl",
        TrialLine("exp1", 1, "geometry", {20, 60}, {10, 100}, "no_wrinkle") + "\n" +
            TrialLine("exp2", 2, "geometry", {20, 40, 70}, {10, 30, 100}, "no_wrinkle") + "\n");
  FlattenReportOptions options;
  options.write_png = false;
  WriteFlattenReport(dir, options);
  const std::string md = Read(dir / "tables.md");
  EXPECT_THAT(md, HasSubstr("| Geometry (global) | 1 | 2 | 1.500 | 0.707 |"));
  EXPECT_THAT(md, Not(HasSubstr("Paired Wilcoxon")));
  // two different names for state 1
  Write(dir / "trials.jsonl",
        TrialLine("exp1", 1, "geometry", {20, 60}, {10, 100}, "no_wrinkle") + "\n" +
            TrialLine("expX", 1, "clustering", {20, 60}, {10, 100}, "no_wrinkle") + "\n");
  try {
    WriteFlattenReport(dir, options);
    FAIL() << "expected cb::Error";
  } catch (const cb::Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("trials.jsonl:2: config_index 1 names both 'exp1' and 'expX'"));
  }
}

TEST(FlattenReportTest, OptionsAreValidated) {
  FlattenReportOptions o;
  std::string why;
  EXPECT_TRUE(o.IsValid(&why));
  o.ci_level = 1.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "ci_level must be in (0, 1)");
  o = {};
  o.rni_threshold = 150;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_THROW(WriteFlattenReport(fs::temp_directory_path() / "cb_no_such_run_dir_xyz"), cb::Error);
}

}  // namespace
}  // namespace cb::report
