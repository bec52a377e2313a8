#pragma once
// The cloth's image region as the flattening policies see it: one solid blob whose border is the
// garment's outline (thesis 3.6 "nearest border", 4.5.2 "garment contour"), and walks within it.

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "cell/frame.h"

namespace cb::policies {

/// The filled outer contours of the mask (or of the valid depth when the frame has no mask),
/// CV_8U 255 inside: holes and folds seen through do not make inner borders.
cv::Mat SolidClothRegion(const Frame& frame);

/// Whether the pixel nearest to p (rounded) is inside `region`; false outside the image.
bool InsideRegion(const cv::Mat& region, const Eigen::Vector2d& p);

/// Distance [px] from `start` along the unit `dir` to the last inside pixel before the region
/// ends, in half-pixel steps (fine enough not to jump a one-pixel neck).
double MarchToBorder(const cv::Mat& region, const Eigen::Vector2d& start,
                     const Eigen::Vector2d& dir);

/// The region pixel nearest to p (p itself when inside); an empty region gives p.
Eigen::Vector2d NearestInside(const cv::Mat& region, const Eigen::Vector2d& p);

}  // namespace cb::policies
