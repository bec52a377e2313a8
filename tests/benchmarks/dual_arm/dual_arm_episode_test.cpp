// One short end-to-end episode of the dual-arm flattening policy on the simulated cell with the
// URDF arms: a small cloth with one wrinkle, parse, plan (Fig. 4.7 poses, Alg. 7), execute both
// arms' motions, record. A small cloth (38 x 30 nodes at the cotton spacing) keeps the simulation cheap.

#include "benchmarks/episode/episode.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "benchmarks/dual_arm/states.h"
#include "benchmarks/episode/pictures.h"
#include "policies/dual_arm/dual_arm_flattening_policy.h"
#include "sim/sim_cell.h"

namespace cb::bench {
namespace {

sim::Snapshot SmallWrinkledCloth() {
  sim::ClothMaterial m;
  m.name = "small";
  m.size_x = 0.36;
  m.size_y = 0.28;
  m.nodes_x = 38;
  m.nodes_y = 30;
  m.mass = 0.04;
  SingleWrinkleOptions wo;
  wo.settle.max_time = 2.0;
  return MakeSingleWrinkle(m, 0.2, wo);
}

sim::SimCellOptions CellWithArms() {
  sim::SimCellOptions copt;
  copt.urdf = (std::filesystem::path(CB_SOURCE_DIR) / "urdf" / "clopema.urdf").string();
  copt.render.render_rgb = false;
  copt.robot.freeze_speed = 0.001;  // as the suites
  return copt;
}

// The episode with the suites' parse (geometry, no maps, no grasp candidates) for at most
// `max_iterations` actions, with a Fig. 4.8 picture per decision.
EpisodeResult RunLoop(sim::SimCell& cell, int max_iterations) {
  perception::ParseOptions popt;
  popt.keep_maps = false;
  popt.compute_grasps = false;
  policies::DualArmFlatteningPolicy policy;
  EpisodeOptions eo;
  eo.max_iterations = max_iterations;
  eo.picture = [&policy](const Frame& f, const perception::Parse& p, const policies::Decision* d,
                         policies::HaltReason) {
    return PlannedPosesPicture(f, p.wrinkles, d ? policy.last() : policies::DualArmDecision{});
  };
  return RunEpisode(
      cell, [&](const Frame& f) { return perception::ParseFrame(f, popt); }, policy, eo);
}

TEST(DualArmLoop, OneIterationEndToEnd) {
  const sim::Snapshot snap = SmallWrinkledCloth();
  sim::SimCell cell(snap, CellWithArms());
  ASSERT_NE(cell.robot_model(), nullptr);
  const EpisodeResult r = RunLoop(cell, 1);
  const EpisodeRecord& rec = r.record;
  ASSERT_EQ(rec.status, "ok") << ToJson(rec).dump(1);
  ASSERT_GE(rec.iterations.size(), 1u);
  const IterationRecord& it0 = rec.iterations[0];
  const nlohmann::json& d = it0.decision.details;
  ASSERT_FALSE(d.empty());
  // the bump is one wrinkle worth flattening: the policy acted with one or both arms
  ASSERT_TRUE(d["kind"] == "dual" || d["kind"] == "single") << d.dump(1);
  EXPECT_GT(d["wrinkle"]["flattening_distance"].get<double>(), 0.005);
  // the wrinkle's angle from the robot's view is the bump's 0.2 rad (11.5 deg) within 5 deg
  EXPECT_NEAR(d["wrinkle"]["angle_deg"].get<double>(), 11.46, 5.0);
  ASSERT_EQ(it0.actions.size(), 2u);
  for (const auto& m2 : it0.actions) EXPECT_EQ(m2.outcome.status, OutcomeStatus::kOk) << m2.label;
  // both grasps held cloth after closing (touch), and every arm let go after put-on-table
  EXPECT_TRUE(it0.judgement["grasp_success"].get<bool>());
  for (bool t : it0.actions[1].outcome.touch) EXPECT_FALSE(t);
  // the ground truth saw the held nodes after closing, none after the release
  ASSERT_TRUE(it0.actions[0].held.has_value());
  for (int arm : d["arms"]) EXPECT_GT(it0.actions[0].held->held_nodes[arm], 0);
  for (int n : it0.actions[1].held->held_nodes) EXPECT_EQ(n, 0);
  // the arms are home again (out of the camera's view) after the action
  const RobotState s = cell.Robot();
  for (int a = 0; a < 2; ++a)
    for (int j = 0; j < 6; ++j) EXPECT_NEAR(s.joints[a][j], cell.robot_model()->arm(a).home[j], 1e-9);
  // after the action the loop captured again and halted (flat, or the 1-action cap)
  EXPECT_EQ(rec.actions, 1);
  ASSERT_EQ(rec.iterations.size(), 2u);
  using policies::HaltReason;
  EXPECT_TRUE(rec.halt == HaltReason::kFlat || rec.halt == HaltReason::kNoWrinkle ||
              rec.halt == HaltReason::kMaxIterations)
      << policies::HaltName(rec.halt);
  ASSERT_EQ(r.pictures.size(), 2u);
  EXPECT_EQ(r.pictures[0].type(), CV_8UC3);
}

// A gripper that never feels enough cloth (min_touch_nodes above the cloth's node count): every
// grasp misses, the cloth stays, and the loop asks for the next wrinkle by volume each time
// instead of repeating the missed decision (DualArmOptions::wrinkle_rank).
TEST(DualArmLoop, MissedGraspsMoveOnToTheNextWrinkle) {
  sim::SimCellOptions copt = CellWithArms();
  copt.robot.gripper.min_touch_nodes = 100000;
  sim::SimCell cell(SmallWrinkledCloth(), copt);
  const EpisodeResult r = RunLoop(cell, 2);
  const EpisodeRecord& rec = r.record;
  ASSERT_EQ(rec.status, "ok") << ToJson(rec).dump(1);
  ASSERT_EQ(rec.actions, 2) << ToJson(rec).dump(1);
  for (int i = 0; i < 2; ++i) {
    const IterationRecord& it = rec.iterations[i];
    EXPECT_FALSE(it.judgement["grasp_success"].get<bool>());
    EXPECT_EQ(it.decision.details["wrinkle_rank"], i);
    for (const auto& m : it.actions) EXPECT_EQ(m.outcome.status, OutcomeStatus::kOk) << m.label;
  }
  EXPECT_EQ(rec.halt, policies::HaltReason::kMaxIterations);
}

}  // namespace
}  // namespace cb::bench
