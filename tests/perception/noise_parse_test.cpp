// The parse of a frame that carries a depth-noise model (docs/sensors.md): frames of the ideal
// renderer parse exactly as before; a noisy frame without a mask gets the depth-only cloth mask
// and noise-aware thresholds. On the three real CTU Kinect maps (camera looking down, fx 570.3
// assumed, see the data README) the noise-free defaults report tens of wrinkles spread over
// the table; with the Kinect model they report few, all on the garment.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <opencv2/imgproc.hpp>

#include "cell/io/depth_png.h"
#include "perception/parse.h"
#include "tests/support/synthetic_depth.h"

namespace cb::perception {
namespace {

ParseOptions NoGrasps(bool follow) {
  ParseOptions o;
  o.compute_grasps = false;
  o.keep_maps = false;
  o.follow_noise_model = follow;
  return o;
}

// The ideal path: a zero noise model changes nothing, bit for bit.
TEST(NoiseParse, NoiseFreeFramesParseAsBefore) {
  const Frame f = testing::RenderHeightField(
      CameraModel::DefaultOverhead(), testing::GaussianRidge(0.02, 0.015, 0.5, 0.02, -0.01),
      testing::Rectangle(0.5, 0.4), [] {
        testing::SyntheticOptions o;
        o.z_max = 0.03;
        return o;
      }());
  const Parse a = ParseFrame(f, NoGrasps(true)), b = ParseFrame(f, NoGrasps(false));
  ASSERT_EQ(a.wrinkles.size(), b.wrinkles.size());
  ASSERT_GE(a.wrinkles.size(), 1u);
  for (size_t i = 0; i < a.wrinkles.size(); ++i) {
    EXPECT_EQ(a.wrinkles[i].length, b.wrinkles[i].length);
    EXPECT_EQ(a.wrinkles[i].mean_height, b.wrinkles[i].mean_height);
  }
  EXPECT_EQ(a.flatness.global_instability, b.flatness.global_instability);
  EXPECT_FALSE(a.depth_mask.ok);  // not used
}

TEST(NoiseParse, NoiseAwareOptionsFollowTheModel) {
  const ParseOptions base;
  const DepthNoise k = DepthNoise::Kinect(570.3);
  const ParseOptions o = NoiseAwareOptions(base, k, 1.2);
  EXPECT_DOUBLE_EQ(o.wrinkles.measure.min_mean_height, 3 * k.TotalSigma(1.2));
  EXPECT_GT(o.wrinkles.measure.min_mean_height, base.wrinkles.measure.min_mean_height);
  EXPECT_EQ(o.surface.bspline.patch_size, SurfaceOptions::KinectVga().bspline.patch_size);
  // near the sensor the noise is below the 2 mm floor: the floor stays
  EXPECT_DOUBLE_EQ(NoiseAwareOptions(base, k, 0.5).wrinkles.measure.min_mean_height,
                   std::max(0.002, 3 * k.TotalSigma(0.5)));
  // no model: the options unchanged
  EXPECT_EQ(NoiseAwareOptions(base, DepthNoise{}, 1.2).wrinkles.measure.min_mean_height,
            base.wrinkles.measure.min_mean_height);
}

// The three real maps: counts before (noise-free defaults, no mask: the whole table) and after
// (the Kinect model: depth-only mask, noise-aware thresholds), both methods. Printed for
// docs/sensors.md. The clustering baseline tiles the whole table with "wrinkles" before.
TEST(NoiseParse, RealKinectMapsLoseTheirFalseWrinkles) {
  for (const char* name : {"cloD00023.png", "cloD01158.png", "cloD02321.png"}) {
    for (ParseMethod method : {ParseMethod::kGeometry, ParseMethod::kClustering}) {
      Frame f;
      f.depth =
          io::ReadDepthPng16(std::string(CB_SHARED_DIR) + "/data/ctu-spread-garments/" + name);
      f.camera = CameraModel{};  // 640 x 480, fx = fy = 570.3 (assumed, see the README)
      ParseOptions o = NoGrasps(true);
      o.method = method;
      const Parse before = ParseFrame(f, o);  // no noise model: as today
      f.noise = DepthNoise::Kinect(f.camera.fx);
      const Parse after = ParseFrame(f, o);
      SCOPED_TRACE(std::string(name) + " " + ParseMethodName(method));
      ASSERT_TRUE(after.depth_mask.ok) << after.depth_mask.reason;
      const int cloth = cv::countNonZero(after.depth_mask.mask);
      std::cout << name << " " << ParseMethodName(method) << ": wrinkles before "
                << before.wrinkles.size() << ", after " << after.wrinkles.size()
                << "; cloth mask " << cloth << " px\n";
      EXPECT_GT(cloth, 20000);  // a garment fills a good part of the view
      EXPECT_LT(cloth, 640 * 480 / 2);
      EXPECT_LE(after.wrinkles.size(), before.wrinkles.size());
      if (method == ParseMethod::kClustering) {
        EXPECT_GE(before.wrinkles.size(), 50u);  // the table tiled with false wrinkles
        EXPECT_LT(after.wrinkles.size() * 4, before.wrinkles.size());
      }
      for (const Wrinkle& w : after.wrinkles) {
        const int u = static_cast<int>(std::lround(w.centre_px.x()));
        const int v = static_cast<int>(std::lround(w.centre_px.y()));
        // on the garment: within 10 px of the mask (a curved wrinkle's centre may lie beside it)
        cv::Mat near;
        cv::dilate(after.depth_mask.mask, near, cv::Mat::ones(21, 21, CV_8U));
        EXPECT_TRUE(near.at<uint8_t>(v, u)) << "a wrinkle off the garment at " << u << ", " << v;
      }
    }
  }
}

}  // namespace
}  // namespace cb::perception
