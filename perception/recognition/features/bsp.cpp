// B-spline patch descriptors (thesis 5.3.4, Eq. 5.4-5.6): 5 x 5 control points of a 21 x 21
// depth patch centred on each ridge pixel, by the cubic open basis of perception/surface/bspline.h.
#include <string>

#include <Eigen/Dense>

#include "cell/error.h"
#include "perception/recognition/features/features.h"
#include "perception/surface/bspline.h"

namespace cb::perception::recognition {

bool BspOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = "BspOptions: " + m;
    return false;
  };
  if (patch < 5 || patch > 201 || patch % 2 == 0) return fail("patch must be odd, in [5, 201] px");
  if (stride < 1) return fail("stride must be >= 1");
  return true;
}

namespace {
// The 5 x patch least-squares pseudo-inverse of the sampled basis (Eq. 5.6 for one axis); the
// tensor-product basis Phi = B (x) B has pseudo-inverse B+ (x) B+, so Omega = B+ P B+^T.
const Eigen::MatrixXf& Pinv(int patch) {
  thread_local int cached = 0;
  thread_local Eigen::MatrixXf pinv;
  if (cached != patch) {
    pinv = PatchBasis::Make(patch - 1).pinv.cast<float>();
    cached = patch;
  }
  return pinv;
}

Eigen::VectorXf FromPatch(const Eigen::MatrixXf& p_mm) {
  const Eigen::MatrixXf& b = Pinv(static_cast<int>(p_mm.rows()));
  const Eigen::Matrix<float, 5, 5> omega = b * p_mm * b.transpose();
  Eigen::VectorXf d(25);
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) d[5 * i + j] = omega(i, j);
  d.array() -= d.mean();
  return d;
}
}  // namespace

Eigen::VectorXf BspDescriptor(const cv::Mat& patch_m) {
  if (patch_m.type() != CV_32FC1 || patch_m.rows != patch_m.cols || patch_m.rows < 5)
    throw Error("BspDescriptor: the patch must be a square CV_32F matrix of side >= 5");
  Eigen::MatrixXf p(patch_m.rows, patch_m.cols);
  for (int y = 0; y < patch_m.rows; ++y)
    for (int x = 0; x < patch_m.cols; ++x) p(y, x) = 1e3f * patch_m.at<float>(y, x);
  return FromPatch(p);
}

Eigen::MatrixXf BspDescriptors(const SurfaceMaps& maps, const BspOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw Error(why);
  if (maps.ridges.empty() || maps.depth.empty()) return Eigen::MatrixXf(0, 25);
  if (maps.depth.type() != CV_32FC1 || maps.ridges.size() != maps.depth.size())
    throw Error("BspDescriptors: depth (CV_32F) and ridges must be of one size");
  const int r = options.patch / 2;
  std::vector<cv::Point> centres;
  int seen = 0;
  for (int v = r; v + r < maps.depth.rows; ++v) {
    const uint8_t* ridge = maps.ridges.ptr<uint8_t>(v);
    const uint8_t* ok = maps.valid.ptr<uint8_t>(v);
    for (int u = r; u + r < maps.depth.cols; ++u)
      if (ridge[u] && ok[u] && (seen++ % options.stride) == 0) centres.emplace_back(u, v);
  }
  Eigen::MatrixXf out(static_cast<Eigen::Index>(centres.size()), 25);
  Eigen::MatrixXf p(options.patch, options.patch);
  Eigen::Index kept = 0;
  for (size_t i = 0; i < centres.size(); ++i) {
    for (int y = 0; y < options.patch; ++y) {
      const float* row = maps.depth.ptr<float>(centres[i].y - r + y) + (centres[i].x - r);
      for (int x = 0; x < options.patch; ++x) p(y, x) = 1e3f * row[x];
    }
    // A ridge pixel near the cloth's border can have depth-less (NaN) pixels in its patch: no
    // least-squares surface is defined there, so the patch gives no descriptor.
    if (!p.allFinite()) continue;
    out.row(kept++) = FromPatch(p).transpose();
  }
  out.conservativeResize(kept, 25);
  return out;
}

}  // namespace cb::perception::recognition
