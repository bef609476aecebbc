// atan2 without libm, for the per-sample loops (apply, the tracker, the
// phase of coverage and turn detection).
//
// Why not std::atan2: it is a call per sample that no compiler vectorises,
// and glibc's and Emscripten's (musl's) differ in the last bit now and then,
// so native and wasm rolls did not agree bit for bit. This one is built from
// + - * / and selects only: with the build's floating-point contract
// (-ffp-contract=off, no fast-math; CMakeLists.txt) every step is an IEEE
// operation rounded the same way on every target, so a scalar call, GCC's
// SSE2 loop and clang's wasm f64x2 loop give the same bits.
//
// Method: the octant is reduced to t = min/max in [0, 1] by the symmetries
// of atan2, then t to u in [-tan(pi/8), tan(pi/8)] by
// atan(t) = pi/4 + atan((t - 1)/(t + 1)) for t > tan(pi/8), written as one
// division (min - max)/(min + max), and atan(u) = u P(u^2) with P the
// degree-6 minimax polynomial (Remez exchange on the absolute error of
// atan(u) over [0, tan(pi/8)]; equioscillation error 4.03e-12 rad).
//
// Maximum error: 4.1e-12 rad against the exact atan2, measured as the
// largest difference from glibc's std::atan2 (itself within 1 ulp) over
// tens of millions of points, tests/core/test_atan2.cpp, which fails past
// 1e-11 rad. The stated bound, for callers: 1e-11 rad.
// Special values as std::atan2: signed zeros (atan2(+-0, -0) = +-pi),
// infinities (atan2(inf, inf) = pi/4), NaN in -> NaN out; no overflow or
// loss of accuracy for any finite input (huge inputs are scaled by a power
// of two, which is exact).
// Thread safe (pure function). Internal to the core: not installed.
#pragma once

#include <cmath>
#include <limits>

namespace magcal::detail {

// Remez coefficients of atan(u) ~ u (c0 + c1 s + ... + c6 s^6), s = u^2, on
// |u| <= tan(pi/8).
inline constexpr double kAtanC[7] = {0.9999999998526206,   -0.3333333006331743,  0.19999789633153742,
                                     -0.14279715562830175, 0.11022367242221194,  -0.08371976726788145,
                                     0.045567369949315574};
inline constexpr double kTanPi8 = 0.41421356237309503;  // tan(pi/8), rounded
inline constexpr double kPi = 3.141592653589793;
inline constexpr double kPi2 = 1.5707963267948966;
inline constexpr double kPi4 = 0.7853981633974483;
// Degrees from radians in one multiplication: * 180 / pi was a second
// division per sample, a third of apply's loop (within 1 ulp of it).
inline constexpr double kDegPerRad = 57.29577951308232;

// Radians in [-pi, pi], as std::atan2(y, x). Branch-free (selects only), so
// a loop over it vectorises.
inline double fast_atan2(double y, double x) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  const double ax = std::fabs(x), ay = std::fabs(y);
  const bool swap = ay > ax;
  double mx = swap ? ay : ax, mn = swap ? ax : ay;
  // Infinities: the ratio of two is taken as 1 (pi/4), of one as 0.
  const bool mx_inf = mx == inf;
  mn = mx_inf ? (mn == inf ? 1.0 : 0.0) : mn;
  mx = mx_inf ? 1.0 : mx;
  // min + max must not overflow: scale huge pairs down by 2^-600 (exact;
  // a min that underflows then is below 1e-120 of max, its angle ~ 0).
  const double scale = mx > 0x1p1000 ? 0x1p-600 : 1.0;
  mx *= scale;
  mn *= scale;
  const bool far = mn > kTanPi8 * mx;
  const double num = far ? mn - mx : mn;
  double den = far ? mn + mx : mx;
  den = den > 0 ? den : 1.0;  // both zero: u = 0, the signs below give +-0 or +-pi
  const double u = num / den, s = u * u;
  double p = kAtanC[6];
  p = p * s + kAtanC[5];
  p = p * s + kAtanC[4];
  p = p * s + kAtanC[3];
  p = p * s + kAtanC[2];
  p = p * s + kAtanC[1];
  p = p * s + kAtanC[0];
  double r = (far ? kPi4 : 0.0) + u * p;  // atan(mn / mx) in [0, pi/4]
  r = swap ? kPi2 - r : r;
  r = std::copysign(1.0, x) < 0 ? kPi - r : r;  // the sign bit, so -0 counts as negative
  r = std::copysign(r, y);
  return (x != x || y != y) ? x + y : r;
}

// The step from angle `from` to angle `to` (radians, both in [-pi, pi]),
// taken the short way round: in [-pi, pi].
inline double angle_step(double from, double to) {
  double d = to - from;
  if (d > M_PI) d -= 2 * M_PI;
  if (d < -M_PI) d += 2 * M_PI;
  return d;
}

}  // namespace magcal::detail
