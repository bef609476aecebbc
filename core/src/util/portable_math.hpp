// sin and cos of an angle in degrees, and the natural logarithm, from IEEE
// 754 additions, multiplications and divisions only, in a fixed order. The
// simulator draws its samples with them, so a capture simulated natively
// (glibc's libm) and in wasm (musl's) is the same bits: the two libms
// differ in the last place for some arguments, which is enough to flip a
// quantised count now and then. Build with -ffp-contract=off (the project
// does): a fused multiply-add on one platform only would differ again.
//
// The polynomials are fdlibm's (k_sin.c, k_cos.c, e_log.c), under its
// notice:
//   Copyright (C) 1993 by Sun Microsystems, Inc. All rights reserved.
//   Developed at SunPro, a Sun Microsystems, Inc. business.
//   Permission to use, copy, modify, and distribute this software is freely
//   granted, provided that this notice is preserved.
// Accuracy: sin and cos within 3 ulp of the exact value for angles up to
// +-1.4e6 degrees (the reduction in degrees stays exact far beyond), log
// within 1 ulp; not correctly rounded, and not meant for anything but
// reproducible draws.
#pragma once

#include <cmath>

namespace magcal::detail {

// sin and cos on [-pi/4, pi/4] (fdlibm's kernels with no tail).
inline double kernel_sin(double x) {
  constexpr double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03,
                   S3 = -1.98412698298579493134e-04, S4 = 2.75573137070700676789e-06,
                   S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
  const double z = x * x, v = z * x;
  const double r = S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)));
  return x + v * (S1 + z * r);
}

inline double kernel_cos(double x) {
  constexpr double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03,
                   C3 = 2.48015872894767294178e-05, C4 = -2.75573143513906633035e-07,
                   C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;
  const double z = x * x, w = z * z;
  const double r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
  const double hz = 0.5 * z, u = 1.0 - hz;
  return u + (((1.0 - u) - hz) + z * r);
}

// sin and cos of `deg` degrees. The reduction is in degrees, where it is
// exact: fmod by 360, then the nearest multiple of 90; what is left, within
// +-45 degrees, goes to radians once.
inline void sincos_deg(double deg, double* s, double* c) {
  const double d = std::fmod(deg, 360.0);
  const double q = std::nearbyint(d / 90.0);
  const double x = (d - 90.0 * q) * (3.141592653589793 / 180.0);
  const double ks = kernel_sin(x), kc = kernel_cos(x);
  switch (((static_cast<int>(q) % 4) + 4) % 4) {
    case 0: *s = ks, *c = kc; break;
    case 1: *s = kc, *c = -ks; break;
    case 2: *s = -ks, *c = -kc; break;
    default: *s = -kc, *c = ks; break;
  }
}

// Natural logarithm of a positive, finite, normal x (fdlibm's e_log.c on
// x = m 2^k, m in [sqrt(2)/2, sqrt(2)); frexp is exact).
inline double portable_log(double x) {
  constexpr double ln2_hi = 6.93147180369123816490e-01, ln2_lo = 1.90821492927058770002e-10;
  constexpr double Lg1 = 6.666666666666735130e-01, Lg2 = 3.999999999940941908e-01, Lg3 = 2.857142874366239149e-01,
                   Lg4 = 2.222219843214978396e-01, Lg5 = 1.818357216161805012e-01, Lg6 = 1.531383769920937332e-01,
                   Lg7 = 1.479819860511658591e-01;
  int k = 0;
  double m = std::frexp(x, &k);  // x = m 2^k, m in [0.5, 1)
  if (m < 0.70710678118654752440) m *= 2, --k;
  const double f = m - 1.0;
  const double s = f / (2.0 + f), z = s * s, w = z * z;
  const double t1 = w * (Lg2 + w * (Lg4 + w * Lg6)), t2 = z * (Lg1 + w * (Lg3 + w * (Lg5 + w * Lg7)));
  const double R = t2 + t1, hfsq = 0.5 * f * f, dk = k;
  return s * (hfsq + R) + dk * ln2_lo - hfsq + f + dk * ln2_hi;
}

}  // namespace magcal::detail
