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

// Writes calibrated x, y (interleaved, 2*count) and roll in degrees (-180, 180]
// to caller-owned arrays (either may be null). `heading_deg` is used only
// when it is finite and the calibration has an azimuth offset.
// Non-finite samples give non-finite outputs, never an error. Thread safe.
void apply_calibration(const Calibration& c, const PointSpan& in, double* out_xy, double* out_roll_deg,
                       double heading_deg = std::numeric_limits<double>::quiet_NaN());

// Smallest signed difference a - b of two angles in degrees, in [-180, 180).
double angle_diff_deg(double a, double b);

}  // namespace magcal
