// Local binary patterns (thesis 5.3.3, Fig. 5.4) with VLFeat's uniform mapping (Vedaldi &
// Fulkerson 2008, vl_lbp, VlLbpUniform): 8 neighbours compared with the centre, 58 bins.
#include <cmath>
#include <string>

#include <opencv2/imgproc.hpp>

#include "cell/error.h"
#include "perception/recognition/features/features.h"

namespace cb::perception::recognition {

bool LbpOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = "LbpOptions: " + m;
    return false;
  };
  if (levels < 1 || levels > 8) return fail("levels must be in [1, 8]");
  if (!(sigma > 0 && sigma < 10)) return fail("sigma must be in (0, 10) px");
  if (factor < 2 || factor > 4) return fail("factor must be in [2, 4]");
  return true;
}

const std::vector<uint8_t>& LbpUniformMapping() {
  static const std::vector<uint8_t> table = [] {
    std::vector<uint8_t> t(256, 57);  // non-uniform
    t[0x00] = 56;                     // flat: no neighbour brighter
    t[0xff] = 56;                     // flat: every neighbour brighter
    // Uniform patterns: a run of j ones (1..7) starting at bit i (0..7), circularly.
    for (int i = 0; i < 8; ++i)
      for (int j = 1; j <= 7; ++j) {
        unsigned s = ((1u << j) - 1u) << i;
        s = (s | (s >> 8)) & 0xffu;
        t[s] = static_cast<uint8_t>(i * 7 + (j - 1));
      }
    return t;
  }();
  return table;
}

cv::Mat LbpCodes(const cv::Mat& image) {
  if (image.empty() || image.type() != CV_32FC1)
    throw Error("LbpCodes: the image must be a non-empty CV_32F single-channel matrix");
  const std::vector<uint8_t>& map = LbpUniformMapping();
  cv::Mat codes(image.size(), CV_8U, cv::Scalar(255));
  for (int y = 1; y + 1 < image.rows; ++y) {
    const float* up = image.ptr<float>(y - 1);
    const float* row = image.ptr<float>(y);
    const float* dn = image.ptr<float>(y + 1);
    uint8_t* out = codes.ptr<uint8_t>(y);
    for (int x = 1; x + 1 < image.cols; ++x) {
      const float c = row[x];
      unsigned b = 0;
      b |= (row[x + 1] > c) << 0;  // E
      b |= (dn[x + 1] > c) << 1;   // SE
      b |= (dn[x] > c) << 2;       // S
      b |= (dn[x - 1] > c) << 3;   // SW
      b |= (row[x - 1] > c) << 4;  // W
      b |= (up[x - 1] > c) << 5;   // NW
      b |= (up[x] > c) << 6;       // N
      b |= (up[x + 1] > c) << 7;   // NE
      out[x] = map[b];
    }
  }
  return codes;
}

Eigen::VectorXd LbpHistogram(const cv::Mat& depth, const cv::Mat& valid, const LbpOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw Error(why);
  if (depth.empty() || depth.type() != CV_32FC1)
    throw Error("LbpHistogram: depth must be a non-empty CV_32F matrix");
  if (!valid.empty() && (valid.type() != CV_8UC1 || valid.size() != depth.size()))
    throw Error("LbpHistogram: valid must be CV_8U of the depth's size");
  Eigen::VectorXd out = Eigen::VectorXd::Zero(kLbpBins * options.levels);
  cv::Mat level = depth;
  cv::Mat mask = valid.empty() ? cv::Mat(depth.size(), CV_8U, cv::Scalar(255)) : valid;
  const int ksize = 2 * static_cast<int>(std::ceil(3 * options.sigma)) + 1;
  for (int l = 0; l < options.levels; ++l) {
    if (l > 0) {
      // Gaussian pyramid (thesis 5.3.3): smooth with sigma, keep every factor-th pixel.
      cv::Mat smooth;
      cv::GaussianBlur(level, smooth, cv::Size(ksize, ksize), options.sigma, options.sigma,
                       cv::BORDER_REPLICATE);
      const int w = (level.cols + options.factor - 1) / options.factor;
      const int h = (level.rows + options.factor - 1) / options.factor;
      cv::Mat next(h, w, CV_32F), next_mask(h, w, CV_8U);
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          next.at<float>(y, x) = smooth.at<float>(y * options.factor, x * options.factor);
          next_mask.at<uint8_t>(y, x) = mask.at<uint8_t>(y * options.factor, x * options.factor);
        }
      level = next;
      mask = next_mask;
    }
    if (level.rows < 3 || level.cols < 3) break;  // nothing left to compare
    const cv::Mat codes = LbpCodes(level);
    cv::Mat inner;  // pixels whose whole 3 x 3 neighbourhood is cloth
    cv::erode(mask, inner, cv::Mat::ones(3, 3, CV_8U), cv::Point(-1, -1), 1, cv::BORDER_CONSTANT,
              cv::Scalar(0));
    Eigen::VectorXd h = Eigen::VectorXd::Zero(kLbpBins);
    for (int y = 1; y + 1 < codes.rows; ++y) {
      const uint8_t* c = codes.ptr<uint8_t>(y);
      const uint8_t* m = inner.ptr<uint8_t>(y);
      for (int x = 1; x + 1 < codes.cols; ++x)
        if (m[x]) h[c[x]] += 1;
    }
    const double n = h.norm();
    if (n > 0) out.segment(kLbpBins * l, kLbpBins) = h / (n * std::sqrt(double(options.levels)));
  }
  return out;
}

}  // namespace cb::perception::recognition
