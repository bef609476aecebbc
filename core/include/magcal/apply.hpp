// Applying a calibration: h = K (h_m - b), roll = atan2(h_y, h_x).
#pragma once

#include <cstddef>
#include <limits>

#include "magcal/calibration.hpp"
#include "magcal/geometry.hpp"
#include "magcal/status.hpp"

namespace magcal {

struct Calibration {
  Mat2 K = Mat2::Identity();
  Vec2 b{0, 0};
  // Optional azimuth-dependent offset: with a known heading psi, b(psi) = b + m cos psi + n sin psi.
  bool has_azimuth_offset = false;
  Vec2 m{0, 0}, n{0, 0};
};

Calibration calibration_of(const CalibrationReport& r);

// The rule every calibration from outside (C API, JSON, JS) must pass, so
// that applying it to any sample within limits::max_abs_sample gives finite
// output that still holds the roll angle: K, b, m and n finite; b, m and n
// within the sample limit; K's largest singular value at most 1e12 and its
// condition number at most 1e8 (a singular or nearly singular K maps the
// plane onto a line and the roll is lost). non_finite or singular (K), or
// invalid_argument, naming the field.
Error validate(const Calibration& c);

// Writes calibrated x, y (interleaved, 2*count) and roll in degrees (-180, 180]
// to caller-owned arrays (either may be null). `heading_deg` is used only
// when the calibration has an azimuth offset; NaN means "not known".
// invalid_argument (and nothing written) for an infinite heading or one
// beyond limits::max_abs_angle_deg. Non-finite samples give non-finite
// outputs for that sample only. Thread safe.
Error apply_calibration(const Calibration& c, const PointSpan& in, double* out_xy, double* out_roll_deg,
                        double heading_deg = std::numeric_limits<double>::quiet_NaN());

// invalid_argument unless `deg` is NaN (unknown) or within limits::max_abs_angle_deg.
Error check_heading(double deg, const char* what = "heading");

// Smallest signed difference a - b of two angles in degrees, in [-180, 180).
double angle_diff_deg(double a, double b);

}  // namespace magcal
