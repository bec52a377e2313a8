// The clothing-recognition features (perception/recognition/features, thesis 5.3.3-5.3.4) against
// derivable ground truth: analytic surfaces, VLFeat's LBP, a Gaussian ridge of known size,
// B-spline reproduction of linear functions, codebook round trips.
#include <gtest/gtest.h>

#ifdef CB_HAVE_VLFEAT
extern "C" {
#include <vl/lbp.h>
}
#endif

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <vector>

#include "cell/error.h"
#include "perception/recognition/features/features.h"
#include "perception/recognition/features/finddd.h"
#include "tests/support/synthetic_depth.h"

namespace cb::perception::recognition {
namespace {

constexpr double kPi = 3.14159265358979323846;

CameraModel Camera(int w, int h, double hfov_deg, const Eigen::Vector3d& eye) {
  return CameraModel::LookAt(w, h, hfov_deg * kPi / 180, eye, {0, 0, 0}, {0, 1, 0});
}

SurfaceOptions UpTo(SurfaceStage s) {
  SurfaceOptions o;
  o.stop_after = s;
  return o;
}

// ---------------------------------------------------------------------------------------------
// Shape-index histogram (Eq. 5.1).

struct SiCase {
  const char* name;
  testing::HeightField h;
  double z_max;
  ShapeType expected;
};

// The analytic surfaces fill the image; the cloth mask is the central disk of 3 cm radius (world
// x-y), applied to the maps' `valid` after the chain: it keeps the counted pixels away from the
// image border and the sphere cap's rim crease, whose fits are perception/surface's business.
TEST(ShapeIndexHistogramTest, AnalyticSurfacesFillTheirBin) {
  const double r = 0.10;
  auto cyl = [r](double y) { return std::sqrt(std::max(0.0, r * r - y * y)); };
  const std::vector<SiCase> cases = {
      {"sphere cap", testing::SphereCap(r, 0.03, 0, 0, 0.005), 0.031, ShapeType::kCap},
      {"cylinder", [&](double, double y) { return 0.03 - r + cyl(y); }, 0.031, ShapeType::kRidge},
      {"saddle", [r](double x, double y) { return 0.03 + (x * x - y * y) / (2 * r); }, 0.05,
       ShapeType::kSaddle},
  };
  const CameraModel cam = Camera(200, 160, 30, {0, 0, 0.6});
  for (const SiCase& c : cases) {
    SCOPED_TRACE(c.name);
    testing::SyntheticOptions so;
    so.z_max = c.z_max;
    const Frame f = testing::RenderHeightField(cam, c.h, [](double, double) { return true; }, so);
    SurfaceMaps m = ComputeSurfaceMaps(f, UpTo(SurfaceStage::kShapeIndex));
    for (int v = 0; v < f.depth.rows; ++v)
      for (int u = 0; u < f.depth.cols; ++u) {
        const Eigen::Vector3d p =
            f.camera.world_T_camera * f.camera.Backproject(u, v, f.depth.at<float>(v, u));
        if (std::hypot(p.x(), p.y()) > 0.03) m.valid.at<uint8_t>(v, u) = 0;
      }
    const Eigen::VectorXd counts = ShapeIndexCounts(m);
    const Eigen::VectorXd hist = ShapeIndexHistogram(m);
    ASSERT_EQ(hist.size(), 9);
    const int bin = static_cast<int>(c.expected);
    ASSERT_GT(counts.sum(), 1000);
    EXPECT_EQ(counts[bin], counts.sum()) << counts.transpose();
    EXPECT_EQ(counts.sum(), cv::countNonZero(m.valid));  // none of them planar
    EXPECT_NEAR(hist.norm(), 1.0, 1e-12);
    EXPECT_NEAR(hist[bin], 1.0, 1e-12);
  }
}

TEST(ShapeIndexHistogramTest, PlaneGivesZeroVector) {
  const CameraModel cam = Camera(120, 100, 30, {0, 0, 0.6});
  const Frame f = testing::RenderHeightField(
      cam, [](double, double) { return 0.01; }, testing::Rectangle(0.2, 0.2));
  const SurfaceMaps m = ComputeSurfaceMaps(f, UpTo(SurfaceStage::kShapeIndex));
  EXPECT_EQ(ShapeIndexHistogram(m).norm(), 0.0);
}

// ---------------------------------------------------------------------------------------------
// LBP (VLFeat's vl_lbp, uniform mapping).

#ifdef CB_HAVE_VLFEAT
TEST(LbpTest, MappingIsVlfeats) {
  VlLbp* lbp = vl_lbp_new(VlLbpUniform, VL_FALSE);
  ASSERT_NE(lbp, nullptr);
  EXPECT_EQ(vl_lbp_get_dimension(lbp), static_cast<vl_size>(kLbpBins));
  const std::vector<uint8_t>& ours = LbpUniformMapping();
  for (int s = 0; s < 256; ++s) EXPECT_EQ(ours[s], lbp->mapping[s]) << "pattern " << s;
  vl_lbp_delete(lbp);
}

// VLFeat with 1 px cells puts each interior pixel's pattern into its own cell (bilinear weight 1)
// and normalises the cell to a one-hot vector: its arg-max is the pixel's code.
cv::Mat VlfeatCodes(const cv::Mat& image) {
  VlLbp* lbp = vl_lbp_new(VlLbpUniform, VL_FALSE);
  const int w = image.cols, h = image.rows;
  std::vector<float> feat(static_cast<size_t>(w) * h * kLbpBins, 0.0f);
  cv::Mat copy = image.clone();
  vl_lbp_process(lbp, feat.data(), copy.ptr<float>(), w, h, 1);
  vl_lbp_delete(lbp);
  cv::Mat codes(h, w, CV_8U, cv::Scalar(255));
  for (int y = 1; y + 1 < h; ++y)
    for (int x = 1; x + 1 < w; ++x) {
      int best = -1;
      float bv = 0;
      for (int k = 0; k < kLbpBins; ++k) {
        const float v = feat[static_cast<size_t>(k) * w * h + y * w + x];
        if (v > bv) bv = v, best = k;
      }
      codes.at<uint8_t>(y, x) = static_cast<uint8_t>(best);
    }
  return codes;
}

TEST(LbpTest, CodesEqualVlfeatOnImages) {
  std::mt19937_64 rng(3);
  for (int levels : {4, 1000}) {  // 4 grey levels: many ties (strict > decides)
    SCOPED_TRACE(levels);
    cv::Mat img(37, 53, CV_32F);
    for (int y = 0; y < img.rows; ++y)
      for (int x = 0; x < img.cols; ++x) img.at<float>(y, x) = float(rng() % levels);
    const cv::Mat ours = LbpCodes(img), theirs = VlfeatCodes(img);
    int diff = 0;
    for (int y = 1; y + 1 < img.rows; ++y)
      for (int x = 1; x + 1 < img.cols; ++x) diff += ours.at<uint8_t>(y, x) != theirs.at<uint8_t>(y, x);
    EXPECT_EQ(diff, 0);
    EXPECT_EQ(ours.at<uint8_t>(0, 5), 255);  // border: no code
  }
}

#endif  // CB_HAVE_VLFEAT

TEST(LbpTest, KnownPatchesGiveKnownCodes) {
  // Neighbour offsets (dx, dy) in bit order E, SE, S, SW, W, NW, N, NE.
  const int dx[8] = {1, 1, 0, -1, -1, -1, 0, 1}, dy[8] = {0, 1, 1, 1, 0, -1, -1, -1};
  auto code = [&](unsigned bits) {
    cv::Mat p(3, 3, CV_32F, cv::Scalar(0.0f));
    for (int k = 0; k < 8; ++k)
      if (bits & (1u << k)) p.at<float>(1 + dy[k], 1 + dx[k]) = 1.0f;
    return static_cast<int>(LbpCodes(p).at<uint8_t>(1, 1));
  };
  EXPECT_EQ(code(0x00), 56);  // flat
  EXPECT_EQ(code(0xff), 56);  // flat (all brighter)
  EXPECT_EQ(code(0x01), 0);   // E only: rotation 0, one bit
  EXPECT_EQ(code(0x03), 1);   // E + SE: rotation 0, two bits
  EXPECT_EQ(code(0x40), 42);  // N only: rotation 6, one bit
  EXPECT_EQ(code(0x81), 50);  // NE + E: rotation 7, two bits (wraps)
  EXPECT_EQ(code(0x7f), 6);   // all but NE: rotation 0, seven bits
  EXPECT_EQ(code(0x11), 57);  // E + W: non-uniform
  EXPECT_EQ(code(0x05), 57);  // E + S: non-uniform
}

TEST(LbpTest, ConstantImageIsAllFlat) {
  const cv::Mat depth(60, 80, CV_32F, cv::Scalar(1.0f));
  const Eigen::VectorXd h = LbpHistogram(depth, cv::Mat(), {});
  ASSERT_EQ(h.size(), 174);
  for (int l = 0; l < 3; ++l)
    for (int k = 0; k < kLbpBins; ++k)
      EXPECT_NEAR(h[l * kLbpBins + k], k == 56 ? 1 / std::sqrt(3.0) : 0.0, 1e-12) << l << " " << k;
  EXPECT_NEAR(h.norm(), 1.0, 1e-12);
}

TEST(LbpTest, PyramidLevelsAreSmoothedAndHalved) {
  // A ramp increasing to the east: every interior pixel sees E, SE, NE brighter (0x83 ->
  // rotation 7, three bits = 51) on every level (smoothing and sub-sampling keep a ramp a ramp).
  cv::Mat depth(64, 64, CV_32F);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) depth.at<float>(y, x) = 0.01f * x;
  const Eigen::VectorXd h = LbpHistogram(depth, cv::Mat(), {});
  for (int l = 0; l < 3; ++l) EXPECT_NEAR(h[l * kLbpBins + 51], 1 / std::sqrt(3.0), 1e-12) << l;
  // Only pixels whose 3 x 3 neighbourhood is cloth count: a mask of one column gives nothing.
  cv::Mat thin(64, 64, CV_8U, cv::Scalar(0));
  thin.col(10).setTo(255);
  EXPECT_EQ(LbpHistogram(depth, thin, {}).norm(), 0.0);
  LbpOptions bad;
  bad.sigma = -1;
  EXPECT_THROW(LbpHistogram(depth, cv::Mat(), bad), Error);
}

// ---------------------------------------------------------------------------------------------
// TSD (Eq. 5.2-5.3).

// A Gaussian ridge h = A exp(-x^2 / 2 s^2), A = 20 mm, s = 8 mm, seen from 0.6 m (fx 600 px:
// 0.97 mm/px at the crest, s = 8.3 px). Its ridge is the crest line and its wrinkle contours the
// inflection lines |x| = s (perception/surface's ridge tests: within 2 px), so Eq. 5.2 gives a
// width of s = 8.3 px and Eq. 5.3 a height of A (1 - exp(-1/2)) = 7.9 mm: the bin (1, 1) of the
// ten bins on [1, 50] (bin 1 = [5.9, 10.8)), which holds contour offsets of -1.3 .. +2.5 px.
TEST(TsdTest, GaussianRidgeLandsInThePredictedBin) {
  const double a = 0.020, s = 0.008;
  const CameraModel cam = Camera(320, 240, 2 * std::atan(160.0 / 600.0) * 180 / kPi, {0, 0, 0.6});
  testing::SyntheticOptions so;
  so.z_max = 0.03;
  const Frame f = testing::RenderHeightField(cam, testing::GaussianRidge(a, s, 0),
                                             [](double, double) { return true; }, so);
  for (ContourMethod method :
       {ContourMethod::kShapeIndexBoundary, ContourMethod::kLaplacianZeroCrossing}) {
    SCOPED_TRACE(static_cast<int>(method));
    SurfaceOptions opt;
    opt.contours.method = method;
    const SurfaceMaps m = ComputeSurfaceMaps(f, opt);
    const std::vector<TsdPoint> pts = TsdPoints(m);
    ASSERT_GT(pts.size(), 250u);
    const double s_px = s / m.pixel_pitch;
    for (const TsdPoint& p : pts) {
      ASSERT_NEAR(p.width_px, s_px, 2.0) << p.u << " " << p.v;
      // The height difference is the ridge's drop over the measured width (Eq. 5.3 given Eq. 5.2).
      const double x = p.width_px * m.pixel_pitch;
      ASSERT_NEAR(p.height_mm, 1e3 * a * (1 - std::exp(-x * x / (2 * s * s))), 1.0);
    }
    const Eigen::VectorXd counts = TsdCounts(pts, {});
    ASSERT_EQ(counts.size(), 100);
    const int bin = 1 * 10 + 1;
    EXPECT_EQ(counts[bin], counts.sum()) << counts.transpose();
    EXPECT_EQ(counts.sum(), static_cast<double>(pts.size()));
    const Eigen::VectorXd hist = TsdHistogram(m, {});
    EXPECT_NEAR(hist[bin], 1.0, 1e-12);
  }
}

TEST(TsdTest, BinningAndWidthLimits) {
  std::vector<TsdPoint> pts(5);
  pts[0].width_px = 4.9;   // < 5: removed
  pts[1].width_px = 50.1;  // > 50: removed
  pts[2].width_px = 5.0, pts[2].height_mm = 0.2;    // width bin 0, height below range -> bin 0
  pts[3].width_px = 49.9, pts[3].height_mm = 80.0;  // width bin 9, height above range -> bin 9
  pts[4].width_px = 11.0, pts[4].height_mm = 6.0;   // width bin 2 ([10.8, 15.7)), height bin 1
  const Eigen::VectorXd c = TsdCounts(pts, {});
  EXPECT_EQ(c.sum(), 3);
  EXPECT_EQ(c[0], 1);
  EXPECT_EQ(c[99], 1);
  EXPECT_EQ(c[21], 1);
}

// ---------------------------------------------------------------------------------------------
// BSP descriptors (Eq. 5.4-5.6).

TEST(BspTest, LinearPatchGivesGrevilleControlPoints) {
  // A cubic B-spline reproduces a linear function exactly, with control points equal to the
  // function at the Greville abscissae (t1 + t2 + t3) / 3 of [0 0 0 0 1 2 2 2 2]: t = 0, 1/3, 1,
  // 5/3, 2, i.e. u = 10 t px on a 21 px patch.
  const double g[5] = {0, 10.0 / 3, 10, 50.0 / 3, 20};
  cv::Mat p(21, 21, CV_32F);
  for (int v = 0; v < 21; ++v)
    for (int u = 0; u < 21; ++u) p.at<float>(v, u) = 1.0f + 1e-4f * u - 2e-4f * v;  // metres
  const Eigen::VectorXf d = BspDescriptor(p);
  ASSERT_EQ(d.size(), 25);
  Eigen::VectorXd expect(25);
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) expect[5 * i + j] = 0.1 * g[j] - 0.2 * g[i];  // mm
  expect.array() -= expect.mean();
  EXPECT_LT((d.cast<double>() - expect).cwiseAbs().maxCoeff(), 2e-3) << d.transpose();
  EXPECT_NEAR(d.mean(), 0.0, 1e-4);
  EXPECT_THROW(BspDescriptor(cv::Mat(21, 20, CV_32F)), Error);
}

TEST(BspTest, OneDescriptorPerRidgePixelInside) {
  SurfaceMaps m;
  m.depth = cv::Mat(50, 60, CV_32F, cv::Scalar(1.0f));
  m.valid = cv::Mat(50, 60, CV_8U, cv::Scalar(255));
  m.ridges = cv::Mat(50, 60, CV_8U, cv::Scalar(0));
  m.ridges.at<uint8_t>(25, 30) = 255;
  m.ridges.at<uint8_t>(26, 31) = 255;
  m.ridges.at<uint8_t>(5, 30) = 255;  // patch would leave the image
  const Eigen::MatrixXf d = BspDescriptors(m, {});
  ASSERT_EQ(d.rows(), 2);
  EXPECT_LT(d.cwiseAbs().maxCoeff(), 1e-3);  // flat patches: zero after the mean
}

// ---------------------------------------------------------------------------------------------
// Codebook, Eq. 5.8 weights, LLC (Eq. 5.7, 5.9).

Eigen::MatrixXf Blobs(int per, uint64_t seed, Eigen::MatrixXf* centres) {
  *centres = Eigen::MatrixXf(4, 3);
  *centres << 0, 0, 0, 10, 0, 0, 0, 10, 0, 0, 0, 10;
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> n(0.0f, 0.3f);
  Eigen::MatrixXf x(4 * per, 3);
  for (int i = 0; i < 4 * per; ++i)
    for (int d = 0; d < 3; ++d) x(i, d) = (*centres)(i % 4, d) + n(rng);
  return x;
}

TEST(CodebookTest, KMeansFindsSeparatedClustersDeterministically) {
  Eigen::MatrixXf truth;
  const Eigen::MatrixXf x = Blobs(250, 5, &truth);
  KMeansOptions o;
  o.K = 4;
  o.max_train = 1000;
  const Codebook a = TrainCodebook(x, o), b = TrainCodebook(x, o);
  EXPECT_EQ(a.words, b.words);
  EXPECT_EQ(a.sizes, b.sizes);
  for (int t = 0; t < 4; ++t) {
    Eigen::Index j;
    const float d = (a.words.rowwise() - truth.row(t)).rowwise().norm().minCoeff(&j);
    EXPECT_LT(d, 0.1f) << t;
    EXPECT_EQ(a.sizes[j], 250);
  }
  o.max_train = 600;  // sub-sampling: sizes count the sampled descriptors
  EXPECT_EQ(TrainCodebook(x, o).sizes.sum(), 600);
  o.K = 2000;
  o.max_train = 2000;
  EXPECT_THROW(TrainCodebook(x, o), Error);
}

TEST(CodebookTest, FileRoundTripAndErrors) {
  Codebook c;
  std::mt19937_64 rng(2);
  std::normal_distribution<float> n;
  c.words.resize(256, 25);
  for (int i = 0; i < c.words.size(); ++i) c.words.data()[i] = n(rng);
  c.sizes = Eigen::VectorXd::LinSpaced(256, 1, 256);
  const std::string path = (std::filesystem::temp_directory_path() / "cb_codebook_test.txt").string();
  c.Save(path);
  const Codebook r = Codebook::Load(path);
  EXPECT_EQ(r.words, c.words);  // %.9g is exact for float
  EXPECT_EQ(r.sizes, c.sizes);
  EXPECT_EQ(r.kind, "bsp");
  {
    std::ofstream f(path);
    f << "clothbench-codebook 2\n";
  }
  try {
    Codebook::Load(path);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("version 2"), std::string::npos);
  }
  {
    std::ofstream f(path);
    f << "clothbench-codebook 1\nkind bsp\nK 2\nD 2\nsizes 1 1\n0 0\n1\n";
  }
  EXPECT_THROW(Codebook::Load(path), Error);
  EXPECT_THROW(Codebook::Load(path + ".missing"), Error);
  std::filesystem::remove(path);
}

TEST(LlcTest, WeightsFollowEq58) {
  Codebook c;
  c.words = Eigen::MatrixXf::Zero(3, 2);
  c.sizes = Eigen::Vector3d(100, 200, 300);  // mean 200
  const Eigen::VectorXd w = c.Weights(0.5e-2);
  EXPECT_NEAR(w[0], 1 / (1 + std::exp(0.5)), 1e-15);
  EXPECT_NEAR(w[1], 0.5, 1e-15);
  EXPECT_NEAR(w[2], 1 / (1 + std::exp(-0.5)), 1e-15);
}

// Eq. 5.7's locality term weights the distances by omega (Eq. 5.8): of two codewords at the same
// distance, the one of the smaller cluster is retrieved first.
TEST(LlcTest, SmallClustersArePreferred) {
  Codebook c;
  c.words = Eigen::MatrixXf::Zero(3, 2);
  c.words << 1, 0, -1, 0, 0, 5;
  c.sizes = Eigen::Vector3d(900, 100, 500);
  LlcOptions o;
  o.k = 1;
  const Eigen::VectorXd code = LlcCode(Eigen::Vector2f(0, 0), c, c.Weights(o.sigma), o);
  EXPECT_EQ(code[1], 1.0);
  c.sizes = Eigen::Vector3d(100, 900, 500);
  EXPECT_EQ(LlcCode(Eigen::Vector2f(0, 0), c, c.Weights(o.sigma), o)[0], 1.0);
}

Codebook RandomCodebook(int k, int d, uint64_t seed) {
  Codebook c;
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> n;
  c.words.resize(k, d);
  for (int i = 0; i < c.words.size(); ++i) c.words.data()[i] = n(rng);
  c.sizes.resize(k);
  for (int j = 0; j < k; ++j) c.sizes[j] = 50 + double(rng() % 400);
  return c;
}

TEST(LlcTest, CodesSumToOneOnKCodewordsAndReconstructCodewords) {
  const Codebook c = RandomCodebook(256, 25, 4);
  const LlcOptions o;
  const Eigen::VectorXd w = c.Weights(o.sigma);
  std::mt19937_64 rng(9);
  std::normal_distribution<float> n;
  for (int t = 0; t < 50; ++t) {
    Eigen::VectorXf x(25);
    for (int i = 0; i < 25; ++i) x[i] = n(rng);
    const Eigen::VectorXd code = LlcCode(x, c, w, o);
    EXPECT_NEAR(code.sum(), 1.0, 1e-12);
    EXPECT_EQ((code.array() != 0).count(), 5);
  }
  // A descriptor that IS a codeword is coded by it alone and reconstructed exactly.
  for (int j : {0, 17, 255}) {
    const Eigen::VectorXf x = c.words.row(j).transpose();
    const Eigen::VectorXd code = LlcCode(x, c, w, o);
    EXPECT_EQ(code[j], 1.0);
    EXPECT_EQ(code.sum(), 1.0);
    const Eigen::VectorXf rec = (code.transpose().cast<float>() * c.words).transpose();
    EXPECT_EQ((rec - x).norm(), 0.0f);
  }
  // A point on the segment between two nearby codewords (0.5 apart) is reconstructed up to the
  // bias of the beta tr(C) conditioning, which the three far neighbours (~7 away) dominate.
  Codebook two = RandomCodebook(256, 25, 6);
  two.words.row(1) = two.words.row(0) + 0.1f * Eigen::RowVectorXf::Ones(25);
  const Eigen::VectorXf mid = (0.3f * two.words.row(0) + 0.7f * two.words.row(1)).transpose();
  const Eigen::VectorXd cm = LlcCode(mid, two, two.Weights(o.sigma), o);
  const Eigen::VectorXf rec = (cm.transpose().cast<float>() * two.words).transpose();
  EXPECT_LT((rec - mid).norm(), 0.02);
  EXPECT_NEAR(cm[0], 0.3, 0.03);
  EXPECT_NEAR(cm[1], 0.7, 0.03);
}

TEST(LlcTest, SumPoolingIsTheNormalisedSumOfCodes) {
  const Codebook c = RandomCodebook(256, 25, 4);
  const LlcOptions o;
  std::mt19937_64 rng(1);
  std::normal_distribution<float> n;
  Eigen::MatrixXf x(30, 25);
  for (int i = 0; i < x.size(); ++i) x.data()[i] = n(rng);
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(256);
  for (int i = 0; i < 30; ++i) sum += LlcCode(x.row(i).transpose(), c, c.Weights(o.sigma), o);
  const Eigen::VectorXd pooled = LlcSumPool(x, c, o);
  EXPECT_LT((pooled - sum / sum.norm()).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_EQ(LlcSumPool(Eigen::MatrixXf(0, 25), c, o).norm(), 0.0);
  EXPECT_THROW(LlcSumPool(Eigen::MatrixXf::Zero(2, 24), c, o), Error);
}

// ---------------------------------------------------------------------------------------------
// Fusion.

TEST(FusionTest, LstbLayoutAndBlocks) {
  const FeatureLayout l = FeatureLayout::Lstb();
  EXPECT_EQ(l.Dimension(), 539);
  EXPECT_EQ(l.ToString(), "lbp:174,si:9,tsd:100,bsp:256");
  EXPECT_TRUE(FeatureLayout::Parse(l.ToString()) == l);
  EXPECT_THROW(FeatureLayout::Parse("lbp:174,si"), Error);
  EXPECT_THROW(FeatureLayout::Parse("lbp:x"), Error);
}

TEST(FusionTest, RidgedClothGivesFiniteNormalisedBlocks) {
  const double fx = 500, w = 240, h = 200;
  const CameraModel cam = Camera(w, h, 2 * std::atan(w / 2 / fx) * 180 / kPi, {0, 0, 1.0});
  const auto r1 = testing::GaussianRidge(0.020, 0.024, kPi / 2, -0.06);
  const auto r2 = testing::GaussianRidge(0.015, 0.018, 0.3, 0.06, 0.02, 0.0);
  const Frame f = testing::RenderHeightField(
      cam, [&](double x, double y) { return r1(x, y) + r2(x, y); }, testing::Rectangle(0.36, 0.30));
  const SurfaceMaps maps = ComputeSurfaceMaps(f, {});
  const Eigen::MatrixXf desc = BspDescriptors(maps, {});
  ASSERT_GT(desc.rows(), 256);
  KMeansOptions ko;
  const Codebook cb = TrainCodebook(desc, ko);
  const FeatureVector v = ComputeFeatures(f, cb);
  ASSERT_EQ(v.values.size(), 539);
  EXPECT_TRUE(v.values.allFinite());
  EXPECT_EQ(v.bsp_descriptors, desc.rows());
  for (const char* b : {"lbp", "si", "tsd", "bsp"}) EXPECT_NEAR(v.Block(b).norm(), 1.0, 1e-9) << b;
  EXPECT_EQ(v.Block("si"), ShapeIndexHistogram(maps));
  EXPECT_THROW(v.Block("finddd"), Error);
  // No cloth: all zero; a codebook of the wrong shape: an error.
  Frame empty = f;
  empty.mask = cv::Mat::zeros(f.mask.size(), CV_8U);
  empty.mask.at<uint8_t>(0, 0) = 255;
  EXPECT_EQ(ComputeFeatures(empty, cb).values.norm(), 0.0);
  Codebook small = cb;
  small.words = cb.words.topRows(10);
  small.sizes = cb.sizes.head(10);
  EXPECT_THROW(ComputeFeatures(f, small), Error);
}

// ---------------------------------------------------------------------------------------------
// FINDDD + bag of features (thesis 5.4.2 baseline).

// Surface maps of a plane with constant slopes (h_x, h_y) on a w x h grid, `hole` px invalid.
SurfaceMaps PlaneMaps(int w, int h, float hx, float hy) {
  SurfaceMaps m;
  m.valid = cv::Mat(h, w, CV_8U, cv::Scalar(255));
  m.fx = cv::Mat(h, w, CV_32F, cv::Scalar(hx));
  m.fy = cv::Mat(h, w, CV_32F, cv::Scalar(hy));
  return m;
}

TEST(FindddTest, BinsAndVotes) {
  const auto& d = FindddBinDirections();
  for (int b = 0; b < 13; ++b) EXPECT_NEAR(d.row(b).norm(), 1.0, 1e-15);
  EXPECT_EQ(d(0, 2), 1.0);
  const Eigen::Matrix<double, 13, 1> v = FindddVotes(Eigen::Vector3d(0, 0, 1));
  EXPECT_NEAR(v.sum(), 1.0, 1e-15);
  // The pole: weight 1 on itself, 1 - 30/45 on each of the four 30-degree bins, 0 at 60 degrees.
  EXPECT_NEAR(v[0], 1 / (1 + 4.0 / 3), 1e-12);
  for (int b = 1; b <= 4; ++b) EXPECT_NEAR(v[b], (1.0 / 3) / (1 + 4.0 / 3), 1e-12);
  for (int b = 5; b < 13; ++b) EXPECT_EQ(v[b], 0.0);
  // A normal far from every bin (horizontal) goes to its nearest bin alone.
  const Eigen::Matrix<double, 13, 1> h = FindddVotes(Eigen::Vector3d(1, 0, 0));
  EXPECT_EQ(h.sum(), 1.0);
  EXPECT_EQ(h[5], 1.0);  // the 60-degree bin at azimuth 0
}

TEST(FindddTest, PlaneGivesTheVotesOfItsNormalInEveryCell) {
  const float hx = 0.3f, hy = -0.2f;
  const SurfaceMaps m = PlaneMaps(100, 100, hx, hy);
  const Eigen::MatrixXf d = FindddDescriptors(m, {});
  ASSERT_EQ(d.rows(), 9);  // grid 0, 21, 42 in both directions (43 px regions, step 21)
  ASSERT_EQ(d.cols(), 16 * 13);
  const Eigen::Matrix<double, 13, 1> v = FindddVotes(Eigen::Vector3d(-hx, -hy, 1).normalized());
  for (int i = 0; i < d.rows(); ++i) {
    EXPECT_NEAR(d.row(i).norm(), 1.0, 1e-6);
    for (int c = 0; c < 16; ++c) {
      // Cells of 10 or 11 px sides differ in pixel count: compare the shape of each cell.
      const Eigen::VectorXd cell = d.row(i).segment(13 * c, 13).transpose().cast<double>();
      EXPECT_LT((cell / cell.sum() - v).cwiseAbs().maxCoeff(), 1e-6) << i << " " << c;
    }
  }
  // An invalid pixel removes every region containing it.
  SurfaceMaps holed = m;
  holed.valid.at<uint8_t>(50, 50) = 0;  // inside regions at 21 and 42 in both axes
  EXPECT_EQ(FindddDescriptors(holed, {}).rows(), 9 - 4);
}

TEST(FindddTest, BagOfFeaturesCountsNearestWords) {
  Codebook c;
  c.words = Eigen::MatrixXf::Zero(3, 2);
  c.words << 0, 0, 1, 0, 0, 1;
  c.sizes = Eigen::Vector3d(1, 1, 1);
  Eigen::MatrixXf x(4, 2);
  x << 0.1f, 0, 0, -0.2f, 0.1f, 0.9f, 0.6f, 0.1f;
  const Eigen::VectorXd h = BagOfFeatures(x, c);
  EXPECT_NEAR(h[0], 2 / std::sqrt(6.0), 1e-12);
  EXPECT_NEAR(h[1], 1 / std::sqrt(6.0), 1e-12);
  EXPECT_NEAR(h[2], 1 / std::sqrt(6.0), 1e-12);
  EXPECT_THROW(BagOfFeatures(Eigen::MatrixXf::Zero(1, 3), c), Error);
}

}  // namespace
}  // namespace cb::perception::recognition
