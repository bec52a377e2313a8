// The grasp planner (policies/grasping/grasp_planner.h) with the committed cell's arms
// (urdf/clopema.urdf): candidates are tried in the strategy's rank order and the best-ranked
// plannable one wins, the candidate cap, the exclusion of failed points, the recorded skip
// reasons, the arm order and the invalid inputs.
//
// The cell seen from above (world x right, y up; table 1.6 x 1.2 m, centre at the origin):
//
//        +-----------------------------+   y = +0.6
//        |                             |
//        |      L . . . . . . . R      |   y = -0.2  candidates: L x = -0.25, R x = +0.25
//        |                             |
//        +-----------------------------+   y = -0.6
//              [0]             [1]         arm bases at (-+0.40, -0.85): 0 = left, 1 = right
//
// Candidates far beyond the table (y = 3 m) are beyond both arms' reach.

#include "policies/grasping/grasp_planner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "cell/error.h"
#include "robot/ik.h"

namespace cb::policies {
namespace {

constexpr double kPi = 3.14159265358979323846;
const std::string kUrdf = std::string(CB_SOURCE_DIR) + "/urdf/clopema.urdf";

const Eigen::Vector3d kLeft(-0.25, -0.2, 0.03);
const Eigen::Vector3d kRight(0.25, -0.2, 0.03);
const Eigen::Vector3d kCentre(0.0, -0.2, 0.03);
const Eigen::Vector3d kFar(0.0, 3.0, 0.03);

class GraspPlanner : public testing::Test {
 protected:
  GraspPlanner() {
    for (int a = 0; a < model_.ArmCount(); ++a) {
      state_.joints.push_back(model_.arm(a).home);
      state_.opening.push_back(model_.gripper().max_opening);
      state_.touch.push_back(false);
    }
  }

  // A 1 cm high, 3 cm wide fold at `p_w` (world) with an upright normal, seen by the camera;
  // ranks as given (-1 = unranked).
  perception::GraspCandidate At(const Eigen::Vector3d& p_w, int flatness_rank,
                                int height_rank) const {
    perception::GraspCandidate c;
    c.position = camera_.world_T_camera.inverse() * p_w;
    c.normal = camera_.world_T_camera.linear().transpose() * Eigen::Vector3d::UnitZ();
    c.height = 0.01;
    c.width = 0.03;
    c.flatness = c.height / c.width;
    c.flatness_rank = flatness_rank;
    c.height_rank = height_rank;
    return c;
  }

  GraspPlan Plan(const std::vector<perception::GraspCandidate>& candidates,
                 GraspStrategy strategy = GraspStrategy::kFlatnessPriority,
                 const GraspPlannerOptions& options = {},
                 const std::vector<Eigen::Vector3d>& failed = {}) const {
    return PlanGrasp(model_, state_, candidates, camera_, strategy, options, failed);
  }

  // What the planner must say when it cannot reach the before pose of `c` with `arm`: the IK's
  // own reason for that pose from the arm's current joints.
  std::string BeforePoseReason(const perception::GraspCandidate& c, int arm) const {
    const GraspPlannerOptions o;
    GraspPoseOptions po = o.poses;
    po.opening = model_.gripper().max_opening;
    po.finger_thickness = model_.gripper().finger_thickness;
    po.finger_width = model_.gripper().finger_width;
    const GraspPoses poses = ComputeGraspPoses(c, camera_, po);
    const robot::IkResult ik =
        robot::SolveIk(model_, arm, poses.before, state_.joints[arm], o.transfer.ik);
    EXPECT_FALSE(ik.ok);
    return "before pose: " + ik.why;
  }

  // The plan reaches the chosen candidate: tool0 at the after pose at the end of the approach.
  void ExpectReachesAfterPose(const GraspPlan& plan) const {
    ASSERT_TRUE(plan.ok) << plan.why;
    ASSERT_EQ(plan.approach.arms.size(), 1u);
    EXPECT_EQ(plan.approach.arms[0].arm, plan.arm);
    EXPECT_EQ(plan.approach.label, "approach");
    ASSERT_FALSE(plan.approach.arms[0].points.empty());
    EXPECT_EQ(plan.approach.arms[0].points.front().gripper, GripperCommand::kOpen);
    const Eigen::Isometry3d tool = model_.ForwardKinematics(plan.arm, plan.q_after);
    EXPECT_LT((tool.translation() - plan.poses.after.translation()).norm(), 1e-3);
    EXPECT_LT((tool.linear() - plan.poses.after.linear()).norm(), 1e-2);
  }

  robot::RobotModel model_ = robot::RobotModel::LoadUrdf(kUrdf);
  RobotState state_;
  CameraModel camera_ = CameraModel::DefaultOverhead();
};

TEST_F(GraspPlanner, TheModelIsTheCellOfTheFigure) {
  ASSERT_EQ(model_.ArmCount(), 2);
  EXPECT_NEAR(model_.BasePose(0).translation().x(), -0.40, 1e-9);
  EXPECT_NEAR(model_.BasePose(1).translation().x(), 0.40, 1e-9);
  EXPECT_NEAR(model_.BasePose(0).translation().y(), model_.BasePose(1).translation().y(), 1e-12);
}

// --- ranking ----------------------------------------------------------------------------------

// L is the flattest (flatness rank 0), R the highest (height rank 0): each strategy takes its
// own rank 0 first, and plans it without a skip.
TEST_F(GraspPlanner, EachStrategyTakesItsOwnRankZero) {
  const std::vector<perception::GraspCandidate> c = {At(kLeft, 0, 1), At(kRight, 1, 0)};
  const GraspPlan flat = Plan(c, GraspStrategy::kFlatnessPriority);
  ExpectReachesAfterPose(flat);
  EXPECT_EQ(flat.strategy, GraspStrategy::kFlatnessPriority);
  EXPECT_EQ(flat.candidate, 0);
  EXPECT_EQ(flat.rank, 0);
  EXPECT_TRUE(flat.skips.empty());
  EXPECT_EQ(flat.planned, 1);
  EXPECT_LT((flat.poses.point - kLeft).norm(), 1e-9);

  const GraspPlan high = Plan(c, GraspStrategy::kHeightPriority);
  ExpectReachesAfterPose(high);
  EXPECT_EQ(high.strategy, GraspStrategy::kHeightPriority);
  EXPECT_EQ(high.candidate, 1);
  EXPECT_EQ(high.rank, 0);
  EXPECT_TRUE(high.skips.empty());
  EXPECT_LT((high.poses.point - kRight).norm(), 1e-9);
}

// Rank 0 is beyond reach: both arms refuse it (skips in arm order, with the IK's reason), and
// the best-ranked plannable candidate (rank 1, listed last) is chosen over rank 2.
TEST_F(GraspPlanner, TheBestRankedPlannableCandidateIsChosen) {
  const std::vector<perception::GraspCandidate> c = {At(kLeft, 2, 2), At(kFar, 0, 0),
                                                     At(kRight, 1, 1)};
  for (GraspStrategy s : {GraspStrategy::kFlatnessPriority, GraspStrategy::kHeightPriority}) {
    const GraspPlan p = Plan(c, s);
    ExpectReachesAfterPose(p);
    EXPECT_EQ(p.candidate, 2);
    EXPECT_EQ(p.rank, 1);
    ASSERT_EQ(p.skips.size(), 2u);
    for (int k = 0; k < 2; ++k) {
      EXPECT_EQ(p.skips[k].candidate, 1);
      EXPECT_EQ(p.skips[k].reason, BeforePoseReason(c[1], p.skips[k].arm));
    }
    // kFar lies on the mid-line: arm 0 first (a tie)
    EXPECT_EQ(p.skips[0].arm, 0);
    EXPECT_EQ(p.skips[1].arm, 1);
    EXPECT_EQ(p.planned, 3);  // kFar x 2 arms, then kRight x its nearer arm
  }
}

// Unranked candidates (-1) come after every ranked one.
TEST_F(GraspPlanner, UnrankedCandidatesComeLast) {
  const std::vector<perception::GraspCandidate> c = {At(kLeft, -1, -1), At(kRight, 3, 3)};
  const GraspPlan p = Plan(c);
  ExpectReachesAfterPose(p);
  EXPECT_EQ(p.candidate, 1);
  EXPECT_EQ(p.rank, 3);
}

// --- skip reasons -----------------------------------------------------------------------------

TEST_F(GraspPlanner, UnreachableCandidatesAreSkippedWithThePlannersReason) {
  const std::vector<perception::GraspCandidate> c = {At(kFar, 0, 0),
                                                     At(Eigen::Vector3d(3.0, -0.2, 0.03), 1, 1)};
  const GraspPlan p = Plan(c);
  EXPECT_FALSE(p.ok);
  EXPECT_EQ(p.why, "all 2 candidates tried were refused");
  EXPECT_EQ(p.planned, 4);
  ASSERT_EQ(p.skips.size(), 4u);
  // kFar: a tie, arm 0 first; x = 3 m lies on the right: arm 1 first
  const int candidate[4] = {0, 0, 1, 1}, arm[4] = {0, 1, 1, 0};
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(p.skips[k].candidate, candidate[k]) << k;
    EXPECT_EQ(p.skips[k].arm, arm[k]) << k;
    EXPECT_EQ(p.skips[k].reason, BeforePoseReason(c[candidate[k]], arm[k])) << k;
    EXPECT_EQ(p.skips[k].reason.rfind("before pose: unreachable: target ", 0), 0u)
        << p.skips[k].reason;
    EXPECT_NE(p.skips[k].reason.find(" m from the arm's base, beyond its reach of "),
              std::string::npos)
        << p.skips[k].reason;
  }
}

// A gripper tilted 30 deg over a ridge 1 cm above the table cannot keep its tips above the
// table (grasp_poses_test.cpp, TiltedGripperKeepsItsTipsAboveTheTable): skipped before any
// planning, with the ridge height and the tilt; a non-finite candidate likewise.
TEST_F(GraspPlanner, CandidatesWithoutPosesAreSkippedBeforePlanning) {
  const double t = 30.0 * kPi / 180.0;
  perception::GraspCandidate tilted = At(Eigen::Vector3d(0.1, -0.2, 0.01), 0, 0);
  tilted.normal = camera_.world_T_camera.linear().transpose() *
                  Eigen::Vector3d(std::sin(t), 0, std::cos(t));
  tilted.height = tilted.width = 0.02;
  perception::GraspCandidate broken = At(kLeft, 1, 1);
  broken.position.x() = std::nan("");
  const std::vector<perception::GraspCandidate> c = {tilted, broken, At(kRight, 2, 2)};
  const GraspPlan p = Plan(c);
  ExpectReachesAfterPose(p);
  EXPECT_EQ(p.candidate, 2);
  EXPECT_EQ(p.planned, 1);
  ASSERT_EQ(p.skips.size(), 2u);
  EXPECT_EQ(p.skips[0].candidate, 0);
  EXPECT_EQ(p.skips[0].arm, -1);
  EXPECT_EQ(p.skips[0].reason,
            "poses: the tilted gripper's tips would go below the table (ridge 1.0 cm high, "
            "normal 30 deg from vertical)");
  EXPECT_EQ(p.skips[1].candidate, 1);
  EXPECT_EQ(p.skips[1].arm, -1);
  EXPECT_EQ(p.skips[1].reason, "poses: grasp poses: candidate has non-finite or zero fields");

  // without a plannable one, nothing was tried
  const GraspPlan none = Plan({tilted, broken});
  EXPECT_FALSE(none.ok);
  EXPECT_EQ(none.why, "no candidate left to try (2 excluded or without poses)");
  EXPECT_EQ(none.planned, 0);
}

// --- the candidate cap ------------------------------------------------------------------------

// max_candidates counts candidates, not planner calls: each candidate tried costs one call per
// arm tried (`planned`). Two unreachable candidates ranked first and a cap of 2: the plannable
// third is never reached.
TEST_F(GraspPlanner, MaxCandidatesCapsTheCandidatesTried) {
  const std::vector<perception::GraspCandidate> c = {
      At(kFar, 0, 0), At(Eigen::Vector3d(0.5, 3.0, 0.03), 1, 1), At(kLeft, 2, 2)};
  GraspPlannerOptions o;
  o.max_candidates = 2;
  const GraspPlan capped = Plan(c, GraspStrategy::kFlatnessPriority, o);
  EXPECT_FALSE(capped.ok);
  EXPECT_EQ(capped.why, "all 2 candidates tried were refused");
  EXPECT_EQ(capped.planned, 4);  // 2 candidates x 2 arms
  EXPECT_EQ(capped.skips.size(), 4u);
  for (const CandidateSkip& s : capped.skips) EXPECT_NE(s.candidate, 2);

  // one arm per candidate: the cap of k is k planner calls
  o.try_both_arms = false;
  const GraspPlan one_arm = Plan(c, GraspStrategy::kFlatnessPriority, o);
  EXPECT_FALSE(one_arm.ok);
  EXPECT_EQ(one_arm.why, "all 2 candidates tried were refused");
  EXPECT_EQ(one_arm.planned, 2);
  EXPECT_EQ(one_arm.skips.size(), 2u);

  o.try_both_arms = true;
  o.max_candidates = 3;
  const GraspPlan enough = Plan(c, GraspStrategy::kFlatnessPriority, o);
  ExpectReachesAfterPose(enough);
  EXPECT_EQ(enough.candidate, 2);
  EXPECT_EQ(enough.planned, 5);
}

// Candidates skipped before planning (no poses, excluded) do not count against the cap.
TEST_F(GraspPlanner, SkipsBeforePlanningDoNotCountAgainstTheCap) {
  GraspPlannerOptions o;
  o.max_candidates = 1;
  const GraspPlan p = Plan({At(kRight, 0, 0), At(kLeft, 1, 1)},
                           GraspStrategy::kFlatnessPriority, o, {kRight});
  ExpectReachesAfterPose(p);
  EXPECT_EQ(p.candidate, 1);
  EXPECT_EQ(p.planned, 1);
}

// --- exclusion of failed points ---------------------------------------------------------------

// A failed grasp 1.9 cm from the rank-0 candidate (in the table plane; its height does not
// matter) excludes it; at 2.1 cm it does not (exclusion_radius 2 cm).
TEST_F(GraspPlanner, CandidatesNearAFailedPointAreExcluded) {
  const std::vector<perception::GraspCandidate> c = {At(kLeft, 0, 0), At(kRight, 1, 1)};
  const Eigen::Vector3d inside = kLeft + Eigen::Vector3d(0.019, 0, 0.30);
  const GraspPlan p = Plan(c, GraspStrategy::kFlatnessPriority, {}, {kFar, inside});
  ExpectReachesAfterPose(p);
  EXPECT_EQ(p.candidate, 1);
  ASSERT_EQ(p.skips.size(), 1u);
  EXPECT_EQ(p.skips[0].candidate, 0);
  EXPECT_EQ(p.skips[0].arm, -1);
  EXPECT_EQ(p.skips[0].reason, "excluded: 1.9 cm from a failed grasp");
  EXPECT_EQ(p.planned, 1);

  const Eigen::Vector3d outside = kLeft + Eigen::Vector3d(0, -0.021, 0);
  const GraspPlan q = Plan(c, GraspStrategy::kFlatnessPriority, {}, {outside});
  ExpectReachesAfterPose(q);
  EXPECT_EQ(q.candidate, 0);
  EXPECT_TRUE(q.skips.empty());

  // a wider radius takes in the 2.1 cm point as well; radius 0 excludes nothing
  GraspPlannerOptions wide;
  wide.exclusion_radius = 0.05;
  EXPECT_EQ(Plan(c, GraspStrategy::kFlatnessPriority, wide, {outside}).candidate, 1);
  GraspPlannerOptions zero;
  zero.exclusion_radius = 0;
  EXPECT_EQ(Plan(c, GraspStrategy::kFlatnessPriority, zero, {kLeft}).candidate, 0);

  // every candidate excluded
  const GraspPlan all = Plan(c, GraspStrategy::kFlatnessPriority, {}, {kLeft, kRight});
  EXPECT_FALSE(all.ok);
  EXPECT_EQ(all.why, "no candidate left to try (2 excluded or without poses)");
  ASSERT_EQ(all.skips.size(), 2u);
  EXPECT_EQ(all.skips[0].reason, "excluded: 0.0 cm from a failed grasp");
  EXPECT_EQ(all.planned, 0);
}

// --- arm choice -------------------------------------------------------------------------------

TEST_F(GraspPlanner, ArmOrderFollowsTheSideOfThePoint) {
  EXPECT_EQ(ArmOrderForPoint(model_, state_, kLeft, true), (std::vector<int>{0, 1}));
  EXPECT_EQ(ArmOrderForPoint(model_, state_, kRight, true), (std::vector<int>{1, 0}));
  EXPECT_EQ(ArmOrderForPoint(model_, state_, kCentre, true), (std::vector<int>{0, 1}));  // tie
  EXPECT_EQ(ArmOrderForPoint(model_, state_, kLeft, false), (std::vector<int>{0}));
  EXPECT_EQ(ArmOrderForPoint(model_, state_, kRight, false), (std::vector<int>{1}));
  EXPECT_EQ(ArmOrderForPoint(model_, state_, kCentre, false), (std::vector<int>{0}));
  // only the table-plane distance counts: a point high above the left side is still left
  EXPECT_EQ(ArmOrderForPoint(model_, state_, Eigen::Vector3d(-0.01, 0.5, 2.0), false),
            (std::vector<int>{0}));
  EXPECT_EQ(ArmOrderForPoint(model_, state_, Eigen::Vector3d(0.01, 0.5, -2.0), false),
            (std::vector<int>{1}));
}

TEST_F(GraspPlanner, TheNearerArmGrasps) {
  const GraspPlan left = Plan({At(kLeft, 0, 0)});
  ExpectReachesAfterPose(left);
  EXPECT_EQ(left.arm, 0);
  const GraspPlan right = Plan({At(kRight, 0, 0)});
  ExpectReachesAfterPose(right);
  EXPECT_EQ(right.arm, 1);
  const GraspPlan centre = Plan({At(kCentre, 0, 0)});
  ExpectReachesAfterPose(centre);
  EXPECT_EQ(centre.arm, 0);
}

// --- empty and invalid input ------------------------------------------------------------------

TEST_F(GraspPlanner, NoCandidates) {
  const GraspPlan p = Plan({}, GraspStrategy::kHeightPriority);
  EXPECT_FALSE(p.ok);
  EXPECT_EQ(p.why, "no grasp candidates");
  EXPECT_EQ(p.strategy, GraspStrategy::kHeightPriority);
  EXPECT_EQ(p.candidate, -1);
  EXPECT_EQ(p.arm, -1);
  EXPECT_EQ(p.planned, 0);
  EXPECT_TRUE(p.skips.empty());
}

TEST_F(GraspPlanner, InvalidOptions) {
  std::string why;
  EXPECT_TRUE(GraspPlannerOptions{}.IsValid(&why)) << why;
  struct Case {
    void (*spoil)(GraspPlannerOptions*);
    const char* why;
  };
  const Case cases[] = {
      {[](GraspPlannerOptions* o) { o->max_candidates = 0; },
       "grasp planner: max_candidates must be >= 1"},
      {[](GraspPlannerOptions* o) { o->exclusion_radius = -0.01; },
       "grasp planner: exclusion_radius must be in [0, 1) m"},
      {[](GraspPlannerOptions* o) { o->exclusion_radius = std::nan(""); },
       "grasp planner: exclusion_radius must be in [0, 1) m"},
      {[](GraspPlannerOptions* o) { o->lift_height = 0; },
       "grasp planner: lift_height must be in (0, 1) m"},
      {[](GraspPlannerOptions* o) { o->hold_time = -1; },
       "grasp planner: hold_time must be in [0, 60) s"},
      {[](GraspPlannerOptions* o) { o->gripper_time = 0; },
       "grasp planner: gripper_time must be in (0, 10) s"},
      {[](GraspPlannerOptions* o) { o->poses.approach_distance = -1; },
       "grasp poses: approach_distance must be in (0, 1) m"},
  };
  for (const Case& c : cases) {
    GraspPlannerOptions o;
    c.spoil(&o);
    why.clear();
    EXPECT_FALSE(o.IsValid(&why)) << c.why;
    EXPECT_EQ(why, c.why);
    EXPECT_FALSE(o.IsValid(nullptr));
    // PlanGrasp refuses them with the same message, even without candidates
    try {
      Plan({}, GraspStrategy::kFlatnessPriority, o);
      ADD_FAILURE() << "expected cb::Error: " << c.why;
    } catch (const Error& e) {
      EXPECT_STREQ(e.what(), c.why);
    }
  }
  GraspPlannerOptions o;
  o.trajectory.max_tool_speed = -1;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why.rfind("grasp planner: trajectory: ", 0), 0u) << why;
  o = {};
  o.transfer.max_tool_speed = -1;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why.rfind("grasp planner: transfer: ", 0), 0u) << why;
}

TEST_F(GraspPlanner, AStateThatDoesNotMatchTheModelIsAnError) {
  RobotState one = state_;
  one.joints.pop_back();
  try {
    PlanGrasp(model_, one, {At(kLeft, 0, 0)}, camera_, GraspStrategy::kFlatnessPriority);
    ADD_FAILURE() << "expected cb::Error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "grasp planner: the cell reports 1 arms, the robot model has 2");
  }
}

}  // namespace
}  // namespace cb::policies
