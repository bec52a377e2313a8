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

// True when a pixel labelled `label` lies within `radius` px of `p`.
bool HasOwnRidgePixel(const cv::Mat& labels, int label, const Eigen::Vector2d& p, double radius) {
  const int r = static_cast<int>(std::ceil(radius));
  const int pu = static_cast<int>(std::lround(p.x())), pv = static_cast<int>(std::lround(p.y()));
  for (int v = std::max(0, pv - r); v <= std::min(labels.rows - 1, pv + r); ++v) {
    const int* row = labels.ptr<int>(v);
    for (int u = std::max(0, pu - r); u <= std::min(labels.cols - 1, pu + r); ++u) {
      if (row[u] != label) continue;
      const double dx = u - p.x(), dy = v - p.y();
      if (dx * dx + dy * dy <= radius * radius) return true;
    }
  }
  return false;
}

// Length [m] of the sampled curve in 3D: steps between samples with depth, over spans
// supported by ridge pixels or gaps of at most max_bridge_px, and no steeper than
// max_step_ratio (a depth jump is an occlusion edge, not the wrinkle).
double CurveLength(const std::vector<Eigen::Vector3d>& p3, const std::vector<char>& has3,
                   const std::vector<char>& supported, const CurveOptions& o) {
  const int n = static_cast<int>(p3.size());
  std::vector<char> use(supported.begin(), supported.end());
  // Bridge short unsupported runs that lie between supported samples.
  for (int i = 0; i < n;) {
    if (use[i]) {
      ++i;
      continue;
    }
    int j = i;
    while (j < n && !supported[j]) ++j;
    const bool inner = i > 0 && j < n;
    if (inner && (j - i + 1) * o.sample_step_px <= o.max_bridge_px)
      for (int k = i; k < j; ++k) use[k] = 1;
    i = j;
  }
  double length = 0;
  for (int i = 1; i < n; ++i) {
    if (!use[i - 1] || !use[i] || !has3[i - 1] || !has3[i]) continue;
    const Eigen::Vector3d d = p3[i] - p3[i - 1];
    const double lateral = d.head<2>().norm();  // camera x-y: across the line of sight
    if (std::abs(d.z()) > o.max_step_ratio * std::max(lateral, 1e-9)) continue;
    length += d.norm();
  }
  return length;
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
  if (!(min_mean_width >= 0 && std::isfinite(min_mean_width)))
    return SetWhy(why, "measure.min_mean_width must be finite and >= 0");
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
        valid_.at<uint8_t>(v, u) = std::isfinite(frame.depth.at<float>(v, u)) &&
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
  if (!valid_.empty() && !z_.empty() && z_.size() == valid_.size() && z_.type() == CV_32F) {
    w_ = valid_.cols;
    h_ = valid_.rows;
  }
}

double SurfaceSampler::Depth(int u, int v) const {
  if (!Valid(u, v)) return std::numeric_limits<double>::quiet_NaN();
  return z_.ptr<float>(v)[u];
}

bool SurfaceSampler::Point(double u, double v, Eigen::Vector3d* p) const {
  if (w_ == 0) return false;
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
  // Phase 1 walks on the pixel maps only (cheap); the geometry (second derivative, 3D path) is
  // evaluated only around the event and only for walks that found one.
  std::vector<uint8_t> contour_steps;
  auto walk = [&](const Eigen::Vector2d& start, const Eigen::Vector3d& start3,
                  const Eigen::Vector2d& dir) {
    WalkResult r;
    auto at = [&](double k) -> Eigen::Vector2d { return start + (k * options.step_px) * dir; };
    contour_steps.assign(1, 0);
    int pu = static_cast<int>(std::lround(start.x())),
        pv = static_cast<int>(std::lround(start.y()));
    int event = -1, last = 0;
    for (int k = 1; k <= n_steps; ++k) {
      const Eigen::Vector2d q = at(k);
      const int u = static_cast<int>(std::lround(q.x())), v = static_cast<int>(std::lround(q.y()));
      if (!sampler.Valid(u, v)) break;
      last = k;
      const bool on_contour = is_contour(u, v);
      contour_steps.push_back(on_contour ? 1 : 0);
      // A diagonal move between pixels could slip through an 8-connected contour line: test
      // the two pixels beside the move too.
      const bool hit =
          on_contour || (u != pu && v != pv && (is_contour(pu, v) || is_contour(u, pv)));
      if (event < 0) {
        if (hit || (!maps.shape_type.empty() && IsConcaveType(maps.shape_type.at<uint8_t>(v, u)))) {
          event = k;
        } else if (!maps.ridges.empty() && maps.ridges.at<uint8_t>(v, u) &&
                   (q - start).squaredNorm() > excl2) {
          break;  // crossed into a neighbouring wrinkle's crest
        }
      }
      if (event >= 0 && k >= event + std::max(refine_steps, 1)) break;
      pu = u;
      pv = v;
    }
    if (event < 0) return r;
    // Second derivative of h along the (image = metric x-y) direction: h_nn = n^T H n.
    auto d2_at = [&](const Eigen::Vector2d& q, double* d2) {
      double xx, yy, xy;
      if (!have_d2 || !sample(maps.fxx, q, &xx) || !sample(maps.fyy, q, &yy) ||
          !sample(maps.fxy, q, &xy))
        return false;
      *d2 = xx * dir.x() * dir.x() + 2 * xy * dir.x() * dir.y() + yy * dir.y() * dir.y();
      return true;
    };
    // The zero crossing (convex to concave) nearest to the map event, within the window.
    double pos = -1, best_dist = 1e300;
    if (refine_steps > 0 && have_d2) {
      const int j_lo = std::max(0, event - refine_steps),
                j_hi = std::min(last, event + refine_steps);
      double prev = 0;
      bool prev_ok = d2_at(at(j_lo), &prev);
      for (int j = j_lo + 1; j <= j_hi; ++j) {
        double cur = 0;
        const bool cur_ok = d2_at(at(j), &cur);
        if (prev_ok && cur_ok && prev < 0 && cur >= 0) {
          const double x = j - 1 + prev / (prev - cur);
          if (std::abs(x - event) < best_dist) {
            best_dist = std::abs(x - event);
            pos = x;
          }
        }
        prev = cur;
        prev_ok = cur_ok;
      }
    }
    if (pos < 0) {
      if (contour_steps[event]) {
        // The middle of the run of steps inside the contour line, so that a one-pixel-wide
        // line is not met half a pixel early on average.
        int k_end = event;
        while (k_end + 1 <= last && contour_steps[k_end + 1]) ++k_end;
        pos = 0.5 * (event + k_end);
      } else {
        pos = event;
      }
    }
    // The 3D path from the start to the contour point, sampled at the walk's steps.
    Eigen::Vector3d prev3 = start3, q3;
    const int k_full = static_cast<int>(std::floor(pos));
    for (int k = 1; k <= k_full; ++k) {
      const Eigen::Vector2d q = at(k);
      if (!sampler.Point(q.x(), q.y(), &q3)) return r;
      r.path += (q3 - prev3).norm();
      prev3 = q3;
    }
    r.px = at(pos);
    if (!sampler.Point(r.px.x(), r.px.y(), &r.point)) return r;
    r.path += (r.point - prev3).norm();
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
    if (!HasOwnRidgePixel(wrinkle_labels, own_label, p, options.max_ridge_offset_px)) continue;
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
  w->mean_width = sw / nt;                                     // Eq. 4.3
  w->mean_height = sh / nt;                                    // Eq. 4.3
  w->volume = w->length * swh / nt;                            // Eq. 4.6
  w->flattening_distance = sflat / nt * options.coeff_spring;  // Eq. 4.7
  // Eq. 3.9 in millimetres: ln(length [mm] x mean height [mm]).
  const double lh = (w->length * 1e3) * (w->mean_height * 1e3);
  w->score = lh > 0 ? std::log(lh) : 0.0;
}

double MinimumDetectableVolume(const WrinkleOptions& options) {
  return options.curve.min_length * options.measure.min_mean_width *
         options.measure.min_mean_height;
}

std::vector<Wrinkle> ExtractWrinkles(const Frame& frame, const SurfaceMaps& maps,
                                     const WrinkleOptions& options, WrinkleTimings* timings,
                                     std::vector<HoughSplit>* splits) {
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
  CheckSize(maps.fxx, size, "fxx");
  CheckSize(maps.fyy, size, "fyy");
  CheckSize(maps.fxy, size, "fxy");
  if (maps.ridges.type() != CV_8U || (!maps.contours.empty() && maps.contours.type() != CV_8U) ||
      (!maps.shape_type.empty() && maps.shape_type.type() != CV_8U) ||
      (!maps.valid.empty() && maps.valid.type() != CV_8U) ||
      (!maps.height.empty() && maps.height.type() != CV_32F) || frame.depth.type() != CV_32F)
    throw Error(
        "ExtractWrinkles: map types must be CV_8U (ridges, contours, shape_type, valid) "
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
  std::vector<CurvePiece> pieces;
  for (const auto& g : groups) {
    std::vector<Eigen::Vector2d> pts;
    pts.reserve(g.size());
    for (const cv::Point& p : g) pts.emplace_back(p.x, p.y);
    for (CurvePiece& piece : FitAndSplit(pts, options.curve, splits))
      pieces.push_back(std::move(piece));
  }
  // Each ridge pixel labelled with its piece: the support of curve samples (length, triplets).
  cv::Mat labels(size, CV_32S, cv::Scalar(-1));
  for (size_t k = 0; k < pieces.size(); ++k)
    for (const Eigen::Vector2d& p : pieces[k].points)
      labels.at<int>(static_cast<int>(p.y()), static_cast<int>(p.x())) = static_cast<int>(k);
  struct Candidate {
    int label = -1;
    Wrinkle w;
  };
  std::vector<Candidate> cands;
  for (size_t k = 0; k < pieces.size(); ++k) {
    Candidate c;
    c.label = static_cast<int>(k);
    const PolyCurve& pc = pieces[k].curve;
    const int n = std::max(
        2, static_cast<int>(std::ceil((pc.x_max - pc.x_min) / options.curve.sample_step_px)) + 1);
    std::vector<Eigen::Vector3d> p3(n);
    std::vector<char> has3(n), supported(n);
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector2d p = pc.Point(pc.x_min + (pc.x_max - pc.x_min) * i / (n - 1));
      c.w.polyline_px.push_back(p);
      has3[i] = sampler.Point(p.x(), p.y(), &p3[i]);
      if (has3[i]) c.w.polyline.push_back(p3[i]);
      supported[i] = HasOwnRidgePixel(labels, c.label, p, options.triplets.max_ridge_offset_px);
    }
    c.w.length = CurveLength(p3, has3, supported, options.curve);
    if (c.w.length < options.curve.min_length) continue;
    c.w.end_a_px = c.w.polyline_px.front();
    c.w.end_b_px = c.w.polyline_px.back();
    c.w.centre_px = pc.Point(std::clamp(0.0, pc.x_min, pc.x_max));
    c.w.direction_px = pc.axis;
    c.w.pixel_count = static_cast<int>(pieces[k].points.size());
    c.w.fit_rmse_px = pc.rmse_px;
    cands.push_back(std::move(c));
  }
  tm.fitting_ms = MsSince(t0);

  // Stage 4: triplets (Alg. 5 along the curve normal, Eq. 4.2).
  t0 = std::chrono::steady_clock::now();
  const Eigen::Vector3d up_camera =
      frame.camera.world_T_camera.linear().transpose() * Eigen::Vector3d::UnitZ();
  for (Candidate& c : cands) {
    c.w.triplets = MatchTriplets(maps, sampler, pieces[c.label], labels, c.label, up_camera,
                                 options.triplets, options.curve.sample_step_px);
  }
  tm.triplets_ms = MsSince(t0);

  // Stage 5: measures and selection.
  t0 = std::chrono::steady_clock::now();
  for (Candidate& c : cands) {
    MeasureWrinkle(options.measure, &c.w);
    if (static_cast<int>(c.w.triplets.size()) < options.measure.min_triplets) continue;
    if (options.measure.min_triplets > 0 && (c.w.mean_height < options.measure.min_mean_height ||
                                             c.w.mean_width < options.measure.min_mean_width))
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
