// The C3D-style matcher (perception/stereo/matcher.h) on synthetic pairs whose disparity is
// known by construction: left = T, right(x', y') = T(x' + dx, y' + dy) for a random texture T.
#include "perception/stereo/matcher.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <random>
#include <vector>

#include "cell/error.h"
#include "perception/stereo/npy.h"

namespace cb::perception::stereo {
namespace {

// Smooth random texture in 0-255 (uniform noise blurred with sigma 1.5 px, then stretched).
cv::Mat Texture(int w, int h, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 255.0f);
  cv::Mat t(h, w, CV_32F);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) t.at<float>(y, x) = u(rng);
  cv::GaussianBlur(t, t, cv::Size(0, 0), 1.5);
  cv::normalize(t, t, 0, 255, cv::NORM_MINMAX);
  return t;
}

// right(x', y') = T(map_x(x', y'), map_y(x', y')), bilinear.
cv::Mat Warp(const cv::Mat& t, const std::function<cv::Point2f(int, int)>& from) {
  cv::Mat mx(t.size(), CV_32F), my(t.size(), CV_32F);
  for (int y = 0; y < t.rows; ++y)
    for (int x = 0; x < t.cols; ++x) {
      const cv::Point2f p = from(x, y);
      mx.at<float>(y, x) = p.x;
      my.at<float>(y, x) = p.y;
    }
  cv::Mat out;
  cv::remap(t, out, mx, my, cv::INTER_LINEAR, cv::BORDER_REFLECT);
  return out;
}

struct Errors {
  int valid = 0, total = 0;
  double mean_abs = 0, max_abs = 0;
  double p99 = 0;  ///< 99th percentile of the error over valid pixels
};

// Errors of (dx, dy) against the truth over the interior box [x0, x1) x [y0, y1).
Errors Measure(const StereoResult& r, int x0, int y0, int x1, int y1,
               const std::function<cv::Point2f(int, int)>& truth) {
  Errors e;
  std::vector<double> all;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      ++e.total;
      if (!r.valid.at<uchar>(y, x)) continue;
      ++e.valid;
      const cv::Point2f t = truth(x, y);
      const double err = std::max(std::abs(r.dx.at<float>(y, x) - t.x),
                                  std::abs(r.dy.at<float>(y, x) - t.y));
      e.mean_abs += err;
      e.max_abs = std::max(e.max_abs, err);
      all.push_back(err);
    }
  if (e.valid) e.mean_abs /= e.valid;
  if (!all.empty()) {
    std::nth_element(all.begin(), all.begin() + all.size() * 99 / 100, all.end());
    e.p99 = all[all.size() * 99 / 100];
  }
  return e;
}

StereoOptions Range(int min_dx, int max_dx, int max_dy = 0) {
  StereoOptions o;
  o.min_dx = min_dx;
  o.max_dx = max_dx;
  o.max_dy = max_dy;
  return o;
}

TEST(StereoMatcherTest, RecoversIntegerShift) {
  const cv::Mat t = Texture(200, 150, 1);
  const cv::Mat right = Warp(t, [](int x, int y) { return cv::Point2f(x + 7.0f, y); });
  const StereoResult r = MatchStereo(t, right, Range(0, 31));
  const Errors e = Measure(r, 20, 10, 190, 140, [](int, int) { return cv::Point2f(7, 0); });
  EXPECT_GT(e.valid, 0.98 * e.total);
  // not exactly 0: the finer levels correlate a right image warped by the coarser estimate,
  // exact only where that estimate is constant over the window (docs/stereo.md)
  EXPECT_LT(e.mean_abs, 0.06);
  EXPECT_LT(e.p99, 0.2);
  EXPECT_LT(e.max_abs, 0.3);
  EXPECT_GE(r.levels, 1);
}

TEST(StereoMatcherTest, RecoversSubPixelShift) {
  // parabola fits on NCC are biased towards integers ("pixel locking"): allow 0.15 px mean
  const cv::Mat t = Texture(200, 150, 2);
  for (float d : {5.25f, 5.5f, 12.75f}) {
    const cv::Mat right = Warp(t, [d](int x, int y) { return cv::Point2f(x + d, y); });
    const StereoResult r = MatchStereo(t, right, Range(0, 31));
    const Errors e = Measure(r, 20, 10, 190, 140, [d](int, int) { return cv::Point2f(d, 0); });
    EXPECT_GT(e.valid, 0.95 * e.total) << d;
    EXPECT_LT(e.mean_abs, 0.15) << d;
    EXPECT_LT(e.p99, 0.5) << d;
  }
}

TEST(StereoMatcherTest, RecoversVerticalShiftOfAnUnrectifiedPair) {
  const cv::Mat t = Texture(200, 150, 3);
  const cv::Mat right = Warp(t, [](int x, int y) { return cv::Point2f(x + 9.0f, y + 2.5f); });
  const StereoResult r = MatchStereo(t, right, Range(0, 31, 4));
  const Errors e = Measure(r, 20, 10, 190, 140, [](int, int) { return cv::Point2f(9, 2.5f); });
  EXPECT_GT(e.valid, 0.95 * e.total);
  EXPECT_LT(e.mean_abs, 0.15);
  // with no vertical search the same pair cannot be matched correctly
  const StereoResult flat = MatchStereo(t, right, Range(0, 31, 0));
  const Errors f = Measure(flat, 20, 10, 190, 140, [](int, int) { return cv::Point2f(9, 2.5f); });
  EXPECT_TRUE(f.valid < 0.5 * f.total || f.mean_abs > 1.0);
}

TEST(StereoMatcherTest, FollowsASlantedPlane) {
  // d(x) = 4 + 0.06 x: the left pixel x matches x' = x - d(x), so right(x') = T((x' + 4) / 0.94)
  const double a = 4.0, b = 0.06;
  const cv::Mat t = Texture(240, 120, 4);
  const cv::Mat right = Warp(t, [&](int x, int y) {
    return cv::Point2f(static_cast<float>((x + a) / (1 - b)), static_cast<float>(y));
  });
  const StereoResult r = MatchStereo(t, right, Range(0, 31));
  const Errors e = Measure(r, 20, 10, 220, 110, [&](int x, int) {
    return cv::Point2f(static_cast<float>(a + b * x), 0);
  });
  EXPECT_GT(e.valid, 0.9 * e.total);
  EXPECT_LT(e.mean_abs, 0.2);
}

TEST(StereoMatcherTest, FlagsTexturelessRegionsInsteadOfGuessing) {
  // left half textured, right half a constant grey in both images
  //   +---------+---------+
  //   | texture |  flat   |
  //   +---------+---------+
  cv::Mat t = Texture(200, 100, 5);
  t(cv::Rect(100, 0, 100, 100)).setTo(128);
  const cv::Mat right = Warp(t, [](int x, int y) { return cv::Point2f(x + 6.0f, y); });
  const StereoResult r = MatchStereo(t, right, Range(0, 15));
  int flagged = 0, total = 0;
  for (int y = 0; y < 100; ++y)
    for (int x = 120; x < 200; ++x) {
      ++total;
      if (!r.valid.at<uchar>(y, x) &&
          r.reason.at<uchar>(y, x) == static_cast<uchar>(Invalid::kTextureless)) {
        ++flagged;
      }
      EXPECT_TRUE(std::isnan(r.dx.at<float>(y, x)) || r.valid.at<uchar>(y, x));
    }
  EXPECT_EQ(flagged, total);
  const Errors e = Measure(r, 20, 10, 90, 90, [](int, int) { return cv::Point2f(6, 0); });
  EXPECT_GT(e.valid, 0.95 * e.total);
  EXPECT_LT(e.p99, 0.2);
  // a constant pair: nothing valid at all
  const cv::Mat grey(80, 80, CV_8U, cv::Scalar(90));
  EXPECT_EQ(cv::countNonZero(MatchStereo(grey, grey, Range(0, 15)).valid), 0);
}

// A foreground square at disparity 12 over a background at disparity 4. The background strip
// of width 12 - 4 = 8 px just left of the square in the left image is hidden in the right one.
//        left image                 right image
//   +-------------------+      +-------------------+
//   |  bg    [occ][ FG ]|      |  bg [ FG ]        |
//   +-------------------+      +-------------------+
struct OcclusionScene {
  cv::Mat left, right;
  int sx0 = 100, sx1 = 160, sy0 = 30, sy1 = 110;
};
OcclusionScene MakeOcclusion() {
  OcclusionScene s;
  const cv::Mat bg = Texture(260, 140, 6), fg = Texture(260, 140, 7);
  s.left = bg.clone();
  fg(cv::Rect(s.sx0, s.sy0, s.sx1 - s.sx0, s.sy1 - s.sy0))
      .copyTo(s.left(cv::Rect(s.sx0, s.sy0, s.sx1 - s.sx0, s.sy1 - s.sy0)));
  s.right.create(bg.size(), CV_32F);
  for (int y = 0; y < bg.rows; ++y)
    for (int x = 0; x < bg.cols; ++x) {
      const int xf = x + 12;
      const bool in_fg = y >= s.sy0 && y < s.sy1 && xf >= s.sx0 && xf < s.sx1;
      s.right.at<float>(y, x) = in_fg ? fg.at<float>(y, xf) : bg.at<float>(y, std::min(x + 4, 259));
    }
  return s;
}

TEST(StereoMatcherTest, LeftRightCheckRemovesTheOccludedStrip) {
  const OcclusionScene s = MakeOcclusion();
  StereoOptions o = Range(0, 31);
  o.speckle_size = 0;  // only the left-right check
  auto wrong_in_strip = [&](const StereoResult& r) {
    int wrong = 0, total = 0;
    for (int y = s.sy0 + 5; y < s.sy1 - 5; ++y)
      // the occluded strip [sx0 - 8, sx0) less 1 px at its left and 3 px at the square: a
      // window there sees the square's texture, matches it and passes the check (foreground
      // fattening of window matchers, docs/stereo.md)
      for (int x = s.sx0 - 7; x < s.sx0 - 3; ++x) {
        ++total;
        if (r.valid.at<uchar>(y, x) && std::abs(r.dx.at<float>(y, x) - 4.0f) > 1.0f) ++wrong;
      }
    return static_cast<double>(wrong) / total;
  };
  const StereoResult checked = MatchStereo(s.left, s.right, o);
  o.lr_tolerance = -1;
  const StereoResult unchecked = MatchStereo(s.left, s.right, o);
  const double before = wrong_in_strip(unchecked), after = wrong_in_strip(checked);
  EXPECT_GT(before, 0.2);           // the occluded pixels get some wrong match...
  EXPECT_LT(after, 0.25 * before);  // ...which the check mostly removes
  std::printf("occluded strip: wrong %.3f unchecked, %.3f checked\n", before, after);
  int inconsistent = 0;
  for (int y = s.sy0 + 5; y < s.sy1 - 5; ++y)
    for (int x = s.sx0 - 7; x < s.sx0 - 3; ++x)
      inconsistent += checked.reason.at<uchar>(y, x) == static_cast<uchar>(Invalid::kInconsistent);
  EXPECT_GT(inconsistent, 0);
  // away from the edges both surfaces are matched correctly
  const Errors fg = Measure(checked, s.sx0 + 8, s.sy0 + 8, s.sx1 - 8, s.sy1 - 8,
                            [](int, int) { return cv::Point2f(12, 0); });
  EXPECT_GT(fg.valid, 0.95 * fg.total);
  EXPECT_LT(fg.p99, 0.2);
  const Errors bg = Measure(checked, 20, 5, 80, 25, [](int, int) { return cv::Point2f(4, 0); });
  EXPECT_GT(bg.valid, 0.95 * bg.total);
  EXPECT_LT(bg.p99, 0.2);
}

TEST(StereoMatcherTest, IsDeterministic) {
  const OcclusionScene s = MakeOcclusion();
  const StereoResult a = MatchStereo(s.left, s.right, Range(0, 31));
  const StereoResult b = MatchStereo(s.left, s.right, Range(0, 31));
  ASSERT_EQ(a.dx.size(), b.dx.size());
  EXPECT_EQ(std::memcmp(a.dx.data, b.dx.data, a.dx.total() * sizeof(float)), 0);
  EXPECT_EQ(std::memcmp(a.score.data, b.score.data, a.score.total() * sizeof(float)), 0);
  EXPECT_EQ(cv::countNonZero(a.reason != b.reason), 0);
}

TEST(StereoMatcherTest, BadInputNamesTheProblem) {
  const cv::Mat a(40, 50, CV_8U, cv::Scalar(1)), b(40, 60, CV_8U, cv::Scalar(1));
  auto message = [](auto&& f) {
    try {
      f();
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message([&] { MatchStereo(a, b); }),
            "stereo: the left image is 50x40 but the right image is 60x40");
  EXPECT_EQ(message([&] { MatchStereo(cv::Mat(), a); }), "stereo: the left image is empty");
  EXPECT_EQ(message([&] { MatchStereo(a, cv::Mat()); }), "stereo: the right image is empty");
  StereoOptions o;
  o.min_dx = 10;
  o.max_dx = 5;
  EXPECT_EQ(message([&] { MatchStereo(a, a, o); }),
            "stereo: invalid options: min_dx must be <= max_dx");
  cv::Mat nan(40, 50, CV_32F, cv::Scalar(std::nanf("")));
  EXPECT_EQ(message([&] { MatchStereo(nan, nan); }),
            "stereo: the left image holds NaN or infinite values");
  EXPECT_EQ(message([] { ReadStereoImage("/nonexistent/left.png"); }),
            "stereo: cannot read image '/nonexistent/left.png'");
  // a file that exists but is no image
  const std::string junk = (std::filesystem::temp_directory_path() / "cb_stereo_junk.png").string();
  { FILE* f = std::fopen(junk.c_str(), "w"); std::fputs("not a png", f); std::fclose(f); }
  EXPECT_EQ(message([&] { ReadStereoImage(junk); }), "stereo: cannot read image '" + junk + "'");
}


// Middlebury 2014 Motorcycle (quarter size) from Debian python3-skimage, against its ground
// truth: where ours answers it must be right to 2 px almost everywhere (the evaluation,
// benchmarks/stereo/stereo_eval, reports every figure; docs/stereo.md).
TEST(StereoMatcherTest, MatchesMiddleburyMotorcycle) {
  const std::string dir = "/usr/lib/python3/dist-packages/skimage/data/";
  if (!std::filesystem::exists(dir + "motorcycle_disp.npz")) {
    GTEST_SKIP() << dir << "motorcycle_* is absent (Debian python3-skimage; scripts/setup.sh)";
  }
  const cv::Mat truth = ReadNpz(dir + "motorcycle_disp.npz");
  StereoOptions o = Range(0, 63);
  const StereoResult r = MatchStereo(ReadStereoImage(dir + "motorcycle_left.png"),
                                     ReadStereoImage(dir + "motorcycle_right.png"), o);
  ASSERT_EQ(r.dx.size(), truth.size());
  long known = 0, answered = 0, bad2 = 0;
  for (int y = 0; y < truth.rows; ++y)
    for (int x = 0; x < truth.cols; ++x) {
      const float t = truth.at<float>(y, x), d = r.dx.at<float>(y, x);
      if (!std::isfinite(t)) continue;
      ++known;
      if (std::isnan(d)) continue;
      ++answered;
      bad2 += std::abs(d - t) > 2.0f;
    }
  EXPECT_GT(static_cast<double>(answered) / known, 0.7);
  EXPECT_LT(static_cast<double>(bad2) / answered, 0.10);
}

}  // namespace
}  // namespace cb::perception::stereo
