// The clothbench executable's error paths: each bad command line or bad input file ends the
// program with a non-zero exit code (not a signal) and a message on stderr that names the file
// or the problem; a frame with nothing to perceive is the documented exception (an empty parse
// with a warning). The executable is run as a user would run it; every case stops before any
// simulation.

#include <gtest/gtest.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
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
