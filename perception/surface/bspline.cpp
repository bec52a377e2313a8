// Piecewise cubic B-spline surface fit (thesis appendix A).
#include "perception/surface/bspline.h"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "cell/error.h"
#include "perception/surface/internal.h"
#include "perception/surface/surface.h"

namespace cb::perception {
namespace {

// The open cubic knot vector of appendix A: 4 = order (cubic), 5 basis functions, t in [0, 2].
constexpr std::array<double, 9> kKnots = {0, 0, 0, 0, 1, 2, 2, 2, 2};
constexpr int kOrder = 4;
constexpr int kBasis = 5;

// B = P (Z - ref) for one patch: Z is n x n (rows `stride` floats apart), P is 5 x n, B is
// 5 x w with w >= n a multiple of 4 (columns n..w-1 read the padding and are never used). The
// innermost loop runs over contiguous columns (inlined, vectorised).
inline void FitPatchRows(const float* __restrict z, size_t stride, const float* __restrict p, int n,
                         int w, float ref, float* __restrict b) {
  for (int k = 0; k < kBasis * w; ++k) b[k] = 0.0f;
  for (int r = 0; r < n; ++r) {
    const float* row = z + r * stride;
    const float p0 = p[r], p1 = p[n + r], p2 = p[2 * n + r], p3 = p[3 * n + r], p4 = p[4 * n + r];
    for (int c = 0; c < w; ++c) {
      const float zc = row[c] - ref;
      b[c] += p0 * zc;
      b[w + c] += p1 * zc;
      b[2 * w + c] += p2 * zc;
      b[3 * w + c] += p3 * zc;
      b[4 * w + c] += p4 * zc;
    }
  }
}

// Fitted control net of one tiling, before evaluation. The image is accessed through a
// replicate-padded copy with `pad` pixels on each side.
__attribute__((target_clones("avx2", "default"))) BSplineTiling FitTilingPadded(
    const cv::Mat& padded, int pad, int rows, int cols, const PatchBasis& basis, int offset,
    bool c1, const cv::Mat& valid_count = cv::Mat()) {
  const int s = basis.patch_size;
  BSplineTiling t;
  t.patch_size = s;
  t.origin_u = offset - s;
  t.origin_v = offset - s;
  // Half-open ownership [corner, corner + s) must reach the last pixel.
  t.patches_u = (cols - t.origin_u + s - 1) / s;
  t.patches_v = (rows - t.origin_v + s - 1) / s;
  const int nr = 4 * t.patches_v + 1, nc = 4 * t.patches_u + 1;
  // With a valid map (its integral image), only patches that own a valid pixel, and their
  // neighbours (their border control points enter the blend), are fitted.
  std::vector<char> needed;
  if (!valid_count.empty()) {
    std::vector<char> owns(t.patches_u * t.patches_v, 0);
    for (int pj = 0; pj < t.patches_v; ++pj) {
      for (int pi = 0; pi < t.patches_u; ++pi) {
        const int r0 = std::clamp(t.origin_v + pj * s, 0, rows),
                  r1 = std::clamp(t.origin_v + (pj + 1) * s, 0, rows);
        const int c0 = std::clamp(t.origin_u + pi * s, 0, cols),
                  c1 = std::clamp(t.origin_u + (pi + 1) * s, 0, cols);
        owns[pj * t.patches_u + pi] = valid_count.at<int>(r1, c1) - valid_count.at<int>(r0, c1) -
                                          valid_count.at<int>(r1, c0) +
                                          valid_count.at<int>(r0, c0) >
                                      0;
      }
    }
    needed.assign(owns.size(), 0);
    for (int pj = 0; pj < t.patches_v; ++pj)
      for (int pi = 0; pi < t.patches_u; ++pi)
        for (int dj = -1; dj <= 1; ++dj)
          for (int di = -1; di <= 1; ++di) {
            const int qj = pj + dj, qi = pi + di;
            if (qj >= 0 && qi >= 0 && qj < t.patches_v && qi < t.patches_u &&
                owns[qj * t.patches_u + qi])
              needed[pj * t.patches_u + pi] = 1;
          }
  }
  Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(nr, nc);
  Eigen::MatrixXd count = Eigen::MatrixXd::Zero(nr, nc);

  // Per-patch least squares (Eq. A.5) with the shared pseudo-inverse: for a full patch the
  // basis matrix is the Kronecker product of the 1D bases, so is its pseudo-inverse, and
  // Omega = P Z P^T (two small products instead of a 25 x (s+1)^2 one). In float, relative to
  // the patch's first pixel (P reproduces constants exactly, so the offset is added back).
  const int n = s + 1;
  std::vector<float> p(kBasis * n);  // 5 x (s+1), row-major
  for (int i = 0; i < kBasis; ++i)
    for (int c = 0; c < n; ++c) p[i * n + c] = static_cast<float>(basis.pinv(i, c));
  const int w = (n + 7) / 8 * 8;  // padded row width (the image padding covers it)
  std::vector<float> b(kBasis * w);
  for (int pj = 0; pj < t.patches_v; ++pj) {
    for (int pi = 0; pi < t.patches_u; ++pi) {
      if (!needed.empty() && !needed[pj * t.patches_u + pi]) continue;
      const int v0 = t.origin_v + pj * s + pad, u0 = t.origin_u + pi * s + pad;
      const float ref = padded.at<float>(v0, u0);
      FitPatchRows(padded.ptr<float>(v0) + u0, padded.step1(), p.data(), n, w, ref, b.data());
      Eigen::Matrix<double, kBasis, kBasis> omega;
      for (int i = 0; i < kBasis; ++i) {
        for (int j = 0; j < kBasis; ++j) {
          double acc = 0;
          for (int c = 0; c < n; ++c) acc += static_cast<double>(b[i * w + c]) * p[j * n + c];
          omega(i, j) = acc + ref;
        }
      }
      // C0 (Fig. A.1-a): border control points of neighbours coincide; accumulate to average.
      sum.block<kBasis, kBasis>(4 * pj, 4 * pi) += omega;
      count.block<kBasis, kBasis>(4 * pj, 4 * pi).array() += 1.0;
    }
  }
  // Control points of patches not fitted stay 0 (never evaluated).
  t.net = sum.cwiseQuotient(count.cwiseMax(1.0));
  if (!c1) return t;

  Eigen::MatrixXd& g = t.net;
  // Twist vectors (Eq. A.6) of the four patches around each interior corner, made equal to
  // their mean by moving the four interior points diagonal to the corner (Eq. A.7, Fig. A.1-b).
  for (int pj = 1; pj < t.patches_v; ++pj) {
    for (int pi = 1; pi < t.patches_u; ++pi) {
      const int r = 4 * pj, c = 4 * pi;
      const double ta = g(r, c) - g(r - 1, c) - g(r, c - 1) + g(r - 1, c - 1);
      const double tb = g(r, c + 1) - g(r - 1, c + 1) - g(r, c) + g(r - 1, c);
      const double tc = g(r + 1, c) - g(r, c) - g(r + 1, c - 1) + g(r, c - 1);
      const double td = g(r + 1, c + 1) - g(r, c + 1) - g(r + 1, c) + g(r, c);
      const double tau = 0.25 * (ta + tb + tc + td);
      g(r - 1, c - 1) = tau - g(r, c) + g(r - 1, c) + g(r, c - 1);
      g(r - 1, c + 1) = -tau + g(r, c + 1) - g(r, c) + g(r - 1, c);
      g(r + 1, c - 1) = -tau + g(r + 1, c) - g(r, c) + g(r, c - 1);
      g(r + 1, c + 1) = tau + g(r, c + 1) + g(r + 1, c) - g(r, c);
    }
  }
  // Border points become the midpoints of their neighbours across the border (Fig. A.1-c):
  // with the double knot at a patch border this is exactly C1 across it.
  auto interior_border = [](int idx, int n) { return idx % 4 == 0 && idx > 0 && idx < 4 * n; };
  for (int pi = 1; pi < t.patches_u; ++pi) {
    const int c = 4 * pi;
    for (int r = 0; r < nr; ++r) {
      if (interior_border(r, t.patches_v)) continue;
      g(r, c) = 0.5 * (g(r, c - 1) + g(r, c + 1));
    }
  }
  for (int pj = 1; pj < t.patches_v; ++pj) {
    const int r = 4 * pj;
    for (int c = 0; c < nc; ++c) {
      if (interior_border(c, t.patches_u)) continue;
      g(r, c) = 0.5 * (g(r - 1, c) + g(r + 1, c));
    }
  }
  // Where four patches meet, the corner is the mean of its four neighbours (appendix A).
  for (int pj = 1; pj < t.patches_v; ++pj) {
    for (int pi = 1; pi < t.patches_u; ++pi) {
      const int r = 4 * pj, c = 4 * pi;
      g(r, c) = 0.25 * (g(r - 1, c) + g(r + 1, c) + g(r, c - 1) + g(r, c + 1));
    }
  }
  return t;
}

void CheckDepth(const cv::Mat& depth, const char* who) {
  if (depth.empty() || depth.type() != CV_32FC1)
    throw Error(std::string(who) + ": depth must be a non-empty CV_32F map [m]");
}

// Adds w0 b[c] + ... + w4 b[4s + c] to dst[c] for c in [c0, c1): the innermost loop of the
// evaluation (inlined and vectorised; no FMA contraction in ISO C++ mode, so the bits do not
// depend on the vector width).
inline void AccumulateRow(float* __restrict dst, const float* __restrict b, int s, int c0, int c1,
                          const float* __restrict w) {
  const float w0 = w[0], w1 = w[1], w2 = w[2], w3 = w[3], w4 = w[4];
  for (int c = c0; c < c1; ++c)
    dst[c] += w0 * b[c] + w1 * b[s + c] + w2 * b[2 * s + c] + w3 * b[3 * s + c] + w4 * b[4 * s + c];
}

}  // namespace

Eigen::Matrix<double, 5, 1> CubicOpenBasis(double t, int derivative) {
  // Cox-de Boor (Eq. A.2-A.3) with the derivative recursion of [Rogers 2001]:
  //   N'_{i,k} = (k-1) (N_{i,k-1} / (x_{i+k-1} - x_i) - N_{i+1,k-1} / (x_{i+k} - x_{i+1})),
  // 0/0 taken as 0. n[k][i] holds order-k functions (k = 1..4), d1/d2 their derivatives.
  t = std::clamp(t, kKnots.front(), kKnots.back());
  double n[kOrder + 1][8] = {}, d1[kOrder + 1][8] = {}, d2[kOrder + 1][8] = {};
  for (int i = 0; i < 8; ++i) {
    const bool last_span =
        t == kKnots.back() && kKnots[i + 1] == kKnots.back() && kKnots[i] < kKnots[i + 1];
    n[1][i] = ((kKnots[i] <= t && t < kKnots[i + 1]) || last_span) ? 1.0 : 0.0;
  }
  auto div = [](double a, double b) { return b == 0 ? 0.0 : a / b; };
  for (int k = 2; k <= kOrder; ++k) {
    for (int i = 0; i + k < static_cast<int>(kKnots.size()); ++i) {
      const double l = kKnots[i + k - 1] - kKnots[i], r = kKnots[i + k] - kKnots[i + 1];
      n[k][i] =
          div((t - kKnots[i]) * n[k - 1][i], l) + div((kKnots[i + k] - t) * n[k - 1][i + 1], r);
      d1[k][i] = (k - 1) * (div(n[k - 1][i], l) - div(n[k - 1][i + 1], r));
      d2[k][i] = (k - 1) * (div(d1[k - 1][i], l) - div(d1[k - 1][i + 1], r));
    }
  }
  Eigen::Matrix<double, 5, 1> out;
  for (int i = 0; i < kBasis; ++i)
    out(i) = derivative == 0 ? n[kOrder][i] : derivative == 1 ? d1[kOrder][i] : d2[kOrder][i];
  return out;
}

PatchBasis PatchBasis::Make(int patch_size) {
  if (patch_size < 4) throw Error("PatchBasis: patch_size must be >= 4 pixel intervals");
  PatchBasis pb;
  pb.patch_size = patch_size;
  const double dt_du = 2.0 / patch_size;
  for (int d = 0; d < 3; ++d) pb.b[d].resize(patch_size + 1, kBasis);
  for (int i = 0; i <= patch_size; ++i) {
    const double t = dt_du * i;
    pb.b[0].row(i) = CubicOpenBasis(t, 0).transpose();
    pb.b[1].row(i) = dt_du * CubicOpenBasis(t, 1).transpose();
    pb.b[2].row(i) = dt_du * dt_du * CubicOpenBasis(t, 2).transpose();
  }
  // Eq. A.5 in 1D: (B^T B)^-1 B^T; B has full column rank for s + 1 >= 5 samples.
  const Eigen::MatrixXd btb = pb.b[0].transpose() * pb.b[0];
  pb.pinv = btb.ldlt().solve(pb.b[0].transpose());
  return pb;
}

double BSplineTiling::Evaluate(double u, double v, int du_order, int dv_order, int pi,
                               int pj) const {
  const double u0 = origin_u + pi * patch_size, v0 = origin_v + pj * patch_size;
  const double k = 2.0 / patch_size;
  const Eigen::Matrix<double, 5, 1> bu =
      std::pow(k, du_order) * CubicOpenBasis(k * (u - u0), du_order);
  const Eigen::Matrix<double, 5, 1> bv =
      std::pow(k, dv_order) * CubicOpenBasis(k * (v - v0), dv_order);
  return bv.dot(net.block<5, 5>(4 * pj, 4 * pi) * bu);
}

BSplineTiling FitBSplineTiling(const cv::Mat& depth, int patch_size, int offset, bool c1) {
  CheckDepth(depth, "FitBSplineTiling");
  const PatchBasis basis = PatchBasis::Make(patch_size);
  return FitTilingPadded(internal::PadOddReflect(depth, patch_size + 8), patch_size + 8, depth.rows,
                         depth.cols, basis, offset, c1);
}

bool BSplineFitOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = "BSplineFitOptions: " + m;
    return false;
  };
  if (patch_size < 4 || patch_size > 256) return fail("patch_size must be in [4, 256] px");
  if (shifts < 1 || shifts > patch_size) return fail("shifts must be in [1, patch_size]");
  return true;
}

// Evaluates one tiling's value and derivatives (Eq. A.8-A.12) into the six accumulators, for
// every patch that owns a valid pixel (`count` is the integral image of `valid`, or empty).
// Compiled for AVX2 and baseline (picked at run time): every element is computed by the same
// operations in the same order (ISO C++ mode: no FMA contraction), so both give identical bits.
static __attribute__((target_clones("avx2", "default"))) void EvaluateTiling(
    const BSplineTiling& t, int s, int s8, int rows, int cols, const std::vector<float> (&bv)[3],
    const std::vector<float> (&but)[3], const cv::Mat& count, float* tv, cv::Mat (&acc)[6]) {
  constexpr int kOut = 6;
  constexpr int kVOrder[kOut] = {0, 0, 1, 0, 2, 1};
  constexpr int kUOrder[kOut] = {0, 1, 0, 2, 0, 1};
  auto has_valid = [&](int r0, int r1, int c0, int c1) {
    if (count.empty()) return true;
    return count.at<int>(r1, c1) - count.at<int>(r0, c1) - count.at<int>(r1, c0) +
               count.at<int>(r0, c0) >
           0;
  };
  for (int pj = 0; pj < t.patches_v; ++pj) {
    const int v0 = t.origin_v + pj * s;
    const int r_begin = std::max(0, -v0), r_end = std::min(s, rows - v0);
    if (r_begin >= r_end) continue;
    for (int pi = 0; pi < t.patches_u; ++pi) {
      const int u0 = t.origin_u + pi * s;
      const int c_begin = std::max(0, -u0), c_end = std::min(s, cols - u0);
      if (c_begin >= c_end) continue;
      if (!has_valid(v0 + r_begin, v0 + r_end, u0 + c_begin, u0 + c_end)) continue;
      // Control values relative to the patch's centre one: the derivative sums then add
      // small numbers instead of cancelling ~1 m values in float (basis derivatives sum to 0;
      // the values' basis sums to 1, so z uses T_0 + ref).
      const double ref = t.net(4 * pj + 2, 4 * pi + 2);
      float om[kBasis][kBasis];
      for (int i = 0; i < kBasis; ++i)
        for (int j = 0; j < kBasis; ++j)
          om[i][j] = static_cast<float>(t.net(4 * pj + i, 4 * pi + j) - ref);
      for (int a = 0; a < 3; ++a) {
        for (int r = r_begin; r < r_end; ++r) {
          const float* b = &bv[a][r * kBasis];
          float* out = &tv[(a * s + r) * kBasis];
          for (int j = 0; j < kBasis; ++j)
            out[j] = b[0] * om[0][j] + b[1] * om[1][j] + b[2] * om[2][j] + b[3] * om[3][j] +
                     b[4] * om[4][j];
        }
      }
      const float fref = static_cast<float>(ref);
      for (int r = r_begin; r < r_end; ++r)
        for (int j = 0; j < kBasis; ++j) tv[(3 * s + r) * kBasis + j] = tv[r * kBasis + j] + fref;
      // Interior patches run the padded full-width loop; patches cut by the left image border
      // the clipped one.
      const int cb = c_begin == 0 ? 0 : c_begin, ce = c_begin == 0 ? s8 : c_end;
      for (int r = r_begin; r < r_end; ++r) {
        for (int o = 0; o < kOut; ++o) {
          float* dst = acc[o].ptr<float>(v0 + r) + u0;
          const int a = o == 0 ? 3 : kVOrder[o];
          AccumulateRow(dst, but[kUOrder[o]].data(), s8, cb, ce, &tv[(a * s + r) * kBasis]);
        }
      }
    }
  }
}

PixelDerivatives FitBSplineSurface(const cv::Mat& depth, const BSplineFitOptions& options,
                                   const cv::Mat& valid) {
  CheckDepth(depth, "FitBSplineSurface");
  std::string why;
  if (!options.IsValid(&why)) throw Error("FitBSplineSurface: " + why);
  if (!valid.empty() && (valid.type() != CV_8UC1 || valid.size() != depth.size()))
    throw Error("FitBSplineSurface: valid must be CV_8U of the depth's size");
  // Integral image of `valid`: a patch is evaluated only if it owns a valid pixel.
  cv::Mat count;
  if (!valid.empty()) cv::integral(valid / 255, count, CV_32S);
  const int s = options.patch_size, rows = depth.rows, cols = depth.cols;
  const PatchBasis basis = PatchBasis::Make(s);
  const int pad = s + 8;  // a patch plus the padded row width
  const cv::Mat padded = internal::PadOddReflect(depth, pad);

  // Evaluation tables in float: bv[a] is s x 5 (rows of a patch), but[b] is 5 x s (transposed
  // so the innermost loop runs over contiguous columns).
  // `but` rows are zero-padded to s8 (a multiple of 8) so that the row loop of an interior
  // patch has no scalar remainder; the padded columns add exact zeros to the next patch's
  // pixels (or to the accumulators' right margin, cropped at the end).
  const int s8 = (s + 7) / 8 * 8;
  std::vector<float> bv[3], but[3];
  for (int d = 0; d < 3; ++d) {
    bv[d].resize(s * kBasis);
    but[d].assign(kBasis * s8, 0.0f);
    for (int i = 0; i < s; ++i) {
      for (int j = 0; j < kBasis; ++j) {
        bv[d][i * kBasis + j] = static_cast<float>(basis.b[d](i, j));
        // The mean over the tilings is folded into the u-basis (no final pass over the maps).
        but[d][j * s8 + i] = static_cast<float>(basis.b[d](i, j) / options.shifts);
      }
    }
  }
  // Output maps (a, b) = (v-order, u-order): z, zu, zv, zuu, zvv, zuv.
  cv::Mat acc[6];
  for (auto& m : acc) m = internal::Zeros({cols + s8, rows}, CV_32F);

  // T_a = Bv_a * Omega for a = 0..2 (relative to ref), and T_0 absolute (slot 3) for z.
  std::vector<float> tv(4 * s * kBasis);
  for (int k = 0; k < options.shifts; ++k) {
    const int offset = k * s / options.shifts;
    const BSplineTiling t =
        FitTilingPadded(padded, pad, rows, cols, basis, offset, options.c1, count);
    EvaluateTiling(t, s, s8, rows, cols, bv, but, count, tv.data(), acc);
  }
  // Views without the right margin (rows are not continuous; read them through ptr()).
  for (auto& m : acc) m = m(cv::Rect(0, 0, cols, rows));
  PixelDerivatives d;
  d.z = acc[0];
  d.zu = acc[1];
  d.zv = acc[2];
  d.zuu = acc[3];
  d.zvv = acc[4];
  d.zuv = acc[5];
  return d;
}

}  // namespace cb::perception
