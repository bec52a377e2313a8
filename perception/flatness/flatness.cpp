#include "perception/flatness/flatness.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <opencv2/core/persistence.hpp>
#include <opencv2/imgproc.hpp>

#include "cell/error.h"
#include "perception/baseline/clustering.h"

namespace cb::perception {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPi = 3.14159265358979323846;

double MedianDepth(const Frame& frame, const cv::Mat& support) {
  // An even stride keeps this O(pixels / 16) at large resolutions.
  const int stride = frame.depth.total() > 400000 ? 4 : 1;
  std::vector<float> z;
  for (int v = 0; v < frame.depth.rows; v += stride)
    for (int u = 0; u < frame.depth.cols; u += stride)
      if (support.at<uint8_t>(v, u)) z.push_back(frame.depth.at<float>(v, u));
  if (z.empty()) return kNaN;
  std::nth_element(z.begin(), z.begin() + z.size() / 2, z.end());
  return z[z.size() / 2];
}

}  // namespace

FlatnessOptions FlatnessOptions::ForDepthNoise(double sigma_z) {
  // Every constant is derived in flatness.h (ForDepthNoise) and docs/perception.md.
  constexpr double kDeg = kPi / 180;
  constexpr double kCap = 5 * kDeg;        // the 2 mm x 10 mm ridge (6.9 deg) must leave it
  constexpr double kRing = 5 * kDeg;       // 2/5/10/20 mm ridges fill 1/3/6/10 rings
  constexpr double kMaxSmoothing = 0.01;   // [m] sigma of the smallest wrinkle (keeps >= 1/2 slope)
  constexpr double kMinStep = 0.002;       // [m] ~1 px of the benchmark camera at 1 m
  const double sz = std::max(0.0, sigma_z);
  // Tilt of a 2 sigma_z depth step after Gaussian smoothing of sigma_s: 2 sz / (sqrt(2 pi) s).
  const double tilt_per_smoothing = 2 * sz / std::sqrt(2 * kPi);
  FlatnessOptions o;
  o.cap = kCap;
  o.inclination_bin = kRing;
  o.smoothing_sigma = tilt_per_smoothing / std::tan(kCap);
  if (o.smoothing_sigma > kMaxSmoothing) {
    o.smoothing_sigma = kMaxSmoothing;
    o.cap = std::atan(tilt_per_smoothing / kMaxSmoothing);
  }
  o.normal_step = std::max(kMinStep, 0.5 * o.smoothing_sigma);
  return o;
}

bool FlatnessOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!(window > 0 && window < 10)) return fail("window must be in (0, 10) m");
  if (!(smoothing_sigma >= 0 && smoothing_sigma < 1)) return fail("smoothing_sigma must be in [0, 1) m");
  if (!(normal_step > 0 && normal_step < 1)) return fail("normal_step must be in (0, 1) m");
  if (!(cap > 0 && cap < kPi / 2)) return fail("cap must be in (0, pi/2) rad");
  if (!(inclination_bin > 0 && inclination_bin <= kPi / 2))
    return fail("inclination_bin must be in (0, pi/2] rad");
  if (azimuth_bins < 1 || azimuth_bins > 360) return fail("azimuth_bins must be in [1, 360]");
  if (!(min_window_fill > 0 && min_window_fill <= 1)) return fail("min_window_fill must be in (0, 1]");
  return true;
}

bool FlatnessCalibration::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!std::isfinite(global_flat) || !std::isfinite(global_worst) || !(global_worst > global_flat))
    return fail("global_worst must be finite and greater than global_flat");
  if (!std::isfinite(local_flat) || !std::isfinite(local_worst) || !(local_worst > local_flat))
    return fail("local_worst must be finite and greater than local_flat");
  if (!(flat_area >= 0 && std::isfinite(flat_area))) return fail("flat_area must be >= 0 m^2");
  return true;
}

FlatnessCalibration DefaultFlatnessCalibration() {
  // Keep in step with results/calibration/flatness.yaml (flatness_test checks they agree); made
  // by `clothbench calibrate flatness` (defaults: cotton, 20 drops, seed 1).
  FlatnessCalibration c;
  c.global_flat = 0.0;
  c.global_worst = 3.2457084357072485e+00;
  // global_worst: the largest instability over the 20 drops (the thesis's was 3.0127 nats);
  // local_flat = ln(MinimumDetectableVolume) = ln 400, local_worst the largest ln(Eq. 4.6
  // volume [mm^3]) over the drops (docs/perception.md).
  c.local_flat = 5.9914645471079817e+00;
  c.local_worst = 1.0948696299223105e+01;
  c.flat_area = 2.0029619000033122e-01;
  c.provisional = false;
  c.source = "clothbench calibrate flatness (cotton, 20 drops, seed 1)";
  return c;
}

FlatnessCalibration ReadFlatnessCalibration(const std::string& path) {
  cv::FileStorage fs;
  try {
    fs.open(path, cv::FileStorage::READ);
  } catch (const cv::Exception& e) {
    throw Error(path + ": cannot parse flatness calibration: " + e.what());
  }
  if (!fs.isOpened()) throw Error(path + ": cannot open flatness calibration file");
  FlatnessCalibration c;
  auto num = [&](const char* key) {
    const cv::FileNode n = fs[key];
    if (n.empty() || (!n.isReal() && !n.isInt()))
      throw Error(path + ": field '" + key + "' missing or not a number");
    return double(n);
  };
  c.global_flat = num("global_flat");
  c.global_worst = num("global_worst");
  c.local_flat = num("local_flat");
  c.local_worst = num("local_worst");
  c.flat_area = num("flat_area");
  c.provisional = fs["provisional"].empty() ? true : int(fs["provisional"]) != 0;
  if (!fs["source"].empty()) c.source = std::string(fs["source"]);
  std::string why;
  if (!c.IsValid(&why)) throw Error(path + ": invalid flatness calibration: " + why);
  return c;
}

void WriteFlatnessCalibration(const std::string& path, const FlatnessCalibration& c) {
  cv::FileStorage fs;
  try {
    fs.open(path, cv::FileStorage::WRITE);
  } catch (const cv::Exception& e) {
    throw Error(path + ": cannot write flatness calibration: " + e.what());
  }
  if (!fs.isOpened()) throw Error(path + ": cannot write flatness calibration file");
  fs.writeComment(
      "clothbench flatness calibration (thesis 3.7.2): 100 % at *_flat, 0 % at *_worst.\n"
      "global: mean window entropy of normal (inclination, azimuth) histograms [nats];\n"
      "local: ln(Eq. 4.6 volume [mm^3]) of the largest geometry wrinkle; flat_area [m^2].");
  fs << "global_flat" << c.global_flat << "global_worst" << c.global_worst;
  fs << "local_flat" << c.local_flat << "local_worst" << c.local_worst;
  fs << "flat_area" << c.flat_area << "provisional" << int(c.provisional);
  fs << "source" << c.source;
}

std::string Flatness::Summary() const {
  char buf[256];
  std::snprintf(buf, sizeof(buf),
                "global %.1f %% (%.3f nats), local %.1f %% (Eq. 4.6 volume %.0f mm^3), "
                "coverage %.1f %%",
                global_percent, global_instability, local_percent, local_volume * 1e9,
                100 * coverage);
  return buf;
}

double Eq46Volume(const Wrinkle& w) {
  const size_t nt = w.triplets.size();
  if (nt == 0) return 0;
  double swh = 0;
  for (const Triplet& t : w.triplets) swh += t.width * t.height;
  return w.length * swh / nt;  // the expression of MeasureWrinkle, so the two agree bit for bit
}

double ToPercent(double value, double flat, double worst) {
  if (!std::isfinite(value)) return kNaN;
  const double p = 100.0 * (worst - value) / (worst - flat);
  return std::clamp(p, 0.0, 100.0);
}

double VisibleArea(const Frame& frame) {
  const cv::Mat support = ClothSupport(frame);
  double area = 0;
  for (int v = 0; v < support.rows; ++v) {
    const uint8_t* s = support.ptr<uint8_t>(v);
    const float* d = frame.depth.ptr<float>(v);
    for (int u = 0; u < support.cols; ++u)
      if (s[u]) area += double(d[u]) * d[u];
  }
  return area / (frame.camera.fx * frame.camera.fy);
}

double GlobalInstability(const Frame& frame, const FlatnessOptions& opt, cv::Mat* window_entropy,
                         int* windows) {
  std::string why;
  if (!opt.IsValid(&why)) throw Error("flatness: invalid options: " + why);
  if (!frame.IsValid(&why)) throw Error("flatness: invalid frame: " + why);
  const int rows = frame.depth.rows, cols = frame.depth.cols;
  if (window_entropy) window_entropy->release();
  if (windows) *windows = 0;
  const cv::Mat support = ClothSupport(frame);
  const double z_med = MedianDepth(frame, support);
  if (!std::isfinite(z_med)) return kNaN;
  const double pitch = z_med / frame.camera.fx;  // [m/px] at the cloth
  const int win = std::max(3, int(std::lround(opt.window / pitch)));
  const int step = std::max(1, int(std::lround(opt.normal_step / pitch)));

  // Normalised Gaussian smoothing restricted to the cloth.
  // Work inside the cloth's bounding box: outside it there is no support, and the zero
  // constant border of the filters below equals the zeros that lie there (identical results).
  const cv::Rect box = cv::boundingRect(support);
  const int ox = box.x, oy = box.y;
  const cv::Mat sup = support(box);
  cv::Mat sup_f, z0;
  sup.convertTo(sup_f, CV_32F, 1.0 / 255.0);
  frame.depth(box).copyTo(z0);
  z0.setTo(0, ~sup);
  cv::Mat z = z0;
  const double sigma_px = opt.smoothing_sigma / pitch;
  if (sigma_px > 0.3) {
    cv::Mat num, den;
    cv::GaussianBlur(z0, num, cv::Size(0, 0), sigma_px, 0, cv::BORDER_CONSTANT);
    cv::GaussianBlur(sup_f, den, cv::Size(0, 0), sigma_px, 0, cv::BORDER_CONSTANT);
    cv::divide(num, cv::max(den, 1e-6f), z);
  }

  // Normals n = dP/dv x dP/du (towards the camera) from central differences of the points.
  const double fx = frame.camera.fx, fy = frame.camera.fy, cx = frame.camera.cx,
               cy = frame.camera.cy;
  // (u, v) are box coordinates; the camera sees pixel (u + ox, v + oy).
  auto point = [&](int u, int v) {
    const double d = z.at<float>(v, u);
    return Eigen::Vector3d((u + ox - cx) / fx * d, (v + oy - cy) / fy * d, d);
  };
  const int bw = box.width, bh = box.height;
  cv::Mat normals(bh, bw, CV_32FC3, cv::Scalar::all(0));
  cv::Mat has(bh, bw, CV_8U, cv::Scalar(0));
  Eigen::Vector3d mean_n = Eigen::Vector3d::Zero();
  for (int v = step; v < bh - step; ++v) {
    const uint8_t* s = sup.ptr<uint8_t>(v);
    const uint8_t* sa = sup.ptr<uint8_t>(v - step);
    const uint8_t* sb = sup.ptr<uint8_t>(v + step);
    for (int u = step; u < bw - step; ++u) {
      if (!s[u] || !s[u - step] || !s[u + step] || !sa[u] || !sb[u]) continue;
      const Eigen::Vector3d pu = point(u + step, v) - point(u - step, v);
      const Eigen::Vector3d pv = point(u, v + step) - point(u, v - step);
      Eigen::Vector3d n = pv.cross(pu);
      const double len = n.norm();
      if (!(len > 0)) continue;
      n /= len;
      normals.at<cv::Vec3f>(v, u) = cv::Vec3f(float(n.x()), float(n.y()), float(n.z()));
      has.at<uint8_t>(v, u) = 1;
      mean_n += n;
    }
  }
  if (!(mean_n.norm() > 0)) return kNaN;
  // Inclination about the cloth's mean normal (invariant to camera tilt; the table normal for an
  // overhead camera), azimuth in a fixed basis perpendicular to it.
  const Eigen::Vector3d axis = mean_n.normalized();
  const Eigen::Vector3d e1 = axis.unitOrthogonal();
  const Eigen::Vector3d e2 = axis.cross(e1);
  // Bins: 0 = the cap [0, cap); then rings [cap + (r - 1) bin, cap + r bin), r = 1..rings (the
  // last one reaching 90 deg and holding anything beyond), each of azimuth_bins sectors.
  const int rings = std::max(1, int(std::ceil((kPi / 2 - opt.cap) / opt.inclination_bin - 1e-9)));
  const int bins = 1 + rings * opt.azimuth_bins;
  const int tiles_x = (cols + win - 1) / win, tiles_y = (rows + win - 1) / win;
  std::vector<int> hist(size_t(tiles_x) * tiles_y * bins, 0);
  std::vector<int> filled(size_t(tiles_x) * tiles_y, 0);
  const double az_scale = opt.azimuth_bins / (2 * kPi);
  for (int v = 0; v < bh; ++v) {
    const uint8_t* h = has.ptr<uint8_t>(v);
    const cv::Vec3f* nr = normals.ptr<cv::Vec3f>(v);
    for (int u = 0; u < bw; ++u) {
      if (!h[u]) continue;
      const Eigen::Vector3d n(nr[u][0], nr[u][1], nr[u][2]);
      // Inclination from the axis (atan2 keeps small angles accurate, unlike acos).
      const double incl = std::atan2(n.cross(axis).norm(), n.dot(axis));
      int bin = 0;
      if (incl >= opt.cap) {
        const int ring = std::min(rings - 1, int((incl - opt.cap) / opt.inclination_bin));
        const double az = std::atan2(n.dot(e2), n.dot(e1)) + kPi;  // [0, 2 pi]
        const int sector = std::min(opt.azimuth_bins - 1, int(az * az_scale));
        bin = 1 + ring * opt.azimuth_bins + sector;
      }
      const size_t tile = size_t((v + oy) / win) * tiles_x + (u + ox) / win;  // image-anchored
      ++hist[tile * bins + bin];
      ++filled[tile];
    }
  }
  if (window_entropy) *window_entropy = cv::Mat(rows, cols, CV_32F, cv::Scalar(kNaN));
  double sum = 0;
  long weight = 0;
  int used = 0;
  for (int ty = 0; ty < tiles_y; ++ty) {
    for (int tx = 0; tx < tiles_x; ++tx) {
      const size_t tile = size_t(ty) * tiles_x + tx;
      const int w = std::min(win, cols - tx * win), h = std::min(win, rows - ty * win);
      const int n = filled[tile];
      if (n == 0 || n < opt.min_window_fill * w * h) continue;
      double entropy = 0;
      for (int b = 0; b < bins; ++b) {
        const int k = hist[tile * bins + b];
        if (k > 0) {
          const double p = double(k) / n;
          entropy -= p * std::log(p);
        }
      }
      sum += entropy * n;
      weight += n;
      ++used;
      if (window_entropy)
        (*window_entropy)(cv::Rect(tx * win, ty * win, w, h)).setTo(cv::Scalar(entropy));
    }
  }
  if (windows) *windows = used;
  if (used == 0) return kNaN;
  return sum / double(weight);
}

Flatness ComputeFlatness(const Frame& frame, const std::vector<Wrinkle>& wrinkles,
                         const FlatnessCalibration& cal, const FlatnessOptions& opt) {
  std::string why;
  if (!cal.IsValid(&why)) throw Error("flatness: invalid calibration: " + why);
  Flatness f;
  f.global_instability = GlobalInstability(frame, opt, nullptr, &f.windows);  // validates input
  f.cloth_pixels = cv::countNonZero(ClothSupport(frame));
  f.global_percent = ToPercent(f.global_instability, cal.global_flat, cal.global_worst);
  f.local_volume = 0;
  for (const Wrinkle& w : wrinkles) f.local_volume = std::max(f.local_volume, Eq46Volume(w));
  f.local_log_volume = f.local_volume > 0
                           ? std::max(cal.local_flat, std::log(f.local_volume * 1e9))  // mm^3
                           : cal.local_flat;
  f.local_percent =
      f.cloth_pixels > 0 ? ToPercent(f.local_log_volume, cal.local_flat, cal.local_worst) : kNaN;
  if (f.cloth_pixels == 0) f.local_volume = f.local_log_volume = kNaN;
  f.local_score = f.local_log_volume;
  f.visible_area = VisibleArea(frame);
  f.coverage = cal.flat_area > 0 ? f.visible_area / cal.flat_area : kNaN;
  return f;
}

}  // namespace cb::perception
