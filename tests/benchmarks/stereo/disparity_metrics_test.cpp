// Disparity error figures (benchmarks/stereo/disparity_metrics.h) on maps counted by hand.
#include "benchmarks/stereo/disparity_metrics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "cell/error.h"

namespace cb::benchmarks::stereo {
namespace {

TEST(DisparityMetricsTest, CountsMissingAnswersApart) {
  const float n = NAN;
  // truth:    10  10  10  n  20  20     estimate: 10.5  12  n   5  20  23.5
  const float t[6] = {10, 10, 10, n, 20, 20};
  const float e[6] = {10.5f, 12, n, 5, 20, 23.5f};
  const cv::Mat truth(1, 6, CV_32F, const_cast<float*>(t));
  const cv::Mat est(1, 6, CV_32F, const_cast<float*>(e));
  const DisparityErrors r = CompareDisparity(est, truth);
  EXPECT_EQ(r.known, 5);     // the NaN truth pixel is left out
  EXPECT_EQ(r.answered, 4);  // 10.5, 12, 20, 23.5
  EXPECT_DOUBLE_EQ(r.coverage, 0.8);
  // errors 0.5, 2, 0, 3.5: > 1 px: 2 of them, > 2 px: 1 (2 is not > 2)
  EXPECT_DOUBLE_EQ(r.bad1_answered, 2.0 / 4);
  EXPECT_DOUBLE_EQ(r.bad2_answered, 1.0 / 4);
  EXPECT_DOUBLE_EQ(r.bad1_all, 3.0 / 5);
  EXPECT_DOUBLE_EQ(r.bad2_all, 2.0 / 5);
  EXPECT_DOUBLE_EQ(r.mae_answered, 6.0 / 4);
  // a mask leaving out the last pixel
  const unsigned char m[6] = {1, 1, 1, 1, 1, 0};
  const DisparityErrors rm =
      CompareDisparity(est, truth, cv::Mat(1, 6, CV_8U, const_cast<unsigned char*>(m)));
  EXPECT_EQ(rm.known, 4);
  EXPECT_DOUBLE_EQ(rm.mae_answered, 2.5 / 3);
}

TEST(DisparityMetricsTest, MismatchedSizesAreAnError) {
  const cv::Mat a(2, 3, CV_32F, cv::Scalar(1)), b(2, 4, CV_32F, cv::Scalar(1));
  EXPECT_THROW(CompareDisparity(a, b), Error);
  EXPECT_THROW(CompareDisparity(a, cv::Mat(2, 3, CV_8U)), Error);
}

}  // namespace
}  // namespace cb::benchmarks::stereo
