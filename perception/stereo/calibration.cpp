// Stereo calibration data and triangulation (thesis 2.1.4; docs/stereo.md).
#include "perception/stereo/calibration.h"

#include <Eigen/Dense>
#include <opencv2/calib3d.hpp>

#include <cmath>
#include <limits>
#include <vector>

#include "cell/error.h"

namespace cb::perception::stereo {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

bool GoodIntrinsics(const Eigen::Matrix3d& K) {
  return K.allFinite() && K(0, 0) > 0 && K(1, 1) > 0 && K(2, 2) == 1.0 && K(1, 0) == 0 &&
         K(2, 0) == 0 && K(2, 1) == 0;
}

cv::Mat CvK(const Eigen::Matrix3d& K) {
  cv::Mat m(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m.at<double>(r, c) = K(r, c);
  return m;
}

// Normalised image coordinates (x/z, y/z) of pixels, distortion removed (cv::undistortPoints).
std::vector<cv::Point2d> Normalise(const std::vector<cv::Point2d>& px, const Eigen::Matrix3d& K,
                                   const std::array<double, 5>& dist) {
  std::vector<cv::Point2d> out;
  if (px.empty()) return out;
  cv::undistortPoints(px, out, CvK(K), cv::Mat(1, 5, CV_64F, const_cast<double*>(dist.data())));
  return out;
}

}  // namespace

StereoCalibration StereoCalibration::Rectified(int width, int height, double f, double cx,
                                               double cy, double baseline, double doffs) {
  StereoCalibration c;
  c.width = width;
  c.height = height;
  c.K_left << f, 0, cx, 0, f, cy, 0, 0, 1;
  c.K_right << f, 0, cx + doffs, 0, f, cy, 0, 0, 1;
  c.T = Eigen::Vector3d(-baseline, 0, 0);
  return c;
}

bool StereoCalibration::IsValid(std::string* why) const {
  auto fail = [why](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (width <= 0 || height <= 0) return fail("image size must be positive");
  if (!GoodIntrinsics(K_left)) return fail("K_left is not a finite camera matrix with f > 0");
  if (!GoodIntrinsics(K_right)) return fail("K_right is not a finite camera matrix with f > 0");
  for (double d : dist_left)
    if (!std::isfinite(d)) return fail("dist_left is not finite");
  for (double d : dist_right)
    if (!std::isfinite(d)) return fail("dist_right is not finite");
  if (!R.allFinite() || (R * R.transpose() - Eigen::Matrix3d::Identity()).norm() > 1e-6 ||
      R.determinant() < 0) {
    return fail("R is not a rotation");
  }
  if (!T.allFinite() || T.norm() <= 0) return fail("T must be finite and non-zero (baseline)");
  return true;
}

cv::Mat DepthFromDisparity(const cv::Mat& dx, double f, double baseline, double doffs) {
  if (dx.type() != CV_32F) throw Error("stereo: DepthFromDisparity needs a CV_32F disparity map");
  cv::Mat z(dx.size(), CV_32F);
  for (int y = 0; y < dx.rows; ++y) {
    const float* d = dx.ptr<float>(y);
    float* o = z.ptr<float>(y);
    for (int x = 0; x < dx.cols; ++x) {
      const double den = d[x] + doffs;
      o[x] = std::isnan(d[x]) || den <= 0 ? kNaN : static_cast<float>(f * baseline / den);
    }
  }
  return z;
}

cv::Mat Triangulate(const StereoResult& match, const StereoCalibration& c, cv::Mat* points) {
  std::string why;
  if (!c.IsValid(&why)) throw Error("stereo: invalid calibration: " + why);
  if (match.dx.empty() || match.dx.type() != CV_32F || match.dy.size() != match.dx.size()) {
    throw Error("stereo: Triangulate needs CV_32F dx and dy maps of one size");
  }
  if (match.dx.cols != c.width || match.dx.rows != c.height) {
    throw Error("stereo: the calibration's image size " + std::to_string(c.width) + "x" +
                std::to_string(c.height) + " does not match the disparity map's " +
                std::to_string(match.dx.cols) + "x" + std::to_string(match.dx.rows));
  }
  const int H = match.dx.rows, W = match.dx.cols;
  std::vector<cv::Point2d> pl, pr;
  std::vector<int> index;
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x) {
      const float dx = match.dx.at<float>(y, x), dy = match.dy.at<float>(y, x);
      if (std::isnan(dx) || std::isnan(dy)) continue;
      pl.emplace_back(x, y);
      pr.emplace_back(x - dx, y - dy);
      index.push_back(y * W + x);
    }
  }
  const std::vector<cv::Point2d> nl = Normalise(pl, c.K_left, c.dist_left);
  const std::vector<cv::Point2d> nr = Normalise(pr, c.K_right, c.dist_right);

  // rays in the left frame: X = s a (left centre at 0), X = C + t b (right centre C = -R^T T)
  const Eigen::Matrix3d Rt = c.R.transpose();
  const Eigen::Vector3d C = -Rt * c.T;
  cv::Mat depth(H, W, CV_32F, cv::Scalar(kNaN));
  if (points) points->create(H, W, CV_32FC3), points->setTo(cv::Scalar::all(kNaN));
  for (size_t i = 0; i < index.size(); ++i) {
    const Eigen::Vector3d a(nl[i].x, nl[i].y, 1.0);
    const Eigen::Vector3d b = Rt * Eigen::Vector3d(nr[i].x, nr[i].y, 1.0);
    // closest points: minimise |s a - C - t b|^2 over s, t
    const double aa = a.dot(a), bb = b.dot(b), ab = a.dot(b);
    const double ac = a.dot(C), bc = b.dot(C);
    const double den = aa * bb - ab * ab;
    if (den <= 1e-18) continue;  // parallel rays: no depth
    const double s = (ac * bb - ab * bc) / den;
    const double t = (ab * ac - aa * bc) / den;
    if (s <= 0 || t <= 0) continue;  // behind a camera
    const Eigen::Vector3d X = 0.5 * (s * a + C + t * b);
    const int y = index[i] / W, x = index[i] % W;
    depth.at<float>(y, x) = static_cast<float>(X.z());
    if (points) {
      points->at<cv::Vec3f>(y, x) = cv::Vec3f(static_cast<float>(X.x()),
                                              static_cast<float>(X.y()),
                                              static_cast<float>(X.z()));
    }
  }
  return depth;
}

}  // namespace cb::perception::stereo
