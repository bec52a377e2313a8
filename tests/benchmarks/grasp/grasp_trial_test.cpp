// A short real grasp trial end to end: simulated cell with the URDF arms, drop, then one episode
// of the grasping policy (plan, approach, close, lift, hold). Checks the record's internal
// consistency, the referee's success criterion against the ground truth recorded after the lift,
// and that the record reads back through the one record reader and the report's view.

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
  o.policy.max_attempts = 2;
  EpisodeRecord rec = RunGraspTrial(spec, o);
  const EpisodeRecord id = GraspTrialIdentity(spec, o);
  rec.trial_id = id.trial_id;
  ASSERT_EQ(rec.status, "ok");
  EXPECT_EQ(rec.policy, "grasping");
  EXPECT_EQ(rec.trial["preparation"]["drop"]["drops"].size(), 1u);
  const std::vector<GraspAttempt> attempts = GraspAttempts(rec, o.success_height);
  ASSERT_GE(attempts.size(), 1u);
  ASSERT_LE(attempts.size(), 2u);
  EXPECT_EQ(attempts[0].strategy, "flatness");
  if (attempts.size() > 1) {
    EXPECT_EQ(attempts[1].strategy, "height");
  }
  int executed = 0;
  for (size_t k = 0; k < attempts.size(); ++k) {
    EXPECT_EQ(attempts[k].attempt, static_cast<int>(k + 1));
    executed += attempts[k].executed;
  }
  ASSERT_GE(executed, 1) << "the trial must execute a grasp (the dropped t-shirt has candidates)";
  // the chosen candidate's before pose lies approach_distance above its point along its normal
  for (const IterationRecord& it : rec.iterations) {
    const nlohmann::json& d = it.decision.details;
    if (d.value("step", "") != "plan" || it.actions.empty()) continue;
    const auto& p = d["candidate"]["point"];
    const auto& n = d["candidate"]["normal"];
    const auto& b = d["poses"]["before"]["position"];
    for (int i = 0; i < 3; ++i)
      EXPECT_NEAR(b[i].get<double>(),
                  p[i].get<double>() +
                      o.policy.planner.poses.approach_distance * n[i].get<double>(),
                  1e-9);
  }
  for (const GraspAttempt& a : attempts)
    if (a.success) {
      // success: held after closing, still held after the hold, held cloth >= 10 cm up
      EXPECT_TRUE(a.touch_after_close);
      EXPECT_TRUE(a.touch_after_hold);
      EXPECT_GT(a.held_nodes, 0);
      EXPECT_GE(a.held_min_z, o.success_height);
      EXPECT_EQ(rec.result["attempts_to_success"], a.attempt);
      EXPECT_EQ(rec.halt, policies::HaltReason::kSuccess);
      EXPECT_EQ(&a, &attempts.back());  // the trial stops at the first success
    }
  EXPECT_EQ(rec.result["n_attempts"], executed);
  EXPECT_EQ(rec.result["success"].get<bool>(), !rec.result["attempts_to_success"].is_null());
  // the record reads back through the one reader and the report's view
  const EpisodeRecord back = EpisodeFromJson(ToJson(rec), "test");
  const report::GraspTrialRecord r = report::GraspTrialFromEpisode(back);
  EXPECT_EQ(r.success, rec.result["success"].get<bool>());
  EXPECT_EQ(r.n_attempts, executed);
  EXPECT_EQ(r.attempts.size(), attempts.size());
}

}  // namespace
}  // namespace cb::bench
