// The Xtion-class sensor model (sim/sensors/xtion.h, docs/sensors.md) against analytic planes:
// the axial spread follows Nguyen et al. 2012 including the angle term, without bias; depths
// come in the Khoshelham and Elberink 2012 quantisation steps; data go missing at grazing
// incidence, at depth steps (with the projector's shadow) and outside the range; the noise is a
// deterministic function of the seed and the capture index.

#include "sim/sensors/xtion.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <set>
#include <vector>

#include "cell/error.h"

namespace cb::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

// 640 x 480, fx 570.3, 1 m over the table
CameraModel Cam() { return XtionCamera(CameraModel::DefaultOverhead().world_T_camera); }

// A plane through (0, 0, z0) (camera frame) tilted by `tilt` about the camera x axis: normal
// (0, sin tilt, -cos tilt). Fills the true z-depth and the incidence angle of every pixel.
struct Plane {
  double z0, tilt;
  Eigen::Vector3d Normal() const { return {0, std::sin(tilt), -std::cos(tilt)}; }
  double DepthAt(const CameraModel& c, int u, int v) const {
    const Eigen::Vector3d r((u - c.cx) / c.fx, (v - c.cy) / c.fy, 1.0);
    return Normal().dot(Eigen::Vector3d(0, 0, z0)) / Normal().dot(r);
  }
  double IncidenceAt(const CameraModel& c, int u, int v) const {
    const Eigen::Vector3d r((u - c.cx) / c.fx, (v - c.cy) / c.fy, 1.0);
    return std::acos(std::abs(Normal().dot(r)) / r.norm());
  }
  cv::Mat Depth(const CameraModel& c) const {
    cv::Mat d(c.height, c.width, CV_32F);
    for (int v = 0; v < c.height; ++v)
      for (int u = 0; u < c.width; ++u) d.at<float>(v, u) = static_cast<float>(DepthAt(c, u, v));
    return d;
  }
};

// Nguyen, Izadi and Lovell 2012, written out here (not the model's own function), and the
// Khoshelham and Elberink 2012 step z^2 / (8 f b) with b = 0.075 m.
double NguyenSigma(double z, double theta) {
  const double g = theta / (kPi / 2 - theta);
  return 0.0012 + 0.0019 * (z - 0.4) * (z - 0.4) + 0.0001 / std::sqrt(z) * g * g;
}
double KinectStep(double z, double fx) { return z * z * 0.125 / (fx * 0.075); }

struct Residuals {
  int n = 0;
  double mean_normalised = 0, std_normalised = 0;  // residual / expected sigma
  double std_metres = 0;                           // raw residual [m]
};

// Residuals of the measured depth to the true plane over the central `half` px square.
Residuals Measure(const cv::Mat& noisy, const Plane& p, const CameraModel& c, int half,
                  bool with_quantisation) {
  std::vector<double> r, q;
  for (int v = c.height / 2 - half; v < c.height / 2 + half; ++v)
    for (int u = c.width / 2 - half; u < c.width / 2 + half; ++u) {
      const float z = noisy.at<float>(v, u);
      if (!std::isfinite(z)) continue;
      const double zt = p.DepthAt(c, u, v);
      double s = NguyenSigma(zt, p.IncidenceAt(c, u, v));
      if (with_quantisation) {
        const double step = KinectStep(zt, c.fx);
        s = std::sqrt(s * s + step * step / 12);
      }
      r.push_back(z - zt);
      q.push_back((z - zt) / s);
    }
  Residuals out;
  out.n = static_cast<int>(r.size());
  auto mean = [](const std::vector<double>& x) {
    double s = 0;
    for (double v : x) s += v;
    return s / x.size();
  };
  auto sd = [](const std::vector<double>& x, double m) {
    double s = 0;
    for (double v : x) s += (v - m) * (v - m);
    return std::sqrt(s / (x.size() - 1));
  };
  out.mean_normalised = mean(q);
  out.std_normalised = sd(q, out.mean_normalised);
  out.std_metres = sd(r, mean(r));
  return out;
}

// Axial noise alone: residual / sigma_z(z, theta) is standard normal. With n samples the
// sample std has a standard error of 1 / sqrt(2n) and the mean one of 1 / sqrt(n); 5 standard
// errors leave a 1-in-10^6 chance of a false failure per check. At 0.6 m the angle term at 60
// deg is a third of sigma_z: dropping it, or the quadratic term, fails by far more.
TEST(XtionNoise, AxialSpreadFollowsNguyenWithoutBias) {
  const CameraModel c = Cam();
  XtionOptions o;
  o.quantise = false;
  o.lateral = false;
  for (double z0 : {0.6, 1.0, 1.5})
    for (double tilt_deg : {0.0, 30.0, 60.0}) {
      const Plane p{z0, tilt_deg * kPi / 180};
      const cv::Mat noisy = ApplyXtionNoise(p.Depth(c), c, o, 7, 0);
      const Residuals r = Measure(noisy, p, c, 60, false);
      SCOPED_TRACE("z0 " + std::to_string(z0) + " tilt " + std::to_string(tilt_deg));
      ASSERT_GT(r.n, 14000);  // 120 x 120 px minus nothing: no dropout at <= 60 deg, no edge
      const double tol_sd = 5.0 / std::sqrt(2.0 * r.n), tol_mean = 5.0 / std::sqrt(r.n);
      EXPECT_NEAR(r.std_normalised, 1.0, tol_sd);
      EXPECT_NEAR(r.mean_normalised, 0.0, tol_mean);
      // and the raw spread near the centre is the formula's (within the spread of theta, z)
      const double s_centre = NguyenSigma(z0, tilt_deg * kPi / 180);
      EXPECT_NEAR(r.std_metres / s_centre, 1.0, 0.15);
    }
}

// With quantisation on, the spread adds the uniform rounding error (step^2 / 12, Sheppard's
// correction; accurate while the step is below about 2 sigma, true here up to 1.5 m).
TEST(XtionNoise, QuantisedSpreadAddsTheRoundingError) {
  const CameraModel c = Cam();
  XtionOptions o;
  o.lateral = false;
  for (double z0 : {0.6, 1.0, 1.5}) {
    const Plane p{z0, 0.0};
    const Residuals r = Measure(ApplyXtionNoise(p.Depth(c), c, o, 3, 0), p, c, 60, true);
    SCOPED_TRACE("z0 " + std::to_string(z0));
    EXPECT_NEAR(r.std_normalised, 1.0, 0.05);  // Sheppard's approximation: a few % at 1.5 m
    EXPECT_NEAR(r.mean_normalised, 0.0, 5.0 / std::sqrt(r.n));
  }
}

// Without random noise, the depths on a slightly tilted plane take only the values f b / (k/8):
// neighbouring levels differ by z^2 / (8 f b) (1.05 mm at 0.6 m, 2.92 mm at 1 m, 6.6 mm at 1.5 m).
TEST(XtionNoise, QuantisationStepsHaveThePredictedSize) {
  const CameraModel c = Cam();
  XtionOptions o;
  o.axial = false;
  o.lateral = false;
  const double fb = c.fx * o.baseline;
  for (double z0 : {0.6, 1.0, 1.5}) {
    const Plane p{z0, 20 * kPi / 180};
    const cv::Mat d = ApplyXtionNoise(p.Depth(c), c, o, 1, 0);
    std::set<float> levels;
    for (int v = 200; v < 280; ++v)
      for (int u = 300; u < 340; ++u)
        if (std::isfinite(d.at<float>(v, u))) levels.insert(d.at<float>(v, u));
    ASSERT_GE(levels.size(), 3u);
    const std::vector<float> l(levels.begin(), levels.end());
    for (size_t k = 1; k < l.size(); ++k) {
      const double mid = 0.5 * (l[k] + l[k - 1]);
      const double predicted = KinectStep(mid, c.fx);
      EXPECT_NEAR((l[k] - l[k - 1]) / predicted, 1.0, 0.02) << "z0 " << z0 << " level " << k;
      // every level is f b / d for a d on the 1/8 px grid
      const double disparity = fb / l[k] / o.disparity_step;
      EXPECT_NEAR(disparity, std::round(disparity), 1e-3);
    }
  }
}

TEST(XtionNoise, GrazingIncidenceLosesData) {
  const CameraModel c = Cam();
  const XtionOptions o;
  // 80 deg at the centre: every pixel of the central band is beyond 75 deg
  const cv::Mat d80 = ApplyXtionNoise(Plane{1.0, 80 * kPi / 180}.Depth(c), c, o, 1, 0);
  const cv::Mat d60 = ApplyXtionNoise(Plane{1.0, 60 * kPi / 180}.Depth(c), c, o, 1, 0);
  int valid80 = 0, valid60 = 0, n = 0;
  for (int v = 230; v < 250; ++v)
    for (int u = 280; u < 360; ++u, ++n) {
      valid80 += std::isfinite(d80.at<float>(v, u));
      valid60 += std::isfinite(d60.at<float>(v, u));
    }
  EXPECT_EQ(valid80, 0);
  EXPECT_EQ(valid60, n);
  // the model's normals give the plane's true incidence (to a few tenths of a degree)
  const cv::Mat th = IncidenceAngles(Plane{1.0, 60 * kPi / 180}.Depth(c), c, o.edge_jump);
  EXPECT_NEAR(th.at<float>(240, 320), 60 * kPi / 180, 0.005);
  const Plane p60{1.0, 60 * kPi / 180};
  EXPECT_NEAR(th.at<float>(100, 500), p60.IncidenceAt(c, 500, 100), 0.005);
}

// A box top 10 cm above a table at 1 m: a missing band along its outline, and left of it the
// projector's shadow f b (1/0.9 - 1/1.0) = 4.75 -> 5 px wide.
TEST(XtionNoise, DepthStepLosesDataWithTheProjectorShadow) {
  const CameraModel c = Cam();
  XtionOptions o;
  o.lateral = false;  // a straight edge, so the band's width can be counted exactly
  cv::Mat d(c.height, c.width, CV_32F, cv::Scalar(1.0f));
  d(cv::Rect(300, 200, 100, 80)).setTo(0.9f);
  const cv::Mat n = ApplyXtionNoise(d, c, o, 1, 0);
  const int row = 240;
  // left edge of the box at u = 300: far pixels 295..299 shadowed, 299 and 300 in the band
  for (int u = 295; u <= 300; ++u) EXPECT_FALSE(std::isfinite(n.at<float>(row, u))) << u;
  EXPECT_TRUE(std::isfinite(n.at<float>(row, 294)));
  EXPECT_TRUE(std::isfinite(n.at<float>(row, 301)));
  // right edge at u = 399/400: only the band (the shadow falls under the box's left side)
  EXPECT_FALSE(std::isfinite(n.at<float>(row, 399)));
  EXPECT_FALSE(std::isfinite(n.at<float>(row, 400)));
  EXPECT_TRUE(std::isfinite(n.at<float>(row, 398)));
  EXPECT_TRUE(std::isfinite(n.at<float>(row, 401)));
  // with lateral noise the outline wobbles: some pixels beside the straight band go missing
  const cv::Mat w = ApplyXtionNoise(d, c, XtionOptions{}, 1, 0);
  int extra = 0;
  for (int v = 210; v < 270; ++v) extra += !std::isfinite(w.at<float>(v, 401));
  EXPECT_GT(extra, 0);
}

TEST(XtionNoise, OutOfRangeIsMissing) {
  const CameraModel c = Cam();
  const XtionOptions o;
  const cv::Mat near = ApplyXtionNoise(Plane{0.4, 0}.Depth(c), c, o, 1, 0);
  const cv::Mat far = ApplyXtionNoise(Plane{3.8, 0}.Depth(c), c, o, 1, 0);
  EXPECT_EQ(cv::countNonZero(near == near), 0);  // NaN != NaN: no finite pixel
  EXPECT_EQ(cv::countNonZero(far == far), 0);
}

TEST(XtionNoise, SameSeedSameImageOtherSeedOrCaptureDiffers) {
  const CameraModel c = Cam();
  const XtionOptions o;
  const cv::Mat truth = Plane{1.2, 0.3}.Depth(c);
  const cv::Mat a = ApplyXtionNoise(truth, c, o, 11, 4), b = ApplyXtionNoise(truth, c, o, 11, 4);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data, b.data, a.total() * a.elemSize()), 0);
  const cv::Mat other_seed = ApplyXtionNoise(truth, c, o, 12, 4);
  const cv::Mat other_capture = ApplyXtionNoise(truth, c, o, 11, 5);
  EXPECT_NE(std::memcmp(a.data, other_seed.data, a.total() * a.elemSize()), 0);
  EXPECT_NE(std::memcmp(a.data, other_capture.data, a.total() * a.elemSize()), 0);
}

// The wrapper: the k-th capture uses stream (seed, k); frames carry the noise model.
class FixedSensor : public DepthSensor {
 public:
  explicit FixedSensor(cv::Mat depth) : depth_(std::move(depth)) {}
  CameraModel Camera() const override { return Cam(); }

 protected:
  Frame DoCapture() override {
    Frame f;
    f.camera = Cam();
    f.depth = depth_.clone();
    return f;
  }

 private:
  cv::Mat depth_;
};

TEST(XtionSensor, WrapsAnotherSensorCaptureByCapture) {
  const CameraModel c = Cam();
  const cv::Mat truth = Plane{1.0, 0.2}.Depth(c);
  FixedSensor ideal(truth);
  XtionSensor x(&ideal, XtionOptions{}, 5);
  const Frame f0 = x.Capture(), f1 = x.Capture();
  EXPECT_EQ(x.captures(), 2u);
  const cv::Mat e0 = ApplyXtionNoise(truth, c, XtionOptions{}, 5, 0);
  const cv::Mat e1 = ApplyXtionNoise(truth, c, XtionOptions{}, 5, 1);
  EXPECT_EQ(std::memcmp(f0.depth.data, e0.data, e0.total() * 4), 0);
  EXPECT_EQ(std::memcmp(f1.depth.data, e1.data, e1.total() * 4), 0);
  EXPECT_FALSE(f0.noise.None());
  EXPECT_DOUBLE_EQ(f0.noise.AxialSigma(1.0), 0.0012 + 0.0019 * 0.36);
  EXPECT_NEAR(f0.noise.QuantisationStep(1.0), 1.0 / (c.fx * 0.075 * 8), 1e-12);
}

TEST(XtionNoise, BadInputIsRefused) {
  const CameraModel c = Cam();
  EXPECT_THROW(ApplyXtionNoise(cv::Mat(10, 10, CV_32F, cv::Scalar(1.0f)), c, {}, 1, 0), Error);
  EXPECT_THROW(ApplyXtionNoise(cv::Mat(480, 640, CV_64F, cv::Scalar(1.0)), c, {}, 1, 0), Error);
  XtionOptions bad;
  bad.max_incidence = 2.0;
  EXPECT_THROW(ApplyXtionNoise(Plane{1, 0}.Depth(c), c, bad, 1, 0), Error);
  // NaN everywhere: no data in, no data out, no crash
  const cv::Mat nan(480, 640, CV_32F, cv::Scalar(std::nanf("")));
  EXPECT_EQ(cv::countNonZero(ApplyXtionNoise(nan, c, {}, 1, 0) > 0), 0);
}

}  // namespace
}  // namespace cb::sim
