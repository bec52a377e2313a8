#pragma once
// The parametric wrinkle curve (thesis Alg. 4 lines 9-14, Eq. 4.1, Eq. 4.2) and the Hough
// transform-based splitting of joined wrinkles (thesis 4.4.5, Alg. 6). Pixel space only.

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace cb::perception {

/// A polynomial curve in a PCA-rotated frame (Eq. 4.1): with the points' mean m and principal
/// axes e1 (largest variance), e2, a point is m + x e1 + f(x) e2 for x in [x_min, x_max] [px].
struct PolyCurve {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();     ///< [px]
  Eigen::Vector2d axis = Eigen::Vector2d::UnitX();    ///< e1, unit, the principal direction
  Eigen::Vector2d normal = Eigen::Vector2d::UnitY();  ///< e2 = e1 rotated by +90 degrees
  double x_min = 0, x_max = 0;                        ///< [px] extent of the points along e1
  double scale = 1;        ///< [px] x is normalised by this before the polynomial
  Eigen::VectorXd coeffs;  ///< f(x) = sum_k coeffs[k] (x / scale)^k
  double rmse_px = 0;      ///< [px] root mean square of the points' residuals along e2

  /// f(x) [px].
  double F(double x) const;
  /// df/dx [-].
  double Slope(double x) const;
  /// The image point at abscissa x [px].
  Eigen::Vector2d Point(double x) const;
  /// Unit tangent at x (Eq. 4.2: alpha = atan f'(x) in the rotated frame).
  Eigen::Vector2d Tangent(double x) const;
  /// Unit normal at x (the tangent turned by +90 degrees): the triplet search direction.
  Eigen::Vector2d Normal(double x) const;
};

/// Options of the curve fit and the Hough split.
struct CurveOptions {
  int degree = 5;  ///< polynomial order (thesis Eq. 4.1, "fifth order works well")
  /// [px] Alg. 6 tol: a wrinkle whose fit RMSE exceeds this is split ("2 pixels", thesis 4.4.5).
  double split_rmse_px = 2.0;
  /// [rad] Alg. 6 thres_theta: the two Hough peaks must differ by more than this (20 degrees).
  double split_angle = 20.0 * 3.14159265358979323846 / 180.0;
  /// Recursion limit of Alg. 6 (the thesis recurses "until all wrinkles are below" tol; a
  /// bound guards against pathological point sets: 4 levels = up to 16 pieces).
  int max_split_depth = 4;
  double hough_theta_step = 3.14159265358979323846 / 180.0;  ///< [rad] Hough angle bin (1 deg)
  double hough_rho_step_px = 1.0;  ///< [px] Hough distance bin (one pixel, the ridge width)
  /// Fewest points of a wrinkle (and of the second Hough peak's support): a fifth-order fit
  /// needs 6; 8 keeps a margin against fitting the noise.
  int min_pixels = 8;
  /// [m] minimum wrinkle length, 3D along the curve. The thesis uses 10 units of its simulator
  /// (3.7.2), whose cloth diagonal is 600 units; for the 0.5 x 0.4 m benchmark cloth (diagonal
  /// 640 mm) that is 10.7 mm, which we round up to 2 cm so that noise fragments on a flat cloth
  /// are not wrinkles.
  double min_length = 0.02;
  double sample_step_px = 1.0;  ///< [px] spacing of the sampled polyline along e1
  /// [px] the length counts the curve where one of the wrinkle's ridge pixels lies within
  /// TripletOptions::max_ridge_offset_px, and across unsupported gaps up to this long (a cut
  /// junction blob is 3-7 px; a wider gap means the group joined separate ridges, whose
  /// in-between the thesis's l_r, summed over nearest ridge points (Eq. 4.6), would not cross
  /// either).
  double max_bridge_px = 10.0;
  /// A curve step whose depth change exceeds this multiple of its lateral extent is an occlusion
  /// edge, not the wrinkle, and adds no length (3 = 72 degrees steep).
  double max_step_ratio = 3.0;

  /// True when the values are usable; otherwise explains why in `why` (if not null).
  bool IsValid(std::string* why) const;
};

/// Alg. 4 lines 10-13: PCA of the points, least-squares polynomial of order
/// min(degree, n - 1) in the rotated frame. Returns false for fewer than 2 distinct points.
bool FitPolyCurve(const std::vector<Eigen::Vector2d>& points, int degree, PolyCurve* curve);

/// One piece of a wrinkle after splitting: its points and fitted curve.
struct CurvePiece {
  std::vector<Eigen::Vector2d> points;  ///< [px]
  PolyCurve curve;  ///< the Eq. 4.1 fit of `points`
};

/// One split of Alg. 6, kept for pictures like thesis Fig. 4.6: the Hough accumulator of the
/// joined wrinkle's points (a), and the two lines with the points assigned to each (b).
struct HoughSplit {
  std::vector<Eigen::Vector2d> points;  ///< [px] the joined wrinkle's ridge points
  double rmse_px = 0;        ///< [px] RMSE of the single fit that triggered the split
  Eigen::Vector2d line1 = Eigen::Vector2d::Zero();  ///< (theta [rad], rho [px]) about the image
  Eigen::Vector2d line2 = Eigen::Vector2d::Zero();  ///< origin: x cos(theta) + y sin(theta) = rho
  /// CV_32F votes, rows = theta bins over [0, pi), columns = rho bins of `rho_step_px` from
  /// `rho_min_px` (rho about the points' mean).
  cv::Mat accumulator;
  double rho_min_px = 0, rho_step_px = 1;
  cv::Point peak1, peak2;  ///< (rho bin, theta bin) of the two peaks in `accumulator`
  std::vector<int> side;   ///< per point: 0 = nearer line1, 1 = nearer line2
};

/// Alg. 6, applied recursively: fits the curve; when its RMSE exceeds `split_rmse_px`, finds the
/// two largest Hough peaks at least `split_angle` apart, assigns each point to the nearer of the
/// two lines and recurses on both subsets. Pieces with fewer than `min_pixels` points are
/// dropped. Deterministic. `splits` (optional) receives every split made, in recursion order.
std::vector<CurvePiece> FitAndSplit(const std::vector<Eigen::Vector2d>& points,
                                    const CurveOptions& options,
                                    std::vector<HoughSplit>* splits = nullptr);

/// The two straight lines of Alg. 6 lines 5-8, as (theta, rho) about the origin of `points`:
/// x cos(theta) + y sin(theta) = rho. Returns false when no second peak with at least
/// `min_votes` votes exists `split_angle` away from the first. `split` (optional) receives the
/// accumulator and the peaks (its points and sides are left to the caller).
bool HoughTwoLines(const std::vector<Eigen::Vector2d>& points, const CurveOptions& options,
                   int min_votes, Eigen::Vector2d* line1, Eigen::Vector2d* line2,
                   HoughSplit* split = nullptr);

}  // namespace cb::perception
