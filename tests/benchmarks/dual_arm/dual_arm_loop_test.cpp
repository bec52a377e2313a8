// One short end-to-end iteration of the dual-arm flattening loop on the simulated cell with the
// URDF arms: a small cloth with one wrinkle, parse, plan (Fig. 4.7 poses, Alg. 7), execute both
// arms' motions, record. A small cloth (38 x 30 nodes at the cotton spacing) keeps the simulation cheap.

#include "benchmarks/dual_arm/dual_arm_loop.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "benchmarks/dual_arm/states.h"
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

// The loop with the suites' parse (geometry, no maps, no grasp candidates) for at most
// `max_iterations` actions.
DualArmTrialResult RunLoop(sim::SimCell& cell, int max_iterations) {
  perception::ParseOptions popt;
  popt.keep_maps = false;
  popt.compute_grasps = false;
  DualArmLoopOptions lo;
  lo.max_iterations = max_iterations;
  return RunDualArmLoop(
      cell, *cell.robot_model(), [&](const Frame& f) { return perception::ParseFrame(f, popt); },
      lo);
}

TEST(DualArmLoop, OneIterationEndToEnd) {
  const sim::Snapshot snap = SmallWrinkledCloth();
  sim::SimCell cell(snap, CellWithArms());
  ASSERT_NE(cell.robot_model(), nullptr);
  const DualArmTrialResult r = RunLoop(cell, 1);
  const auto& rec = r.record;
  ASSERT_EQ(rec["status"], "ok") << rec.dump(1);
  ASSERT_GE(rec["iterations"].size(), 1u);
  const auto& it0 = rec["iterations"][0];
  ASSERT_TRUE(it0.contains("decision")) << it0.dump(1);
  const auto& d = it0["decision"];
  // the bump is one wrinkle worth flattening: the policy acted with one or both arms
  ASSERT_TRUE(d["kind"] == "dual" || d["kind"] == "single") << d.dump(1);
  EXPECT_GT(d["wrinkle"]["flattening_distance"].get<double>(), 0.005);
  // the wrinkle's angle from the robot's view is the bump's 0.2 rad (11.5 deg) within 5 deg
  EXPECT_NEAR(d["wrinkle"]["angle_deg"].get<double>(), 11.46, 5.0);
  ASSERT_EQ(it0["motions"].size(), 2u);
  for (const auto& m2 : it0["motions"]) EXPECT_EQ(m2["status"], "ok") << m2.dump();
  // both grasps held cloth after closing (touch), and every arm let go after put-on-table
  EXPECT_TRUE(it0["grasp_success"].get<bool>()) << it0["motions"].dump(1);
  for (const auto& t : it0["motions"][1]["touch"]) EXPECT_FALSE(t.get<bool>());
  // the arms are home again (out of the camera's view) after the action
  const RobotState s = cell.Robot();
  for (int a = 0; a < 2; ++a)
    for (int j = 0; j < 6; ++j) EXPECT_NEAR(s.joints[a][j], cell.robot_model()->arm(a).home[j], 1e-9);
  // after the action the loop captured again and halted (flat, or the 1-action cap)
  EXPECT_EQ(rec["actions"], 1);
  ASSERT_EQ(rec["iterations"].size(), 2u);
  EXPECT_TRUE(rec["halt"] == "flat" || rec["halt"] == "no_wrinkle" ||
              rec["halt"] == "max_iterations")
      << rec["halt"];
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
  const DualArmTrialResult r = RunLoop(cell, 2);
  const auto& rec = r.record;
  ASSERT_EQ(rec["status"], "ok") << rec.dump(1);
  ASSERT_EQ(rec["actions"], 2) << rec.dump(1);
  for (int i = 0; i < 2; ++i) {
    const auto& it = rec["iterations"][i];
    EXPECT_FALSE(it["grasp_success"].get<bool>());
    EXPECT_EQ(it["wrinkle_rank"], i);
    for (const auto& m : it["motions"]) EXPECT_EQ(m["status"], "ok") << m.dump();
  }
  EXPECT_EQ(rec["halt"], "max_iterations");
}

}  // namespace
}  // namespace cb::bench
