// A short real grasp trial end to end: simulated cell with the URDF arms, drop, capture, parse,
// plan, approach, close, lift, hold (benchmarks/grasp/grasp_trial.h). Checks the record's
// internal consistency and the physical success criterion against the simulator's own state,
// and that the record reads back through the report's parser.

#include "benchmarks/grasp/grasp_trial.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "benchmarks/grasp/grasp_report.h"

namespace cb::bench {
namespace {

TEST(GraspTrial, OneShortTrialEndToEnd) {
  const auto items = LoadGraspItems(DefaultGraspIndexPath());
  GraspTrialSpec spec{items.at(0), 0, GraspTrialSeed(1, 0, 0)};  // tshirt-1
  GraspTrialOptions o;
  o.cell.urdf = (std::filesystem::path(CB_SOURCE_DIR) / "urdf" / "clopema.urdf").string();
  o.max_attempts = 2;
  const nlohmann::json rec = RunGraspTrial(spec, o);
  ASSERT_EQ(rec["status"], "ok");
  EXPECT_EQ(rec["trial_id"], "tshirt-1/00");
  EXPECT_EQ(rec["drop"]["drops"].size(), 1u);
  const auto& attempts = rec["attempts"];
  ASSERT_GE(attempts.size(), 1u);
  ASSERT_LE(attempts.size(), 2u);
  EXPECT_EQ(attempts[0]["strategy"], "flatness");
  if (attempts.size() > 1) {
    EXPECT_EQ(attempts[1]["strategy"], "height");
  }
  int executed = 0;
  for (size_t k = 0; k < attempts.size(); ++k) {
    const auto& a = attempts[k];
    EXPECT_EQ(a["attempt"], static_cast<int>(k + 1));
    if (!a["executed"].get<bool>()) continue;
    ++executed;
    // the chosen candidate's before pose lies approach_distance above its point along its normal
    const auto& p = a["candidate"]["point"];
    const auto& n = a["candidate"]["normal"];
    const auto& b = a["poses"]["before"]["position"];
    for (int i = 0; i < 3; ++i)
      EXPECT_NEAR(b[i].get<double>(),
                  p[i].get<double>() + o.planner.poses.approach_distance * n[i].get<double>(),
                  1e-9);
    if (a["success"].get<bool>()) {
      // success means: held after closing, still held after the hold, held cloth >= 10 cm up
      EXPECT_TRUE(a["touch_after_close"].get<bool>());
      EXPECT_TRUE(a["touch_after_hold"].get<bool>());
      EXPECT_GE(a["held_min_z"].get<double>(), o.success_height);
      EXPECT_EQ(rec["attempts_to_success"], a["attempt"]);
      EXPECT_EQ(k + 1, attempts.size());  // the trial stops at the first success
    }
  }
  EXPECT_EQ(rec["n_attempts"], executed);
  EXPECT_EQ(rec["success"].get<bool>(), !rec["attempts_to_success"].is_null());
  // the record reads back through the report's parser
  const report::GraspTrialRecord r = report::ParseGraspRecord(rec, "test");
  EXPECT_EQ(r.success, rec["success"].get<bool>());
  EXPECT_EQ(r.n_attempts, executed);
}

}  // namespace
}  // namespace cb::bench
