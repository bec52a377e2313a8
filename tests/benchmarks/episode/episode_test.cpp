// The episode loop with the single-arm pull policy and scripted policies on a fake cell whose
// perception is scripted too: halting rules, the action budget, refusals, failures, decisions
// that need no new frame, the judgement and the ground truth's held nodes.

#include "benchmarks/episode/episode.h"

#include <gtest/gtest.h>

#include "benchmarks/episode/pictures.h"
#include "policies/flattening/single_arm_policy.h"
#include "policies/flattening/table_geometry.h"

namespace cb::bench {
namespace {

using policies::HaltReason;

// A cell whose camera sees a flat 0.5 x 0.4 m cloth and which records the actions it is given.
class FakeCell : public Cell, public DepthSensor, public GroundTruth {
 public:
  std::vector<Action> actions;
  int captures = 0;
  OutcomeStatus next_status = OutcomeStatus::kOk;
  bool with_truth = false;
  bool cloth_everywhere = false;
  bool flat_sheet = false;  // ground truth: a flat 0.4 x 0.5 m sheet of two triangles
  int arms = 0;
  std::string sensor_fault;  // a sensor that gives no depth (an all-NaN, flagged frame)

  DepthSensor& Sensor() override { return *this; }
  std::string Name() const override { return "fake"; }
  CameraModel Camera() const override { return CameraModel::DefaultOverhead(160, 120); }
  RobotState Robot() const override {
    RobotState s;
    s.joints.resize(arms);
    s.opening.assign(arms, 0.05);
    s.touch.assign(arms, false);
    return s;
  }
  const GroundTruth* ground_truth() const override { return with_truth ? this : nullptr; }
  // ground truth: node k at height 0.01 k; arm 0 holds nodes 3 and 5 once an action ran
  std::vector<Eigen::Vector3d> NodePositions() const override {
    if (flat_sheet)
      return {{-0.2, -0.25, 0.0015}, {0.2, -0.25, 0.0015}, {0.2, 0.25, 0.0015},
              {-0.2, 0.25, 0.0015}};
    std::vector<Eigen::Vector3d> p;
    for (int k = 0; k < 8; ++k) p.emplace_back(0, 0, 0.01 * k);
    return p;
  }
  std::vector<int> HeldNodes(int arm) const override {
    return arm == 0 && !actions.empty() ? std::vector<int>{3, 5} : std::vector<int>{};
  }
  double FlatArea() const override { return 0.2; }
  std::vector<std::array<uint32_t, 3>> Triangles() const override {
    if (!flat_sheet) return {};
    return {{0, 1, 2}, {0, 2, 3}};
  }
  double Thickness() const override { return flat_sheet ? 0.003 : std::nan(""); }
  double SimTime() const override { return 1.5; }

 protected:
  Outcome DoExecute(const Action& a) override {
    actions.push_back(a);
    Outcome o;
    o.status = next_status;
    if (next_status != OutcomeStatus::kOk) o.reason = "simulation exploded: node speed 1e4 m/s";
    o.touch.assign(arms, true);
    return o;
  }
  Frame DoCapture() override {
    ++captures;
    Frame f;
    f.camera = Camera();
    if (!sensor_fault.empty()) {
      f.depth = cv::Mat(f.camera.height, f.camera.width, CV_32F, cv::Scalar(std::nanf("")));
      f.fault = sensor_fault;
      return f;
    }
    f.depth = cv::Mat(f.camera.height, f.camera.width, CV_32F, cv::Scalar(1.0f));
    f.mask = cv::Mat::zeros(f.depth.size(), CV_8U);
    for (int v = 0; v < f.depth.rows; ++v)
      for (int u = 0; u < f.depth.cols; ++u) {
        const auto p = policies::PixelOnPlane(f.camera, Eigen::Vector2d(u, v), 0.005);
        if (cloth_everywhere || (std::abs(p->x()) <= 0.25 && std::abs(p->y()) <= 0.2)) {
          f.mask.at<uint8_t>(v, u) = 255;
          f.depth.at<float>(v, u) = 0.995f;
        }
      }
    f.timestamp = static_cast<double>(actions.size());
    return f;
  }
};

perception::Wrinkle AWrinkle() {
  perception::Wrinkle w;
  w.polyline_px = {{60, 70}, {100, 70}};
  w.end_a_px = {60, 70};
  w.end_b_px = {100, 70};
  w.score = 7.0;
  return w;
}

// Perception that sees one wrinkle until `clear_after` actions, global flatness rising 10 % each.
Perceiver FakePerception(const FakeCell& cell, size_t clear_after) {
  return [&cell, clear_after](const Frame&) {
    perception::Parse p;
    const size_t n = cell.actions.size();
    if (n < clear_after) p.wrinkles = {AWrinkle()};
    p.flatness.global_percent = 10.0 * static_cast<double>(n);
    p.flatness.local_percent = p.wrinkles.empty() ? 100 : 40;
    p.flatness.coverage = 0.8;
    return p;
  };
}

TEST(EpisodeTest, SingleArmPullHaltsWhenNoWrinkleIsLeft) {
  FakeCell cell;
  policies::SingleArmPullPolicy policy;
  EpisodeOptions opt;
  opt.picture = [&policy](const Frame& f, const perception::Parse&, const policies::Decision* d,
                          HaltReason) {
    return DepthPicture(f, d && !d->actions.empty() ? &policy.last() : nullptr);
  };
  const EpisodeResult r = RunEpisode(cell, FakePerception(cell, 3), policy, opt);
  const EpisodeRecord& rec = r.record;
  EXPECT_EQ(rec.halt, HaltReason::kNoWrinkle);
  EXPECT_EQ(rec.status, "ok");
  EXPECT_EQ(rec.policy, "single-arm-pull");
  EXPECT_EQ(rec.cell, "fake");
  ASSERT_EQ(rec.iterations.size(), 4u);  // iter 0..3, three pulls
  EXPECT_EQ(rec.actions, 3);
  EXPECT_EQ(cell.actions.size(), 3u);
  EXPECT_EQ(rec.iterations[0].decision.kind, "pull");
  ASSERT_EQ(rec.iterations[0].actions.size(), 1u);
  EXPECT_EQ(rec.iterations[0].actions[0].kind, "pull");
  EXPECT_FALSE(rec.iterations[0].actions[0].held);  // no ground truth, no arms
  EXPECT_TRUE(rec.iterations[3].actions.empty());
  EXPECT_EQ(rec.iterations[3].decision.halt, HaltReason::kNoWrinkle);
  EXPECT_DOUBLE_EQ(rec.iterations[2].perception->global_flatness, 20.0);
  EXPECT_TRUE(std::isnan(rec.sim_time_s));  // no ground truth
  EXPECT_EQ(r.pictures.size(), 4u);
  EXPECT_FALSE(PictureStrip(r.pictures).empty());
}

TEST(EpisodeTest, HaltsAtTheActionBudgetAndAtTheTarget) {
  FakeCell cell;
  policies::SingleArmPullPolicy policy;
  EpisodeOptions opt;
  opt.max_iterations = 5;
  auto r = RunEpisode(cell, FakePerception(cell, 1000), policy, opt);
  EXPECT_EQ(r.record.halt, HaltReason::kMaxIterations);
  EXPECT_EQ(cell.actions.size(), 5u);
  EXPECT_EQ(r.record.iterations.size(), 6u);

  // at the budget the policy still says when the task is done: no_wrinkle wins over the cap
  FakeCell done;
  opt.max_iterations = 2;
  r = RunEpisode(done, FakePerception(done, 2), policy, opt);
  EXPECT_EQ(r.record.halt, HaltReason::kNoWrinkle);

  FakeCell cell2;
  policies::SingleArmPolicyOptions target;
  target.flatness_target = 35.0;
  policies::SingleArmPullPolicy to_target(target);
  opt.max_iterations = 30;
  r = RunEpisode(cell2, FakePerception(cell2, 1000), to_target, opt);
  EXPECT_EQ(r.record.halt, HaltReason::kTarget);
  EXPECT_EQ(cell2.actions.size(), 4u);  // 40 % reached after the fourth pull
}

TEST(EpisodeTest, AFailedActionEndsTheTrialWithItsReason) {
  FakeCell cell;
  cell.next_status = OutcomeStatus::kFailed;
  policies::SingleArmPullPolicy policy;
  const auto r = RunEpisode(cell, FakePerception(cell, 1000), policy, EpisodeOptions{});
  EXPECT_EQ(r.record.status, "failed");
  EXPECT_EQ(r.record.halt, HaltReason::kActionFailed);
  EXPECT_EQ(r.record.failure, "simulation exploded: node speed 1e4 m/s");
  EXPECT_EQ(r.record.iterations[0].actions[0].outcome.status, OutcomeStatus::kFailed);
  EXPECT_EQ(r.record.actions, 0);
}

TEST(EpisodeTest, AFrameWithoutDepthFailsTheTrialInsteadOfLookingFlat) {
  FakeCell cell;
  cell.sensor_fault = "stereo pair: only 0.00 % of the pixels matched";
  policies::SingleArmPullPolicy policy;
  const auto r = RunEpisode(cell, FakePerception(cell, 1000), policy, EpisodeOptions{});
  EXPECT_EQ(r.record.status, "failed");
  EXPECT_EQ(r.record.halt, HaltReason::kError);
  EXPECT_EQ(r.record.failure, "sensor: stereo pair: only 0.00 % of the pixels matched");
  EXPECT_TRUE(cell.actions.empty());  // nothing was planned on the empty map
  ASSERT_EQ(r.record.iterations.size(), 1u);
}

TEST(EpisodeTest, PullsGoAwayFromTheWrinkleAtTheNearestBorder) {
  FakeCell cell;
  policies::SingleArmPullPolicy policy;
  RunEpisode(cell, FakePerception(cell, 1), policy, EpisodeOptions{});
  ASSERT_EQ(cell.actions.size(), 1u);
  // The wrinkle lies along image x at v = 70 (below the centre row 59.5: world y < 0), so the
  // nearer border is y = -0.2 and the pull goes towards -y.
  const auto& pull = std::get<PullAction>(cell.actions[0]);
  EXPECT_LT(pull.displacement.y(), 0);
  EXPECT_NEAR(pull.displacement.x(), 0, 1e-3);
}

// A scripted policy: settles `steps` times, each decision with the given flags, then halts
// kSuccess; records what it saw.
class ScriptedPolicy : public policies::Policy {
 public:
  int steps = 3;
  bool observe_next = true;
  bool stop_on_refusal = true;
  std::vector<policies::Observation> seen;
  std::string Name() const override { return "scripted"; }
  void Reset() override { seen.clear(); }
  policies::Decision Decide(const policies::Observation& obs) override {
    seen.push_back(obs);
    policies::Decision d;
    if (static_cast<int>(seen.size()) > steps) {
      d.halt = HaltReason::kSuccess;
      d.why = "done";
      return d;
    }
    if (!obs.may_act) return d;
    d.kind = "settle";
    d.actions = {SettleAction{0.5}, SettleAction{0.25}};
    d.observe_next = observe_next;
    d.stop_on_refusal = stop_on_refusal;
    d.details = {{"step", static_cast<int>(seen.size())}};
    return d;
  }
  nlohmann::json Judge(const std::vector<Outcome>& outcomes) override {
    return {{"outcomes", outcomes.size()}};
  }
};

Perceiver AlwaysWrinkled() {
  return [](const Frame&) {
    perception::Parse p;
    p.wrinkles = {AWrinkle()};
    return p;
  };
}

TEST(EpisodeTest, DecisionsWithoutANewFrameReuseTheLastOne) {
  FakeCell cell;
  ScriptedPolicy policy;
  policy.observe_next = false;
  const auto r = RunEpisode(cell, AlwaysWrinkled(), policy, EpisodeOptions{});
  EXPECT_EQ(r.record.halt, HaltReason::kSuccess);
  EXPECT_EQ(r.record.halt_why, "done");
  EXPECT_EQ(cell.captures, 1);  // only the first decision captured
  ASSERT_EQ(r.record.iterations.size(), 4u);
  EXPECT_TRUE(r.record.iterations[0].perception.has_value());
  EXPECT_FALSE(r.record.iterations[1].perception.has_value());
  ASSERT_EQ(policy.seen.size(), 4u);
  EXPECT_TRUE(policy.seen[0].fresh);
  EXPECT_FALSE(policy.seen[1].fresh);
  EXPECT_EQ(policy.seen[1].last_outcomes.size(), 2u);  // both actions of the previous decision
  EXPECT_EQ(r.record.iterations[0].judgement["outcomes"], 2);
  EXPECT_EQ(r.record.iterations[0].actions.size(), 2u);
  EXPECT_EQ(r.record.iterations[0].timings.actions_ms.size(), 2u);
  EXPECT_EQ(cell.actions.size(), 6u);
}

TEST(EpisodeTest, ARefusalEndsTheEpisodeUnlessThePolicyAsksToSeeIt) {
  FakeCell cell;
  cell.next_status = OutcomeStatus::kRefused;
  ScriptedPolicy policy;
  auto r = RunEpisode(cell, AlwaysWrinkled(), policy, EpisodeOptions{});
  EXPECT_EQ(r.record.halt, HaltReason::kActionRefused);
  EXPECT_EQ(r.record.status, "ok");
  EXPECT_EQ(cell.actions.size(), 1u);  // the second action of the decision is not sent
  EXPECT_EQ(r.record.iterations.back().actions.size(), 1u);

  FakeCell cell2;
  cell2.next_status = OutcomeStatus::kRefused;
  policy.stop_on_refusal = false;
  r = RunEpisode(cell2, AlwaysWrinkled(), policy, EpisodeOptions{});
  EXPECT_EQ(r.record.halt, HaltReason::kSuccess);
  EXPECT_EQ(cell2.actions.size(), 3u);  // one refused action per decision
  ASSERT_EQ(policy.seen.size(), 4u);
  EXPECT_EQ(policy.seen[1].last_outcomes.at(0).status, OutcomeStatus::kRefused);
}

TEST(EpisodeTest, GroundTruthHeldNodesAreRecordedAfterEachAction) {
  FakeCell cell;
  cell.with_truth = true;
  cell.arms = 2;
  ScriptedPolicy policy;
  policy.steps = 1;
  const auto r = RunEpisode(cell, AlwaysWrinkled(), policy, EpisodeOptions{});
  const ActionRecord& a = r.record.iterations[0].actions[0];
  ASSERT_TRUE(a.held.has_value());
  EXPECT_EQ(a.held->held_nodes, (std::vector<int>{2, 0}));
  EXPECT_DOUBLE_EQ(a.held->held_min_z[0], 0.03);
  EXPECT_DOUBLE_EQ(a.held->held_mean_z[0], 0.04);
  EXPECT_TRUE(std::isnan(a.held->held_min_z[1]));
  EXPECT_EQ(a.outcome.touch, (std::vector<bool>{true, true}));
  EXPECT_DOUBLE_EQ(r.record.sim_time_s, 1.5);
}

// The referee judges the cloth before every decision, from the ground truth alone.
TEST(EpisodeTest, TheRefereeIsRecordedAtEveryIterationWhenThereIsGroundTruth) {
  FakeCell cell;
  cell.with_truth = true;
  cell.flat_sheet = true;
  ScriptedPolicy policy;
  policy.steps = 2;
  const auto r = RunEpisode(cell, AlwaysWrinkled(), policy, EpisodeOptions{});
  ASSERT_EQ(r.record.iterations.size(), 3u);
  for (const auto& it : r.record.iterations) {
    ASSERT_TRUE(it.referee.has_value()) << it.iter;
    EXPECT_NEAR(it.referee->coverage, 1.0, 1e-9);  // 0.4 x 0.5 m of 0.2 m^2
    EXPECT_EQ(it.referee->max_layers, 1);
    EXPECT_DOUBLE_EQ(it.referee->global_percent, 100.0);
    ASSERT_TRUE(it.perception.has_value());
    ASSERT_TRUE(it.perception->camera_position.has_value());
    EXPECT_DOUBLE_EQ(it.perception->camera_position->z(), 1.0);
  }
  // written and read back by the one writer and reader
  const EpisodeRecord back = EpisodeFromJson(ToJson(r.record), "test");
  ASSERT_TRUE(back.iterations[1].referee.has_value());
  EXPECT_DOUBLE_EQ(back.iterations[1].referee->coverage, r.record.iterations[1].referee->coverage);
  // no ground truth or no referee: none recorded
  EpisodeOptions off;
  off.referee.reset();
  EXPECT_FALSE(RunEpisode(cell, AlwaysWrinkled(), policy, off).record.iterations[0].referee);
  cell.with_truth = false;
  EXPECT_FALSE(RunEpisode(cell, AlwaysWrinkled(), policy, {}).record.iterations[0].referee);
}

TEST(EpisodeTest, ClothOnTheImageBorderEndsTheEpisodeOutOfView) {
  Frame f;
  f.camera = CameraModel::DefaultOverhead(40, 30);
  f.depth = cv::Mat(30, 40, CV_32F, cv::Scalar(1.0f));
  f.mask = cv::Mat::zeros(30, 40, CV_8U);
  f.mask(cv::Rect(5, 5, 10, 10)).setTo(255);
  EXPECT_EQ(ClothPixelsOnImageBorder(f), 0);
  f.mask(cv::Rect(0, 10, 3, 7)).setTo(255);  // 7 pixels in column 0
  EXPECT_EQ(ClothPixelsOnImageBorder(f), 7);
  f.mask.setTo(255);  // every border pixel: 2 x 40 + 2 x 28
  EXPECT_EQ(ClothPixelsOnImageBorder(f), 136);

  // the fake cell's cloth spans 0.5 x 0.4 m of the 1.15 x 0.87 m view: inside
  FakeCell inside;
  ScriptedPolicy policy;
  EpisodeOptions opt;
  EXPECT_EQ(RunEpisode(inside, AlwaysWrinkled(), policy, opt).record.halt, HaltReason::kSuccess);
  // a cloth over the whole image: 2 x 160 + 2 x 118 border pixels
  FakeCell everywhere;
  everywhere.cloth_everywhere = true;
  const auto r = RunEpisode(everywhere, AlwaysWrinkled(), policy, opt);
  EXPECT_EQ(r.record.halt, HaltReason::kOutOfView);
  EXPECT_EQ(r.record.iterations.at(0).perception->border_pixels, 556);
  EXPECT_TRUE(policy.seen.empty());  // the loop halted without asking the policy
  opt.max_border_pixels = -1;  // never
  EXPECT_EQ(RunEpisode(everywhere, AlwaysWrinkled(), policy, opt).record.halt,
            HaltReason::kSuccess);
}

}  // namespace
}  // namespace cb::bench
