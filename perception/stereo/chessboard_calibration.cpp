#include "perception/stereo/chessboard_calibration.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <filesystem>

#include "cell/error.h"

namespace cb::perception::stereo {
namespace {

// The board's corners in its own plane [m], row by row as findChessboardCorners orders them.
std::vector<cv::Point3f> BoardPoints(const ChessboardOptions& o) {
  std::vector<cv::Point3f> p;
  for (int r = 0; r < o.inner_corners.height; ++r)
    for (int c = 0; c < o.inner_corners.width; ++c)
      p.emplace_back(static_cast<float>(c * o.square), static_cast<float>(r * o.square), 0.f);
  return p;
}

Eigen::Matrix3d ToEigen3(const cv::Mat& m) {
  Eigen::Matrix3d e;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) e(r, c) = m.at<double>(r, c);
  return e;
}

std::array<double, 5> ToDist(const cv::Mat& d) {
  std::array<double, 5> a{0, 0, 0, 0, 0};
  for (int i = 0; i < 5 && i < static_cast<int>(d.total()); ++i) a[i] = d.at<double>(i);
  return a;
}

cv::Mat ToCv(const Eigen::Matrix3d& e) {
  cv::Mat m(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m.at<double>(r, c) = e(r, c);
  return m;
}

cv::Mat ToCv(const std::array<double, 5>& a) { return cv::Mat(1, 5, CV_64F, const_cast<double*>(a.data())).clone(); }

}  // namespace

bool ChessboardOptions::IsValid(std::string* why) const {
  if (inner_corners.width < 2 || inner_corners.height < 2) {
    if (why) *why = "chessboard: at least 2 x 2 inner corners";
    return false;
  }
  if (!(std::isfinite(square) && square > 0)) {
    if (why) *why = "chessboard: square size must be positive [m]";
    return false;
  }
  return true;
}

std::vector<cv::Point2f> FindChessboard(const cv::Mat& grey, cv::Size inner_corners) {
  std::vector<cv::Point2f> corners;
  if (grey.empty()) return corners;
  if (!cv::findChessboardCorners(grey, inner_corners, corners,
                                 cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE))
    return {};
  cv::cornerSubPix(grey, corners, cv::Size(11, 11), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 30, 0.01));
  return corners;
}

StereoCalibrationResult CalibrateStereo(const std::vector<CornerPair>& pairs, cv::Size size,
                                        const ChessboardOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw Error(why);
  if (size.width <= 0 || size.height <= 0) throw Error("stereo calibration: empty image size");
  if (pairs.size() < 3)
    throw Error("stereo calibration: " + std::to_string(pairs.size()) +
                " usable chessboard pairs; at least 3 are needed");
  const size_t n = static_cast<size_t>(options.inner_corners.area());
  const std::vector<cv::Point3f> board = BoardPoints(options);
  std::vector<std::vector<cv::Point3f>> object;
  std::vector<std::vector<cv::Point2f>> left, right;
  for (const CornerPair& p : pairs) {
    if (p.left.size() != n || p.right.size() != n)
      throw Error("stereo calibration: " + p.name + ": " + std::to_string(p.left.size()) + " and " +
                  std::to_string(p.right.size()) + " corners, the board has " + std::to_string(n));
    object.push_back(board);
    left.push_back(p.left);
    right.push_back(p.right);
  }
  StereoCalibrationResult r;
  cv::Mat kl, dl, kr, dr, rv, tv;
  r.rms_left_px = cv::calibrateCamera(object, left, size, kl, dl, rv, tv);
  r.rms_right_px = cv::calibrateCamera(object, right, size, kr, dr, rv, tv);
  cv::Mat R, T, E, F;
  r.rms_px = cv::stereoCalibrate(object, left, right, kl, dl, kr, dr, size, R, T, E, F,
                                 cv::CALIB_FIX_INTRINSIC);
  StereoCalibration& c = r.calibration;
  c.width = size.width;
  c.height = size.height;
  c.K_left = ToEigen3(kl);
  c.K_right = ToEigen3(kr);
  c.dist_left = ToDist(dl);
  c.dist_right = ToDist(dr);
  c.R = ToEigen3(R);
  for (int i = 0; i < 3; ++i) c.T(i) = T.at<double>(i);
  r.pairs_used = static_cast<int>(pairs.size());
  if (!std::isfinite(r.rms_px) || !c.IsValid(&why))
    throw Error("stereo calibration failed: " + (why.empty() ? "non-finite error" : why));
  return r;
}

StereoCalibrationResult CalibrateStereoFromFiles(const std::vector<std::string>& left,
                                                 const std::vector<std::string>& right,
                                                 const ChessboardOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw Error(why);
  if (left.size() != right.size())
    throw Error("stereo calibration: " + std::to_string(left.size()) + " left and " +
                std::to_string(right.size()) + " right images; they must pair up");
  cv::Size size;
  std::vector<CornerPair> pairs;
  std::vector<std::string> rejected;
  for (size_t i = 0; i < left.size(); ++i) {
    cv::Mat img[2];
    const std::string* path[2] = {&left[i], &right[i]};
    for (int s = 0; s < 2; ++s) {
      img[s] = cv::imread(*path[s], cv::IMREAD_GRAYSCALE);
      if (img[s].empty()) throw Error(*path[s] + ": cannot read the image");
      if (size.area() == 0) size = img[s].size();
      if (img[s].size() != size)
        throw Error(*path[s] + ": " + std::to_string(img[s].cols) + " x " +
                    std::to_string(img[s].rows) + " px, the first image is " +
                    std::to_string(size.width) + " x " + std::to_string(size.height));
    }
    CornerPair p;
    p.name = std::filesystem::path(left[i]).filename().string();
    p.left = FindChessboard(img[0], options.inner_corners);
    p.right = FindChessboard(img[1], options.inner_corners);
    if (p.left.empty() || p.right.empty()) {
      rejected.push_back(p.name + ": no " + std::to_string(options.inner_corners.width) + " x " +
                         std::to_string(options.inner_corners.height) + " board in the " +
                         (p.left.empty() ? "left" : "right") + " image");
      continue;
    }
    pairs.push_back(std::move(p));
  }
  StereoCalibrationResult r = CalibrateStereo(pairs, size, options);
  r.rejected = rejected;
  return r;
}

void SaveStereoCalibration(const std::string& path, const StereoCalibrationResult& result) {
  const StereoCalibration& c = result.calibration;
  cv::FileStorage fs(path, cv::FileStorage::WRITE | cv::FileStorage::FORMAT_YAML);
  if (!fs.isOpened()) throw Error(path + ": cannot write the calibration");
  fs << "format" << "clothbench stereo calibration 1";
  fs << "image_width" << c.width << "image_height" << c.height;
  fs << "K_left" << ToCv(c.K_left) << "dist_left" << ToCv(c.dist_left);
  fs << "K_right" << ToCv(c.K_right) << "dist_right" << ToCv(c.dist_right);
  fs << "R" << ToCv(c.R);
  cv::Mat T(3, 1, CV_64F);
  for (int i = 0; i < 3; ++i) T.at<double>(i) = c.T(i);
  fs << "T_m" << T;
  fs << "rms_px" << result.rms_px << "pairs_used" << result.pairs_used;
}

StereoCalibration LoadStereoCalibration(const std::string& path) {
  cv::FileStorage fs;
  try {
    fs.open(path, cv::FileStorage::READ);
  } catch (const cv::Exception& e) {
    throw Error(path + ": not a calibration file (" + e.msg + ")");
  }
  if (!fs.isOpened()) throw Error(path + ": cannot read the calibration");
  if (static_cast<std::string>(fs["format"]) != "clothbench stereo calibration 1")
    throw Error(path + ": not a clothbench stereo calibration (format key missing or other)");
  auto matrix = [&](const char* key, int rows, int cols) {
    cv::Mat m;
    fs[key] >> m;
    if (m.rows * m.cols != rows * cols || m.type() != CV_64F)
      throw Error(path + ": " + key + " must be a " + std::to_string(rows) + " x " +
                  std::to_string(cols) + " matrix of doubles");
    return m.reshape(1, rows);
  };
  StereoCalibration c;
  c.width = static_cast<int>(fs["image_width"]);
  c.height = static_cast<int>(fs["image_height"]);
  c.K_left = ToEigen3(matrix("K_left", 3, 3));
  c.K_right = ToEigen3(matrix("K_right", 3, 3));
  c.dist_left = ToDist(matrix("dist_left", 1, 5));
  c.dist_right = ToDist(matrix("dist_right", 1, 5));
  c.R = ToEigen3(matrix("R", 3, 3));
  const cv::Mat T = matrix("T_m", 3, 1);
  for (int i = 0; i < 3; ++i) c.T(i) = T.at<double>(i);
  std::string why;
  if (!c.IsValid(&why)) throw Error(path + ": " + why);
  return c;
}

}  // namespace cb::perception::stereo
