#include "perception/baseline/clustering.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <opencv2/imgproc.hpp>
#include <random>

#include "cell/error.h"
#include "perception/baseline/reference_plane.h"

namespace cb::perception {
namespace {

// Uniform double in [0, 1) from the generator's raw bits (the same on every standard library,
// unlike std::uniform_real_distribution).
double Uniform01(std::mt19937_64& rng) { return double(rng() >> 11) * 0x1.0p-53; }

struct Pt {
  float u, v;
};

double Dist2(const Pt& p, const Eigen::Vector2d& c) {
  const double du = p.u - c.x(), dv = p.v - c.y();
  return du * du + dv * dv;
}

int Nearest(const Pt& p, const std::vector<Eigen::Vector2d>& centres) {
  int best = 0;
  double best_d = std::numeric_limits<double>::max();
  for (size_t k = 0; k < centres.size(); ++k) {
    const double d = Dist2(p, centres[k]);
    if (d < best_d) {  // strict: ties go to the lower index (deterministic)
      best_d = d;
      best = int(k);
    }
  }
  return best;
}

// k-means++ seeding (Arthur & Vassilvitskii 2007) then Lloyd iterations up to a fixed cap.
std::vector<Eigen::Vector2d> KMeans(const std::vector<Pt>& pts, int k, int max_iter,
                                    uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<Eigen::Vector2d> c;
  c.reserve(k);
  const Pt& p0 = pts[rng() % pts.size()];
  c.emplace_back(p0.u, p0.v);
  std::vector<double> d2(pts.size());
  for (size_t i = 0; i < pts.size(); ++i) d2[i] = Dist2(pts[i], c[0]);
  while (int(c.size()) < k) {
    const double total = std::accumulate(d2.begin(), d2.end(), 0.0);
    if (total <= 0) break;  // fewer distinct points than centres
    const double r = Uniform01(rng) * total;
    double acc = 0;
    size_t pick = pts.size() - 1;
    for (size_t i = 0; i < pts.size(); ++i) {
      acc += d2[i];
      if (acc > r) {
        pick = i;
        break;
      }
    }
    c.emplace_back(pts[pick].u, pts[pick].v);
    for (size_t i = 0; i < pts.size(); ++i) d2[i] = std::min(d2[i], Dist2(pts[i], c.back()));
  }
  std::vector<int> assign(pts.size(), -1);
  for (int it = 0; it < max_iter; ++it) {
    bool changed = false;
    for (size_t i = 0; i < pts.size(); ++i) {
      const int a = Nearest(pts[i], c);
      if (a != assign[i]) {
        assign[i] = a;
        changed = true;
      }
    }
    if (!changed) break;
    std::vector<Eigen::Vector2d> sum(c.size(), Eigen::Vector2d::Zero());
    std::vector<int> n(c.size(), 0);
    for (size_t i = 0; i < pts.size(); ++i) {
      sum[assign[i]] += Eigen::Vector2d(pts[i].u, pts[i].v);
      ++n[assign[i]];
    }
    for (size_t j = 0; j < c.size(); ++j)
      if (n[j] > 0) c[j] = sum[j] / n[j];  // an empty cluster keeps its centre
  }
  return c;
}

int Find(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

// Box mean of `value` over the pixels of `support` in a p x p patch centred on each pixel.
cv::Mat PatchMean(const cv::Mat& value, const cv::Mat& support_f, int p) {
  cv::Mat num, den;
  const cv::Size k(p, p);
  cv::boxFilter(value, num, CV_32F, k, cv::Point(-1, -1), false, cv::BORDER_CONSTANT);
  cv::boxFilter(support_f, den, CV_32F, k, cv::Point(-1, -1), false, cv::BORDER_CONSTANT);
  cv::Mat out;
  cv::divide(num, cv::max(den, 1.0f), out);
  return out;
}

// Point at sub-pixel (x, y): the sub-pixel ray with the depth bilinearly interpolated where the
// four neighbours have depth, else the nearest pixel's depth, else the reference plane's.
Eigen::Vector3d PointAtSubpixel(const Frame& f, const ReferencePlane& plane, double x, double y) {
  const int u0 = int(std::floor(x)), v0 = int(std::floor(y));
  const double a = x - u0, b = y - v0;
  double z = std::numeric_limits<double>::quiet_NaN();
  if (u0 >= 0 && v0 >= 0 && u0 + 1 < f.depth.cols && v0 + 1 < f.depth.rows) {
    const double z00 = f.depth.at<float>(v0, u0), z10 = f.depth.at<float>(v0, u0 + 1);
    const double z01 = f.depth.at<float>(v0 + 1, u0), z11 = f.depth.at<float>(v0 + 1, u0 + 1);
    z = (1 - b) * ((1 - a) * z00 + a * z10) + b * ((1 - a) * z01 + a * z11);
  }
  if (!std::isfinite(z) || z <= 0) {
    const int u = std::clamp(int(std::lround(x)), 0, f.depth.cols - 1);
    const int v = std::clamp(int(std::lround(y)), 0, f.depth.rows - 1);
    z = f.depth.at<float>(v, u);
    if (!std::isfinite(z) || z <= 0) z = plane.At(x, y);
  }
  return f.camera.Backproject(x, y, z);
}

Eigen::Vector3d PointAt(const Frame& f, const ReferencePlane& plane, int u, int v) {
  float z = f.depth.at<float>(v, u);
  if (!std::isfinite(z) || z <= 0) z = float(plane.At(u, v));
  return f.camera.Backproject(u, v, z);
}

}  // namespace

ClusteringOptions ClusteringOptions::ForDepthNoise(double sigma_z) {
  ClusteringOptions o;
  o.sigma1 = 0.5 * kThesisUnit + 2 * std::max(0.0, sigma_z);  // derived in clustering.h
  return o;
}

bool ClusteringOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  for (int p : patch_sizes)
    if (p < 1 || p > 1000) return fail("patch_sizes must be in [1, 1000] px");
  if (!(smoothing_sigma_px >= 0 && smoothing_sigma_px < 100))
    return fail("smoothing_sigma_px must be in [0, 100)");
  if (!(sigma1 > 0 && std::isfinite(sigma1))) return fail("sigma1 must be a positive length [m]");
  if (num_centres < 1 || num_centres > 10000) return fail("num_centres must be in [1, 10000]");
  if (!(sigma2_px > 0 && std::isfinite(sigma2_px))) return fail("sigma2_px must be positive");
  if (kmeans_max_iterations < 1) return fail("kmeans_max_iterations must be >= 1");
  if (kmeans_max_samples < num_centres) return fail("kmeans_max_samples must be >= num_centres");
  if (min_wrinkle_pixels < 1) return fail("min_wrinkle_pixels must be >= 1");
  if (!(coeff_spring > 0 && std::isfinite(coeff_spring))) return fail("coeff_spring must be > 0");
  return true;
}

cv::Mat ClothSupport(const Frame& frame) {
  cv::Mat finite;
  // NaN compares false, so this is "finite and positive" (inf is excluded below).
  cv::compare(frame.depth, 0.0, finite, cv::CMP_GT);
  cv::Mat not_inf;
  cv::compare(frame.depth, std::numeric_limits<float>::max(), not_inf, cv::CMP_LE);
  finite &= not_inf;
  if (!frame.mask.empty()) {
    cv::Mat m;
    cv::compare(frame.mask, 0, m, cv::CMP_GT);
    finite &= m;
  }
  return finite;
}

std::vector<Wrinkle> DetectWrinklesClustering(const Frame& frame, const ClusteringOptions& opt,
                                              ClusteringDebug* debug) {
  std::string why;
  if (!opt.IsValid(&why)) throw Error("clustering baseline: invalid options: " + why);
  if (!frame.IsValid(&why)) throw Error("clustering baseline: invalid frame: " + why);
  const int full_rows = frame.depth.rows, full_cols = frame.depth.cols;
  std::vector<Wrinkle> out;
  if (debug) *debug = ClusteringDebug{};
  const cv::Mat full_support = ClothSupport(frame);
  if (cv::countNonZero(full_support) < 3) return out;
  // Work inside the cloth's bounding box: outside it every map is zero, which the filters'
  // zero constant border reproduces exactly. (u, v) below are box coordinates; the image pixel
  // is (u + ox, v + oy).
  const cv::Rect box = cv::boundingRect(full_support);
  const int ox = box.x, oy = box.y;
  const cv::Mat support = full_support(box);
  const cv::Mat depth = frame.depth(box);

  // d_c: the cloth's reference depth (Eq. 3.1), see reference_plane.h.
  ReferencePlane plane;
  if (opt.fit_reference_plane) {
    plane = FitReferencePlane(depth, support);
    plane.a -= plane.b * ox + plane.c * oy;  // box -> image pixel coordinates
  } else {
    plane = ReferencePlane::Constant(cv::mean(depth, support)[0]);
  }
  if (!plane.valid) return out;
  const int rows = box.height, cols = box.width;

  // |d_j - d_c| on the cloth, 0 elsewhere.
  cv::Mat dev(rows, cols, CV_32F, cv::Scalar(0));
  for (int v = 0; v < rows; ++v) {
    const float* d = depth.ptr<float>(v);
    const uint8_t* s = support.ptr<uint8_t>(v);
    float* o = dev.ptr<float>(v);
    for (int u = 0; u < cols; ++u)
      if (s[u]) o[u] = std::abs(d[u] - float(plane.At(u + ox, v + oy)));
  }
  cv::Mat support_f;
  support.convertTo(support_f, CV_32F, 1.0 / 255.0);

  // Eq. 3.1 at the three patch sizes, merged by averaging (Fig. 3.4 e).
  cv::Mat merged(rows, cols, CV_32F, cv::Scalar(0));
  for (size_t i = 0; i < opt.patch_sizes.size(); ++i) {
    cv::Mat amd = PatchMean(dev, support_f, opt.patch_sizes[i]);
    merged += amd;
    if (debug) {
      debug->amd[i] = cv::Mat::zeros(full_rows, full_cols, CV_32F);
      cv::Mat(amd.mul(support_f)).copyTo(debug->amd[i](box));
    }
  }
  merged *= 1.0 / double(opt.patch_sizes.size());
  cv::Mat feature = merged;
  if (opt.smoothing_sigma_px > 0) {
    // Normalised smoothing inside the cloth: the table must not dilute the border.
    cv::Mat num, den;
    cv::Mat m = merged.mul(support_f);
    cv::GaussianBlur(m, num, cv::Size(0, 0), opt.smoothing_sigma_px, 0, cv::BORDER_CONSTANT);
    cv::GaussianBlur(support_f, den, cv::Size(0, 0), opt.smoothing_sigma_px, 0,
                     cv::BORDER_CONSTANT);
    cv::divide(num, cv::max(den, 1e-6f), feature);
  }
  feature = feature.mul(support_f);

  // Wrinkle pixels (Fig. 3.4 f, Alg. 1 line 3).
  std::vector<Pt> pts;
  cv::Mat wrinkle_px(rows, cols, CV_8U, cv::Scalar(0));
  for (int v = 0; v < rows; ++v) {
    const float* f = feature.ptr<float>(v);
    const uint8_t* s = support.ptr<uint8_t>(v);
    uint8_t* w = wrinkle_px.ptr<uint8_t>(v);
    for (int u = 0; u < cols; ++u)
      if (s[u] && f[u] > opt.sigma1) {
        w[u] = 255;
        pts.push_back({float(u + ox), float(v + oy)});
      }
  }
  if (debug) {
    debug->feature = cv::Mat::zeros(full_rows, full_cols, CV_32F);
    feature.copyTo(debug->feature(box));
    debug->wrinkle_pixels = cv::Mat::zeros(full_rows, full_cols, CV_8U);
    wrinkle_px.copyTo(debug->wrinkle_pixels(box));
    debug->labels = cv::Mat(full_rows, full_cols, CV_32S, cv::Scalar(-1));
  }
  if (int(pts.size()) < opt.min_wrinkle_pixels) return out;

  // k-means on an even stride of the wrinkle pixels, then every pixel to its nearest centre.
  std::vector<Pt> sample;
  const size_t stride = (pts.size() + opt.kmeans_max_samples - 1) / opt.kmeans_max_samples;
  for (size_t i = 0; i < pts.size(); i += stride) sample.push_back(pts[i]);
  const int k = std::min<int>(opt.num_centres, int(sample.size()));
  std::vector<Eigen::Vector2d> centres = KMeans(sample, k, opt.kmeans_max_iterations, opt.seed);
  std::vector<int> assign(pts.size());
  std::vector<int> count(centres.size(), 0);
  for (size_t i = 0; i < pts.size(); ++i) {
    assign[i] = Nearest(pts[i], centres);
    ++count[assign[i]];
  }

  // Bottom-up single-linkage clustering of the centres, stopped at sigma_2: the groups are the
  // connected components of the graph "centre distance <= sigma_2" (Alg. 1 line 5). Single
  // linkage chains centres along an elongated wrinkle, as the thesis's wrinkles require.
  const int nc = int(centres.size());
  std::vector<int> parent(nc);
  std::iota(parent.begin(), parent.end(), 0);
  const double s2 = opt.sigma2_px * opt.sigma2_px;
  for (int i = 0; i < nc; ++i)
    for (int j = i + 1; j < nc; ++j)
      if (count[i] > 0 && count[j] > 0 && (centres[i] - centres[j]).squaredNorm() <= s2)
        parent[Find(parent, i)] = Find(parent, j);
  std::vector<int> group_pixels(nc, 0);
  for (int i = 0; i < nc; ++i) group_pixels[Find(parent, i)] += count[i];
  // Groups ordered by pixel count (largest first), ties by root index: deterministic.
  std::vector<int> roots;
  for (int i = 0; i < nc; ++i)
    if (Find(parent, i) == i && group_pixels[i] >= opt.min_wrinkle_pixels) roots.push_back(i);
  std::stable_sort(roots.begin(), roots.end(),
                   [&](int a, int b) { return group_pixels[a] > group_pixels[b]; });
  std::vector<int> root_to_wrinkle(nc, -1);
  for (size_t w = 0; w < roots.size(); ++w) root_to_wrinkle[roots[w]] = int(w);
  std::vector<int> centre_wrinkle(nc);
  for (int i = 0; i < nc; ++i) centre_wrinkle[i] = root_to_wrinkle[Find(parent, i)];

  cv::Mat labels(full_rows, full_cols, CV_32S, cv::Scalar(-1));  // image coordinates
  std::vector<std::vector<Pt>> members(roots.size());
  for (size_t i = 0; i < pts.size(); ++i) {
    const int w = centre_wrinkle[assign[i]];
    if (w < 0) continue;
    members[w].push_back(pts[i]);
    labels.at<int>(int(pts[i].v), int(pts[i].u)) = w;
  }

  const double pixel_area = 1.0 / (frame.camera.fx * frame.camera.fy);  // x z^2 [m^2]
  for (size_t w = 0; w < roots.size(); ++w) {
    const std::vector<Pt>& m = members[w];
    Wrinkle wr;
    wr.pixel_count = int(m.size());
    // Centre and principal direction (PCA of the pixel coordinates).
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const Pt& p : m) mean += Eigen::Vector2d(p.u, p.v);
    mean /= double(m.size());
    Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
    for (const Pt& p : m) {
      const Eigen::Vector2d d = Eigen::Vector2d(p.u, p.v) - mean;
      cov += d * d.transpose();
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
    Eigen::Vector2d dir = eig.eigenvectors().col(1);  // largest eigenvalue
    if (dir.x() < 0 || (dir.x() == 0 && dir.y() < 0)) dir = -dir;  // a fixed sign
    wr.centre_px = mean;
    wr.direction_px = dir;
    // End points (Alg. 1 line 7): the x-extreme or y-extreme pair, whichever is farther apart.
    const Pt *xmin = &m[0], *xmax = &m[0], *ymin = &m[0], *ymax = &m[0];
    for (const Pt& p : m) {
      if (p.u < xmin->u) xmin = &p;
      if (p.u > xmax->u) xmax = &p;
      if (p.v < ymin->v) ymin = &p;
      if (p.v > ymax->v) ymax = &p;
    }
    auto d2 = [](const Pt* a, const Pt* b) {
      return double(a->u - b->u) * (a->u - b->u) + double(a->v - b->v) * (a->v - b->v);
    };
    const bool use_x = d2(xmin, xmax) >= d2(ymin, ymax);
    const Pt* ea = use_x ? xmin : ymin;
    const Pt* eb = use_x ? xmax : ymax;
    wr.end_a_px = Eigen::Vector2d(ea->u, ea->v);
    wr.end_b_px = Eigen::Vector2d(eb->u, eb->v);
    wr.polyline_px = {wr.end_a_px, wr.end_b_px};
    const Eigen::Vector3d pa = PointAt(frame, plane, int(ea->u), int(ea->v));
    const Eigen::Vector3d pb = PointAt(frame, plane, int(eb->u), int(eb->v));
    wr.polyline = {pa, pb};
    wr.length = (pb - pa).norm();
    // Height: robust peak (95th percentile) of the thresholded deviation; area: pixel footprints.
    std::vector<float> devs;
    devs.reserve(m.size());
    double area = 0;
    for (const Pt& p : m) {
      const int u = int(p.u), v = int(p.v);
      devs.push_back(dev.at<float>(v - oy, u - ox));
      const double z = frame.depth.at<float>(v, u);
      area += z * z * pixel_area;
    }
    const size_t q = std::min(devs.size() - 1, size_t(0.95 * double(devs.size())));
    std::nth_element(devs.begin(), devs.begin() + q, devs.end());
    wr.mean_height = devs[q];
    wr.mean_width = wr.length > 0 ? area / wr.length : 0.0;
    const double lh_mm2 = wr.length * 1e3 * wr.mean_height * 1e3;
    wr.score = std::log(std::max(1.0, lh_mm2));
    wr.volume = wr.length * wr.mean_width * wr.mean_height;
    // Flattening distance (Eq. 4.7) from one cross-section: walk both ways from the wrinkle
    // pixel nearest the centre along the normal to the principal direction while inside it.
    const Pt* c0 = &m[0];
    for (const Pt& p : m)
      if (Dist2(p, mean) < Dist2(*c0, mean)) c0 = &p;
    const Eigen::Vector2d nrm(-dir.y(), dir.x());
    std::vector<Eigen::Vector3d> profile;
    for (int side = -1; side <= 1; side += 2) {
      std::vector<Eigen::Vector3d> half;
      for (int t = (side < 0 ? 1 : 0); t < full_rows + full_cols; ++t) {
        // Exact sub-pixel samples (rounded ones would zig-zag and inflate the arc length).
        const double x = c0->u + side * t * nrm.x(), y = c0->v + side * t * nrm.y();
        const int u = int(std::lround(x)), v = int(std::lround(y));
        if (u < 0 || v < 0 || u >= full_cols || v >= full_rows || labels.at<int>(v, u) != int(w))
          break;
        half.push_back(PointAtSubpixel(frame, plane, x, y));
      }
      if (side < 0) {
        profile.assign(half.rbegin(), half.rend());
      } else {
        profile.insert(profile.end(), half.begin(), half.end());
      }
    }
    if (profile.size() >= 2) {
      double arc = 0;
      for (size_t i = 1; i < profile.size(); ++i) arc += (profile[i] - profile[i - 1]).norm();
      const double chord = (profile.back() - profile.front()).norm();
      wr.flattening_distance = std::max(0.0, arc - chord) * opt.coeff_spring;
    }
    out.push_back(std::move(wr));
  }
  if (debug) {
    debug->centres = centres;
    debug->centre_wrinkle = centre_wrinkle;
    debug->labels = labels;
  }
  return out;
}

}  // namespace cb::perception
