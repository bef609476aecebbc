#include "magcal/apply.hpp"

#include <cmath>
#include <cstdio>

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

double angle_diff_deg(double a, double b) {
  double d = std::fmod(a - b, 360.0);
  if (d < -180) d += 360;
  if (d >= 180) d -= 360;
  return d;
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
  for (std::size_t i = 0; i < in.count; ++i) {
    const Vec2 h = c.K * (in.at(i) - b);
    if (out_xy) out_xy[2 * i] = h.x(), out_xy[2 * i + 1] = h.y();
    if (out_roll) out_roll[i] = std::atan2(h.y(), h.x()) * 180.0 / M_PI;
  }
  return {};
}

}  // namespace magcal
