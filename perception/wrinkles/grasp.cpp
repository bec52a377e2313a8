#include "perception/wrinkles/grasp.h"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <numeric>

#include "cell/error.h"

namespace cb::perception {
namespace {

constexpr double kPi = 3.14159265358979323846;

bool SetWhy(std::string* why, const std::string& text) {
  if (why) *why = text;
  return false;
}

// Indices of the points in the square window of half side `half` around each point, through a
// grid of cells of side 2 * half (a std::map: ordered, hence deterministic).
class WindowIndex {
 public:
  WindowIndex(const std::vector<Eigen::Vector2d>& px, double half) : px_(px), half_(half) {
    cell_ = std::max(1.0, 2 * half);
    for (size_t i = 0; i < px.size(); ++i) grid_[Key(px[i])].push_back(static_cast<int>(i));
  }
  std::vector<int> Query(const Eigen::Vector2d& c) const {
    std::vector<int> out;
    const auto [cx, cy] = Key(c);
    for (long dy = -1; dy <= 1; ++dy) {
      for (long dx = -1; dx <= 1; ++dx) {
        const auto it = grid_.find({cx + dx, cy + dy});
        if (it == grid_.end()) continue;
        for (int j : it->second) {
          if (std::abs(px_[j].x() - c.x()) <= half_ && std::abs(px_[j].y() - c.y()) <= half_)
            out.push_back(j);
        }
      }
    }
    std::sort(out.begin(), out.end());
    return out;
  }

 private:
  std::pair<long, long> Key(const Eigen::Vector2d& p) const {
    return {static_cast<long>(std::floor(p.x() / cell_)),
            static_cast<long>(std::floor(p.y() / cell_))};
  }
  const std::vector<Eigen::Vector2d>& px_;
  double half_, cell_;
  std::map<std::pair<long, long>, std::vector<int>> grid_;
};

}  // namespace

bool GraspOptions::IsValid(std::string* why) const {
  if (window_px < 2 || window_px > 1024) return SetWhy(why, "grasp.window_px must be in [2, 1024]");
  if (!(max_mahalanobis > 0 && std::isfinite(max_mahalanobis)))
    return SetWhy(why, "grasp.max_mahalanobis must be finite and > 0");
  if (min_window_triplets < 1) return SetWhy(why, "grasp.min_window_triplets must be >= 1");
  if (!(covariance_regulariser_px2 > 0 && std::isfinite(covariance_regulariser_px2)))
    return SetWhy(why, "grasp.covariance_regulariser_px2 must be finite and > 0");
  if (!(normal_radius > 0 && normal_radius <= 0.2))
    return SetWhy(why, "grasp.normal_radius must be in (0, 0.2] m");
  if (min_normal_points < 3) return SetWhy(why, "grasp.min_normal_points must be >= 3");
  return true;
}

std::vector<bool> MahalanobisInliers(const std::vector<Eigen::Vector2d>& px,
                                     const GraspOptions& options) {
  std::vector<bool> keep(px.size(), false);
  const WindowIndex index(px, 0.5 * options.window_px);
  for (size_t i = 0; i < px.size(); ++i) {
    const std::vector<int> nb = index.Query(px[i]);
    if (static_cast<int>(nb.size()) < options.min_window_triplets) continue;
    Eigen::Vector2d mu = Eigen::Vector2d::Zero();
    for (int j : nb) mu += px[j];
    mu /= static_cast<double>(nb.size());
    Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
    for (int j : nb) cov += (px[j] - mu) * (px[j] - mu).transpose();
    cov /= static_cast<double>(nb.size());
    cov += options.covariance_regulariser_px2 * Eigen::Matrix2d::Identity();
    const Eigen::Vector2d d = px[i] - mu;
    const double m2 = d.dot(cov.ldlt().solve(d));  // Eq. 4.4 squared
    keep[i] = std::sqrt(std::max(0.0, m2)) <= options.max_mahalanobis;
  }
  return keep;
}

std::vector<GraspCandidate> ComputeGraspCandidates(const Frame& frame, const SurfaceMaps& maps,
                                                   const std::vector<Wrinkle>& wrinkles,
                                                   const GraspOptions& options,
                                                   double* elapsed_ms) {
  const auto t0 = std::chrono::steady_clock::now();
  std::string why;
  if (!options.IsValid(&why)) throw Error("ComputeGraspCandidates: invalid options: " + why);
  std::vector<GraspCandidate> out;
  auto finish = [&]() {
    if (elapsed_ms)
      *elapsed_ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return out;
  };
  if (frame.depth.empty() || frame.depth.type() != CV_32F) return finish();
  const cv::Size size = frame.depth.size();
  const bool use_valid =
      !maps.valid.empty() && maps.valid.size() == size && maps.valid.type() == CV_8U;
  const bool use_mask =
      !frame.mask.empty() && frame.mask.size() == size && frame.mask.type() == CV_8U;

  // All triplets, in (wrinkle, triplet) order.
  std::vector<Eigen::Vector2d> px;
  std::vector<std::pair<int, int>> ref;
  for (size_t w = 0; w < wrinkles.size(); ++w) {
    for (size_t t = 0; t < wrinkles[w].triplets.size(); ++t) {
      px.push_back(wrinkles[w].triplets[t].ridge_px);
      ref.emplace_back(static_cast<int>(w), static_cast<int>(t));
    }
  }
  const std::vector<bool> keep = MahalanobisInliers(px, options);

  // Survivors, with their normals (PCA of the local back-projected depth).
  const double pitch = maps.pixel_pitch > 0 ? maps.pixel_pitch : 0.0;
  for (size_t i = 0; i < px.size(); ++i) {
    if (!keep[i]) continue;
    const Triplet& t = wrinkles[ref[i].first].triplets[ref[i].second];
    const double z_ref = t.ridge.z() > 0 ? t.ridge.z() : 1.0;
    // Radius in pixels at this point's depth (or through the maps' pitch when given).
    const double r_px =
        std::max(1.5, options.normal_radius / (pitch > 0 ? pitch : z_ref / frame.camera.fx));
    const int r = static_cast<int>(std::ceil(r_px)) + 1;
    const int cu = static_cast<int>(std::lround(t.ridge_px.x()));
    const int cv_ = static_cast<int>(std::lround(t.ridge_px.y()));
    std::vector<Eigen::Vector3d> cloud;
    for (int v = cv_ - r; v <= cv_ + r; ++v) {
      for (int u = cu - r; u <= cu + r; ++u) {
        if (u < 0 || v < 0 || u >= size.width || v >= size.height) continue;
        const double du = u - t.ridge_px.x(), dv = v - t.ridge_px.y();  // disc about the point
        if (du * du + dv * dv > r_px * r_px) continue;
        if (use_valid && !maps.valid.at<uint8_t>(v, u)) continue;
        if (!use_valid && use_mask && !frame.mask.at<uint8_t>(v, u)) continue;
        const float z = frame.depth.at<float>(v, u);
        if (!std::isfinite(z) || z <= 0) continue;
        cloud.push_back(frame.camera.Backproject(u, v, z));
      }
    }
    if (static_cast<int>(cloud.size()) < options.min_normal_points) continue;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& p : cloud) mean += p;
    mean /= static_cast<double>(cloud.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const auto& p : cloud) cov += (p - mean) * (p - mean).transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
    Eigen::Vector3d n = es.eigenvectors().col(0);  // smallest eigenvalue first
    if (n.dot(-t.ridge) < 0) n = -n;               // towards the camera
    GraspCandidate g;
    g.px = t.ridge_px;
    g.position = t.ridge;
    g.normal = n.normalized();
    g.height = t.height;
    g.width = t.width;
    g.flatness = t.width > 0 ? t.height / t.width : 0.0;  // Eq. 4.5
    g.wrinkle_index = ref[i].first;
    out.push_back(g);
  }

  // Gripper rotation: principal direction of the surviving candidates in the window, turned by
  // 90 degrees in the tangent plane (thesis 4.5.1).
  std::vector<Eigen::Vector2d> cpx;
  for (const auto& g : out) cpx.push_back(g.px);
  const WindowIndex index(cpx, 0.5 * options.window_px);
  for (size_t i = 0; i < out.size(); ++i) {
    GraspCandidate& g = out[i];
    const std::vector<int> nb = index.Query(g.px);
    Eigen::Vector3d dir = Eigen::Vector3d::Zero();
    if (nb.size() >= 2) {
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (int j : nb) mean += out[j].position;
      mean /= static_cast<double>(nb.size());
      Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
      for (int j : nb) cov += (out[j].position - mean) * (out[j].position - mean).transpose();
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
      dir = es.eigenvectors().col(2);
    } else {
      // A lone candidate: the wrinkle's own direction in the image, back-projected.
      const Wrinkle& w = wrinkles[g.wrinkle_index];
      dir = Eigen::Vector3d(w.direction_px.x() / frame.camera.fx,
                            w.direction_px.y() / frame.camera.fy, 0.0);
    }
    // Tangent-plane frame: e1 = camera x projected on the plane, e2 = n x e1.
    const Eigen::Vector3d& n = g.normal;
    Eigen::Vector3d e1 = Eigen::Vector3d::UnitX() - n.x() * n;
    if (e1.norm() < 1e-6) e1 = Eigen::Vector3d::UnitY() - n.y() * n;
    e1.normalize();
    const Eigen::Vector3d e2 = n.cross(e1);
    const Eigen::Vector3d closing = n.cross(dir);  // perpendicular to the wrinkle, in the plane
    double a = std::atan2(closing.dot(e2), closing.dot(e1));
    // A parallel gripper is symmetric under a half turn.
    if (a <= -kPi / 2) a += kPi;
    if (a > kPi / 2) a -= kPi;
    g.gripper_rotation = a;
  }

  // Rankings (thesis 4.5.1): height priority = highest point in the world first; flatness
  // priority = largest h / w first. Stable, so ties keep the triplet order.
  std::vector<int> order(out.size());
  std::iota(order.begin(), order.end(), 0);
  std::vector<double> world_z(out.size());
  for (size_t i = 0; i < out.size(); ++i)
    world_z[i] = (frame.camera.world_T_camera * out[i].position).z();
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return world_z[a] > world_z[b]; });
  for (size_t r = 0; r < order.size(); ++r) out[order[r]].height_rank = static_cast<int>(r);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return out[a].flatness > out[b].flatness; });
  for (size_t r = 0; r < order.size(); ++r) out[order[r]].flatness_rank = static_cast<int>(r);
  return finish();
}

}  // namespace cb::perception
