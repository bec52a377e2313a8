// The surface stage chain (thesis 3.5, 4.4.1-4.4.3).
#include "perception/surface/surface.h"

#include <chrono>
#include <cstdio>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "cell/error.h"

namespace cb::perception {
namespace {

using Clock = std::chrono::steady_clock;

double Ms(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

// Zero maps of the image size for every stage that was asked for, when there is no data.
void FillEmpty(const cv::Size size, SurfaceStage last, SurfaceMaps* m) {
  auto f = [&] { return cv::Mat::zeros(size, CV_32F); };
  auto b = [&] { return cv::Mat::zeros(size, CV_8U); };
  m->valid = b();
  m->depth = f();
  if (last >= SurfaceStage::kMetric) {
    m->height = f(), m->fx = f(), m->fy = f(), m->fxx = f(), m->fyy = f(), m->fxy = f();
    m->jacobian = cv::Mat::zeros(size, CV_32FC4);
  }
  if (last >= SurfaceStage::kCurvatures) {
    m->mean_curvature = f(), m->gaussian_curvature = f(), m->k_max = f(), m->k_min = f();
    m->k_max_direction = f();
  }
  if (last >= SurfaceStage::kShapeIndex) {
    m->shape_index = f();
    m->shape_type = cv::Mat(size, CV_8U, cv::Scalar(static_cast<uint8_t>(ShapeType::kNone)));
  }
  if (last >= SurfaceStage::kRidges) m->ridges = b();
  if (last >= SurfaceStage::kContours) m->contours = b();
}

}  // namespace

void KeepFreedMemory() {
#if defined(__GLIBC__)
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
#endif
}

std::string StageTimings::Summary() const {
  char buf[200];
  std::snprintf(
      buf, sizeof(buf),
      "pre %.2f fit %.2f metric %.2f curv %.2f si %.2f ridge %.2f cont %.2f total %.2f ms",
      preprocess_ms, fit_ms, metric_ms, curvature_ms, shape_index_ms, ridges_ms, contours_ms,
      total_ms);
  return buf;
}

SurfaceOptions SurfaceOptions::KinectVga() {
  SurfaceOptions o;
  o.bspline.patch_size = 46;
  return o;
}

bool SurfaceOptions::IsValid(std::string* why) const {
  if (!preprocess.IsValid(why) || !bspline.IsValid(why) || !gaussian.IsValid(why) ||
      !curvature.IsValid(why) || !shape_index.IsValid(why) || !ridges.IsValid(why) ||
      !contours.IsValid(why))
    return false;
  if (derivatives != DerivativeMethod::kBSpline && derivatives != DerivativeMethod::kGaussian) {
    if (why) *why = "SurfaceOptions: unknown derivative method";
    return false;
  }
  if (stop_after < SurfaceStage::kPreprocess || stop_after > SurfaceStage::kContours) {
    if (why) *why = "SurfaceOptions: stop_after is not a stage";
    return false;
  }
  return true;
}

SurfaceMaps ComputeSurfaceMaps(const Frame& frame, const SurfaceOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw Error("ComputeSurfaceMaps: invalid options: " + why);
  const auto t0 = Clock::now();
  SurfaceMaps maps;
  const PreprocessedDepth pre = Preprocess(frame, options.preprocess);
  const auto t1 = Clock::now();
  maps.timings.preprocess_ms = Ms(t0, t1);
  const SurfaceStage last = options.stop_after;
  if (pre.empty()) {
    FillEmpty(frame.depth.size(), last, &maps);
    maps.timings.total_ms = Ms(t0, Clock::now());
    return maps;
  }
  maps.valid = pre.valid;
  maps.depth = pre.depth;
  maps.reference_depth = pre.reference_depth;
  maps.pixel_pitch = pre.reference_depth / frame.camera.fx;
  auto done = [&](SurfaceStage s) {
    if (last > s) return false;
    maps.timings.total_ms = Ms(t0, Clock::now());
    return true;
  };
  if (done(SurfaceStage::kPreprocess)) return maps;

  auto t = Clock::now();
  const PixelDerivatives d = options.derivatives == DerivativeMethod::kBSpline
                                 ? FitBSplineSurface(pre.depth, options.bspline, pre.valid)
                                 : GaussianDerivatives(pre.depth, options.gaussian);
  maps.timings.fit_ms = Ms(t, Clock::now());
  if (done(SurfaceStage::kFit)) return maps;

  t = Clock::now();
  ToMetricDerivatives(d, pre.valid, frame.camera, &maps);
  maps.timings.metric_ms = Ms(t, Clock::now());
  if (done(SurfaceStage::kMetric)) return maps;

  t = Clock::now();
  ComputeCurvatures(options.curvature, frame.camera, &maps);
  maps.timings.curvature_ms = Ms(t, Clock::now());
  if (done(SurfaceStage::kCurvatures)) return maps;

  t = Clock::now();
  ComputeShapeIndex(options.shape_index, &maps);
  maps.timings.shape_index_ms = Ms(t, Clock::now());
  if (done(SurfaceStage::kShapeIndex)) return maps;

  t = Clock::now();
  DetectRidges(options.ridges, frame.camera, &maps);
  maps.timings.ridges_ms = Ms(t, Clock::now());
  if (done(SurfaceStage::kRidges)) return maps;

  t = Clock::now();
  DetectContours(options.contours, &maps);
  maps.timings.contours_ms = Ms(t, Clock::now());
  done(SurfaceStage::kContours);
  return maps;
}

}  // namespace cb::perception
