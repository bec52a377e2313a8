#include "perception/wrinkles/wrinkles.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>

#include "cell/error.h"

namespace cb::perception {
namespace {

bool SetWhy(std::string* why, const std::string& text) {
  if (why) *why = text;
  return false;
}

double MsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// Concave types of thesis 4.4.3: cup, trough, rut, saddle rut, saddle.
bool IsConcaveType(uint8_t t) { return t <= static_cast<uint8_t>(ShapeType::kSaddle); }

void CheckSize(const cv::Mat& m, const cv::Size& size, const char* what) {
  if (!m.empty() && m.size() != size) {
    throw Error(std::string("ExtractWrinkles: SurfaceMaps::") + what + " is " +
                std::to_string(m.cols) + "x" + std::to_string(m.rows) + " but the frame is " +
                std::to_string(size.width) + "x" + std::to_string(size.height));
  }
}

struct WalkResult {
  bool found = false;
  Eigen::Vector2d px = Eigen::Vector2d::Zero();
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  double path = 0;  // [m] 3D path length from the start
};

}  // namespace

std::string WrinkleTimings::Summary() const {
  char buf[160];
  std::snprintf(buf, sizeof(buf),
                "track %.2f group %.2f fit %.2f trip %.2f meas %.2f total %.2f ms", tracking_ms,
                grouping_ms, fitting_ms, triplets_ms, measures_ms, total_ms);
  return buf;
}

bool TripletOptions::IsValid(std::string* why) const {
  if (!(max_search_distance > 0 && max_search_distance <= 1.0))
    return SetWhy(why, "triplets.max_search_distance must be in (0, 1] m");
  if (!(step_px > 0 && step_px <= 1.0)) return SetWhy(why, "triplets.step_px must be in (0, 1]");
  if (!(refine_window_px >= 0 && refine_window_px <= 20))
    return SetWhy(why, "triplets.refine_window_px must be in [0, 20]");
  if (!(ridge_exclusion_px >= 0 && std::isfinite(ridge_exclusion_px)))
    return SetWhy(why, "triplets.ridge_exclusion_px must be finite and >= 0");
  if (!(max_ridge_offset_px >= 0.5 && max_ridge_offset_px <= 10))
    return SetWhy(why, "triplets.max_ridge_offset_px must be in [0.5, 10]");
  return true;
}

bool MeasureOptions::IsValid(std::string* why) const {
  if (!(coeff_spring > 0 && std::isfinite(coeff_spring)))
    return SetWhy(why, "measure.coeff_spring must be finite and > 0");
  if (min_triplets < 0) return SetWhy(why, "measure.min_triplets must be >= 0");
  if (!(min_mean_height >= 0 && std::isfinite(min_mean_height)))
    return SetWhy(why, "measure.min_mean_height must be finite and >= 0");
  return true;
}

bool WrinkleOptions::IsValid(std::string* why) const {
  return junction.IsValid(why) && grouping.IsValid(why) && curve.IsValid(why) &&
         triplets.IsValid(why) && measure.IsValid(why);
}

SurfaceSampler::SurfaceSampler(const Frame& frame, const SurfaceMaps& maps,
                               bool use_smoothed_height)
    : frame_(frame) {
  const cv::Size size = frame.depth.size();
  if (!maps.valid.empty() && maps.valid.size() == size && maps.valid.type() == CV_8U) {
    valid_ = maps.valid;
  } else if (!frame.depth.empty()) {
    valid_ = cv::Mat::zeros(size, CV_8U);
    for (int v = 0; v < size.height; ++v)
      for (int u = 0; u < size.width; ++u)
        valid_.at<uint8_t>(v, u) =
            std::isfinite(frame.depth.at<float>(v, u)) &&
                    (frame.mask.empty() || frame.mask.at<uint8_t>(v, u))
                ? 255
                : 0;
  }
  if (use_smoothed_height && !maps.height.empty() && maps.height.size() == size &&
      maps.height.type() == CV_32F) {
    z_ = -maps.height;  // h = -z (surface_maps.h)
  } else {
    z_ = frame.depth;
  }
}

bool SurfaceSampler::Valid(int u, int v) const {
  return !valid_.empty() && u >= 0 && v >= 0 && u < valid_.cols && v < valid_.rows &&
         valid_.at<uint8_t>(v, u) != 0;
}

double SurfaceSampler::Depth(int u, int v) const {
  if (!Valid(u, v) || z_.empty()) return std::numeric_limits<double>::quiet_NaN();
  return z_.at<float>(v, u);
}

bool SurfaceSampler::Point(double u, double v, Eigen::Vector3d* p) const {
  if (z_.empty()) return false;
  const int u0 = static_cast<int>(std::floor(u)), v0 = static_cast<int>(std::floor(v));
  const double fu = u - u0, fv = v - v0;
  double sw = 0, sz = 0;
  for (int dv = 0; dv <= 1; ++dv) {
    for (int du = 0; du <= 1; ++du) {
      const double w = (du ? fu : 1 - fu) * (dv ? fv : 1 - fv);
      const double z = Depth(u0 + du, v0 + dv);
      if (w > 0 && std::isfinite(z) && z > 0) {
        sw += w;
        sz += w * z;
      }
    }
  }
  if (sw < 1e-9) {  // exactly on a pixel centre whose weightless neighbours are invalid
    const double z = Depth(static_cast<int>(std::lround(u)), static_cast<int>(std::lround(v)));
    if (!(std::isfinite(z) && z > 0)) return false;
    *p = frame_.camera.Backproject(u, v, z);
    return true;
  }
  *p = frame_.camera.Backproject(u, v, sz / sw);
  return true;
}

std::vector<Triplet> MatchTriplets(const SurfaceMaps& maps, const SurfaceSampler& sampler,
                                   const CurvePiece& piece, const cv::Mat& wrinkle_labels,
                                   int own_label, const Eigen::Vector3d& up_camera,
                                   const TripletOptions& options, double sample_step_px) {
  std::vector<Triplet> out;
  if (maps.contours.empty() || maps.pixel_pitch <= 0) return out;
  const PolyCurve& c = piece.curve;
  const int w = maps.contours.cols, h = maps.contours.rows;
  const double max_px = options.max_search_distance / maps.pixel_pitch;
  const int n_steps = static_cast<int>(std::ceil(max_px / options.step_px));
  const int off = static_cast<int>(std::ceil(options.max_ridge_offset_px));
  const double off2 = options.max_ridge_offset_px * options.max_ridge_offset_px;
  const double excl2 = options.ridge_exclusion_px * options.ridge_exclusion_px;
  auto is_contour = [&](int u, int v) {
    return u >= 0 && v >= 0 && u < w && v < h && maps.contours.at<uint8_t>(v, u) != 0;
  };
  const bool have_d2 = !maps.fxx.empty() && !maps.fyy.empty() && !maps.fxy.empty() &&
                       maps.fxx.type() == CV_32F && maps.fyy.type() == CV_32F &&
                       maps.fxy.type() == CV_32F;
  // Bilinear value of a CV_32F map over the valid neighbours; false if none.
  auto sample = [&](const cv::Mat& m, const Eigen::Vector2d& q, double* out) {
    const int u0 = static_cast<int>(std::floor(q.x())), v0 = static_cast<int>(std::floor(q.y()));
    const double fu = q.x() - u0, fv = q.y() - v0;
    double sw = 0, sv = 0;
    for (int dv = 0; dv <= 1; ++dv) {
      for (int du = 0; du <= 1; ++du) {
        const double wgt = (du ? fu : 1 - fu) * (dv ? fv : 1 - fv);
        if (wgt <= 0 || !sampler.Valid(u0 + du, v0 + dv)) continue;
        sw += wgt;
        sv += wgt * m.at<float>(v0 + dv, u0 + du);
      }
    }
    if (sw < 1e-9) return false;
    *out = sv / sw;
    return true;
  };
  const int refine_steps = static_cast<int>(std::ceil(options.refine_window_px / options.step_px));
  struct Step {
    Eigen::Vector2d q;
    double path = 0;
    double d2 = 0;
    bool has_d2 = false;
    bool contour = false;
  };
  std::vector<Step> steps;
  auto walk = [&](const Eigen::Vector2d& start, const Eigen::Vector3d& start3,
                  const Eigen::Vector2d& dir) {
    WalkResult r;
    // Second derivative of h along the (image = metric x-y) direction: h_nn = n^T H n.
    auto d2_at = [&](const Eigen::Vector2d& q, double* d2) {
      double xx, yy, xy;
      if (!have_d2 || !sample(maps.fxx, q, &xx) || !sample(maps.fyy, q, &yy) ||
          !sample(maps.fxy, q, &xy))
        return false;
      *d2 = xx * dir.x() * dir.x() + 2 * xy * dir.x() * dir.y() + yy * dir.y() * dir.y();
      return true;
    };
    steps.clear();
    Step s0;
    s0.q = start;
    s0.has_d2 = d2_at(start, &s0.d2);
    steps.push_back(s0);
    Eigen::Vector3d prev3 = start3;
    int pu = static_cast<int>(std::lround(start.x())), pv = static_cast<int>(std::lround(start.y()));
    int event = -1;
    for (int k = 1; k <= n_steps; ++k) {
      Step st;
      st.q = start + (k * options.step_px) * dir;
      const int u = static_cast<int>(std::lround(st.q.x())), v = static_cast<int>(std::lround(st.q.y()));
      if (!sampler.Valid(u, v)) break;
      Eigen::Vector3d q3;
      if (!sampler.Point(st.q.x(), st.q.y(), &q3)) break;
      st.path = steps.back().path + (q3 - prev3).norm();
      prev3 = q3;
      st.has_d2 = d2_at(st.q, &st.d2);
      st.contour = is_contour(u, v);
      // A diagonal move between pixels could slip through an 8-connected contour line: test
      // the two pixels beside the move too.
      const bool hit = st.contour || (u != pu && v != pv && (is_contour(pu, v) || is_contour(u, pv)));
      steps.push_back(st);
      if (event < 0) {
        if (hit || (!maps.shape_type.empty() && IsConcaveType(maps.shape_type.at<uint8_t>(v, u)))) {
          event = k;
        } else if (!maps.ridges.empty() && maps.ridges.at<uint8_t>(v, u) &&
                   (st.q - start).squaredNorm() > excl2) {
          break;  // crossed into a neighbouring wrinkle's crest
        }
      }
      if (event >= 0 && k >= event + std::max(refine_steps, 1)) break;
      pu = u;
      pv = v;
    }
    if (event < 0) return r;
    const int last = static_cast<int>(steps.size()) - 1;
    // The zero crossing nearest to the map event, within the refinement window.
    double best_pos = -1, best_dist = 1e300;
    for (int j = std::max(1, event - refine_steps); j <= std::min(last, event + refine_steps) &&
                                                    refine_steps > 0;
         ++j) {
      const Step& a = steps[j - 1];
      const Step& b = steps[j];
      if (!a.has_d2 || !b.has_d2 || !(a.d2 < 0 && b.d2 >= 0)) continue;
      const double lambda = a.d2 / (a.d2 - b.d2);
      const double pos = j - 1 + lambda;
      if (std::abs(pos - event) < best_dist) {
        best_dist = std::abs(pos - event);
        best_pos = pos;
      }
    }
    double pos;
    if (best_pos >= 0) {
      pos = best_pos;
    } else if (steps[event].contour) {
      // The middle of the run of steps inside the contour line, so that a one-pixel-wide line
      // is not met half a pixel early on average.
      int k_end = event;
      while (k_end + 1 <= last && steps[k_end + 1].contour) ++k_end;
      pos = 0.5 * (event + k_end);
    } else {
      pos = event;
    }
    const int j0 = std::min(static_cast<int>(std::floor(pos)), last);
    const int j1 = std::min(j0 + 1, last);
    const double f = pos - j0;
    r.px = start + (pos * options.step_px) * dir;
    if (!sampler.Point(r.px.x(), r.px.y(), &r.point)) return r;
    r.path = (1 - f) * steps[j0].path + f * steps[j1].path;
    r.found = true;
    return r;
  };
  const int n = std::max(2, static_cast<int>(std::ceil((c.x_max - c.x_min) / sample_step_px)) + 1);
  for (int i = 0; i < n; ++i) {
    const double x = c.x_min + (c.x_max - c.x_min) * i / (n - 1);
    const Eigen::Vector2d p = c.Point(x);
    const int pu = static_cast<int>(std::lround(p.x())), pv = static_cast<int>(std::lround(p.y()));
    if (!sampler.Valid(pu, pv)) continue;
    // Only samples supported by the wrinkle's own ridge pixels.
    bool supported = false;
    for (int dv = -off; dv <= off && !supported; ++dv) {
      for (int du = -off; du <= off && !supported; ++du) {
        const int u = pu + du, v = pv + dv;
        if (u < 0 || v < 0 || u >= w || v >= h) continue;
        if (wrinkle_labels.at<int>(v, u) != own_label) continue;
        const double dx = u - p.x(), dy = v - p.y();
        supported = dx * dx + dy * dy <= off2;
      }
    }
    if (!supported) continue;
    Eigen::Vector3d r3;
    if (!sampler.Point(p.x(), p.y(), &r3)) continue;
    const Eigen::Vector2d nrm = c.Normal(x);
    const WalkResult a = walk(p, r3, nrm);
    if (!a.found) continue;
    const WalkResult b = walk(p, r3, -nrm);
    if (!b.found) continue;
    Triplet t;
    t.ridge_px = p;
    t.contour_a_px = a.px;
    t.contour_b_px = b.px;
    t.ridge = r3;
    t.contour_a = a.point;
    t.contour_b = b.point;
    const Eigen::Vector3d ab = t.contour_b - t.contour_a;
    const double cw = ab.norm();
    if (!(cw > 0)) continue;
    // Height of the embedded triangle: 2 x area / c (Heron's formula gives the same area; the
    // printed Eq. 3.8 lacks its square root).
    const double area = 0.5 * ab.cross(t.ridge - t.contour_a).norm();
    t.width = cw;
    t.height = 2 * area / cw;
    // A wrinkle is convex: the ridge point must lie above the chord between the contours.
    const Eigen::Vector3d foot = t.contour_a + ((t.ridge - t.contour_a).dot(ab) / (cw * cw)) * ab;
    if ((t.ridge - foot).dot(up_camera) <= 0) continue;
    t.geodesic = a.path + b.path;
    out.push_back(t);
  }
  return out;
}

void MeasureWrinkle(const MeasureOptions& options, Wrinkle* w) {
  w->length = 0;
  for (size_t i = 1; i < w->polyline.size(); ++i) w->length += (w->polyline[i] - w->polyline[i - 1]).norm();
  w->mean_width = w->mean_height = w->volume = w->flattening_distance = w->score = 0;
  const size_t nt = w->triplets.size();
  if (nt == 0) return;
  double sw = 0, sh = 0, swh = 0, sflat = 0;
  for (const Triplet& t : w->triplets) {
    sw += t.width;
    sh += t.height;
    swh += t.width * t.height;
    sflat += t.geodesic - t.width;  // G - E (Eq. 4.7); E = |c_l - c_r| = the triplet width
  }
  w->mean_width = sw / nt;    // Eq. 4.3
  w->mean_height = sh / nt;   // Eq. 4.3
  w->volume = w->length * swh / nt;  // Eq. 4.6
  w->flattening_distance = sflat / nt * options.coeff_spring;  // Eq. 4.7
  // Eq. 3.9 in millimetres: ln(length [mm] x mean height [mm]).
  const double lh = (w->length * 1e3) * (w->mean_height * 1e3);
  w->score = lh > 0 ? std::log(lh) : 0.0;
}

std::vector<Wrinkle> ExtractWrinkles(const Frame& frame, const SurfaceMaps& maps,
                                     const WrinkleOptions& options, WrinkleTimings* timings) {
  const auto t_start = std::chrono::steady_clock::now();
  std::string why;
  if (!options.IsValid(&why)) throw Error("ExtractWrinkles: invalid options: " + why);
  WrinkleTimings tm;
  std::vector<Wrinkle> wrinkles;
  auto finish = [&]() {
    tm.total_ms = MsSince(t_start);
    if (timings) *timings = tm;
    return wrinkles;
  };
  if (maps.ridges.empty() || frame.depth.empty() || !(maps.pixel_pitch > 0) ||
      !std::isfinite(maps.pixel_pitch))
    return finish();
  const cv::Size size = frame.depth.size();
  CheckSize(maps.ridges, size, "ridges");
  CheckSize(maps.shape_type, size, "shape_type");
  CheckSize(maps.contours, size, "contours");
  CheckSize(maps.valid, size, "valid");
  CheckSize(maps.height, size, "height");
  if (maps.ridges.type() != CV_8U || (!maps.contours.empty() && maps.contours.type() != CV_8U) ||
      (!maps.shape_type.empty() && maps.shape_type.type() != CV_8U) ||
      (!maps.valid.empty() && maps.valid.type() != CV_8U) ||
      (!maps.height.empty() && maps.height.type() != CV_32F) || frame.depth.type() != CV_32F)
    throw Error("ExtractWrinkles: map types must be CV_8U (ridges, contours, shape_type, valid) "
                "and CV_32F (height, frame depth)");

  // Stage 1: junction cut (Fig. 4.5) and tracking (Alg. 3).
  auto t0 = std::chrono::steady_clock::now();
  const JunctionCut cut = CutRidgesAtJunctions(maps.ridges, maps.shape_type, options.junction);
  const std::vector<RidgeSegment> segments = TrackRidgeSegments(cut.ridges);
  tm.tracking_ms = MsSince(t0);

  // Stage 2: re-join at junctions, then Alg. 4 / Eq. 3.7.
  t0 = std::chrono::steady_clock::now();
  const std::vector<int> initial = RejoinAtJunctions(segments, cut, options.junction);
  const std::vector<std::vector<cv::Point>> groups =
      GroupSegments(segments, initial, maps.shape_type, maps.pixel_pitch, options.grouping);
  tm.grouping_ms = MsSince(t0);

  // Stage 3: curves (Eq. 4.1) with the Hough split (Alg. 6), sampled; minimum length.
  t0 = std::chrono::steady_clock::now();
  const SurfaceSampler sampler(frame, maps, options.triplets.use_smoothed_height);
  struct Candidate {
    CurvePiece piece;
    Wrinkle w;
  };
  std::vector<Candidate> cands;
  for (const auto& g : groups) {
    std::vector<Eigen::Vector2d> pts;
    pts.reserve(g.size());
    for (const cv::Point& p : g) pts.emplace_back(p.x, p.y);
    for (CurvePiece& piece : FitAndSplit(pts, options.curve)) {
      Candidate c;
      const PolyCurve& pc = piece.curve;
      const int n = std::max(
          2, static_cast<int>(std::ceil((pc.x_max - pc.x_min) / options.curve.sample_step_px)) + 1);
      for (int i = 0; i < n; ++i) {
        const double x = pc.x_min + (pc.x_max - pc.x_min) * i / (n - 1);
        const Eigen::Vector2d p = pc.Point(x);
        c.w.polyline_px.push_back(p);
        Eigen::Vector3d p3;
        if (sampler.Point(p.x(), p.y(), &p3)) c.w.polyline.push_back(p3);
      }
      double length = 0;
      for (size_t i = 1; i < c.w.polyline.size(); ++i)
        length += (c.w.polyline[i] - c.w.polyline[i - 1]).norm();
      if (length < options.curve.min_length) continue;
      c.w.end_a_px = c.w.polyline_px.front();
      c.w.end_b_px = c.w.polyline_px.back();
      c.w.centre_px = pc.Point(std::clamp(0.0, pc.x_min, pc.x_max));
      c.w.direction_px = pc.axis;
      c.w.pixel_count = static_cast<int>(piece.points.size());
      c.w.fit_rmse_px = pc.rmse_px;
      c.piece = std::move(piece);
      cands.push_back(std::move(c));
    }
  }
  tm.fitting_ms = MsSince(t0);

  // Stage 4: triplets (Alg. 5 along the curve normal, Eq. 4.2).
  t0 = std::chrono::steady_clock::now();
  cv::Mat labels(size, CV_32S, cv::Scalar(-1));
  for (size_t k = 0; k < cands.size(); ++k)
    for (const Eigen::Vector2d& p : cands[k].piece.points)
      labels.at<int>(static_cast<int>(p.y()), static_cast<int>(p.x())) = static_cast<int>(k);
  const Eigen::Vector3d up_camera =
      frame.camera.world_T_camera.linear().transpose() * Eigen::Vector3d::UnitZ();
  for (size_t k = 0; k < cands.size(); ++k) {
    cands[k].w.triplets = MatchTriplets(maps, sampler, cands[k].piece, labels,
                                        static_cast<int>(k), up_camera, options.triplets,
                                        options.curve.sample_step_px);
  }
  tm.triplets_ms = MsSince(t0);

  // Stage 5: measures and selection.
  t0 = std::chrono::steady_clock::now();
  for (Candidate& c : cands) {
    MeasureWrinkle(options.measure, &c.w);
    if (static_cast<int>(c.w.triplets.size()) < options.measure.min_triplets) continue;
    if (options.measure.min_triplets > 0 && c.w.mean_height < options.measure.min_mean_height)
      continue;
    wrinkles.push_back(std::move(c.w));
  }
  if (options.measure.sort_by_volume) {
    std::stable_sort(wrinkles.begin(), wrinkles.end(),
                     [](const Wrinkle& a, const Wrinkle& b) { return a.volume > b.volume; });
  }
  tm.measures_ms = MsSince(t0);
  return finish();
}

}  // namespace cb::perception
