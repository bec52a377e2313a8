// Global / local flatness and coverage (thesis 3.7.2) on analytic surfaces.
#include "perception/flatness/flatness.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <random>
#include <utility>
#include <vector>

#include "cell/error.h"
#include "cell/io/depth_png.h"
#include "perception/baseline/clustering.h"
#include "tests/perception/flatness/flatness_scenes.h"
#include "tests/support/synthetic_depth.h"

namespace cb::perception {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The measures are metric, so a 320 x 240 image (3.5 mm pixels on the cloth) keeps tests fast.
Frame Render(const testing::HeightField& h, double z_max = 0.05, int width = 320) {
  testing::SyntheticOptions o;
  o.z_max = z_max;
  o.march_step = 0.001;  // finer than every feature here (sigma >= 2 cm), refined by bisection
  return testing::RenderHeightField(CameraModel::DefaultOverhead(width, width * 3 / 4), h,
                                    testing::Rectangle(0.5, 0.4), o);
}

// Parallel ridges 8 cm apart across the cloth: h = 5 mm + a (1 + sin(2 pi x / 8 cm)) / 2.
testing::HeightField Waves(double a) {
  return [a](double x, double) { return 0.005 + 0.5 * a * (1 + std::sin(2 * kPi * x / 0.08)); };
}

TEST(FlatnessTest, PlaneIsPerfectlyFlat) {
  const Frame f = Render([](double, double) { return 0.005; });
  int windows = 0;
  EXPECT_EQ(GlobalInstability(f, {}, nullptr, &windows), 0.0);
  // Windows of round(2 cm / pitch) px; at least (n - 1) x (m - 1) of them lie inside the cloth.
  const double pitch = 0.995 / f.camera.fx;
  const double win = std::round(0.02 / pitch) * pitch;
  EXPECT_GE(windows, (std::floor(0.5 / win) - 1) * (std::floor(0.4 / win) - 1));
  const Flatness fl = ComputeFlatness(f, {}, DefaultFlatnessCalibration());
  EXPECT_EQ(fl.global_percent, 100.0);
  EXPECT_EQ(fl.local_percent, 100.0);
  // Coverage: 0.5 x 0.4 m = 0.2 m^2 seen; pixel quantisation of the outline (perimeter 1.8 m x
  // half a 3.47 mm pixel) bounds the error by ~0.0031 m^2.
  EXPECT_NEAR(fl.visible_area, 0.2, 0.0031);
  EXPECT_NEAR(fl.coverage, fl.visible_area / DefaultFlatnessCalibration().flat_area, 1e-12);
}

TEST(FlatnessTest, TiltedPlaneIsFlatToo) {
  const double t = std::tan(20 * kPi / 180);
  const Frame f = Render([&](double x, double) { return 0.1 + t * x; }, 0.2, 320);
  EXPECT_EQ(GlobalInstability(f, {}), 0.0);
}

// Four Gaussian ridges (sigma 2 cm) of amplitude a at different orientations across the cloth.
testing::HeightField Ridges(double a) {
  return [a](double x, double y) {
    const double angle[4] = {0.3, 1.2, 2.0, 2.7}, offset[4] = {-0.1, 0.05, 0.12, -0.02};
    double h = 0.005;
    for (int k = 0; k < 4; ++k) {
      const double s = -std::sin(angle[k]) * x + std::cos(angle[k]) * y - offset[k];
      h += a * std::exp(-0.5 * s * s / (0.02 * 0.02));
    }
    return h;
  };
}

TEST(FlatnessTest, GlobalFlatnessFallsMonotonicallyWithWrinkleAmplitude) {
  // Slopes below the 5 deg cap count as flat by design: a 2 mm wave rises at most
  // atan(0.001 x 2 pi / 0.08) = 4.5 deg.
  EXPECT_EQ(GlobalInstability(Render(Waves(0.002)), {}), 0.0);
  const FlatnessCalibration cal = DefaultFlatnessCalibration();
  double last_instability = 0, last_percent = 100;
  for (double a : {0.005, 0.01, 0.02, 0.04}) {
    const Frame f = Render(Ridges(a), 0.1);
    const Flatness fl = ComputeFlatness(f, {}, cal);
    SCOPED_TRACE(a);
    EXPECT_GT(fl.global_instability, last_instability);
    EXPECT_LE(fl.global_percent, last_percent);
    EXPECT_LT(fl.global_percent, 100.0);
    last_instability = fl.global_instability;
    last_percent = fl.global_percent;
  }
}

// The finding this measure answers: with 1 cm smoothing and a 10 deg cap, a cloth-length ridge
// 5 mm high (sigma 1 cm) and a 6 x 40 mm fold read 0 nats. On the benchmark camera, noise-free
// (the simulated camera), the instability must rise strictly with the ridge amplitude from 2 mm
// (steepest slope 6.9 deg, the first that leaves the 5 deg cap), and the fold must register. The
// 1 mm ridge (3.5 deg) stays in the cap: below the measure's resolution by design.
TEST(FlatnessTest, SeesWrinklesFromTwoMillimetresOnTheBenchmarkCamera) {
  const FlatnessOptions sim = FlatnessOptions::ForDepthNoise(0);
  EXPECT_EQ(GlobalInstability(testing::RenderCloth(testing::RidgeField(0.0)), sim), 0.0);
  EXPECT_EQ(GlobalInstability(testing::RenderCloth(testing::RidgeField(0.001)), sim), 0.0);
  double last = 0;
  for (double a : {0.002, 0.005, 0.010, 0.020}) {
    const double g = GlobalInstability(testing::RenderCloth(testing::RidgeField(a)), sim);
    SCOPED_TRACE(a);
    EXPECT_GT(g, last);
    last = g;
  }
  EXPECT_GT(GlobalInstability(testing::RenderCloth(testing::FoldField()), sim), 0.05);
}

// With its noise figure the measure keeps a flat cloth flat under that noise and still sees the
// 2 mm ridge: 0.5 mm Gaussian depth noise, ForDepthNoise(0.5 mm) (4.6 mm smoothing, 5 deg cap).
TEST(FlatnessTest, NoiseFigureKeepsANoisyFlatClothFlat) {
  const FlatnessOptions o = FlatnessOptions::ForDepthNoise(0.0005);
  EXPECT_LT(GlobalInstability(testing::RenderCloth(testing::RidgeField(0.0), 0.0005), o), 0.01);
  double last = 0.01;
  for (double a : {0.002, 0.005, 0.010, 0.020}) {
    const double g = GlobalInstability(testing::RenderCloth(testing::RidgeField(a), 0.0005), o);
    SCOPED_TRACE(a);
    EXPECT_GT(g, last);
    last = g;
  }
  // Without its noise figure the same flat cloth spreads over the rings and sectors.
  EXPECT_GT(GlobalInstability(testing::RenderCloth(testing::RidgeField(0.0), 0.0005), {}), 1.0);
}

TEST(FlatnessTest, OptionsFollowTheDepthNoiseFigure) {
  constexpr double kDeg = kPi / 180;
  const FlatnessOptions d;
  const FlatnessOptions z = FlatnessOptions::ForDepthNoise(0);
  // The defaults are the noise-free camera's.
  EXPECT_EQ(d.smoothing_sigma, z.smoothing_sigma);
  EXPECT_EQ(d.normal_step, z.normal_step);
  EXPECT_EQ(d.cap, z.cap);
  EXPECT_EQ(d.inclination_bin, z.inclination_bin);
  EXPECT_EQ(z.smoothing_sigma, 0.0);
  EXPECT_EQ(z.normal_step, 0.002);
  EXPECT_NEAR(z.cap, 5 * kDeg, 1e-15);
  EXPECT_NEAR(z.inclination_bin, 5 * kDeg, 1e-15);
  // Below 1 cm of smoothing: sigma_s = 2 sigma_z / (sqrt(2 pi) tan 5 deg), cap 5 deg.
  const FlatnessOptions h = FlatnessOptions::ForDepthNoise(0.0005);
  EXPECT_NEAR(h.smoothing_sigma, 2 * 0.0005 / (std::sqrt(2 * kPi) * std::tan(5 * kDeg)), 1e-12);
  EXPECT_NEAR(h.normal_step, 0.5 * h.smoothing_sigma, 1e-15);
  EXPECT_NEAR(h.cap, 5 * kDeg, 1e-15);
  // A Kinect at 1.2 m (sigma_z = 1.4e-3 z^2 = 2 mm): 1 cm, the cap widens to hold the steps.
  const FlatnessOptions k = FlatnessOptions::ForDepthNoise(0.002);
  EXPECT_EQ(k.smoothing_sigma, 0.01);
  EXPECT_EQ(k.normal_step, 0.005);
  EXPECT_NEAR(k.cap, std::atan(2 * 0.002 / (std::sqrt(2 * kPi) * 0.01)), 1e-15);
  EXPECT_NEAR(k.cap / kDeg, 9.07, 0.01);
  for (double s : {0.0, 1e-4, 5e-4, 1e-3, 2e-3, 5e-3}) {
    std::string why;
    EXPECT_TRUE(FlatnessOptions::ForDepthNoise(s).IsValid(&why)) << s << ": " << why;
  }
}

// ---- Closed forms. Frames of planar facets built pixel by pixel (depth of the plane n.P = n.P0
// along each pixel's ray), no smoothing, central differences over +-1 px: a pixel gets a normal
// when it and its four neighbours at +-1 px are on the cloth, and then that normal is its
// facet's (to float rounding). Pixels left off the cloth separate the facets, so no normal
// mixes two of them. One window covers the whole image unless said otherwise.

// Camera with pixel pitch 2 mm at 1 m (fx = 500), principal point (cx, cy).
CameraModel TestCamera(int cols, int rows, double cx, double cy) {
  CameraModel c = CameraModel::DefaultOverhead(cols, rows);
  c.fx = c.fy = 500;
  c.cx = cx;
  c.cy = cy;
  c.world_T_camera = Eigen::Isometry3d::Identity();
  return c;
}

// Unit normal towards the camera (-z) at inclination `incl` and image azimuth `az`: the
// measure's azimuth is atan2(n_x, n_y) + pi in the basis its axis (0, 0, -1) gives
// (e1 = camera +y, e2 = camera +x), so az = 22.5 deg + k 45 deg is the middle of a sector.
Eigen::Vector3d Facet(double incl, double az) {
  const double a = az - kPi;  // atan2(n_x, n_y)
  return {std::sin(incl) * std::sin(a), std::sin(incl) * std::cos(a), -std::cos(incl)};
}

// `facet(u, v)` gives the pixel's facet index into `normals`, or -1 = off the cloth.
template <class F>
Frame FacetFrame(const CameraModel& cam, const std::vector<Eigen::Vector3d>& normals, F facet) {
  Frame f;
  f.camera = cam;
  f.depth = cv::Mat(cam.height, cam.width, CV_32F, cv::Scalar(1.0f));
  f.mask = cv::Mat::zeros(cam.height, cam.width, CV_8U);
  const Eigen::Vector3d p0(0, 0, 1);
  for (int v = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u) {
      const int k = facet(u, v);
      if (k < 0) continue;
      const Eigen::Vector3d ray((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1.0);
      f.depth.at<float>(v, u) = float(normals[k].dot(p0) / normals[k].dot(ray));
      f.mask.at<uint8_t>(v, u) = 255;
    }
  return f;
}

// No smoothing, +-1 px differences (2 mm pitch), one window over the whole image.
FlatnessOptions ClosedFormOptions() {
  FlatnessOptions o = FlatnessOptions::ForDepthNoise(0);
  o.smoothing_sigma = 0;
  o.normal_step = 0.002;
  o.window = 5.0;  // 2500 px: wider than every test image
  o.min_window_fill = 0.1;
  return o;
}

// The middle of ring `ring` beyond the cap (0 = the first), far from every bin edge.
double MidRing(const FlatnessOptions& o, int ring) {
  return o.cap + (ring + 0.5) * o.inclination_bin;
}

TEST(FlatnessClosedForm, OneInclinationTwoSectorsInEqualProportionGivesLn2) {
  const FlatnessOptions o = ClosedFormOptions();
  const double incl = MidRing(o, 3);
  // Opposite azimuths (sectors 0 and 4): their mean normal is the axis, so both keep `incl`.
  const std::vector<Eigen::Vector3d> n = {Facet(incl, 22.5 * kPi / 180),
                                          Facet(incl, 202.5 * kPi / 180)};
  // Two 30 x 40 px facets, one column apart: 28 x 38 normals each.
  const Frame f = FacetFrame(TestCamera(61, 40, 30, 20), n, [](int u, int) {
    return u < 30 ? 0 : u > 30 ? 1 : -1;
  });
  int windows = 0;
  EXPECT_NEAR(GlobalInstability(f, o, nullptr, &windows), std::log(2.0), 1e-12);
  EXPECT_EQ(windows, 1);
}

TEST(FlatnessClosedForm, TwoInclinationsTimesTwoSectorsGiveLn4) {
  // Four equal facets: rings 1 and 5 beyond the cap, each in sectors 0 and 4 (opposite, so the
  // mean normal stays the axis): four equally filled bins, ln 4 (ln 2 if rings were ignored).
  const FlatnessOptions o = ClosedFormOptions();
  const double i1 = MidRing(o, 1), i2 = MidRing(o, 5);
  const double a0 = 22.5 * kPi / 180, a4 = 202.5 * kPi / 180;
  const std::vector<Eigen::Vector3d> n = {Facet(i1, a0), Facet(i1, a4), Facet(i2, a0),
                                          Facet(i2, a4)};
  // 2 x 2 facets of 30 x 30 px separated by an off-cloth row and column: 28 x 28 normals each.
  const Frame f = FacetFrame(TestCamera(61, 61, 30, 30), n, [](int u, int v) {
    if (u == 30 || v == 30) return -1;
    return (u > 30 ? 1 : 0) + (v > 30 ? 2 : 0);
  });
  EXPECT_NEAR(GlobalInstability(f, o), std::log(4.0), 1e-12);
}

TEST(FlatnessClosedForm, ConeCentredInTheWindowGivesLn8) {
  // A cone with its apex on the optical axis, the image's centre pixel: z = z0 + r tan(incl),
  // r = sqrt(x^2 + y^2), so along the pixel ray (a, b, 1): z = z0 / (1 - sqrt(a^2 + b^2) tan).
  // Every normal is at `incl` from the axis and points radially, so its azimuth is the pixel's
  // direction from the apex. The square window centred on the apex is symmetric under the
  // square's eight symmetries, which map the eight 45-deg sectors onto each other; pixels on a
  // sector edge (image axes and diagonals through the apex) and within 3 px of the apex (no
  // tangent plane) are left off the cloth, symmetrically. So each sector holds exactly 1/8 of
  // the normals: entropy ln 8 = 2.079 nats (3 if the log were base 2; 0 without azimuth).
  const FlatnessOptions o = ClosedFormOptions();
  const double incl = MidRing(o, 3), t = std::tan(incl);
  constexpr int kHalf = 40;
  const CameraModel cam = TestCamera(2 * kHalf + 1, 2 * kHalf + 1, kHalf, kHalf);
  Frame f;
  f.camera = cam;
  f.depth = cv::Mat(cam.height, cam.width, CV_32F);
  f.mask = cv::Mat::zeros(cam.height, cam.width, CV_8U);
  int on = 0;
  for (int v = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u) {
      const int du = u - kHalf, dv = v - kHalf;
      const double a = du / cam.fx, b = dv / cam.fy;
      f.depth.at<float>(v, u) = float(1.0 / (1.0 - std::sqrt(a * a + b * b) * t));
      const bool edge = du == 0 || dv == 0 || std::abs(du) == std::abs(dv);
      if (!edge && du * du + dv * dv > 9) {
        f.mask.at<uint8_t>(v, u) = 255;
        ++on;
      }
    }
  ASSERT_GT(on, 5000);
  int windows = 0;
  EXPECT_NEAR(GlobalInstability(f, o, nullptr, &windows), std::log(8.0), 1e-12);
  EXPECT_EQ(windows, 1);
}

TEST(FlatnessClosedForm, PlaneGivesZero) {
  const FlatnessOptions o = ClosedFormOptions();
  const std::vector<Eigen::Vector3d> n = {Facet(MidRing(o, 3), 22.5 * kPi / 180)};
  // A single tilted plane: its normal is the mean normal, inclination 0: the cap.
  const Frame f = FacetFrame(TestCamera(60, 40, 30, 20), n, [](int, int) { return 0; });
  EXPECT_EQ(GlobalInstability(f, o), 0.0);
}

TEST(FlatnessClosedForm, WindowsAreWeightedByTheirNormalCounts) {
  // Two windows (60 px nominal, 2 mm pitch; any width in 51..69 px gives the same split): the
  // left holds a flat 50 x 50 px facet (48 x 48 = 2304 normals, entropy 0), the right two
  // tilted 12 x 50 px facets in opposite sectors (10 x 48 = 480 normals each, entropy ln 2).
  // The facets' mean normal is the axis. Weighted by normal counts the instability is
  // 960 ln 2 / (2304 + 960) = 0.2039 nats; an unweighted mean of windows would be ln 2 / 2.
  FlatnessOptions o = ClosedFormOptions();
  o.window = 0.12;  // 60 px at 2 mm
  const double incl = MidRing(o, 3);
  const std::vector<Eigen::Vector3d> n = {Eigen::Vector3d(0, 0, -1),
                                          Facet(incl, 22.5 * kPi / 180),
                                          Facet(incl, 202.5 * kPi / 180)};
  const Frame f = FacetFrame(TestCamera(120, 50, 60, 25), n, [](int u, int) {
    if (u < 50) return 0;
    if (u >= 70 && u < 82) return 1;
    if (u >= 83 && u < 95) return 2;
    return -1;
  });
  int windows = 0;
  EXPECT_NEAR(GlobalInstability(f, o, nullptr, &windows), 960 * std::log(2.0) / (2304 + 960),
              1e-12);
  EXPECT_EQ(windows, 2);
}

// The real Kinect maps (CTU spread garments) need their noise figure: with the noise-free
// defaults the sensor's disparity steps (~4 mm at 1.2 m) read as wrinkles; with ForDepthNoise
// of Khoshelham & Elberink's sigma_z = 1.4e-3 z^2 at the map's median depth they do not.
TEST(FlatnessTest, KinectMapsNeedTheirNoiseFigure) {
  for (const char* name : {"cloD00023.png", "cloD01158.png", "cloD02321.png"}) {
    Frame f;
    f.camera = CameraModel();  // nominal Kinect VGA intrinsics (the data's README)
    f.depth = io::ReadDepthPng16(std::string(CB_SHARED_DIR) + "/data/ctu-spread-garments/" + name);
    std::vector<float> z;
    for (int v = 0; v < f.depth.rows; ++v)
      for (int u = 0; u < f.depth.cols; ++u)
        if (std::isfinite(f.depth.at<float>(v, u)) && f.depth.at<float>(v, u) > 0)
          z.push_back(f.depth.at<float>(v, u));
    std::nth_element(z.begin(), z.begin() + z.size() / 2, z.end());
    const double zm = z[z.size() / 2];
    SCOPED_TRACE(name);
    const double noisy = GlobalInstability(f, FlatnessOptions::ForDepthNoise(1.4e-3 * zm * zm));
    EXPECT_GT(GlobalInstability(f, {}), 2 * noisy);
  }
}

// A heavily crumpled synthetic cloth (40 Gaussian bumps 1-5 cm high, sigma 1-4 cm, seed 1)
// lies low on the simulator-calibrated global scale: well below the flat 100 % and within the
// range of the 20 grasp-drops (its instability is of the order of the worst drop's).
TEST(FlatnessTest, CrumpledSyntheticClothIsLowOnTheCalibratedScale) {
  std::mt19937_64 rng(1);
  auto uniform = [&](double a, double b) { return a + (b - a) * double(rng() >> 11) * 0x1.0p-53; };
  struct Bump {
    double x, y, h, s;
  };
  std::vector<Bump> bumps;
  for (int i = 0; i < 40; ++i) {
    const double x = uniform(-0.25, 0.25), y = uniform(-0.2, 0.2);
    const double h = uniform(0.01, 0.05), s = uniform(0.01, 0.04);
    bumps.push_back({x, y, h, s});
  }
  auto field = [&](double x, double y) {
    double z = 0.005;
    for (const Bump& b : bumps)
      z += b.h * std::exp(-0.5 * ((x - b.x) * (x - b.x) + (y - b.y) * (y - b.y)) / (b.s * b.s));
    return std::min(z, 0.099);
  };
  testing::SyntheticOptions o;
  o.z_max = 0.1;
  o.march_step = 0.001;
  const Frame f = testing::RenderHeightField(CameraModel::DefaultOverhead(320, 240), field,
                                             testing::Rectangle(0.5, 0.4), o);
  const Flatness fl = ComputeFlatness(f, {}, DefaultFlatnessCalibration());
  EXPECT_LT(fl.global_percent, 50.0);
}

// A wrinkle of `length` [m] with triplets of the given (width, height) [m].
Wrinkle WithTriplets(double length, const std::vector<std::pair<double, double>>& wh) {
  Wrinkle w;
  w.length = length;
  for (const auto& [width, height] : wh) {
    Triplet t;
    t.width = width;
    t.height = height;
    w.triplets.push_back(t);
  }
  return w;
}

TEST(FlatnessTest, Eq46VolumeIsLengthTimesMeanWidthTimesHeight) {
  // 5 cm long, triplets 10 x 3 mm and 20 x 5 mm: 0.05 x (3e-5 + 1e-4) / 2 = 3.25e-6 m^3; the
  // mean width x mean height (15 x 4 mm) would give 3.0e-6.
  EXPECT_NEAR(Eq46Volume(WithTriplets(0.05, {{0.010, 0.003}, {0.020, 0.005}})), 3.25e-6, 1e-18);
  Wrinkle none;  // a clustering wrinkle: no triplets, whatever its own volume says
  none.length = 0.3;
  none.volume = 1e-3;
  EXPECT_EQ(Eq46Volume(none), 0.0);
}

// The local scale: ln(Eq. 4.6 volume [mm^3]) of the largest wrinkle with triplets, 100 % at
// local_flat (ln of the smallest admitted volume), 0 % at local_worst, linear in between.
TEST(FlatnessTest, LocalFlatnessIsTheLogOfTheLargestEq46Volume) {
  FlatnessCalibration cal = DefaultFlatnessCalibration();
  cal.local_flat = std::log(400.0);        // 20 mm x 10 mm x 2 mm
  cal.local_worst = std::log(400.0 * 1e3);  // a wrinkle 1000 x larger
  const Frame f = Render([](double, double) { return 0.005; });
  // No wrinkle: 100 %, volume 0.
  Flatness fl = ComputeFlatness(f, {}, cal);
  EXPECT_EQ(fl.local_volume, 0.0);
  EXPECT_EQ(fl.local_log_volume, cal.local_flat);
  EXPECT_EQ(fl.local_percent, 100.0);
  // The smallest admitted wrinkle (one triplet 10 x 2 mm over 20 mm): 100 %.
  fl = ComputeFlatness(f, {WithTriplets(0.02, {{0.01, 0.002}})}, cal);
  EXPECT_NEAR(fl.local_volume, 4e-7, 1e-19);
  EXPECT_NEAR(fl.local_percent, 100.0, 1e-9);
  // Half way on the log scale: a volume 10^1.5 times the smallest reads 50 %, whatever the
  // smaller wrinkles and the wrinkles without triplets (their own fields are ignored).
  const double v50 = 4e-7 * std::pow(10.0, 1.5);
  Wrinkle clustering;
  clustering.volume = 1.0;
  clustering.score = 50.0;
  fl = ComputeFlatness(
      f, {WithTriplets(0.02, {{0.01, 0.002}}), WithTriplets(0.1, {{v50 / 0.1 / 0.004, 0.004}}),
          clustering},
      cal);
  EXPECT_NEAR(fl.local_volume, v50, 1e-15);
  EXPECT_NEAR(fl.local_log_volume, std::log(v50 * 1e9), 1e-9);
  EXPECT_EQ(fl.local_score, fl.local_log_volume);
  EXPECT_NEAR(fl.local_percent, 50.0, 1e-9);
  // At or beyond the worst: 0 %. Below the smallest: 100 % (not "flatter than flat").
  EXPECT_EQ(ComputeFlatness(f, {WithTriplets(1.0, {{0.4, 0.01}})}, cal).local_percent, 0.0);
  EXPECT_EQ(ComputeFlatness(f, {WithTriplets(0.01, {{0.005, 0.001}})}, cal).local_percent, 100.0);
}

TEST(FlatnessTest, ToPercentIsLinearAndClamped) {
  EXPECT_EQ(ToPercent(1.0, 1.0, 3.0), 100.0);
  EXPECT_EQ(ToPercent(2.0, 1.0, 3.0), 50.0);
  EXPECT_EQ(ToPercent(5.0, 1.0, 3.0), 0.0);
  EXPECT_EQ(ToPercent(0.0, 1.0, 3.0), 100.0);
  EXPECT_TRUE(std::isnan(ToPercent(NAN, 1.0, 3.0)));
}

TEST(FlatnessTest, DegenerateInputsAreUndefinedNotCrashes) {
  Frame f = Render([](double, double) { return 0.005; }, 0.03, 160);
  f.mask.setTo(0);
  Flatness fl = ComputeFlatness(f, {}, DefaultFlatnessCalibration());
  EXPECT_TRUE(std::isnan(fl.global_instability));
  EXPECT_TRUE(std::isnan(fl.global_percent));
  EXPECT_TRUE(std::isnan(fl.local_percent));
  EXPECT_EQ(fl.visible_area, 0.0);
  EXPECT_EQ(fl.cloth_pixels, 0);
  Frame one;
  one.camera = CameraModel::DefaultOverhead(1, 1);
  one.depth = cv::Mat(1, 1, CV_32F, cv::Scalar(1.0f));
  fl = ComputeFlatness(one, {}, DefaultFlatnessCalibration());
  EXPECT_TRUE(std::isnan(fl.global_instability));
  EXPECT_EQ(fl.windows, 0);
}

TEST(FlatnessTest, CommittedCalibrationFileMatchesTheCompiledDefaults) {
  const FlatnessCalibration file = ReadFlatnessCalibration(
      std::string(CB_SOURCE_DIR) + "/results/calibration/flatness.yaml");
  const FlatnessCalibration def = DefaultFlatnessCalibration();
  EXPECT_EQ(file.global_flat, def.global_flat);
  EXPECT_EQ(file.global_worst, def.global_worst);
  EXPECT_EQ(file.local_flat, def.local_flat);
  EXPECT_EQ(file.local_worst, def.local_worst);
  EXPECT_EQ(file.flat_area, def.flat_area);
  EXPECT_EQ(file.provisional, def.provisional);
}

TEST(FlatnessTest, CalibrationRoundTripAndErrors) {
  const std::string path =
      (std::filesystem::temp_directory_path() / "cb_flatness_test_cal.yaml").string();
  FlatnessCalibration c = DefaultFlatnessCalibration();
  c.global_worst = 2.5;
  c.source = "test";
  WriteFlatnessCalibration(path, c);
  const FlatnessCalibration r = ReadFlatnessCalibration(path);
  EXPECT_EQ(r.global_worst, 2.5);
  EXPECT_EQ(r.source, "test");
  try {
    ReadFlatnessCalibration("/nonexistent/cal.yaml");
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/cal.yaml: cannot open flatness calibration file");
  }
  c.local_worst = c.local_flat;  // an empty scale
  WriteFlatnessCalibration(path, c);
  try {
    ReadFlatnessCalibration(path);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              path + ": invalid flatness calibration: local_worst must be finite and greater "
                     "than local_flat");
  }
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace cb::perception
