#include "benchmarks/flatten/flatten_loop.h"

#include <gtest/gtest.h>

#include "policies/flattening/table_geometry.h"

namespace cb::bench {
namespace {

// A cell whose camera sees a flat 0.5 x 0.4 m cloth and which records the pulls it is given.
class FakeCell : public Cell, public DepthSensor {
 public:
  std::vector<PullAction> pulls;
  OutcomeStatus next_status = OutcomeStatus::kOk;

  DepthSensor& Sensor() override { return *this; }
  std::string Name() const override { return "fake"; }
  CameraModel Camera() const override { return CameraModel::DefaultOverhead(160, 120); }

 protected:
  Outcome DoExecute(const Action& a) override {
    pulls.push_back(std::get<PullAction>(a));
    Outcome o;
    o.status = next_status;
    if (next_status != OutcomeStatus::kOk) o.reason = "simulation exploded: node speed 1e4 m/s";
    return o;
  }
  Frame DoCapture() override {
    Frame f;
    f.camera = Camera();
    f.depth = cv::Mat(f.camera.height, f.camera.width, CV_32F, cv::Scalar(1.0f));
    f.mask = cv::Mat::zeros(f.depth.size(), CV_8U);
    for (int v = 0; v < f.depth.rows; ++v)
      for (int u = 0; u < f.depth.cols; ++u) {
        const auto p = policies::PixelOnPlane(f.camera, Eigen::Vector2d(u, v), 0.005);
        if (std::abs(p->x()) <= 0.25 && std::abs(p->y()) <= 0.2) {
          f.mask.at<uint8_t>(v, u) = 255;
          f.depth.at<float>(v, u) = 0.995f;
        }
      }
    f.timestamp = static_cast<double>(pulls.size());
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

// Perception that sees one wrinkle until `clear_after` pulls, global flatness rising 10 % a pull.
PerceiveFn FakePerception(const FakeCell& cell, size_t clear_after) {
  return [&cell, clear_after](const Frame&) {
    Perceived p;
    const size_t n = cell.pulls.size();
    if (n < clear_after) p.wrinkles = {AWrinkle()};
    p.global_flatness = 10.0 * static_cast<double>(n);
    p.local_flatness = p.wrinkles.empty() ? 100 : 40;
    p.coverage = 0.8;
    return p;
  };
}

TEST(FlattenLoopTest, HaltsWhenNoWrinkleIsLeft) {
  FakeCell cell;
  FlattenLoopOptions opt;
  opt.keep_pictures = true;
  const auto r = RunFlattenLoop(cell, FakePerception(cell, 3), opt);
  EXPECT_EQ(r.record["halt"], "no_wrinkle");
  EXPECT_EQ(r.record["status"], "ok");
  ASSERT_EQ(r.record["iterations"].size(), 4u);  // iter 0..3, three pulls
  EXPECT_EQ(cell.pulls.size(), 3u);
  EXPECT_EQ(r.record["iterations"][0]["iter"], 0);
  EXPECT_EQ(r.record["iterations"][0]["action"]["kind"], "pull");
  EXPECT_TRUE(r.record["iterations"][3]["action"].is_null());
  EXPECT_DOUBLE_EQ(r.record["iterations"][2]["global_flatness"].get<double>(), 20.0);
  EXPECT_EQ(r.pictures.size(), 4u);
  EXPECT_FALSE(PictureStrip(r.pictures).empty());
}

TEST(FlattenLoopTest, HaltsAtTheIterationCapAndAtTheTarget) {
  FakeCell cell;
  FlattenLoopOptions opt;
  opt.max_iterations = 5;
  opt.keep_pictures = false;
  auto r = RunFlattenLoop(cell, FakePerception(cell, 1000), opt);
  EXPECT_EQ(r.record["halt"], "max_iterations");
  EXPECT_EQ(cell.pulls.size(), 5u);
  EXPECT_EQ(r.record["iterations"].size(), 6u);

  FakeCell cell2;
  opt.max_iterations = 30;
  opt.flatness_target = 35.0;
  r = RunFlattenLoop(cell2, FakePerception(cell2, 1000), opt);
  EXPECT_EQ(r.record["halt"], "target");
  EXPECT_EQ(cell2.pulls.size(), 4u);  // 40 % reached after the fourth pull
}

TEST(FlattenLoopTest, AFailedActionEndsTheTrialWithItsReason) {
  FakeCell cell;
  cell.next_status = OutcomeStatus::kFailed;
  FlattenLoopOptions opt;
  opt.keep_pictures = false;
  const auto r = RunFlattenLoop(cell, FakePerception(cell, 1000), opt);
  EXPECT_EQ(r.record["status"], "failed");
  EXPECT_EQ(r.record["halt"], "action_failed");
  EXPECT_EQ(r.record["failure"], "simulation exploded: node speed 1e4 m/s");
  EXPECT_EQ(r.record["iterations"][0]["outcome"]["status"], "failed");
}

TEST(FlattenLoopTest, PullsGoAwayFromTheWrinkleAtTheNearestBorder) {
  FakeCell cell;
  FlattenLoopOptions opt;
  opt.keep_pictures = false;
  RunFlattenLoop(cell, FakePerception(cell, 1), opt);
  ASSERT_EQ(cell.pulls.size(), 1u);
  // The wrinkle lies along image x at v = 70 (below the centre row 59.5: world y < 0), so the
  // nearer border is y = -0.2 and the pull goes towards -y.
  EXPECT_LT(cell.pulls[0].displacement.y(), 0);
  EXPECT_NEAR(cell.pulls[0].displacement.x(), 0, 1e-3);
}

}  // namespace
}  // namespace cb::bench

namespace cb::bench {
namespace {

TEST(FlattenLoopOutOfViewTest, ClothOnTheImageBorderHaltsTheLoop) {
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
}

}  // namespace
}  // namespace cb::bench
