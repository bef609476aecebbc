#include "magcal/apply.hpp"

#include <cmath>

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

void apply_calibration(const Calibration& c, const PointSpan& in, double* out_xy, double* out_roll, double heading) {
  Vec2 b = c.b;
  if (c.has_azimuth_offset && std::isfinite(heading)) {
    const double psi = heading * M_PI / 180.0;
    b += c.m * std::cos(psi) + c.n * std::sin(psi);
  }
  for (std::size_t i = 0; i < in.count; ++i) {
    const Vec2 h = c.K * (in.at(i) - b);
    if (out_xy) out_xy[2 * i] = h.x(), out_xy[2 * i + 1] = h.y();
    if (out_roll) out_roll[i] = std::atan2(h.y(), h.x()) * 180.0 / M_PI;
  }
}

}  // namespace magcal
