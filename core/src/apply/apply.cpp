#include "magcal/apply.hpp"

#include <cmath>
#include <cstdio>

#include "util/fast_atan2.hpp"
#include "util/simd_clones.hpp"
#include "magcal/limits.hpp"

namespace magcal {

Calibration calibration_of(const CalibrationReport& r) {
  Calibration c;
  c.K = r.K;
  c.b = r.b;
  if (r.azimuth_offset.valid) {
    c.has_azimuth_offset = true;
    c.m = r.azimuth_offset.m;
    c.n = r.azimuth_offset.n;
  }
  return c;
}

double corrected_roll(const RollCorrection& c, double roll_deg) {
  if (c.order == 0) return roll_deg;
  // angle_diff_deg wraps to [-180, 180); the roll's convention is (-180, 180].
  const double r = angle_diff_deg(roll_deg - c.at(roll_deg), 0);
  return r == -180 ? 180 : r;
}

double angle_diff_deg(double a, double b) {
  double d = std::fmod(a - b, 360.0);
  if (d < -180) d += 360;
  if (d >= 180) d -= 360;
  return d;
}

double RollCorrection::at(double roll_deg) const {
  const double r = roll_deg * (M_PI / 180);
  double sum = constant_deg;
  for (int k = 1; k <= order; ++k) sum += sin_deg[k - 1] * std::sin(k * r) + cos_deg[k - 1] * std::cos(k * r);
  return sum;
}

namespace {

constexpr double kRadPerDeg = M_PI / 180;

}  // namespace

Error validate_correction(const RollCorrection& c) {
  char b[160];
  if (c.order < 0 || c.order > limits::max_roll_correction_order) {
    std::snprintf(b, sizeof b, "correction.order = %d is outside [0, %d]", c.order, limits::max_roll_correction_order);
    return {Status::invalid_argument, b};
  }
  auto term_ok = [&](double v, const std::string& name) -> Error {
    if (!std::isfinite(v)) return {Status::non_finite, "correction." + name + " is not finite"};
    if (!(std::abs(v) <= 180)) {
      std::snprintf(b, sizeof b, "correction.%s = %g deg is beyond +-180 deg", name.c_str(), v);
      return {Status::invalid_argument, b};
    }
    return {};
  };
  Error e = term_ok(c.constant_deg, "constant_deg");
  if (e.status != Status::ok) return e;
  if (c.order == 0 && c.constant_deg != 0)
    return {Status::invalid_argument, "correction.constant_deg is set but correction.order is 0 (no correction)"};
  double slope = 0;
  for (int k = 1; k <= c.order; ++k) {
    for (const auto& [v, name] : {std::pair{c.sin_deg[k - 1], "sin_deg"}, std::pair{c.cos_deg[k - 1], "cos_deg"}}) {
      e = term_ok(v, std::string(name) + "[" + std::to_string(k - 1) + "]");
      if (e.status != Status::ok) return e;
    }
    slope += k * std::hypot(c.sin_deg[k - 1], c.cos_deg[k - 1]) * kRadPerDeg;
  }
  if (!(slope <= limits::max_roll_correction_slope)) {
    std::snprintf(b, sizeof b,
                  "correction's slope %.3g deg/deg is beyond %g: the corrected roll would not turn once per turn",
                  slope, limits::max_roll_correction_slope);
    return {Status::invalid_argument, b};
  }
  return {};
}

Error validate(const Calibration& c) {
  const char* names[4] = {"K[0][0]", "K[0][1]", "K[1][0]", "K[1][1]"};
  for (int i = 0; i < 4; ++i)
    if (!std::isfinite(c.K(i / 2, i % 2))) return {Status::non_finite, std::string(names[i]) + " is not finite"};
  auto vec_ok = [](const Vec2& v, const char* name) -> Error {
    for (int i = 0; i < 2; ++i) {
      if (!std::isfinite(v(i))) return {Status::non_finite, std::string(name) + "[" + std::to_string(i) + "] is not finite"};
      if (!(std::abs(v(i)) <= limits::max_abs_sample)) {
        char b[120];
        std::snprintf(b, sizeof b, "%s[%d] = %g is beyond the limit +-%g", name, i, v(i), limits::max_abs_sample);
        return {Status::invalid_argument, b};
      }
    }
    return {};
  };
  for (const auto& [v, name] : {std::pair{&c.b, "b"}, std::pair{&c.m, "m"}, std::pair{&c.n, "n"}}) {
    Error e = vec_ok(*v, name);
    if (e.status != Status::ok) return e;
  }
  Error e = validate_correction(c.correction);
  if (e.status != Status::ok) return e;
  // The singular values of a 2x2 matrix in closed form (no SVD template in
  // the build): half the sum and difference of two hypotenuses.
  const double k00 = c.K(0, 0), k01 = c.K(0, 1), k10 = c.K(1, 0), k11 = c.K(1, 1);
  const double p = std::hypot(k00 + k11, k10 - k01), q = std::hypot(k00 - k11, k01 + k10);
  const Vec2 sv((p + q) / 2, std::abs(p - q) / 2);
  char b[160];
  if (!(sv(0) <= 1e12)) {
    std::snprintf(b, sizeof b, "K is too large (largest singular value %g > 1e12)", sv(0));
    return {Status::invalid_argument, b};
  }
  if (!(sv(1) > sv(0) * 1e-8)) {
    std::snprintf(b, sizeof b, "K is singular or ill-conditioned (singular values %g and %g; condition > 1e8)", sv(0),
                  sv(1));
    return {Status::singular, b};
  }
  return {};
}

namespace {

struct Kernel {
  double k00, k01, k10, k11, bx, by;
};

// h = K (p - b) and its angle in degrees, written out in scalars: the same
// operations in the same order as Eigen's 2x2 product, so the rolls are
// those of K * (p - b) up to the atan2's stated error (detail::fast_atan2).
template <bool XY, bool ROLL>
inline __attribute__((always_inline)) void apply_loop(const Kernel& k, const double* in, std::size_t n,
                                                      double* out_xy, double* out_roll) {
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = in[2 * i] - k.bx, dy = in[2 * i + 1] - k.by;
    const double hx = k.k00 * dx + k.k01 * dy, hy = k.k10 * dx + k.k11 * dy;
    if (XY) out_xy[2 * i] = hx, out_xy[2 * i + 1] = hy;
    if (ROLL) out_roll[i] = detail::fast_atan2(hy, hx) * detail::kDegPerRad;
  }
}

// One loop per output combination, so that each is a straight loop the
// compiler vectorises (SSE2 / AVX2 natively, f64x2 in wasm); AVX2's four
// lanes and one-instruction selects are worth a clone here (simd_clones.hpp;
// the figures: docs/performance.md, "Measurements behind the code").
MAGCAL_SIMD_CLONES void apply_block(const Kernel& k, const double* in, std::size_t n, double* out_xy,
                                    double* out_roll) {
  if (out_xy && out_roll) apply_loop<true, true>(k, in, n, out_xy, out_roll);
  else if (out_xy) apply_loop<true, false>(k, in, n, out_xy, out_roll);
  else if (out_roll) apply_loop<false, true>(k, in, n, out_xy, out_roll);
}

}  // namespace

Error check_heading(double deg, const char* what) {
  if (std::isnan(deg) || std::abs(deg) <= limits::max_abs_angle_deg) return {};
  char b[120];
  std::snprintf(b, sizeof b, "%s %g deg is beyond the limit +-%g deg", what, deg, limits::max_abs_angle_deg);
  return {Status::invalid_argument, b};
}

Error apply_calibration(const Calibration& c, const PointSpan& in, double* out_xy, double* out_roll, double heading) {
  Error e = check_heading(heading);
  if (e.status != Status::ok) return e;
  Vec2 b = c.b;
  if (c.has_azimuth_offset && std::isfinite(heading)) {
    const double psi = std::fmod(heading, 360.0) * M_PI / 180.0;
    b += c.m * std::cos(psi) + c.n * std::sin(psi);
  }
  const Kernel k{c.K(0, 0), c.K(0, 1), c.K(1, 0), c.K(1, 1), b.x(), b.y()};
  apply_block(k, in.xy, in.count, out_xy, out_roll);
  if (out_roll && c.correction.order > 0)
    for (std::size_t i = 0; i < in.count; ++i) out_roll[i] = corrected_roll(c.correction, out_roll[i]);
  return {};
}

}  // namespace magcal
