// Shape-index histogram (thesis 5.3.3, Eq. 5.1): the nine shape types of the majority-filtered
// shape-index map of perception/surface, counted over the cloth and L2-normalised.
#include "perception/recognition/features/features.h"

#include "cell/error.h"

namespace cb::perception::recognition {

Eigen::VectorXd ShapeIndexCounts(const SurfaceMaps& maps) {
  Eigen::VectorXd h = Eigen::VectorXd::Zero(9);
  if (maps.valid.empty() || maps.shape_type.empty()) return h;
  if (maps.shape_type.type() != CV_8UC1 || maps.shape_type.size() != maps.valid.size())
    throw Error("ShapeIndexCounts: shape_type must be CV_8U of the size of valid (run the "
                "surface chain up to kShapeIndex)");
  for (int v = 0; v < maps.valid.rows; ++v) {
    const uint8_t* m = maps.valid.ptr<uint8_t>(v);
    const uint8_t* t = maps.shape_type.ptr<uint8_t>(v);
    for (int u = 0; u < maps.valid.cols; ++u)
      if (m[u] && t[u] < 9) h[t[u]] += 1;
  }
  return h;
}

Eigen::VectorXd ShapeIndexHistogram(const SurfaceMaps& maps) {
  Eigen::VectorXd h = ShapeIndexCounts(maps);
  const double n = h.norm();
  if (n > 0) h /= n;
  return h;
}

}  // namespace cb::perception::recognition
