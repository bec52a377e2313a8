#pragma once
// Pictures of a parse, like the thesis's figures (drawn with OpenCV imgproc, BGR CV_8UC3):
//   Fig. 3.4  clustering: deviation maps, merged feature, segmentation, centres, wrinkles
//   Fig. 3.6  k_max feature map and ridges;  Fig. 3.7 / 4.3-I shape-index types
//   Fig. 3.8  wrinkles (largest in red) with triplets;  Fig. 3.9 top grasp candidates
//   Fig. 4.6  a Hough split of joined wrinkles: accumulator with its two peaks, points by line

#include <string>
#include <vector>

#include "cell/frame.h"
#include "perception/parse.h"

namespace cb::perception::viz {

/// Depth as a grey image (near = bright) over the cloth support, table/no data dark blue-grey.
cv::Mat DrawDepth(const Frame& frame);
/// A CV_32F map (finite where `valid`) through the "jet" colour map between its 1st and 99th
/// percentile over `valid` (or [lo, hi] when hi > lo); invalid pixels black.
cv::Mat DrawScalarMap(const cv::Mat& map, const cv::Mat& valid, double lo = 0, double hi = 0);
/// BGR colour of a shape type (legend in DrawShapeTypes).
cv::Scalar ShapeTypeColour(ShapeType type);
/// The filtered shape-type map with a legend.
cv::Mat DrawShapeTypes(const SurfaceMaps& maps);
/// Ridges (red) and wrinkle contours (green) over the depth.
cv::Mat DrawRidgesAndContours(const Frame& frame, const SurfaceMaps& maps);
/// Wrinkles over the depth: polylines in distinct colours, the first (largest) red and thick,
/// end points and centre marked; with `triplets`, each triplet as yellow lines joining a red
/// ridge point to its two green contour points (Fig. 3.5, 3.9).
cv::Mat DrawWrinkles(const Frame& frame, const std::vector<Wrinkle>& wrinkles, bool triplets);
/// The `top` best grasp candidates under each ranking: height priority (orange squares) and
/// flatness priority (cyan circles), with the gripper's closing direction as a short line.
cv::Mat DrawGrasps(const Frame& frame, const std::vector<GraspCandidate>& grasps, int top = 5);
/// One Alg. 6 split (Fig. 4.6): left, the Hough accumulator (theta down, rho across) with the two
/// peaks circled; right, the joined wrinkle's points coloured by their line (red line 1, green
/// line 2) with the two Hough lines in blue, cropped around the points and enlarged.
cv::Mat DrawHoughSplit(const HoughSplit& split);
/// Clustering segmentation (Fig. 3.4 f-g): wrinkle pixels white, k-means centres as dots
/// coloured by their merged wrinkle (grey = dropped).
cv::Mat DrawClusterCentres(const ClusteringDebug& debug);
/// Clustering result (Fig. 3.4 h): pixels coloured by wrinkle, the largest red, its end points
/// joined.
cv::Mat DrawClusterWrinkles(const Frame& frame, const ClusteringDebug& debug,
                            const std::vector<Wrinkle>& wrinkles);

/// Writes every picture that applies to the parse's method into `dir` (created if missing) and
/// returns the file names written. Throws cb::Error naming the file on a write failure.
std::vector<std::string> WriteParsePictures(const std::string& dir, const Frame& frame,
                                            const Parse& parse, const FlatnessOptions& flatness);

}  // namespace cb::perception::viz
