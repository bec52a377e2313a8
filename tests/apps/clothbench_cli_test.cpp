// The clothbench executable's error paths: each bad command line or bad input file ends the
// program with a non-zero exit code (not a signal) and a message on stderr that names the file
// or the problem; a frame with nothing to perceive is the documented exception (an empty parse
// with a warning). The executable is run as a user would run it; every case stops before any
// simulation, but those of "shards and merge", which run a few short flatten8 trials.

#include <gtest/gtest.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "benchmarks/episode/episode_record.h"
#include "cell/camera_model.h"
#include "cell/io/camera_yaml.h"

extern char** environ;

namespace cb::app {
namespace {

namespace fs = std::filesystem;

struct Result {
  bool exited = false;  ///< ended by exit(), not by a signal
  int code = -1;        ///< exit code (when exited)
  int signal = 0;       ///< the signal that ended it (when not exited)
  std::string out, err;
  double seconds = 0;
};

std::string ReadText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

class ClothbenchCli : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("cb_cli_" + std::string(testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Runs `clothbench args...` with stdout and stderr into files of the test folder.
  Result Run(const std::vector<std::string>& args) const {
    const std::string out = (dir_ / "stdout.txt").string(), err = (dir_ / "stderr.txt").string();
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                     0644);
    posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                     0644);
    std::vector<std::string> argv_s = {CB_CLOTHBENCH_EXE};
    argv_s.insert(argv_s.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : argv_s) argv.push_back(a.data());
    argv.push_back(nullptr);
    const auto t0 = std::chrono::steady_clock::now();
    pid_t pid = 0;
    const int rc = posix_spawn(&pid, CB_CLOTHBENCH_EXE, &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    Result r;
    if (rc != 0) {
      ADD_FAILURE() << "cannot start " << CB_CLOTHBENCH_EXE << ": " << std::strerror(rc);
      return r;
    }
    int status = 0;
    waitpid(pid, &status, 0);
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.exited = WIFEXITED(status);
    if (r.exited) r.code = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
    r.out = ReadText(out);
    r.err = ReadText(err);
    return r;
  }

  // The common verdict: a clean exit with `code` (1 = cb::Error, CLI11's own codes for a bad
  // command line) and `message` on stderr.
  static void ExpectError(const Result& r, int code, const std::string& message) {
    EXPECT_TRUE(r.exited) << "ended by signal " << r.signal << "\nstderr:\n" << r.err;
    EXPECT_EQ(r.code, code) << "stderr:\n" << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos)
        << "expected on stderr: " << message << "\nstderr:\n"
        << r.err;
    EXPECT_LT(r.seconds, 10.0) << "an error path should stop early";
  }

  std::string Path(const std::string& name) const { return (dir_ / name).string(); }

  // A 64 x 48 camera looking down from 1 m, written as camera YAML.
  std::string WriteCamera() const {
    const std::string path = Path("camera.yaml");
    io::WriteCameraYaml(path, CameraModel::DefaultOverhead(64, 48));
    return path;
  }

  fs::path dir_;
};

// --- the command line -------------------------------------------------------------------------

// CLI11 alone would answer "A subcommand is required"; the message names the word.
TEST_F(ClothbenchCli, UnknownCommand) {
  const Result r = Run({"nosuchcommand"});
  ExpectError(r, 106,  // CLI11's exit code for a missing required subcommand
              "clothbench: error: unknown command 'nosuchcommand' for 'clothbench' (commands: ");
  EXPECT_NE(r.err.find(", run, "), std::string::npos) << r.err;
  ExpectError(Run({"run", "flatten9"}), 106,
              "clothbench: error: unknown command 'flatten9' for 'clothbench run' (commands: "
              "flatten8, ");
  // --help still works, and a known command with a bad option keeps CLI11's message
  const Result help = Run({"--help"});
  EXPECT_TRUE(help.exited);
  EXPECT_EQ(help.code, 0);
  const Result option = Run({"report", "--no-such-option", Path("run")});
  EXPECT_TRUE(option.exited);
  EXPECT_NE(option.code, 0);
  EXPECT_NE(option.err.find("--no-such-option"), std::string::npos) << option.err;
}

TEST_F(ClothbenchCli, RunFlatten8OnlyUnknownState) {
  const Result r = Run({"run", "flatten8", "-o", Path("run"), "--only", "nosuchstate"});
  ExpectError(r, 1, "clothbench: error: no cloth state named 'nosuchstate' in flatten8\n");
}

TEST_F(ClothbenchCli, RunFlatten8OnlyRepeatedState) {
  const Result r =
      Run({"run", "flatten8", "-o", Path("run"), "--only", "exp1", "--only", "exp1"});
  ExpectError(r, 1, "clothbench: error: 'exp1' named twice in --only\n");
  // the same through the comma list
  ExpectError(Run({"run", "flatten8", "-o", Path("run"), "--only", "exp1,exp2,exp1"}), 1,
              "clothbench: error: 'exp1' named twice in --only\n");
}

TEST_F(ClothbenchCli, ResumeOfAMissingFolder) {
  const std::string missing = Path("no-such-run");
  ExpectError(Run({"run", "flatten8", "--resume", missing}), 1,
              "clothbench: error: " + missing + ": no trials.jsonl to resume\n");
  EXPECT_FALSE(fs::exists(missing));
}

TEST_F(ClothbenchCli, RunGraspUnknownItem) {
#ifndef CB_WITH_GRASP_SUITE
  GTEST_SKIP() << "clothbench was built without the grasp suite";
#endif
  const Result r = Run({"run", "grasp", "-o", Path("run"), "--items", "nosuchitem"});
  ExpectError(r, 1, "clothbench: error: --items: unknown item or category 'nosuchitem' (items: ");
}

// --- shards and merge (docs/cluster.md) -------------------------------------------------------

// The records of a trials.jsonl without their timings, one JSON text each, in file order.
std::vector<std::string> RecordsWithoutTimings(const fs::path& trials) {
  std::vector<std::string> out;
  std::istringstream in(ReadText(trials));
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) out.push_back(bench::WithoutTimings(nlohmann::json::parse(line)).dump());
  return out;
}

// tables.md without the sections that record how and how fast the run was made.
std::string TablesWithoutProvenance(const fs::path& tables) {
  std::istringstream in(ReadText(tables));
  std::string out;
  bool keep = true;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("## ", 0) == 0)
      keep = line.rfind("## How this was produced", 0) != 0 &&
             line.rfind("## Median timings", 0) != 0;
    if (keep) out += line + "\n";
  }
  return out;
}

// Sharding changes nothing: 4 shards merged == the -j 1 run, byte for byte after sorting,
// timings excluded. The -j 1 run writes the trial list's order and so does the merge, so the
// records are compared in file order (sorting would hide nothing more).
TEST_F(ClothbenchCli, FourShardsMergedEqualTheRunWithoutShards) {
  const std::vector<std::string> study = {"run", "flatten8", "--only", "exp1,exp2,exp5",
                                          "--max-iterations", "1", "-j", "1"};
  auto with = [&study](std::vector<std::string> more) {
    std::vector<std::string> a = study;
    a.insert(a.end(), more.begin(), more.end());
    return a;
  };
  Result r = Run(with({"--out", Path("whole")}));
  ASSERT_EQ(r.code, 0) << r.err;
  std::vector<std::string> shards;
  for (int k = 0; k < 4; ++k) {
    shards.push_back(Path("shard" + std::to_string(k)));
    r = Run(with({"--shard", std::to_string(k) + "/4", "--out", shards.back()}));
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_FALSE(fs::exists(fs::path(shards.back()) / "tables.md")) << "a shard has no report";
  }
  // six trials in shards of 2, 2, 1, 1
  EXPECT_EQ(RecordsWithoutTimings(fs::path(shards[0]) / "trials.jsonl").size(), 2u);
  EXPECT_EQ(RecordsWithoutTimings(fs::path(shards[3]) / "trials.jsonl").size(), 1u);
  std::vector<std::string> merge = {"merge", Path("merged")};
  merge.insert(merge.end(), shards.rbegin(), shards.rend());  // any order
  r = Run(merge);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("6 trials from 4 shards, 0 failed\n"), std::string::npos) << r.out;

  const fs::path a = dir_ / "whole", b = dir_ / "merged";
  const auto ra = RecordsWithoutTimings(a / "trials.jsonl");
  const auto rb = RecordsWithoutTimings(b / "trials.jsonl");
  ASSERT_EQ(ra.size(), 6u);
  ASSERT_EQ(ra.size(), rb.size());
  for (size_t i = 0; i < ra.size(); ++i) EXPECT_EQ(ra[i], rb[i]) << "record " << i + 1;
  EXPECT_EQ(TablesWithoutProvenance(a / "tables.md"), TablesWithoutProvenance(b / "tables.md"));
  for (const char* f : {"rni.csv", "quality.csv", "sd_differences.csv", "flatness_curves.svg",
                        "quality.svg", "km_referee_global.svg", "km_own_global.svg",
                        "strips/exp5_clustering.png", "strips/exp1_geometry.png"})
    EXPECT_EQ(ReadText(a / f), ReadText(b / f)) << f;
}

TEST_F(ClothbenchCli, ShardErrors) {
  ExpectError(Run({"run", "flatten8", "-o", Path("run"), "--shard", "4/4"}), 1,
              "clothbench: error: --shard '4/4': the shard index must be in [0, 3], got 4\n");
  ExpectError(Run({"run", "dual-arm", "-o", Path("run"), "--shard", "two"}), 1,
              "clothbench: error: --shard 'two': expected K/N, e.g. 0/4");
  const std::string missing = Path("no-such-shard");
  ExpectError(Run({"merge", Path("out"), missing}), 1,
              "clothbench: error: " + missing + ": not a folder\n");
  // a shard resumed as another shard
  const Result r = Run({"run", "flatten8", "--only", "exp1", "--max-iterations", "0",
                        "--methods", "geometry", "--shard", "0/2", "-o", Path("s0")});
  ASSERT_EQ(r.code, 0) << r.err;
  ExpectError(Run({"run", "flatten8", "--only", "exp1", "--max-iterations", "0", "--methods",
                   "geometry", "--shard", "1/2", "--resume", Path("s0")}),
              1,
              "clothbench: error: " + Path("s0") +
                  "/run.json: this folder holds shard 0/2, the command asks for shard 1/2: "
                  "resume with the --shard of the run\n");
}

TEST_F(ClothbenchCli, ListTrialsPrintsTheShardsTrials) {
  const Result r = Run({"run", "flatten8", "--only", "exp1,exp2,exp3", "--shard", "1/4",
                        "--list-trials", "-o", Path("never")});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "exp2/clustering\nexp3/geometry\n");
  EXPECT_FALSE(fs::exists(Path("never")));
}

// Without --submit, clothbench slurm checks the run options (by listing the trials) and writes
// the scripts; sbatch is not needed.
TEST_F(ClothbenchCli, SlurmWritesTheScripts) {
  const Result r = Run({"slurm", "flatten8", "--shards", "3", "--out", Path("study"), "--time",
                        "30", "--", "--only", "exp1,exp2,exp3,exp4", "--max-iterations", "2"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("8 trials in 3 shards of 2-3\n"), std::string::npos) << r.out;
  const std::string array = ReadText(dir_ / "study" / "slurm" / "shards.sbatch");
  EXPECT_NE(array.find("#SBATCH --array=0-2\n"), std::string::npos) << array;
  EXPECT_NE(array.find("#SBATCH --time=30\n"), std::string::npos) << array;
  EXPECT_NE(array.find(" run 'flatten8' '--only' 'exp1,exp2,exp3,exp4' '--max-iterations' '2' "
                       "-j 2 --shard \"$k/3\" \"${where[@]}\"\n"),
            std::string::npos)
      << array;
  EXPECT_TRUE(fs::exists(dir_ / "study" / "slurm" / "merge.sbatch"));
  EXPECT_TRUE(fs::exists(dir_ / "study" / "slurm" / "submit.sh"));
  EXPECT_TRUE(fs::is_directory(dir_ / "study" / "slurm" / "logs"));
}

TEST_F(ClothbenchCli, SlurmErrors) {
  ExpectError(Run({"slurm", "flatten8", "--shards", "2", "--out", Path("s"), "--", "--only",
                   "nosuchstate"}),
              1,
              "clothbench: error: slurm: the run command does not start: clothbench run "
              "flatten8 --only nosuchstate: clothbench: error: no cloth state named "
              "'nosuchstate' in flatten8\n");
  ExpectError(Run({"slurm", "flatten8", "--shards", "40", "--out", Path("s"), "--", "--only",
                   "exp1"}),
              1, "clothbench: error: slurm: 40 shards for 2 trials would leave shards empty: "
                 "use at most 2\n");
  ExpectError(Run({"slurm", "flatten8", "--shards", "2", "--out", Path("s"), "--", "-o", "x"}),
              1, "clothbench: error: slurm: the run options hold '-o', which the job scripts "
                 "set themselves");
  EXPECT_FALSE(fs::exists(Path("s")));
}

// --- report -----------------------------------------------------------------------------------

TEST_F(ClothbenchCli, ReportOfAMissingFolder) {
  const std::string missing = Path("no-such-run");
  ExpectError(Run({"report", missing}), 1,
              "clothbench: error: " + missing + ": not a run folder (no such directory)\n");
  EXPECT_FALSE(fs::exists(missing));
}

// A torn line in the middle of trials.jsonl (not the last) is not a write cut short by a crash:
// the report refuses the file and names the file and the line.
TEST_F(ClothbenchCli, ReportOfATornMiddleLine) {
  const fs::path run = dir_ / "run";
  fs::create_directories(run);
  bench::EpisodeRecord r;
  r.suite = "flatten8";
  r.trial_id = "exp1/geometry";
  r.config = "exp1";
  r.config_index = 1;
  r.method = "geometry";
  r.halt = policies::HaltReason::kFlat;
  const std::string record = bench::ToJson(r).dump();
  std::ofstream(run / "trials.jsonl") << record << "\n"
                                      << R"({"trial_id":"exp2/geometry","con)" << "\n"
                                      << record << "\n";
  const std::string file = (run / "trials.jsonl").string();
  ExpectError(Run({"report", run.string(), "--no-png"}), 1,
              "clothbench: error: " + file + ":2: malformed trial record (not valid JSON)");
}

// --- parse ------------------------------------------------------------------------------------

TEST_F(ClothbenchCli, ParseOfAMissingFile) {
  const std::string missing = Path("no-such-depth.png");
  ExpectError(Run({"parse", missing, "--camera", WriteCamera()}), 1,
              "clothbench: error: " + missing + ": no such file\n");
  const std::string snap = Path("no-such-state.snap");
  ExpectError(Run({"parse", snap}), 1,
              "clothbench: error: snapshot " + snap + ": cannot open file\n");
}

// A depth PNG16 of zeros: 0 mm = no data, so every pixel of the depth map is NaN. Such a frame
// gives an empty parse with undefined flatness (docs/perception.md, and
// tests/perception/cli_test.cpp): exit 0, an empty JSON parse, and a warning naming the file.
TEST_F(ClothbenchCli, ParseOfANanFilledDepthMapWarnsAndGivesAnEmptyParse) {
  const std::string depth = Path("depth.png"), json = Path("p.json");
  ASSERT_TRUE(cv::imwrite(depth, cv::Mat(48, 64, CV_16UC1, cv::Scalar(0))));
  const Result r = Run({"parse", depth, "--camera", WriteCamera(), "--json", json});
  EXPECT_TRUE(r.exited) << "ended by signal " << r.signal << "\nstderr:\n" << r.err;
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find(depth + ": no valid depth (every pixel is 0 = no data); the parse is empty"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.out.find("0 wrinkle(s); 0 grasp candidate(s)"), std::string::npos) << r.out;
  EXPECT_NE(ReadText(json).find("\"wrinkles\": []"), std::string::npos) << ReadText(json);
}

// A flat table 1 m below the camera with an all-zero mask: no cloth pixel to parse.
TEST_F(ClothbenchCli, ParseWithAnEmptyMaskWarnsAndGivesAnEmptyParse) {
  const std::string depth = Path("depth.png"), mask = Path("mask.png");
  ASSERT_TRUE(cv::imwrite(depth, cv::Mat(48, 64, CV_16UC1, cv::Scalar(1000))));
  ASSERT_TRUE(cv::imwrite(mask, cv::Mat(48, 64, CV_8UC1, cv::Scalar(0))));
  const Result r = Run({"parse", depth, "--camera", WriteCamera(), "--mask", mask});
  EXPECT_TRUE(r.exited) << "ended by signal " << r.signal << "\nstderr:\n" << r.err;
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find(mask + ": the mask selects no pixel with depth; the parse is empty"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.out.find("0 wrinkle(s); 0 grasp candidate(s)"), std::string::npos) << r.out;
}

// A mask of the wrong size is an error naming the mask.
TEST_F(ClothbenchCli, ParseWithAMaskOfTheWrongSize) {
  const std::string depth = Path("depth.png"), mask = Path("mask.png");
  ASSERT_TRUE(cv::imwrite(depth, cv::Mat(48, 64, CV_16UC1, cv::Scalar(1000))));
  ASSERT_TRUE(cv::imwrite(mask, cv::Mat(24, 32, CV_8UC1, cv::Scalar(255))));
  ExpectError(Run({"parse", depth, "--camera", WriteCamera(), "--mask", mask}), 1,
              "clothbench: error: " + mask + ": mask is 32x24");
}

// --- scene check ------------------------------------------------------------------------------

// A key indented under a scalar on line 2: the check prints the line-numbered problem on stdout
// (the check's report) and fails naming the file on stderr.
TEST_F(ClothbenchCli, SceneCheckOfMalformedYaml) {
  const std::string yaml = Path("bad.yaml");
  std::ofstream(yaml) << "name: cotton\n"
                         "  density: 0.2\n"
                         "stretch: 3\n";
  const Result r = Run({"scene", "check", yaml});
  ExpectError(r, 1, "clothbench: error: " + yaml + ": 1 problem(s)\n");
  EXPECT_EQ(r.out, yaml + ":2: malformed YAML: illegal map value\n");
}

TEST_F(ClothbenchCli, SceneCheckOfAMissingFile) {
  const std::string missing = Path("no-such.yaml");
  const Result r = Run({"scene", "check", missing});
  ExpectError(r, 1, "clothbench: error: " + missing + ": 1 problem(s)\n");
  EXPECT_EQ(r.out, missing + ": cannot open file\n");
}
}  // namespace
}  // namespace cb::app

// Included here, not at the top: it declares cb::testing, which would shadow ::testing in the
// unqualified `testing::Test` above.
#include "tests/support/crumpled_depth.h"

namespace cb::app {
namespace {

// --- recognition features (docs/recognition.md) ------------------------------------------------

// A tiny clothes dataset (thesis 5.4.1 layout): DIR/0C/clothes_N_capture_M_{depth,mask}.png,
// depth 16-bit in 0.1 mm, of synthetic crumpled cloth at 320 x 240.
void WriteTinyDataset(const fs::path& dir) {
  CameraModel cam;
  cam.width = 320;
  cam.height = 240;
  cam.fx = cam.fy = 570.3 / 2;
  cam.cx = 159.5;
  cam.cy = 119.5;
  for (int c = 1; c <= 2; ++c)
    for (int m = 1; m <= 2; ++m) {
      const Frame f = cb::testing::CrumpledClothFrame(cam, 10 * c + m);
      cv::Mat d16;
      f.depth.convertTo(d16, CV_16U, 1e4);
      const fs::path sub = dir / (c == 1 ? "01" : "02");
      fs::create_directories(sub);
      const std::string stem = (sub / ("clothes_" + std::to_string(c) + "_capture_" +
                                       std::to_string(m) + "_")).string();
      cv::imwrite(stem + "depth.png", d16);
      cv::imwrite(stem + "mask.png", f.mask);
    }
}

TEST_F(ClothbenchCli, RecognitionFeaturesOfADatasetAndOfOneMap) {
  WriteTinyDataset(Path("data"));
  Result r = Run({"recognition", "features", "--dataset", Path("data"), "--train-codebook",
                  Path("cb.txt"), "--out", Path("f.csv")});
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string csv = ReadText(Path("f.csv"));
  EXPECT_EQ(csv.rfind("# clothbench-features 1 layout=lbp:174,si:9,tsd:100,bsp:256\n", 0), 0u);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 2 + 4);
  EXPECT_EQ(ReadText(Path("cb.txt")).rfind("clothbench-codebook 1\nkind bsp\nK 256\nD 25\n", 0), 0u);
  const std::string depth = Path("data") + "/01/clothes_1_capture_2_depth.png";
  const std::string mask = Path("data") + "/01/clothes_1_capture_2_mask.png";
  r = Run({"recognition", "features", "--depth", depth, "--mask", mask, "--item", "1",
           "--category", "1", "--configuration", "2", "--codebook", Path("cb.txt"), "--out",
           Path("g.npy")});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(Path("g.npy")));
  EXPECT_EQ(ReadText(Path("g.npy.header")).rfind("# clothbench-features 1 layout=", 0), 0u);
}

TEST_F(ClothbenchCli, RecognitionFeaturesErrors) {
  WriteTinyDataset(Path("data"));
  const std::string mask = Path("data") + "/02/clothes_2_capture_1_mask.png";
  fs::remove(mask);
  ExpectError(Run({"recognition", "features", "--dataset", Path("data"), "--train-codebook",
                   Path("cb.txt"), "--out", Path("f.csv")}),
              1, "missing mask " + mask);
  ExpectError(Run({"recognition", "features", "--dataset", Path("data"), "--codebook",
                   Path("cb.txt"), "--out", Path("f.txt")}),
              1, "use a .csv or .npy file");
  ExpectError(Run({"recognition", "features", "--dataset", Path("data"), "--out", Path("f.csv")}),
              1, "exactly one of --codebook FILE or --train-codebook FILE");
  ExpectError(Run({"recognition", "features", "--dataset", Path("data"), "--codebook",
                   Path("none.txt"), "--out", Path("f.csv")}),
              1, "codebook file " + Path("none.txt"));
}

}  // namespace
}  // namespace cb::app

namespace cb::app {
namespace {

// dataset make -> recognition features -> recognition cv on a tiny simulated dataset, then the
// error messages of recognition cv (docs/recognition.md "Experiments").
TEST_F(ClothbenchCli, DatasetMakeFeaturesAndRecognitionCv) {
  const Result make = Run({"dataset", "make", "--out", Path("ds"), "--categories", "towel,jeans",
                           "--items", "2", "--configs", "2", "--spacing", "0.04", "--max-drops",
                           "1"});
  ASSERT_EQ(make.code, 0) << make.err;
  EXPECT_NE(make.err.find("8 samples written, 0 skipped"), std::string::npos) << make.err;
  const Result again = Run({"dataset", "make", "--out", Path("ds"), "--categories", "towel,jeans",
                            "--items", "2", "--configs", "2", "--spacing", "0.04", "--max-drops",
                            "1"});
  EXPECT_NE(again.err.find("0 samples written, 8 skipped"), std::string::npos) << again.err;
  const Result feat = Run({"recognition", "features", "--dataset", Path("ds"), "--kinect",
                           "--train-codebook", Path("cb.txt"), "--codebook-samples", "2000",
                           "--out", Path("f.csv")});
  ASSERT_EQ(feat.code, 0) << feat.err;
  const Result cv = Run({"recognition", "cv", "--features", Path("f.csv"), "--classifier",
                         "svm-rbf", "--folds", "2", "--repeats", "2", "--out", Path("cv")});
  ASSERT_EQ(cv.code, 0) << cv.err;
  for (const char* f : {"summary.md", "summary.csv", "confusion_lbp+si+tsd+bsp.csv",
                        "confusion_lbp+si+tsd+bsp.png", "confusion_lbp.csv", "confusion_lbp+si+tsd.png"})
    EXPECT_TRUE(fs::exists(dir_ / "cv" / f)) << f;
  const std::string csv = ReadText(dir_ / "cv" / "summary.csv");
  EXPECT_NE(csv.find("acc_jeans,acc_towel"), std::string::npos) << csv;
  // Errors: a block the file does not have, a file of another layout to predict, bad options.
  ExpectError(Run({"recognition", "cv", "--features", Path("f.csv"), "--blocks", "finddd",
                   "--out", Path("cv2")}),
              1, "feature block 'finddd' is not in the feature file (its blocks: lbp, si, tsd, bsp)");
  {
    std::ofstream o(Path("other.csv"));
    o << "# clothbench-features 1 layout=lbp:2\nitem,category,configuration,lbp_0,lbp_1\n1,1,1,0.5,0.5\n";
  }
  ExpectError(Run({"recognition", "cv", "--features", Path("f.csv"), "--folds", "2", "--repeats",
                   "1", "--no-block-study", "--predict", Path("other.csv"), "--out", Path("cv3")}),
              1, "other.csv");
  ExpectError(Run({"recognition", "cv", "--features", Path("f.csv"), "--classifier", "knn",
                   "--out", Path("cv4")}),
              1, "unknown classifier 'knn'");
  ExpectError(Run({"recognition", "cv", "--features", Path("f.csv"), "--folds", "5", "--out",
                   Path("cv5")}),
              1, "needs 2 <= k <= number of groups (4)");
  ExpectError(Run({"dataset", "make", "--out", Path("ds2"), "--categories", "hat"}), 1,
              "unknown category 'hat'");
}

}  // namespace
}  // namespace cb::app
