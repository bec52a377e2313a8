// Our normal + curvature estimation against PCL's on the same organised cloud of a sphere cap
// (docs/perception.md "PCL comparison"). One thread each.
//
//   BM_Ours: cb::perception::ComputeSurfaceMaps stopped after the curvature stage (B-spline fit
//            of the depth map, exact metric chain rule, Eq. 3.2-3.4) -> k_max [1/m].
//   BM_Pcl:  pcl::NormalEstimation + pcl::PrincipalCurvaturesEstimation, both with a KdTree
//            (FLANN) radius search of kPclRadius, on the cloth points of the organised cloud
//            (setIndices; the search surface is the whole cloud, table included) -> pc1.
//
// PCL's pc1 is not a curvature in 1/m: it is the largest eigenvalue of the covariance of the
// neighbours' normals projected onto the tangent plane (divided by the neighbour count), i.e. a
// dimensionless spread of normals. On a sphere of radius R a neighbour at tangential offset t has
// projected normal t / R, so pc1 = var(t) / R^2; for neighbours filling a disk of radius rho
// uniformly var(t) = rho^2 / 4, hence k = 2 sqrt(pc1) / rho [1/m] (the conversion used here).
//
// Counters: wall_ms (mean per call; PCL's split into tree_ms, normals_ms, curv_ms), med_err /
// p90_err (relative error of |k| against 1 / R on the cap's interior pixels), n_interior, and on
// BM_Pcl ratio (PCL wall time / ours) and pc1_med with pc1_expected = rho^2 / (4 R^2).
//
// BM_Pcl's ratio is against BM_Ours/22 (the default options).
//
// Run: pcl_compare --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>
#include <pcl/features/normal_3d.h>
#include <pcl/features/principal_curvatures.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <opencv2/core.hpp>
#include <vector>

#include "perception/surface/surface.h"
#include "tests/support/synthetic_depth.h"

namespace {

constexpr double kRadius = 0.10;  ///< [m] sphere radius (the brief)
constexpr double kTop = 0.06;     ///< [m] cap top above the table; base plane at 5 mm
/// [m] the cap meets its base plane at r = sqrt(R^2 - (R - (top - base))^2) = 89 mm; interior
/// pixels are those within 50 mm of the axis: 39 mm from the rim is more than one 22 px B-spline
/// patch (~35 mm at this depth) and far more than the PCL search radius, so neither method's
/// neighbourhood reaches the rim's crease.
constexpr double kInteriorRadius = 0.05;
/// [m] PCL search radius for normals and curvatures (the brief's 1 cm; ~6 px at 0.95 m).
constexpr double kPclRadius = 0.01;

struct Scene {
  cb::Frame frame;
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud;
  pcl::IndicesPtr cloth;      ///< cloud indices (v * width + u) of the cloth pixels
  std::vector<int> interior;  ///< pixel indices of the cap's interior
};

// Built once (static), outside every timing loop.
const Scene& GetScene() {
  static const Scene scene = [] {
    Scene s;
    const cb::CameraModel cam = cb::CameraModel::DefaultOverhead();
    // The cloth: a 0.3 x 0.3 m sheet 5 mm thick with the cap in its middle.
    s.frame = cb::testing::RenderHeightField(cam, cb::testing::SphereCap(kRadius, kTop),
                                             cb::testing::Rectangle(0.3, 0.3));
    s.cloud.reset(new pcl::PointCloud<pcl::PointXYZ>(cam.width, cam.height));
    s.cloud->is_dense = false;
    s.cloth.reset(new pcl::Indices);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (int v = 0; v < cam.height; ++v) {
      for (int u = 0; u < cam.width; ++u) {
        const float z = s.frame.depth.at<float>(v, u);
        pcl::PointXYZ& p = s.cloud->at(u, v);
        if (!std::isfinite(z)) {
          p.x = p.y = p.z = nan;
          continue;
        }
        const Eigen::Vector3d c = cam.Backproject(u, v, z);  // camera frame [m]
        p.x = static_cast<float>(c.x());
        p.y = static_cast<float>(c.y());
        p.z = static_cast<float>(c.z());
        if (s.frame.mask.at<uint8_t>(v, u) == 0) continue;
        const int i = v * cam.width + u;
        s.cloth->push_back(i);
        const Eigen::Vector3d w = cam.world_T_camera * c;
        if (std::hypot(w.x(), w.y()) < kInteriorRadius) s.interior.push_back(i);
      }
    }
    return s;
  }();
  return scene;
}

double Quantile(std::vector<double> x, double q) {
  if (x.empty()) return std::numeric_limits<double>::quiet_NaN();
  const size_t k = std::min(x.size() - 1, static_cast<size_t>(q * (x.size() - 1) + 0.5));
  std::nth_element(x.begin(), x.begin() + static_cast<long>(k), x.end());
  return x[k];
}

double g_ours_ms = 0;  // BM_Ours' mean wall time, for BM_Pcl's ratio counter

void BM_Ours(benchmark::State& state) {
  cv::setNumThreads(1);
  const Scene& s = GetScene();
  cb::perception::SurfaceOptions options;
  options.stop_after = cb::perception::SurfaceStage::kCurvatures;
  options.bspline.patch_size = static_cast<int>(state.range(0));  // 22 = the default
  cb::perception::SurfaceMaps maps;
  double total_ms = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    maps = cb::perception::ComputeSurfaceMaps(s.frame, options);
    total_ms +=
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    benchmark::DoNotOptimize(maps.k_max.data);
  }
  std::vector<double> err;
  const int w = s.frame.depth.cols;
  for (int i : s.interior) {
    if (maps.valid.at<uint8_t>(i / w, i % w) == 0) continue;
    const double k = std::abs(maps.k_max.at<float>(i / w, i % w));
    err.push_back(std::abs(k * kRadius - 1.0));
  }
  const double ms = total_ms / static_cast<double>(state.iterations());
  if (state.range(0) == cb::perception::BSplineFitOptions{}.patch_size) g_ours_ms = ms;
  state.counters["wall_ms"] = ms;
  state.counters["n_interior"] = static_cast<double>(err.size());
  state.counters["med_err"] = Quantile(err, 0.5);
  state.counters["p90_err"] = Quantile(err, 0.9);
}
// Arg: B-spline patch size [px]; the default 22 and 11 (less smoothing bias on this sphere).
BENCHMARK(BM_Ours)->Arg(22)->Arg(11)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Pcl(benchmark::State& state) {
  const Scene& s = GetScene();
  pcl::PointCloud<pcl::Normal>::Ptr normals(new pcl::PointCloud<pcl::Normal>);
  pcl::PointCloud<pcl::PrincipalCurvatures> curv;
  double total_ms = 0, tree_ms = 0, normals_ms = 0;
  using Clock = std::chrono::steady_clock;
  auto ms_since = [](Clock::time_point t) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
  };
  for (auto _ : state) {
    const auto t0 = Clock::now();
    // Built here explicitly to time it; both features then reuse it (Feature::initCompute only
    // rebuilds when the search surface changes).
    pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
    tree->setInputCloud(s.cloud);
    tree_ms += ms_since(t0);
    pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
    ne.setInputCloud(s.cloud);
    ne.setIndices(s.cloth);
    ne.setSearchMethod(tree);
    ne.setRadiusSearch(kPclRadius);
    ne.setViewPoint(0, 0, 0);  // the camera: normals point towards it
    ne.compute(*normals);      // one normal per index, in index order
    normals_ms += ms_since(t0);
    // PrincipalCurvaturesEstimation needs a normal per point of its search surface: scatter
    // the cloth normals into an organised normal cloud (NaN elsewhere).
    pcl::PointCloud<pcl::Normal>::Ptr all(
        new pcl::PointCloud<pcl::Normal>(s.cloud->width, s.cloud->height));
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (auto& n : all->points) n.normal_x = n.normal_y = n.normal_z = n.curvature = nan;
    for (size_t j = 0; j < s.cloth->size(); ++j) (*all)[(*s.cloth)[j]] = (*normals)[j];
    pcl::PrincipalCurvaturesEstimation<pcl::PointXYZ, pcl::Normal, pcl::PrincipalCurvatures> pc;
    pc.setInputCloud(s.cloud);
    pc.setInputNormals(all);
    pc.setIndices(s.cloth);
    pc.setSearchMethod(tree);
    pc.setRadiusSearch(kPclRadius);
    pc.compute(curv);
    benchmark::DoNotOptimize(curv.points.data());
    total_ms += ms_since(t0);
  }
  // curv[j] belongs to cloud index (*s.cloth)[j]; map the interior pixels to j.
  std::vector<int> slot(s.cloud->size(), -1);
  for (size_t j = 0; j < s.cloth->size(); ++j) slot[(*s.cloth)[j]] = static_cast<int>(j);
  std::vector<double> err, pc1s;
  for (int i : s.interior) {
    const int j = slot[i];
    if (j < 0 || !std::isfinite(curv[j].pc1)) continue;
    const double pc1 = curv[j].pc1;
    pc1s.push_back(pc1);
    const double k = 2.0 * std::sqrt(pc1) / kPclRadius;  // disk model, see the header comment
    err.push_back(std::abs(k * kRadius - 1.0));
  }
  const double n = static_cast<double>(state.iterations());
  const double ms = total_ms / n;
  state.counters["wall_ms"] = ms;
  state.counters["tree_ms"] = tree_ms / n;                    // KdTree build over the cloud
  state.counters["normals_ms"] = (normals_ms - tree_ms) / n;  // NormalEstimation
  state.counters["curv_ms"] = (total_ms - normals_ms) / n;    // scatter + curvatures
  if (g_ours_ms > 0) state.counters["ratio"] = ms / g_ours_ms;
  state.counters["n_interior"] = static_cast<double>(err.size());
  state.counters["med_err"] = Quantile(err, 0.5);
  state.counters["p90_err"] = Quantile(err, 0.9);
  state.counters["pc1_med"] = Quantile(pc1s, 0.5);
  state.counters["pc1_expected"] = kPclRadius * kPclRadius / (4 * kRadius * kRadius);
}
BENCHMARK(BM_Pcl)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  cb::perception::KeepFreedMemory();  // as the app does (see surface.h)
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
