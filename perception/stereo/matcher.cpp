// C3D-style coarse-to-fine correlation matcher (thesis 2.1.5, Eq. 2.1); docs/stereo.md.
#include "perception/stereo/matcher.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "cell/error.h"

namespace cb::perception::stereo {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
// Below this window variance (grey levels^2) the NCC denominator is numerically meaningless.
constexpr float kMinVariance = 1e-6f;
// Rows per work item: each is matched alone (with a halo of the window radius), so the result
// does not depend on how many threads run them.
constexpr int kStripRows = 64;

cv::Mat ToGrey32(const cv::Mat& in, const char* which) {
  if (in.empty()) throw Error(std::string("stereo: the ") + which + " image is empty");
  cv::Mat grey;
  if (in.channels() == 3) {
    cv::cvtColor(in, grey, cv::COLOR_BGR2GRAY);
  } else if (in.channels() == 1) {
    grey = in;
  } else {
    throw Error(std::string("stereo: the ") + which + " image has " +
                std::to_string(in.channels()) + " channels (expected 1 or 3)");
  }
  if (grey.depth() != CV_8U && grey.depth() != CV_32F) {
    throw Error(std::string("stereo: the ") + which +
                " image must be 8-bit or 32-bit float (0-255)");
  }
  cv::Mat out;
  grey.convertTo(out, CV_32F);
  if (!cv::checkRange(out)) {
    throw Error(std::string("stereo: the ") + which + " image holds NaN or infinite values");
  }
  return out;
}

// Gaussian-weighted window mean (the w(u, v) of Eq. 2.1), cut at 3 sigma, replicated borders.
void WindowMean(const cv::Mat& src, cv::Mat& dst, const cv::Mat& kernel) {
  cv::sepFilter2D(src, dst, CV_32F, kernel, kernel, cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
}

// NCC of Eq. 2.1 (normalised) computed directly at one pixel for one constant disparity, for
// the sub-pixel neighbours the shifted-warp volume does not hold exactly (where the prediction
// changes across the band). -2 when the match lies outside the right image.
float ExactNcc(const cv::Mat& L, const cv::Mat& R, const cv::Mat& kernel, float muL, float varL,
               int x, int y, int dx, int dy) {
  const int r = kernel.rows / 2;
  const int cx = x - dx, cy = y - dy;
  if (cx < 0 || cx >= R.cols || cy < 0 || cy >= R.rows) return -2.0f;
  const float* k = kernel.ptr<float>();
  double sr = 0, srr = 0, slr = 0;
  if (x - r >= 0 && x + r < L.cols && y - r >= 0 && y + r < L.rows && cx - r >= 0 &&
      cx + r < R.cols && cy - r >= 0 && cy + r < R.rows) {
    // the window inside both images: no clamping, so the inner loop vectorises
    for (int v = -r; v <= r; ++v) {
      const float* l = L.ptr<float>(y + v) + x - r;
      const float* rr = R.ptr<float>(cy + v) + cx - r;
      float row_r = 0, row_rr = 0, row_lr = 0;
      for (int u = 0; u <= 2 * r; ++u) {
        row_r += k[u] * rr[u];
        row_rr += k[u] * rr[u] * rr[u];
        row_lr += k[u] * l[u] * rr[u];
      }
      sr += k[v + r] * row_r;
      srr += k[v + r] * row_rr;
      slr += k[v + r] * row_lr;
    }
    const double varR = srr - sr * sr;
    const double den = static_cast<double>(varL) * varR;
    return den > 1e-12 ? static_cast<float>((slr - muL * sr) / std::sqrt(den)) : -2.0f;
  }
  for (int v = -r; v <= r; ++v) {
    const float* l = L.ptr<float>(std::clamp(y + v, 0, L.rows - 1));
    const float* rr = R.ptr<float>(std::clamp(cy + v, 0, R.rows - 1));
    double row_r = 0, row_rr = 0, row_lr = 0;
    for (int u = -r; u <= r; ++u) {
      const float lv = l[std::clamp(x + u, 0, L.cols - 1)];
      const float rv = rr[std::clamp(cx + u, 0, R.cols - 1)];
      row_r += k[u + r] * rv;
      row_rr += k[u + r] * rv * rv;
      row_lr += k[u + r] * lv * rv;
    }
    sr += k[v + r] * row_r;
    srr += k[v + r] * row_rr;
    slr += k[v + r] * row_lr;
  }
  const double varR = srr - sr * sr;
  const double den = static_cast<double>(varL) * varR;
  return den > 1e-12 ? static_cast<float>((slr - muL * sr) / std::sqrt(den)) : -2.0f;
}

struct Range2 {
  int x_lo, x_hi, y_lo, y_hi;
};

// One level's integer-disparity search with sub-pixel refinement. The right image is first
// warped by the prediction (W(q) = R(q - pred(q))), then candidate offsets o are correlated as
// constant shifts of W, so every candidate costs one product image and one separable blur
// (E_w[L W_o]); the means and variances of L and W are shifted, not recomputed. The candidate
// disparity at q is o + pred(q - o): exactly what was correlated at the window centre.
struct LevelOutput {
  cv::Mat dx, dy, score, reason;  // dx, dy NaN where invalid
};

LevelOutput MatchLevel(const cv::Mat& L, const cv::Mat& R, const cv::Mat& pdx,
                       const cv::Mat& pdy, const Range2& offsets, const Range2& allowed,
                       const cv::Mat& kernel, double min_corr, double min_texture,
                       bool exact_subpixel) {
  const int H = L.rows, W = L.cols;
  const int Hr = R.rows, Wr = R.cols;
  const int radius = kernel.rows / 2;

  cv::Mat muL, l2, varL;
  WindowMean(L, muL, kernel);
  WindowMean(L.mul(L), l2, kernel);
  varL = l2 - muL.mul(muL);

  // warp, with a flag where the warped sample lies inside the right image
  cv::Mat Wp(H, W, CV_32F), inside(H, W, CV_8U);
  for (int y = 0; y < H; ++y) {
    const int* px = pdx.ptr<int>(y);
    const int* py = pdy.ptr<int>(y);
    float* w = Wp.ptr<float>(y);
    uchar* in = inside.ptr<uchar>(y);
    for (int x = 0; x < W; ++x) {
      const int rx = x - px[x], ry = y - py[x];
      in[x] = rx >= 0 && rx < Wr && ry >= 0 && ry < Hr;
      w[x] = R.at<float>(std::clamp(ry, 0, Hr - 1), std::clamp(rx, 0, Wr - 1));
    }
  }
  cv::Mat muW, w2, varW;
  WindowMean(Wp, muW, kernel);
  WindowMean(Wp.mul(Wp), w2, kernel);
  varW = w2 - muW.mul(muW);

  // where the prediction is constant over a window (+1 px for the band's neighbours) the
  // volume is the exact NCC of Eq. 2.1; elsewhere the finest level's sub-pixel fit is direct
  cv::Mat steady;
  if (exact_subpixel) {
    cv::Mat fx, fy, lo_x, hi_x, lo_y, hi_y;
    pdx.convertTo(fx, CV_32F);
    pdy.convertTo(fy, CV_32F);
    // the widest offset either way (a one-level search of the right-to-left pass has only
    // negative offsets)
    const int reach_x = std::max(std::abs(offsets.x_lo), std::abs(offsets.x_hi));
    const int reach_y = std::max(std::abs(offsets.y_lo), std::abs(offsets.y_hi));
    const cv::Mat box = cv::getStructuringElement(
        cv::MORPH_RECT, cv::Size(2 * radius + 3 + 2 * reach_x, 2 * radius + 3 + 2 * reach_y));
    cv::erode(fx, lo_x, box);
    cv::dilate(fx, hi_x, box);
    cv::erode(fy, lo_y, box);
    cv::dilate(fy, hi_y, box);
    steady = (lo_x == hi_x) & (lo_y == hi_y);
  }
  // 1 / sigma of both windows (0 where the variance is too small for NCC)
  auto inverse_sigma = [](const cv::Mat& var) {
    cv::Mat inv(var.size(), CV_32F);
    for (int y = 0; y < var.rows; ++y) {
      const float* v = var.ptr<float>(y);
      float* o = inv.ptr<float>(y);
      for (int x = 0; x < var.cols; ++x) o[x] = v[x] > kMinVariance ? 1.0f / std::sqrt(v[x]) : 0.0f;
    }
    return inv;
  };
  const cv::Mat isL = inverse_sigma(varL), isW = inverse_sigma(varW);
  const int nx = offsets.x_hi - offsets.x_lo + 1;
  const int ny = offsets.y_hi - offsets.y_lo + 1;
  const int nc = nx * ny;

  LevelOutput out;
  out.dx.create(H, W, CV_32F);
  out.dy.create(H, W, CV_32F);
  out.score.create(H, W, CV_32F);
  out.reason.create(H, W, CV_8U);

  const int strips = (H + kStripRows - 1) / kStripRows;
  cv::parallel_for_(cv::Range(0, strips), [&](const cv::Range& range) {
    std::vector<cv::Mat> vol(nc);
    std::vector<const float*> vrow(nc);
    std::vector<int> best_c(W);
    std::vector<float> best_s(W);
    cv::Mat P, EP;
    for (int s = range.start; s < range.end; ++s) {
      const int y0 = s * kStripRows, y1 = std::min(H, y0 + kStripRows);
      const int a = std::max(0, y0 - radius), b = std::min(H, y1 + radius);
      const int rows = y1 - y0;
      P.create(b - a, W, CV_32F);
      for (int c = 0; c < nc; ++c) {
        const int ox = offsets.x_lo + c % nx, oy = offsets.y_lo + c / nx;
        for (int y = a; y < b; ++y) {
          const float* l = L.ptr<float>(y);
          const float* w = Wp.ptr<float>(std::clamp(y - oy, 0, H - 1));
          float* p = P.ptr<float>(y - a);
          const int x_lo = std::clamp(ox, 0, W), x_hi = std::clamp(W + ox, 0, W);
          for (int x = 0; x < x_lo; ++x) p[x] = l[x] * w[0];
          for (int x = x_lo; x < x_hi; ++x) p[x] = l[x] * w[x - ox];
          for (int x = x_hi; x < W; ++x) p[x] = l[x] * w[W - 1];
        }
        WindowMean(P, EP, kernel);
        vol[c].create(rows, W, CV_32F);
        for (int y = y0; y < y1; ++y) {
          const int ys = y - oy;
          float* v = vol[c].ptr<float>(y - y0);
          if (ys < 0 || ys >= H) {
            std::fill(v, v + W, -2.0f);
            continue;
          }
          const float* ep = EP.ptr<float>(y - a);
          const float* ml = muL.ptr<float>(y);
          const float* il = isL.ptr<float>(y);
          const float* mw = muW.ptr<float>(ys);
          const float* iw = isW.ptr<float>(ys);
          const uchar* in = inside.ptr<uchar>(ys);
          const int* px = pdx.ptr<int>(ys);
          const int* py = pdy.ptr<int>(ys);
          for (int x = 0; x < W; ++x) {
            const int xs = x - ox;
            if (xs < 0 || xs >= W || !in[xs]) {
              v[x] = -2.0f;
              continue;
            }
            const int dx = ox + px[xs], dy = oy + py[xs];
            if (dx < allowed.x_lo || dx > allowed.x_hi || dy < allowed.y_lo || dy > allowed.y_hi) {
              v[x] = -2.0f;
              continue;
            }
            const float inv = il[x] * iw[xs];
            v[x] = inv > 0.0f ? (ep[x] - ml[x] * mw[xs]) * inv : -2.0f;
          }
        }
      }
      // winner and sub-pixel refinement (parabola through the peak along each axis)
      for (int y = y0; y < y1; ++y) {
        const int r = y - y0;
        float* odx = out.dx.ptr<float>(y);
        float* ody = out.dy.ptr<float>(y);
        float* osc = out.score.ptr<float>(y);
        uchar* ore = out.reason.ptr<uchar>(y);
        const float* vl = varL.ptr<float>(y);
        for (int c = 0; c < nc; ++c) vrow[c] = vol[c].ptr<float>(r);
        std::fill(best_c.begin(), best_c.end(), -1);
        std::fill(best_s.begin(), best_s.end(), -1.5f);
        for (int c = 0; c < nc; ++c) {
          const float* v = vrow[c];
          for (int x = 0; x < W; ++x) {
            if (v[x] > best_s[x]) best_s[x] = v[x], best_c[x] = c;
          }
        }
        for (int x = 0; x < W; ++x) {
          const int best = best_c[x];
          const float bs = best_s[x];
          if (best < 0) {
            odx[x] = ody[x] = osc[x] = kNaN;
            ore[x] = static_cast<uchar>(std::sqrt(std::max(vl[x], 0.0f)) < min_texture
                                            ? Invalid::kTextureless
                                            : Invalid::kOutOfImage);
            continue;
          }
          const int ix = best % nx, iy = best / nx;
          const int ox = offsets.x_lo + ix, oy = offsets.y_lo + iy;
          const int xs = x - ox, ys = y - oy;
          float fx = static_cast<float>(ox + pdx.ptr<int>(ys)[xs]);
          float fy = static_cast<float>(oy + pdy.ptr<int>(ys)[xs]);
          auto parabola = [](float sm, float s0, float sp) {
            const float curv = sm - 2.0f * s0 + sp;
            if (sm < -1.5f || sp < -1.5f || curv >= 0.0f) return 0.0f;
            return std::clamp(0.5f * (sm - sp) / curv, -0.5f, 0.5f);
          };
          // the volume's neighbour o -+ 1 is the disparity d -+ 1 only where the prediction
          // is the same at q - o -+ 1; elsewhere the neighbour is correlated directly
          const int dxi = static_cast<int>(fx), dyi = static_cast<int>(fy);
          const float ml = muL.ptr<float>(y)[x];
          // set when a neighbour had to be correlated directly
          bool exact = exact_subpixel && !steady.ptr<uchar>(y)[x];
          auto neighbour = [&](int c, int sx, int sy) {
            const int nxs = xs - sx, nys = ys - sy;
            const bool in_band = c >= 0 && c < nc && nxs >= 0 && nxs < W && nys >= 0 && nys < H;
            // candidate o + s has disparity o + s + pred(q - o - s): d + s when pred agrees
            if (in_band && (!exact_subpixel || (!exact && pdx.ptr<int>(nys)[nxs] == dxi - ox &&
                                                pdy.ptr<int>(nys)[nxs] == dyi - oy))) {
              return vol[c].ptr<float>(r)[x];
            }
            if (!exact_subpixel) return -2.0f;  // coarse levels: no refinement here
            exact = true;
            return ExactNcc(L, R, kernel, ml, vl[x], x, y, dxi + sx, dyi + sy);
          };
          // the peak itself, directly, when a neighbour was: the parabola then uses one measure
          auto centre = [&] {
            return exact ? ExactNcc(L, R, kernel, ml, vl[x], x, y, dxi, dyi) : bs;
          };
          if (ix > 0 && ix < nx - 1) {
            const float sm = neighbour(best - 1, -1, 0), sp = neighbour(best + 1, 1, 0);
            fx += parabola(sm, centre(), sp);
          } else if (nx > 1 && exact_subpixel) {
            fx += parabola(ExactNcc(L, R, kernel, ml, vl[x], x, y, dxi - 1, dyi),
                           ExactNcc(L, R, kernel, ml, vl[x], x, y, dxi, dyi),
                           ExactNcc(L, R, kernel, ml, vl[x], x, y, dxi + 1, dyi));
          }
          if (iy > 0 && iy < ny - 1) {
            exact = exact_subpixel && !steady.ptr<uchar>(y)[x];
            const float sm = neighbour(best - nx, 0, -1), sp = neighbour(best + nx, 0, 1);
            fy += parabola(sm, centre(), sp);
          } else if (ny > 1 && exact_subpixel) {
            fy += parabola(ExactNcc(L, R, kernel, ml, vl[x], x, y, dxi, dyi - 1),
                           ExactNcc(L, R, kernel, ml, vl[x], x, y, dxi, dyi),
                           ExactNcc(L, R, kernel, ml, vl[x], x, y, dxi, dyi + 1));
          }
          osc[x] = bs;
          Invalid why = Invalid::kNone;
          if (std::sqrt(std::max(vl[x], 0.0f)) < min_texture) {
            why = Invalid::kTextureless;
          } else if (bs < min_corr) {
            why = Invalid::kLowCorrelation;
          }
          ore[x] = static_cast<uchar>(why);
          odx[x] = why == Invalid::kNone ? fx : kNaN;
          ody[x] = why == Invalid::kNone ? fy : kNaN;
        }
      }
    }
  });
  return out;
}

// Fills invalid disparities row by row with the nearer-to-background (smaller dx) of the
// nearest valid neighbours on the left and right: holes at a coarse level are mostly
// occlusions or textureless areas, and the finer level re-searches around the filled value.
void FillHoles(cv::Mat& dx, cv::Mat& dy, float fallback_dx) {
  const int H = dx.rows, W = dx.cols;
  std::vector<int> left(W), right(W);
  for (int y = 0; y < H; ++y) {
    float* px = dx.ptr<float>(y);
    float* py = dy.ptr<float>(y);
    int last = -1;
    for (int x = 0; x < W; ++x) {
      if (!std::isnan(px[x])) last = x;
      left[x] = last;
    }
    last = -1;
    for (int x = W - 1; x >= 0; --x) {
      if (!std::isnan(px[x])) last = x;
      right[x] = last;
    }
    if (left[W - 1] < 0) {  // no valid pixel in the row: the previous row, or the range centre
      for (int x = 0; x < W; ++x) {
        px[x] = y > 0 ? dx.ptr<float>(y - 1)[x] : fallback_dx;
        py[x] = y > 0 ? dy.ptr<float>(y - 1)[x] : 0.0f;
      }
      continue;
    }
    for (int x = 0; x < W; ++x) {
      if (!std::isnan(px[x])) continue;
      int src = left[x] >= 0 ? left[x] : right[x];
      if (left[x] >= 0 && right[x] >= 0 && px[right[x]] < px[left[x]]) src = right[x];
      px[x] = px[src];
      py[x] = py[src];
    }
  }
}

int AutoLevels(const StereoOptions& o, cv::Size size) {
  const int range = std::max(o.max_dx - o.min_dx, 2 * o.max_dy);
  int levels = 1;
  while (range / (1 << (levels - 1)) > 48 && std::min(size.width, size.height) >> levels >= 16) {
    ++levels;
  }
  return levels;
}

int FloorDiv(int a, int s) { return a >= 0 ? a / s : -((-a + s - 1) / s); }
int CeilDiv(int a, int s) { return -FloorDiv(-a, s); }

StereoResult MatchPyramids(const std::vector<cv::Mat>& pl, const std::vector<cv::Mat>& pr,
                           const StereoOptions& o) {
  const int levels = static_cast<int>(pl.size());
  const int radius = static_cast<int>(std::ceil(3.0 * o.window_sigma));
  const cv::Mat kernel = cv::getGaussianKernel(2 * radius + 1, o.window_sigma, CV_32F);
  cv::Mat fdx, fdy;  // filled estimate of the coarser level, at that level's scale
  LevelOutput lo;
  for (int k = levels - 1; k >= 0; --k) {
    const int s = 1 << k;
    const int slack = k > 0 ? 1 : 0;
    const Range2 allowed{FloorDiv(o.min_dx, s) - slack, CeilDiv(o.max_dx, s) + slack,
                         -CeilDiv(o.max_dy, s), CeilDiv(o.max_dy, s)};
    const cv::Size size = pl[k].size();
    cv::Mat pdx(size, CV_32S), pdy(size, CV_32S);
    Range2 offsets;
    if (k == levels - 1) {
      pdx.setTo(0);
      pdy.setTo(0);
      offsets = allowed;
    } else {
      cv::Mat ux, uy;
      cv::resize(fdx, ux, size, 0, 0, cv::INTER_LINEAR);
      cv::resize(fdy, uy, size, 0, 0, cv::INTER_LINEAR);
      // a median keeps the prediction piecewise constant (fewer steps inside a window)
      // without moving disparity edges
      cv::medianBlur(ux, ux, 5);
      cv::medianBlur(uy, uy, 5);
      ux.convertTo(pdx, CV_32S, 2.0);  // convertTo rounds to nearest
      uy.convertTo(pdy, CV_32S, 2.0);
      const int by = o.max_dy > 0 ? o.band_y : 0;
      offsets = {-o.band_x, o.band_x, -by, by};
    }
    const double min_corr = k == 0 ? o.min_correlation : std::min(o.min_correlation, 0.5);
    lo = MatchLevel(pl[k], pr[k], pdx, pdy, offsets, allowed, kernel, min_corr,
                    o.min_texture / s, k == 0);
    if (k < levels - 1 && o.neighbour_hypotheses) {
      // thin structures and edges the coarser level blurred away: also try the smallest and
      // largest prediction around each pixel, keep the best-correlated answer
      const cv::Mat box = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(7, 7));
      cv::Mat fx;
      pdx.convertTo(fx, CV_32F);  // morphology has no 32-bit integer path
      for (int h = 0; h < 2; ++h) {
        cv::Mat ex, hx;
        if (h == 0) cv::erode(fx, ex, box); else cv::dilate(fx, ex, box);
        ex.convertTo(hx, CV_32S);
        const LevelOutput alt = MatchLevel(pl[k], pr[k], hx, pdy, offsets, allowed, kernel,
                                           min_corr, o.min_texture / s, k == 0);
        for (int y = 0; y < size.height; ++y)
          for (int x = 0; x < size.width; ++x) {
            const float a = alt.score.at<float>(y, x), b = lo.score.at<float>(y, x);
            if (!std::isnan(a) && (std::isnan(b) || a > b)) {
              lo.dx.at<float>(y, x) = alt.dx.at<float>(y, x);
              lo.dy.at<float>(y, x) = alt.dy.at<float>(y, x);
              lo.score.at<float>(y, x) = a;
              lo.reason.at<uchar>(y, x) = alt.reason.at<uchar>(y, x);
            }
          }
      }
    }
    if (k > 0) {
      fdx = lo.dx.clone();
      fdy = lo.dy.clone();
      FillHoles(fdx, fdy, 0.5f * static_cast<float>(allowed.x_lo + allowed.x_hi));
    }
  }
  StereoResult res;
  res.dx = lo.dx;
  res.dy = lo.dy;
  res.score = lo.score;
  res.reason = lo.reason;
  res.valid = res.reason == static_cast<uchar>(Invalid::kNone);
  res.levels = levels;
  return res;
}

std::vector<cv::Mat> Pyramid(const cv::Mat& img, int levels) {
  std::vector<cv::Mat> p{img};
  for (int k = 1; k < levels; ++k) {
    cv::Mat down;
    cv::pyrDown(p.back(), down);
    p.push_back(down);
  }
  return p;
}

void CheckInputs(const cv::Mat& left, const cv::Mat& right, const StereoOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw Error("stereo: invalid options: " + why);
  if (left.empty()) throw Error("stereo: the left image is empty");
  if (right.empty()) throw Error("stereo: the right image is empty");
  if (left.size() != right.size()) {
    throw Error("stereo: the left image is " + std::to_string(left.cols) + "x" +
                std::to_string(left.rows) + " but the right image is " +
                std::to_string(right.cols) + "x" + std::to_string(right.rows));
  }
  if (left.type() != right.type()) {
    throw Error("stereo: the left and right images have different types");
  }
}

void Invalidate(StereoResult& r, int x, int y, Invalid why) {
  r.dx.at<float>(y, x) = kNaN;
  r.dy.at<float>(y, x) = kNaN;
  r.reason.at<uchar>(y, x) = static_cast<uchar>(why);
  r.valid.at<uchar>(y, x) = 0;
}

}  // namespace

bool StereoOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (levels < 0 || levels > 12) return fail("levels must be in [0, 12] (0 = automatic)");
  if (!(window_sigma >= 0.5 && window_sigma <= 20)) {
    return fail("window_sigma must be in [0.5, 20] px");
  }
  if (min_dx > max_dx) return fail("min_dx must be <= max_dx");
  if (max_dy < 0) return fail("max_dy must be >= 0");
  if (band_x < 1 || band_x > 16) return fail("band_x must be in [1, 16]");
  if (band_y < 0 || band_y > 16) return fail("band_y must be in [0, 16]");
  if (!(min_correlation >= -1 && min_correlation <= 1)) {
    return fail("min_correlation must be in [-1, 1]");
  }
  if (!(min_texture >= 0)) return fail("min_texture must be >= 0");
  if (std::isnan(lr_tolerance)) return fail("lr_tolerance must be a number");
  if (speckle_size < 0) return fail("speckle_size must be >= 0");
  if (!(speckle_range > 0)) return fail("speckle_range must be > 0");
  return true;
}

const char* InvalidName(Invalid reason) {
  switch (reason) {
    case Invalid::kNone: return "valid";
    case Invalid::kOutOfImage: return "out_of_image";
    case Invalid::kTextureless: return "textureless";
    case Invalid::kLowCorrelation: return "low_correlation";
    case Invalid::kInconsistent: return "inconsistent";
    case Invalid::kSpeckle: return "speckle";
  }
  return "unknown";
}

double StereoResult::Coverage() const {
  return valid.empty() ? 0.0 : static_cast<double>(cv::countNonZero(valid)) / valid.total();
}

StereoResult MatchOneWay(const cv::Mat& left, const cv::Mat& right, const StereoOptions& o) {
  CheckInputs(left, right, o);
  const cv::Mat l = ToGrey32(left, "left"), r = ToGrey32(right, "right");
  const int levels = o.levels > 0 ? o.levels : AutoLevels(o, l.size());
  return MatchPyramids(Pyramid(l, levels), Pyramid(r, levels), o);
}

StereoResult MatchStereo(const cv::Mat& left, const cv::Mat& right, const StereoOptions& o) {
  CheckInputs(left, right, o);
  const cv::Mat l = ToGrey32(left, "left"), r = ToGrey32(right, "right");
  const int levels = o.levels > 0 ? o.levels : AutoLevels(o, l.size());
  const std::vector<cv::Mat> pl = Pyramid(l, levels), pr = Pyramid(r, levels);
  StereoResult res = MatchPyramids(pl, pr, o);
  const int H = l.rows, W = l.cols;

  if (o.lr_tolerance >= 0) {
    // right to left: the same matcher with the images swapped and the ranges negated
    StereoOptions ro = o;
    ro.min_dx = -o.max_dx;
    ro.max_dx = -o.min_dx;
    const StereoResult back = MatchPyramids(pr, pl, ro);
    const float tol = static_cast<float>(o.lr_tolerance);
    for (int y = 0; y < H; ++y) {
      for (int x = 0; x < W; ++x) {
        if (!res.valid.at<uchar>(y, x)) continue;
        const float dx = res.dx.at<float>(y, x), dy = res.dy.at<float>(y, x);
        const int xr = static_cast<int>(std::lround(x - dx));
        const int yr = static_cast<int>(std::lround(y - dy));
        bool ok = xr >= 0 && xr < W && yr >= 0 && yr < H && back.valid.at<uchar>(yr, xr);
        if (ok) {
          ok = std::abs(dx + back.dx.at<float>(yr, xr)) <= tol &&
               std::abs(dy + back.dy.at<float>(yr, xr)) <= tol;
        }
        if (!ok) Invalidate(res, x, y, Invalid::kInconsistent);
      }
    }
  }

  if (o.speckle_size > 0) {
    // cv::filterSpeckles works on 16-bit fixed point; 1/16 px keeps the range test's precision
    constexpr short kNone = std::numeric_limits<short>::min();
    cv::Mat fixed(H, W, CV_16S);
    for (int y = 0; y < H; ++y) {
      for (int x = 0; x < W; ++x) {
        const float d = res.dx.at<float>(y, x);
        fixed.at<short>(y, x) =
            std::isnan(d) ? kNone
                          : static_cast<short>(std::clamp(std::lround(d * 16.0f), -32767L, 32767L));
      }
    }
    cv::filterSpeckles(fixed, kNone, o.speckle_size, o.speckle_range * 16.0);
    for (int y = 0; y < H; ++y) {
      for (int x = 0; x < W; ++x) {
        if (res.valid.at<uchar>(y, x) && fixed.at<short>(y, x) == kNone) {
          Invalidate(res, x, y, Invalid::kSpeckle);
        }
      }
    }
  }
  return res;
}

cv::Mat ReadStereoImage(const std::string& path) {
  cv::Mat img = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (img.empty()) throw Error("stereo: cannot read image '" + path + "'");
  if (img.channels() == 4) cv::cvtColor(img, img, cv::COLOR_BGRA2BGR);
  if (img.depth() == CV_16U) img.convertTo(img, CV_8U, 1.0 / 257.0);
  return img;
}

}  // namespace cb::perception::stereo
