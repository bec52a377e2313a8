// End to end: synthetic depth (exact ray casting of analytic height fields) -> ComputeSurfaceMaps
// -> ExtractWrinkles / ComputeGraspCandidates, against the analytic truth of ridge_scene.h:
//
//   true triplet height = A (1 - e^{-1/2}): the contours (convex/concave boundary, h'' = 0) of
//   a Gaussian ridge lie at s = +-sigma, at height base + A e^{-1/2}, the crest at base + A;
//   true width = 2 sigma (both contour points at the same height);
//   true length = the crest's length inside the cloth rectangle;
//   true direction = the ridge's direction (image right = world +x, image up = world +y).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "cell/io/depth_png.h"
#include "perception/surface/surface.h"
#include "perception/wrinkles/grasp.h"
#include "perception/wrinkles/wrinkles.h"
#include "ridge_scene.h"

namespace cb::perception {
namespace {

using testing::RidgeScene;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

double AxisAngle(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return std::acos(std::min(1.0, std::abs(a.normalized().dot(b.normalized()))));
}

struct Case {
  double height, sigma, angle_deg;
  int width_px;  // image width (4:3)
};

void PrintCase(const Case& c, const RidgeScene& sc, const std::vector<Wrinkle>& w,
               const WrinkleTimings& tm, const SurfaceMaps& maps) {
  std::printf("A %.3f sigma %.3f angle %.0f @%d: %zu wrinkle(s)", c.height, c.sigma, c.angle_deg,
              c.width_px, w.size());
  if (!w.empty()) {
    std::printf(
        " | h %.2f mm (true %.2f) w %.2f mm (true %.2f) len %.1f mm (true %.1f) "
        "flat %.2f mm (true %.2f) triplets %zu rmse %.2f px",
        w[0].mean_height * 1e3, sc.TrueTripletHeight() * 1e3, w[0].mean_width * 1e3,
        sc.TrueWidth() * 1e3, w[0].length * 1e3, sc.TrueLength(0) * 1e3,
        w[0].flattening_distance * 1e3, 1.1e3 * (sc.TrueContourGeodesic() - sc.TrueWidth()),
        w[0].triplets.size(), w[0].fit_rmse_px);
  }
  std::printf("\n  surface: %s\n  wrinkles: %s\n", maps.timings.Summary().c_str(),
              tm.Summary().c_str());
}

class GaussianRidgeE2E : public ::testing::TestWithParam<Case> {};

TEST_P(GaussianRidgeE2E, OneWrinkleWithTheTrueHeightWidthLengthAndDirection) {
  const Case c = GetParam();
  RidgeScene sc;
  sc.height = c.height;
  sc.sigma = c.sigma;
  sc.angle = c.angle_deg * kDeg;
  const Frame f = sc.Render(CameraModel::DefaultOverhead(c.width_px, c.width_px * 3 / 4));
  const SurfaceMaps maps = ComputeSurfaceMaps(f);
  WrinkleTimings tm;
  const auto w = ExtractWrinkles(f, maps, WrinkleOptions{}, &tm);
  PrintCase(c, sc, w, tm, maps);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NEAR(w[0].mean_height, sc.TrueTripletHeight(), 0.10 * sc.TrueTripletHeight());
  EXPECT_NEAR(w[0].mean_width, sc.TrueWidth(), 0.15 * sc.TrueWidth());
  // Length: the surface stage finds no ridge within RidgeOptions::border px of the valid
  // region's edge, and its majority filter (radius ShapeIndexOptions::majority_radius px) mixes
  // in the filled-in surface beyond the edge, where the crest decays (a dome: a junction type,
  // cut by Fig. 4.5). So the detectable crest ends border + radius px inside the cloth.
  const SurfaceOptions so;
  const double margin = (so.ridges.border + so.shape_index.majority_radius) * maps.pixel_pitch;
  std::printf("  length %.1f mm, crest inside the cloth %.1f mm, %.1f mm with the edge margin\n",
              w[0].length * 1e3, sc.TrueLength(0) * 1e3, sc.TrueLength(margin) * 1e3);
  EXPECT_NEAR(w[0].length, sc.TrueLength(margin), 0.10 * sc.TrueLength(margin));
  EXPECT_LT(AxisAngle(w[0].direction_px, sc.ImageDir()), 3 * kDeg);
}

INSTANTIATE_TEST_SUITE_P(HeightsWidthsAngles, GaussianRidgeE2E,
                         ::testing::Values(Case{0.03, 0.02, 20, 640}, Case{0.02, 0.015, 0, 640},
                                           Case{0.04, 0.025, 60, 320}, Case{0.015, 0.02, 90, 320},
                                           Case{0.03, 0.02, 135, 320}));

TEST(WrinklesE2E, FlatteningDistanceMatchesTheArcLengthExcess) {
  RidgeScene sc;  // A 3 cm, sigma 2 cm
  sc.angle = 30 * kDeg;
  const Frame f = sc.Render(CameraModel::DefaultOverhead(640, 480));
  const SurfaceMaps maps = ComputeSurfaceMaps(f);
  const auto w = ExtractWrinkles(f, maps, WrinkleOptions{});
  ASSERT_EQ(w.size(), 1u);
  // Eq. 4.7: 1.10 (G - E), G the arc length of the cross-section between the contours.
  const double truth = 1.10 * (sc.TrueContourGeodesic() - sc.TrueWidth());
  std::printf("flattening distance %.3f mm, analytic %.3f mm\n", w[0].flattening_distance * 1e3,
              truth * 1e3);
  EXPECT_NEAR(w[0].flattening_distance, truth, 0.10 * truth);
}

// A ridge bent through a right angle (an L of two 0.16 m arms, no junction between them): one
// quintic cannot follow the corner within 2 px, so Alg. 6 splits it at the Hough peaks of the
// two arms (thesis Fig. 4.6) and two straight wrinkles result.
//
//        arm 2 (+y)
//          |
//          |
//          +-------- arm 1 (+x)
TEST(WrinklesE2E, BentRidgeIsSplitByTheHoughLines) {
  const double amp = 0.025, sigma = 0.012, arm = 0.16;
  const Eigen::Vector2d corner(-0.08, -0.08);
  auto dist = [&](double x, double y) {  // distance to the L (two segments from the corner)
    const double dx = x - corner.x(), dy = y - corner.y();
    const double d1 = std::hypot(dy, std::max(0.0, std::max(-dx, dx - arm)));
    const double d2 = std::hypot(dx, std::max(0.0, std::max(-dy, dy - arm)));
    return std::min(d1, d2);
  };
  const Frame f = cb::testing::RenderHeightField(
      CameraModel::DefaultOverhead(640, 480),
      [&](double x, double y) {
        const double d = dist(x, y);
        return 0.005 + amp * std::exp(-d * d / (2 * sigma * sigma));
      },
      cb::testing::Rectangle(0.5, 0.4));
  std::vector<HoughSplit> splits;
  const auto w = ExtractWrinkles(f, ComputeSurfaceMaps(f), WrinkleOptions{}, nullptr, &splits);
  ASSERT_GE(splits.size(), 1u);
  // the first split separates the two arms: image x (world +x) and image -y (world +y)
  const HoughSplit& s = splits[0];
  auto normal_angle = [](double theta) { return std::fmod(theta + kPi, kPi); };
  const double t1 = normal_angle(s.line1.x()), t2 = normal_angle(s.line2.x());
  // a line along image x has its normal at 90 deg; along image y at 0 deg
  const double e_x = std::min(std::abs(t1 - kPi / 2), std::abs(t2 - kPi / 2));
  const double e_y = std::min(std::min(t1, kPi - t1), std::min(t2, kPi - t2));
  EXPECT_LT(e_x, 3 * kDeg);
  EXPECT_LT(e_y, 3 * kDeg);
  for (const auto& k : w)
    std::printf("  dir (%.2f, %.2f) len %.1f mm rmse %.2f px; %zu split(s)\n", k.direction_px.x(),
                k.direction_px.y(), k.length * 1e3, k.fit_rmse_px, splits.size());
  ASSERT_EQ(w.size(), 2u);
  for (const auto& k : w) {
    const double along_x = AxisAngle(k.direction_px, {1, 0}), along_y = AxisAngle(k.direction_px, {0, 1});
    EXPECT_LT(std::min(along_x, along_y), 3 * kDeg);
    // each arm's crest, plus at most the rounded end caps and the corner (a few sigma)
    EXPECT_GT(k.length, 0.9 * arm);
    EXPECT_LT(k.length, arm + 4 * sigma);
  }
  EXPECT_GT(AxisAngle(w[0].direction_px, w[1].direction_px), 80 * kDeg);
}

TEST(WrinklesE2E, TwoCrossingRidgesGiveTwoWrinkles) {
  const double a1 = 10 * kDeg, a2 = 75 * kDeg, amp = 0.03, sigma = 0.015;
  const auto r1 = cb::testing::GaussianRidge(amp, sigma, a1, 0, 0, 0.0);
  const auto r2 = cb::testing::GaussianRidge(amp, sigma, a2, 0, 0, 0.0);
  const Frame f = cb::testing::RenderHeightField(
      CameraModel::DefaultOverhead(640, 480),
      [&](double x, double y) { return 0.005 + r1(x, y) + r2(x, y); },
      cb::testing::Rectangle(0.5, 0.4));
  const SurfaceMaps maps = ComputeSurfaceMaps(f);
  WrinkleTimings tm;
  const auto w = ExtractWrinkles(f, maps, WrinkleOptions{}, &tm);
  std::printf("crossing: %zu wrinkle(s); %s\n", w.size(), tm.Summary().c_str());
  for (const auto& k : w)
    std::printf("  dir %.1f deg len %.1f mm h %.2f mm rmse %.2f px\n",
                std::atan2(-k.direction_px.y(), k.direction_px.x()) / kDeg, k.length * 1e3,
                k.mean_height * 1e3, k.fit_rmse_px);
  ASSERT_EQ(w.size(), 2u);
  const Eigen::Vector2d d1(std::cos(a1), -std::sin(a1)), d2(std::cos(a2), -std::sin(a2));
  const bool first_is_1 = AxisAngle(w[0].direction_px, d1) < AxisAngle(w[0].direction_px, d2);
  EXPECT_LT(AxisAngle(w[first_is_1 ? 0 : 1].direction_px, d1), 3 * kDeg);
  EXPECT_LT(AxisAngle(w[first_is_1 ? 1 : 0].direction_px, d2), 3 * kDeg);
  // Each keeps its whole crest (the cut junction is bridged), less the edge margin of
  // GaussianRidgeE2E.
  const SurfaceOptions so;
  const double margin = (so.ridges.border + so.shape_index.majority_radius) * maps.pixel_pitch;
  RidgeScene s1, s2;
  s1.angle = a1;
  s2.angle = a2;
  EXPECT_NEAR(w[first_is_1 ? 0 : 1].length, s1.TrueLength(margin), 0.10 * s1.TrueLength(margin));
  EXPECT_NEAR(w[first_is_1 ? 1 : 0].length, s2.TrueLength(margin), 0.10 * s2.TrueLength(margin));
}

// A flat 5 mm cloth with 0.5 mm Gaussian depth noise (rendered once: two tests use it).
const Frame& NoisyPlane() {
  static const Frame f = [] {
    cb::testing::SyntheticOptions opt;
    opt.noise_sigma = 0.0005;  // 0.5 mm
    opt.seed = 7;
    return cb::testing::RenderHeightField(
        CameraModel::DefaultOverhead(640, 480), [](double, double) { return 0.005; },
        cb::testing::Rectangle(0.5, 0.4), opt);
  }();
  return f;
}

TEST(WrinklesE2E, NoisyPlaneHasNoWrinkle) {
  const Frame& f = NoisyPlane();
  const SurfaceMaps maps = ComputeSurfaceMaps(f);
  WrinkleTimings tm;
  const auto w = ExtractWrinkles(f, maps, WrinkleOptions{}, &tm);
  std::printf("noisy plane: %d ridge px, %zu wrinkle(s); %s\n", cv::countNonZero(maps.ridges),
              w.size(), tm.Summary().c_str());
  EXPECT_TRUE(w.empty());
  EXPECT_TRUE(ComputeGraspCandidates(f, maps, w, GraspOptions{}).empty());
}

// The same noisy plane through a surface stage made five times more sensitive (ridge thresholds
// / 5, planar curvedness / 6): noise now makes ridges and contours, and it is the wrinkle stages'
// own minima (2 cm length, 2 mm mean triplet height, 1 cm mean width) that reject every
// candidate.
TEST(WrinklesE2E, NoisyPlaneThroughSensitiveSurfaceStageHasNoWrinkle) {
  const Frame& f = NoisyPlane();
  SurfaceOptions so;
  for (double& t : so.ridges.thresholds) t /= 5;
  so.shape_index.planar_curvedness /= 6;
  so.contours.laplacian_min_step /= 6;
  const SurfaceMaps maps = ComputeSurfaceMaps(f, so);
  ASSERT_GT(cv::countNonZero(maps.ridges), 500);  // the premise: plenty of noise ridges
  EXPECT_TRUE(ExtractWrinkles(f, maps, WrinkleOptions{}).empty());
  WrinkleOptions no_minima;
  no_minima.curve.min_length = 0;
  no_minima.measure.min_mean_height = 0;
  no_minima.measure.min_mean_width = 0;
  const auto w = ExtractWrinkles(f, maps, no_minima);
  EXPECT_FALSE(w.empty());  // without the minima, noise candidates would pass
  for (const Wrinkle& k : w) EXPECT_LT(k.mean_height, 0.001);
}

TEST(WrinklesE2E, GraspCandidatesOnARidgeSitOnItsCrest) {
  RidgeScene sc;
  sc.angle = 50 * kDeg;
  const Frame f = sc.Render(CameraModel::DefaultOverhead(320, 240));
  const SurfaceMaps maps = ComputeSurfaceMaps(f);
  const auto w = ExtractWrinkles(f, maps, WrinkleOptions{});
  ASSERT_EQ(w.size(), 1u);
  double ms = 0;
  const auto g = ComputeGraspCandidates(f, maps, w, GraspOptions{}, &ms);
  std::printf("grasp: %zu candidates from %zu triplets in %.2f ms\n", g.size(),
              w[0].triplets.size(), ms);
  ASSERT_GT(g.size(), 10u);
  const Eigen::Vector3d up =
      f.camera.world_T_camera.linear().transpose() * Eigen::Vector3d::UnitZ();
  for (const auto& c : g) {
    const Eigen::Vector3d pw = f.camera.world_T_camera * c.position;
    const double s = pw.head<2>().dot(sc.Normal());
    EXPECT_LT(std::abs(s), 0.2 * sc.sigma);  // on the crest
    EXPECT_NEAR(pw.z(), sc.base + sc.height, 0.1 * sc.height);
    // The normal of the surface at the candidate (the crest's slope is steep a millimetre
    // off it: 0.1 rad per 1.3 mm here), from the raw depth of a 1 cm disc.
    EXPECT_LT(std::acos(std::min(1.0, c.normal.dot(sc.TrueNormalCamera(f.camera, c.position)))),
              3 * kDeg);
    EXPECT_GT(c.normal.dot(up), 0.9);  // faces the camera
  }
}

TEST(WrinklesE2E, EmptyMaskGivesNothing) {
  Frame f = RidgeScene{}.Render(CameraModel::DefaultOverhead(160, 120));
  f.mask.setTo(0);
  const SurfaceMaps maps = ComputeSurfaceMaps(f);
  const auto w = ExtractWrinkles(f, maps, WrinkleOptions{});
  EXPECT_TRUE(w.empty());
  EXPECT_TRUE(ComputeGraspCandidates(f, maps, w, GraspOptions{}).empty());
}

}  // namespace
}  // namespace cb::perception

namespace cb::perception {
namespace {

// Real Kinect-like depth maps of garments spread flat (CTU, see the data README: nominal VGA
// intrinsics assumed, no mask, so the table is part of the surface), through the surface stage's
// Kinect profile: the wrinkle stages run, every number is finite and within its geometric
// bounds, and no large wrinkle is reported on a spread garment.
TEST(WrinklesE2E, RealSpreadGarmentsGiveSaneWrinkles) {
  for (const char* name : {"cloD00023.png", "cloD01158.png", "cloD02321.png"}) {
    Frame f;
    f.depth = io::ReadDepthPng16(std::string(CB_SHARED_DIR) + "/data/ctu-spread-garments/" + name);
    f.camera = CameraModel{};  // 640 x 480, fx = fy = 570.3 (assumed, see the README)
    const SurfaceMaps maps = ComputeSurfaceMaps(f, SurfaceOptions::KinectVga());
    WrinkleTimings tm;
    const auto w = ExtractWrinkles(f, maps, WrinkleOptions{}, &tm);
    double g_ms = 0;
    const auto g = ComputeGraspCandidates(f, maps, w, GraspOptions{}, &g_ms);
    double max_h = 0;
    for (const Wrinkle& k : w) {
      max_h = std::max(max_h, k.mean_height);
      EXPECT_TRUE(std::isfinite(k.score) && std::isfinite(k.volume)) << name;
      EXPECT_GE(k.length, WrinkleOptions{}.curve.min_length) << name;
      EXPECT_GE(k.flattening_distance, 0.0) << name;  // a path is never shorter than its chord
      for (const Triplet& t : k.triplets) {
        EXPECT_GT(t.width, 0.0);
        EXPECT_GT(t.height, 0.0);
        EXPECT_GE(t.geodesic, t.width - 1e-12);
      }
    }
    for (const GraspCandidate& c : g) {
      EXPECT_NEAR(c.normal.norm(), 1.0, 1e-9);
      EXPECT_TRUE(std::isfinite(c.gripper_rotation));
    }
    std::printf(
        "%s: %zu wrinkle(s), largest mean height %.1f mm, %zu grasp candidates; %s, "
        "grasps %.2f ms\n",
        name, w.size(), max_h * 1e3, g.size(), tm.Summary().c_str(), g_ms);
    EXPECT_LT(max_h, 0.02) << name;  // spread flat: no wrinkle 2 cm high
  }
}

}  // namespace
}  // namespace cb::perception
