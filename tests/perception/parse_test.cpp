// ParseFrame with both methods: synthetic ridge and plane, degenerate inputs, bad input, JSON,
// pictures, and the three real CTU Kinect maps.
#include "perception/parse.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>

#include "cell/error.h"
#include "cell/io/depth_png.h"
#include "perception/viz/viz.h"
#include "tests/support/synthetic_depth.h"

namespace cb::perception {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kAngle = 30 * kPi / 180;

testing::SyntheticOptions Fast() {
  testing::SyntheticOptions o;
  o.z_max = 0.03;
  return o;
}

// One 2 cm Gaussian ridge (sigma 1.5 cm) at 30 deg on a 0.5 x 0.4 m cloth (as the baseline test).
const Frame& RidgeFrame() {
  static const Frame f = testing::RenderHeightField(
      CameraModel::DefaultOverhead(), testing::GaussianRidge(0.02, 0.015, kAngle, 0.02, -0.01),
      testing::Rectangle(0.5, 0.4), Fast());
  return f;
}

const Frame& PlaneFrame() {
  static const Frame f = testing::RenderHeightField(
      CameraModel::DefaultOverhead(), [](double, double) { return 0.005; },
      testing::Rectangle(0.5, 0.4), Fast());
  return f;
}

ParseOptions With(ParseMethod m) {
  ParseOptions o;
  o.method = m;
  return o;
}

class ParseBothMethods : public ::testing::TestWithParam<ParseMethod> {};

TEST_P(ParseBothMethods, PlaneIsFlatWithoutWrinkles) {
  const Parse p = ParseFrame(PlaneFrame(), With(GetParam()));
  EXPECT_TRUE(p.wrinkles.empty());
  EXPECT_TRUE(p.grasps.empty());
  EXPECT_EQ(p.flatness.global_percent, 100.0);
  EXPECT_EQ(p.flatness.local_percent, 100.0);
  EXPECT_GT(p.timings.total_ms, 0.0);
}

TEST_P(ParseBothMethods, RidgeIsFoundAlongItsDirection) {
  const Parse p = ParseFrame(RidgeFrame(), With(GetParam()));
  ASSERT_FALSE(p.wrinkles.empty());
  const Eigen::Vector2d dir(std::cos(kAngle), -std::sin(kAngle));  // image v points to -y
  EXPECT_GT(std::abs(p.wrinkles[0].direction_px.dot(dir)), std::cos(10 * kPi / 180));
  if (GetParam() == ParseMethod::kGeometry) {
    // Triplet height: the contours (convex/concave boundary) lie at the inflection points
    // s = +-sigma, where the ridge is H e^-1/2 high, so the triangle is H (1 - e^-1/2) = 7.9 mm
    // high; +-25 % for the contour's pixel placement and the fit's smoothing.
    EXPECT_NEAR(p.wrinkles[0].mean_height, 0.02 * (1 - std::exp(-0.5)), 0.25 * 0.0079);
  } else {
    // Robust peak of |d - d_c|: 80-100 % of the 2 cm peak (see the baseline test).
    EXPECT_GT(p.wrinkles[0].mean_height, 0.016);
    EXPECT_LT(p.wrinkles[0].mean_height, 0.021);
  }
  EXPECT_LT(p.flatness.global_percent, 100.0);
  EXPECT_LT(p.flatness.local_percent, 100.0);
}

// One local flatness for both methods: the Eq. 4.6 volume of the largest wrinkle the geometry
// parser finds, whichever method drives the policy (thesis 3.7.2). The clustering parse keeps
// its own wrinkles (no triplets) and reports the same local figure, bit for bit.
TEST(ParseTest, BothMethodsGiveTheSameLocalFlatnessOnAGaussianRidge) {
  const Parse g = ParseFrame(RidgeFrame(), With(ParseMethod::kGeometry));
  const Parse c = ParseFrame(RidgeFrame(), With(ParseMethod::kClustering));
  ASSERT_FALSE(g.wrinkles.empty());
  ASSERT_FALSE(c.wrinkles.empty());
  for (const Wrinkle& w : c.wrinkles) EXPECT_TRUE(w.triplets.empty());  // still the baseline's
  EXPECT_GT(g.flatness.local_volume, 0.0);
  EXPECT_EQ(c.flatness.local_volume, g.flatness.local_volume);
  EXPECT_EQ(c.flatness.local_log_volume, g.flatness.local_log_volume);
  EXPECT_EQ(c.flatness.local_percent, g.flatness.local_percent);
  // It is the geometry parse's largest wrinkle (wrinkles are sorted by Eq. 4.6 volume), and
  // Eq46Volume agrees with MeasureWrinkle's volume.
  EXPECT_EQ(g.flatness.local_volume, g.wrinkles[0].volume);
  EXPECT_EQ(Eq46Volume(g.wrinkles[0]), g.wrinkles[0].volume);
  EXPECT_NEAR(g.flatness.local_log_volume, std::log(g.wrinkles[0].volume * 1e9), 1e-12);
  // Volume per length = mean(w_t h_t): the ridge's triangle, base 2 sigma = 30 mm and height
  // A (1 - e^{-1/2}) = 7.87 mm, within 15 % (the e2e accuracy: widths ~3 %, heights ~7 %).
  const double wh = g.flatness.local_volume / g.wrinkles[0].length;
  EXPECT_NEAR(wh, 0.03 * 0.02 * (1 - std::exp(-0.5)), 0.15 * 0.03 * 0.02 * (1 - std::exp(-0.5)));
  // The clustering baseline's own "volume" (length x width x 95th-percentile height) is a
  // different quantity: not what the local flatness reads.
  EXPECT_NE(c.wrinkles[0].volume, c.flatness.local_volume);
}

TEST(ParseTest, SmallestAdmittedVolumeIsTheProductOfTheDetectorsMinima) {
  const WrinkleOptions o;
  EXPECT_EQ(o.curve.min_length, 0.02);
  EXPECT_EQ(o.measure.min_mean_width, 0.01);
  EXPECT_EQ(o.measure.min_mean_height, 0.002);
  EXPECT_NEAR(MinimumDetectableVolume(o), 4e-7, 1e-20);  // 400 mm^3: ln 400 = 5.99
}

TEST_P(ParseBothMethods, DegenerateFramesGiveAnEmptyParse) {
  std::vector<Frame> frames;
  Frame f = PlaneFrame();
  f.mask.setTo(0);  // empty mask
  frames.push_back(f);
  f = PlaneFrame();
  f.depth.setTo(std::numeric_limits<float>::quiet_NaN());  // all NaN
  frames.push_back(f);
  Frame one;  // 1 x 1
  one.camera = CameraModel::DefaultOverhead(1, 1);
  one.depth = cv::Mat(1, 1, CV_32F, cv::Scalar(1.0f));
  frames.push_back(one);
  for (const Frame& g : frames) {
    const Parse p = ParseFrame(g, With(GetParam()));
    EXPECT_TRUE(p.wrinkles.empty());
    EXPECT_TRUE(p.grasps.empty());
    EXPECT_TRUE(std::isnan(p.flatness.global_percent));
    EXPECT_NO_THROW(ParseToJson(p));
  }
}

TEST_P(ParseBothMethods, HolesDoNotHideTheRidge) {
  Frame f = RidgeFrame();
  // 5 x 5 px holes every 40 px (sensor drop-outs).
  for (int v = 10; v + 5 < f.depth.rows; v += 40)
    for (int u = 10; u + 5 < f.depth.cols; u += 40)
      f.depth(cv::Rect(u, v, 5, 5)).setTo(std::numeric_limits<float>::quiet_NaN());
  const Parse p = ParseFrame(f, With(GetParam()));
  ASSERT_FALSE(p.wrinkles.empty());
  EXPECT_TRUE(std::isfinite(p.flatness.global_percent));
}

TEST_P(ParseBothMethods, SizeDisagreeingWithTheCameraIsAClearError) {
  Frame f = PlaneFrame();
  f.camera = CameraModel::DefaultOverhead(320, 240);
  try {
    ParseFrame(f, With(GetParam()));
    FAIL() << "expected cb::Error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "parse: invalid frame: depth is 640x480 but the camera is 320x240");
  }
}

INSTANTIATE_TEST_SUITE_P(Methods, ParseBothMethods,
                         ::testing::Values(ParseMethod::kGeometry, ParseMethod::kClustering),
                         [](const auto& info) { return std::string(ParseMethodName(info.param)); });

TEST(ParseTest, MethodNames) {
  EXPECT_EQ(ParseMethodFromName("geometry"), ParseMethod::kGeometry);
  EXPECT_EQ(ParseMethodFromName("clustering"), ParseMethod::kClustering);
  EXPECT_STREQ(ParseMethodName(ParseMethodFromName("clustering")), "clustering");
  try {
    ParseMethodFromName("svm");
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "unknown perception method 'svm' (expected geometry or clustering)");
  }
}

TEST(ParseTest, InvalidOptionsAreAClearError) {
  ParseOptions o = With(ParseMethod::kClustering);
  o.clustering.num_centres = 0;
  try {
    ParseFrame(PlaneFrame(), o);
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(),
                 "parse: invalid options: clustering: num_centres must be in [1, 10000]");
  }
}

TEST(ParseTest, JsonListsEveryWrinkleWithItsMeasures) {
  const Parse p = ParseFrame(RidgeFrame(), With(ParseMethod::kClustering));
  const nlohmann::json j = nlohmann::json::parse(ParseToJson(p));
  EXPECT_EQ(j["method"], "clustering");
  ASSERT_EQ(j["wrinkles"].size(), p.wrinkles.size());
  const Wrinkle& w = p.wrinkles[0];
  const auto& jw = j["wrinkles"][0];
  EXPECT_EQ(jw["length_m"].get<double>(), w.length);
  EXPECT_EQ(jw["height_m"].get<double>(), w.mean_height);
  EXPECT_EQ(jw["width_m"].get<double>(), w.mean_width);
  EXPECT_EQ(jw["volume_m3"].get<double>(), w.volume);
  EXPECT_EQ(jw["score"].get<double>(), w.score);
  EXPECT_EQ(jw["flattening_distance_m"].get<double>(), w.flattening_distance);
  EXPECT_EQ(jw["triplet_count"].get<size_t>(), w.triplets.size());
  EXPECT_EQ(jw["end_a_px"][0].get<double>(), w.end_a_px.x());
  EXPECT_EQ(jw["polyline_px"].size(), w.polyline_px.size());
  EXPECT_EQ(j["flatness"]["global_percent"].get<double>(), p.flatness.global_percent);
  EXPECT_EQ(j["flatness"]["coverage"].get<double>(), p.flatness.coverage);
  // Undefined figures become null, not NaN (which is not JSON).
  Parse empty;
  empty.flatness.global_percent = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(nlohmann::json::parse(ParseToJson(empty))["flatness"]["global_percent"].is_null());
}

TEST(ParseTest, PicturesAreWrittenForBothMethods) {
  const std::string dir =
      (std::filesystem::temp_directory_path() / "cb_parse_test_pictures").string();
  std::filesystem::remove_all(dir);
  const Parse c = ParseFrame(RidgeFrame(), With(ParseMethod::kClustering));
  const auto fc = viz::WriteParsePictures(dir, RidgeFrame(), c, {});
  EXPECT_NE(std::find(fc.begin(), fc.end(), "clustering_wrinkles.png"), fc.end());
  const Parse g = ParseFrame(RidgeFrame(), With(ParseMethod::kGeometry));
  const auto fg = viz::WriteParsePictures(dir, RidgeFrame(), g, {});
  for (const char* name : {"shape_types.png", "ridges.png", "triplets.png", "grasps.png"})
    EXPECT_NE(std::find(fg.begin(), fg.end(), name), fg.end()) << name;
  for (const auto& name : fg) EXPECT_GT(std::filesystem::file_size(dir + "/" + name), 1000u);
  std::filesystem::remove_all(dir);
}

TEST(ParseTest, HoughSplitPictureIsWrittenWhenTheParseSplit) {
  // a crossing of two pixel lines, split by Alg. 6 (curve_fit_test has the geometry)
  std::vector<Eigen::Vector2d> pts;
  for (int i = 0; i <= 100; ++i) pts.emplace_back(200 + i, 240);
  for (int i = -45; i <= 45; ++i)
    pts.emplace_back(std::round(250 + i * 0.5), std::round(240 + i * std::sqrt(3.0) / 2));
  Parse p = ParseFrame(PlaneFrame(), With(ParseMethod::kGeometry));
  ASSERT_TRUE(p.splits.empty());  // a plane has nothing to split
  FitAndSplit(pts, CurveOptions{}, &p.splits);
  ASSERT_EQ(p.splits.size(), 1u);
  const cv::Mat img = viz::DrawHoughSplit(p.splits[0]);
  EXPECT_EQ(img.size(), cv::Size(720, 360));
  // both point colours are drawn (red line-1 points, green line-2 points)
  int red = 0, green = 0;
  for (int v = 0; v < img.rows; ++v)
    for (int u = 360; u < img.cols; ++u) {
      const cv::Vec3b c = img.at<cv::Vec3b>(v, u);
      red += c == cv::Vec3b(0, 0, 255);
      green += c == cv::Vec3b(0, 200, 0);
    }
  EXPECT_GT(red, 100);
  EXPECT_GT(green, 100);
  const std::string dir = (std::filesystem::temp_directory_path() / "cb_parse_test_hough").string();
  std::filesystem::remove_all(dir);
  const auto files = viz::WriteParsePictures(dir, PlaneFrame(), p, {});
  EXPECT_NE(std::find(files.begin(), files.end(), "hough_split.png"), files.end());
  std::filesystem::remove_all(dir);
}

// The three real CTU maps (garments spread flat on a table, Kinect, 640 x 480 mm PNG16). The
// README's assumed intrinsics (fx = fy = 570.3, cx 319.5, cy 239.5), identity pose; mask rule:
// the whole valid map (table and garment both lie on the table plane).
class CtuMaps : public ::testing::TestWithParam<std::tuple<const char*, ParseMethod>> {};

TEST_P(CtuMaps, ParseFlatWithoutLargeWrinkles) {
  const std::string dir = std::string(CB_SHARED_DIR) + "/data/ctu-spread-garments/";
  Frame f;
  f.camera = CameraModel();  // the Kinect VGA defaults above
  f.depth = io::ReadDepthPng16(dir + std::get<0>(GetParam()));
  ASSERT_EQ(f.depth.size(), cv::Size(640, 480));
  // The global flatness and the baseline's sigma_1 with the sensor's noise figure
  // (FlatnessOptions::ForDepthNoise, ClusteringOptions::ForDepthNoise):
  // Khoshelham & Elberink 2012, sigma_z = 1.4e-3 z^2 at the map's median depth (2.0, 1.6,
  // 1.6 mm at 1.19, 1.05, 1.08 m).
  std::vector<float> z;
  for (int v = 0; v < f.depth.rows; ++v)
    for (int u = 0; u < f.depth.cols; ++u)
      if (std::isfinite(f.depth.at<float>(v, u)) && f.depth.at<float>(v, u) > 0)
        z.push_back(f.depth.at<float>(v, u));
  std::nth_element(z.begin(), z.begin() + z.size() / 2, z.end());
  const double zm = z[z.size() / 2];
  ParseOptions opt = With(std::get<1>(GetParam()));
  opt.flatness = FlatnessOptions::ForDepthNoise(1.4e-3 * zm * zm);
  opt.clustering = ClusteringOptions::ForDepthNoise(1.4e-3 * zm * zm);
  const Parse p = ParseFrame(f, opt);
  // "High global flatness": flatter than a synthetic cloth with four 2 cm ridges (the
  // monotonicity test's family), noise-free, whose instability is computed here with the same
  // options.
  const double ridged = [&] {
    auto h = [](double x, double y) {
      const double angle[4] = {0.3, 1.2, 2.0, 2.7}, offset[4] = {-0.1, 0.05, 0.12, -0.02};
      double z = 0.005;
      for (int k = 0; k < 4; ++k) {
        const double s = -std::sin(angle[k]) * x + std::cos(angle[k]) * y - offset[k];
        z += 0.02 * std::exp(-0.5 * s * s / (0.02 * 0.02));
      }
      return z;
    };
    testing::SyntheticOptions o;
    o.z_max = 0.05;
    o.march_step = 0.001;
    return GlobalInstability(testing::RenderHeightField(CameraModel::DefaultOverhead(320, 240),
                                                        h, testing::Rectangle(0.5, 0.4), o),
                             opt.flatness);
  }();
  EXPECT_LT(p.flatness.global_instability, ridged);
  // "No large wrinkle": none reaches the thesis's smallest detectable wrinkle height (3.7.2:
  // 15 units = 16 mm at 1 unit = 1.07 mm, the benchmark cloth's diagonal / 600). Checked for the geometry method only: the clustering
  // baseline, whose feature is the deviation from one plane through the whole map (Eq. 3.1),
  // flags garment layers and off-table objects 2-3.6 cm high on these maps (a known limitation,
  // docs/perception.md), so for it only the parse and the global flatness are checked.
  if (std::get<1>(GetParam()) == ParseMethod::kGeometry) {
    const double unit = std::hypot(0.5, 0.4) / 600;  // [m] thesis unit on the benchmark cloth
    for (const Wrinkle& w : p.wrinkles) EXPECT_LT(w.mean_height, 15 * unit);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Real, CtuMaps,
    ::testing::Combine(::testing::Values("cloD00023.png", "cloD01158.png", "cloD02321.png"),
                       ::testing::Values(ParseMethod::kGeometry, ParseMethod::kClustering)));

}  // namespace
}  // namespace cb::perception
