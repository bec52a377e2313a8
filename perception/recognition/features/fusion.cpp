// The fused L-S-T-B feature vector (thesis 5.4.2): LBP 174, SI 9, TSD 100, BSP/LLC 256.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>

#include "cell/error.h"
#include "perception/recognition/features/features.h"

namespace cb::perception::recognition {

int FeatureLayout::Dimension() const {
  int d = 0;
  for (const FeatureBlock& b : blocks) d += b.dimension;
  return d;
}

std::string FeatureLayout::ToString() const {
  std::string s;
  for (const FeatureBlock& b : blocks)
    s += (s.empty() ? "" : ",") + b.name + ":" + std::to_string(b.dimension);
  return s;
}

FeatureLayout FeatureLayout::Parse(const std::string& text) {
  FeatureLayout l;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const size_t colon = item.find(':');
    if (colon == std::string::npos || colon == 0)
      throw Error("feature layout '" + text + "': expected name:dimension, got '" + item + "'");
    FeatureBlock b;
    b.name = item.substr(0, colon);
    try {
      size_t used = 0;
      b.dimension = std::stoi(item.substr(colon + 1), &used);
      if (used != item.size() - colon - 1) throw std::invalid_argument("trailing");
    } catch (const std::exception&) {
      throw Error("feature layout '" + text + "': bad dimension in '" + item + "'");
    }
    if (b.dimension < 1) throw Error("feature layout '" + text + "': dimension < 1 in '" + item + "'");
    l.blocks.push_back(b);
  }
  if (l.blocks.empty()) throw Error("feature layout '" + text + "': no blocks");
  return l;
}

FeatureLayout FeatureLayout::Lstb() {
  return FeatureLayout{{{"lbp", 3 * kLbpBins}, {"si", 9}, {"tsd", 100}, {"bsp", 256}}};
}

bool FeatureLayout::operator==(const FeatureLayout& o) const {
  if (blocks.size() != o.blocks.size()) return false;
  for (size_t i = 0; i < blocks.size(); ++i)
    if (blocks[i].name != o.blocks[i].name || blocks[i].dimension != o.blocks[i].dimension)
      return false;
  return true;
}

bool FeatureOptions::IsValid(std::string* why) const {
  return surface.IsValid(why) && lbp.IsValid(why) && tsd.IsValid(why) && bsp.IsValid(why) &&
         llc.IsValid(why);
}

std::string FeatureTimings::Summary() const {
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "surface %.1f si %.1f lbp %.1f tsd %.1f bsp %.1f llc %.1f total %.1f ms",
                surface_ms, si_ms, lbp_ms, tsd_ms, bsp_ms, llc_ms, total_ms);
  return buf;
}

Eigen::VectorXd FeatureVector::Block(const std::string& name) const {
  int at = 0;
  for (const FeatureBlock& b : layout.blocks) {
    if (b.name == name) return values.segment(at, b.dimension);
    at += b.dimension;
  }
  throw Error("feature vector has no block '" + name + "' (layout " + layout.ToString() + ")");
}

namespace {
using Clock = std::chrono::steady_clock;
double Ms(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}
}  // namespace

FeatureVector ComputeFeatures(const SurfaceMaps& maps, const Codebook& codebook,
                              const FeatureOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw Error(why);
  const FeatureLayout layout = FeatureLayout::Lstb();
  if (options.lbp.levels * kLbpBins != layout.blocks[0].dimension || options.tsd.bins != 10)
    throw Error("ComputeFeatures: the L-S-T-B layout needs 3 LBP levels and 10 TSD bins");
  if (codebook.K() != 256 || codebook.D() != 25)
    throw Error("ComputeFeatures: the BSP codebook must have K = 256 words of D = 25 (it has K = " +
                std::to_string(codebook.K()) + ", D = " + std::to_string(codebook.D()) + ")");
  FeatureVector out;
  out.layout = layout;
  out.values = Eigen::VectorXd::Zero(layout.Dimension());
  if (maps.valid.empty() || cv::countNonZero(maps.valid) == 0) return out;
  const auto t0 = Clock::now();
  out.values.segment(0, 174) = LbpHistogram(maps.depth, maps.valid, options.lbp);
  const auto t1 = Clock::now();
  out.values.segment(174, 9) = ShapeIndexHistogram(maps);
  const auto t2 = Clock::now();
  out.values.segment(183, 100) = TsdHistogram(maps, options.tsd);
  const auto t3 = Clock::now();
  const Eigen::MatrixXf bsp = BspDescriptors(maps, options.bsp);
  const auto t4 = Clock::now();
  out.values.segment(283, 256) = LlcSumPool(bsp, codebook, options.llc);
  const auto t5 = Clock::now();
  out.ridge_points = maps.ridges.empty() ? 0 : cv::countNonZero(maps.ridges);
  out.bsp_descriptors = static_cast<int>(bsp.rows());
  out.timings.lbp_ms = Ms(t0, t1);
  out.timings.si_ms = Ms(t1, t2);
  out.timings.tsd_ms = Ms(t2, t3);
  out.timings.bsp_ms = Ms(t3, t4);
  out.timings.llc_ms = Ms(t4, t5);
  out.timings.total_ms = Ms(t0, t5);
  return out;
}

FeatureVector ComputeFeatures(const Frame& frame, const Codebook& codebook,
                              const FeatureOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw Error(why);
  const auto t0 = Clock::now();
  SurfaceOptions so = options.surface;
  so.stop_after = SurfaceStage::kContours;
  const SurfaceMaps maps = ComputeSurfaceMaps(frame, so);
  const auto t1 = Clock::now();
  FeatureVector out = ComputeFeatures(maps, codebook, options);
  out.timings.surface_ms = Ms(t0, t1);
  out.timings.total_ms += out.timings.surface_ms;
  return out;
}

}  // namespace cb::perception::recognition
