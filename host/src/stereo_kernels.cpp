// SPDX-License-Identifier: MIT
#include "stereo_kernels.hpp"

#include "cpu_dispatch.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

// `omp simd` asks for vectorization across the points of a block; built with
// -fopenmp-simd it needs no OpenMP runtime, and without it the pragma is ignored.
#define HEADKIT_SIMD _Pragma("omp simd")

// The block solvers carry an AVX2 + FMA clone (cpu_dispatch.hpp): twice the lanes where the
// machine has them.

namespace headkit::detail {
namespace {

template <int N>
struct Block {
  double xl[N], yl[N], xr[N], yr[N];
};

template <int N>
struct Solved {
  double x[N], y[N], z[N];
  double parallax_ok[N], front_ok[N];  // 1 or 0: doubles keep every lane the same width
};

// Lindstrom's niter2 for one point: the smallest L2 pixel corrections that satisfy
// x^T F x' = 0. Scalar code, inlined into loops that vectorize across points.
[[gnu::always_inline]] inline void lindstrom_correct(const double* __restrict f, double& xl, double& yl, double& xr,
                                                     double& yr) {
  const double fx0 = f[0] * xr + f[1] * yr + f[2];  // F x'
  const double fx1 = f[3] * xr + f[4] * yr + f[5];
  const double fx2 = f[6] * xr + f[7] * yr + f[8];
  double n0 = fx0, n1 = fx1;
  double m0 = f[0] * xl + f[3] * yl + f[6];  // (F^T x)_0,1
  double m1 = f[1] * xl + f[4] * yl + f[7];
  const double a = n0 * (f[0] * m0 + f[1] * m1) + n1 * (f[3] * m0 + f[4] * m1);
  const double b = 0.5 * (n0 * n0 + n1 * n1 + m0 * m0 + m1 * m1);
  const double c = xl * fx0 + yl * fx1 + fx2;
  const double disc = b * b - a * c;
  // max(disc, 0) written without a branch, which would stop the loop vectorizing.
  const double d = std::sqrt(0.5 * (disc + std::abs(disc)));
  double lambda = c / (b + d);
  const double dx0 = lambda * n0, dx1 = lambda * n1, dy0 = lambda * m0, dy1 = lambda * m1;
  n0 -= f[0] * dy0 + f[1] * dy1;
  n1 -= f[3] * dy0 + f[4] * dy1;
  m0 -= f[0] * dx0 + f[3] * dx1;
  m1 -= f[1] * dx0 + f[4] * dx1;
  lambda *= 2.0 * d / (n0 * n0 + n1 * n1 + m0 * m0 + m1 * m1);
  xl -= lambda * n0;
  yl -= lambda * n1;
  xr -= lambda * m0;
  yr -= lambda * m1;
}

// The rays through both pixels in FLANGE and the midpoint of their common perpendicular
// (section 12), with the parallax and in-front tests; kFull = false stops after the
// parallax test (all the pseudoinverse needs).
template <bool kFull>
[[gnu::always_inline]] inline void midpoint(const StereoKernel& k, double xl, double yl, double xr, double yr,
                                            double& x, double& y, double& z, double& parallax_ok, double& front_ok) {
  const double* __restrict ml = k.left.ray;
  const double* __restrict mr = k.right.ray;
  const double lx = ml[0] * xl + ml[1] * yl + ml[2];
  const double ly = ml[3] * xl + ml[4] * yl + ml[5];
  const double lz = ml[6] * xl + ml[7] * yl + ml[8];
  const double rx = mr[0] * xr + mr[1] * yr + mr[2];
  const double ry = mr[3] * xr + mr[4] * yr + mr[5];
  const double rz = mr[6] * xr + mr[7] * yr + mr[8];
  const double ll = lx * lx + ly * ly + lz * lz, rr = rx * rx + ry * ry + rz * rz, lr = lx * rx + ly * ry + lz * rz;
  const double den = ll * rr - lr * lr;  // |l x r|^2
  parallax_ok = den > k.min_parallax_sq * ll * rr ? 1.0 : 0.0;
  if constexpr (kFull) {
    const double* __restrict cl = k.left.centre;
    const double* __restrict cr = k.right.centre;
    const double e0 = cr[0] - cl[0], e1 = cr[1] - cl[1], e2 = cr[2] - cl[2];
    const double le = lx * e0 + ly * e1 + lz * e2, re = rx * e0 + ry * e1 + rz * e2;
    const double inv = 1.0 / den;
    // a and b run along rays whose camera-frame z is 1: they are the depths in each camera.
    const double a = (le * rr - lr * re) * inv, b = (lr * le - ll * re) * inv;
    x = 0.5 * (cl[0] + a * lx + cr[0] + b * rx);
    y = 0.5 * (cl[1] + a * ly + cr[1] + b * ry);
    z = 0.5 * (cl[2] + a * lz + cr[2] + b * rz);
    front_ok = (a > 0) & (b > 0) ? 1.0 : 0.0;
  }
}

// Section 11 for one point: the four linear equations (x_hat P2 - P0) . X = 0, ... in
// least squares, through the 3 x 3 normal equations solved by cofactors.
[[gnu::always_inline]] inline void pseudoinverse(const StereoKernel& k, double xl, double yl, double xr, double yr,
                                                 double& x, double& y, double& z, double& front_ok) {
  const double* __restrict pl = k.left.projection;
  const double* __restrict pr = k.right.projection;
  double n00 = 0, n01 = 0, n02 = 0, n11 = 0, n12 = 0, n22 = 0, v0 = 0, v1 = 0, v2 = 0;
  auto add_row = [&](const double* top, const double* bottom, double s) {
    const double a0 = s * bottom[0] - top[0], a1 = s * bottom[1] - top[1], a2 = s * bottom[2] - top[2];
    const double rhs = top[3] - s * bottom[3];
    n00 += a0 * a0;
    n01 += a0 * a1;
    n02 += a0 * a2;
    n11 += a1 * a1;
    n12 += a1 * a2;
    n22 += a2 * a2;
    v0 += a0 * rhs;
    v1 += a1 * rhs;
    v2 += a2 * rhs;
  };
  add_row(pl, pl + 8, xl);
  add_row(pl + 4, pl + 8, yl);
  add_row(pr, pr + 8, xr);
  add_row(pr + 4, pr + 8, yr);
  const double c00 = n11 * n22 - n12 * n12, c01 = n02 * n12 - n01 * n22, c02 = n01 * n12 - n02 * n11;
  const double c11 = n00 * n22 - n02 * n02, c12 = n01 * n02 - n00 * n12, c22 = n00 * n11 - n01 * n01;
  const double inv_det = 1.0 / (n00 * c00 + n01 * c01 + n02 * c02);
  x = (c00 * v0 + c01 * v1 + c02 * v2) * inv_det;
  y = (c01 * v0 + c11 * v1 + c12 * v2) * inv_det;
  z = (c02 * v0 + c12 * v1 + c22 * v2) * inv_det;
  const double zl = pl[8] * x + pl[9] * y + pl[10] * z + pl[11];
  const double zr = pr[8] * x + pr[9] * y + pr[10] * z + pr[11];
  front_ok = (zl > 0) & (zr > 0) ? 1.0 : 0.0;
}

template <int N>
[[gnu::always_inline]] inline void solve_block(const StereoKernel& k, StereoMethod method, const double* left_xy,
                                               const double* right_xy, double* points_xyz, StereoStatus* status) {
  alignas(32) Block<N> p;
  HEADKIT_SIMD
  for (int i = 0; i < N; ++i) {
    const std::ptrdiff_t xy = 2 * static_cast<std::ptrdiff_t>(i);  // point i's (x, y)
    p.xl[i] = left_xy[xy];
    p.yl[i] = left_xy[xy + 1];
    p.xr[i] = right_xy[xy];
    p.yr[i] = right_xy[xy + 1];
  }

  // One loop per method, each vectorized across the block's points.
  alignas(32) Solved<N> s;
  switch (method) {
    case StereoMethod::optimal:
      // Two passes measured faster than one fused loop (which runs out of registers).
      HEADKIT_SIMD
      for (int i = 0; i < N; ++i) lindstrom_correct(k.fundamental, p.xl[i], p.yl[i], p.xr[i], p.yr[i]);
      HEADKIT_SIMD
      for (int i = 0; i < N; ++i) {
        midpoint<true>(k, p.xl[i], p.yl[i], p.xr[i], p.yr[i], s.x[i], s.y[i], s.z[i], s.parallax_ok[i], s.front_ok[i]);
      }
      break;
    // Not the same loop as pseudoinverse's: clang-tidy 14 (with -fopenmp-simd) compares
    // `omp simd` directives without the loops they carry.
    // NOLINTNEXTLINE(bugprone-branch-clone): a false positive, as above
    case StereoMethod::midpoint:
      HEADKIT_SIMD
      for (int i = 0; i < N; ++i) {
        midpoint<true>(k, p.xl[i], p.yl[i], p.xr[i], p.yr[i], s.x[i], s.y[i], s.z[i], s.parallax_ok[i], s.front_ok[i]);
      }
      break;
    case StereoMethod::pseudoinverse:
      HEADKIT_SIMD
      for (int i = 0; i < N; ++i) {
        double ux, uy, uz, uf;  // per-point scratch the parallax-only form leaves alone
        midpoint<false>(k, p.xl[i], p.yl[i], p.xr[i], p.yr[i], ux, uy, uz, s.parallax_ok[i], uf);
        pseudoinverse(k, p.xl[i], p.yl[i], p.xr[i], p.yr[i], s.x[i], s.y[i], s.z[i], s.front_ok[i]);
      }
      break;
    default:  // not a method: every point fails (StereoRig never passes one)
      for (int i = 0; i < N; ++i) s.x[i] = s.y[i] = s.z[i] = s.parallax_ok[i] = s.front_ok[i] = 0.0;
      break;
  }

  // Status (parallel 1, behind 2, ok 0) as arithmetic on the 0/1 flags, so this loop
  // vectorizes too. A non-finite pixel makes every comparison false and so lands here as
  // "parallel"; the rare failures are then told apart in the scalar loop below.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  alignas(32) double code[N];
  HEADKIT_SIMD
  for (int i = 0; i < N; ++i) {
    const double par = s.parallax_ok[i], front = s.front_ok[i];
    code[i] = (1.0 - par) + par * 2.0 * (1.0 - front);
    const bool keep = par * front != 0.0;
    s.x[i] = keep ? s.x[i] : nan;
    s.y[i] = keep ? s.y[i] : nan;
    s.z[i] = keep ? s.z[i] : nan;
  }
  // Plain interleaving stores: no read-modify-write of the output.
  for (int i = 0; i < N; ++i) {
    points_xyz[3 * i + 0] = s.x[i];
    points_xyz[3 * i + 1] = s.y[i];
    points_xyz[3 * i + 2] = s.z[i];
  }
  for (int i = 0; i < N; ++i) {
    StereoStatus st = static_cast<StereoStatus>(static_cast<int>(code[i]));
    const std::ptrdiff_t xy = 2 * static_cast<std::ptrdiff_t>(i);
    if (st != StereoStatus::ok && !(std::isfinite(left_xy[xy]) && std::isfinite(left_xy[xy + 1]) &&
                                    std::isfinite(right_xy[xy]) && std::isfinite(right_xy[xy + 1]))) {
      st = StereoStatus::invalid_input;
    }
    status[i] = st;
  }
}

}  // namespace

static_assert(static_cast<int>(StereoStatus::ok) == 0 && static_cast<int>(StereoStatus::nearly_parallel) == 1 &&
                  static_cast<int>(StereoStatus::behind_camera) == 2 &&
                  static_cast<int>(StereoStatus::invalid_input) == 3,
              "solve_block encodes the status as these numbers");

// Cloned like the block so that one point and a batch round identically on a machine.
HEADKIT_CPU_CLONES void stereo_one(const StereoKernel& k, StereoMethod method, const double* left_xy,
                                   const double* right_xy, double* points_xyz, StereoStatus* status) {
  solve_block<1>(k, method, left_xy, right_xy, points_xyz, status);
}

HEADKIT_CPU_CLONES void stereo_block(const StereoKernel& k, StereoMethod method, const double* left_xy,
                                     const double* right_xy, double* points_xyz, StereoStatus* status) {
  solve_block<kStereoBlock>(k, method, left_xy, right_xy, points_xyz, status);
}

}  // namespace headkit::detail
