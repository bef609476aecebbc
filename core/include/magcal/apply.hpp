// Applying a calibration: h = K (h_m - b), roll = atan2(h_y, h_x).
#pragma once

#include <array>
#include <cstddef>
#include <limits>

#include "magcal/calibration.hpp"
#include "magcal/geometry.hpp"
#include "magcal/limits.hpp"
#include "magcal/status.hpp"

namespace magcal {

// A correction of the calibrated roll for what a reference showed and no
// ellipse fit can see (a heading-dependent distortion of the field; magcal
// verify --fit-correction fits it): corrected roll = roll - (constant_deg +
// sum_k sin_deg[k-1] sin(k roll) + cos_deg[k-1] cos(k roll)), k = 1..order,
// degrees, wrapped to (-180, 180]. It corrects one carrier in the place it
// was measured (docs/method.md, "The deviation correction"). order 0: none
// (and constant_deg 0).
struct RollCorrection {
  int order = 0;
  double constant_deg = 0;
  std::array<double, limits::max_roll_correction_order> sin_deg{}, cos_deg{};
  // The correction at `roll_deg` (the term subtracted), degrees.
  double at(double roll_deg) const;
};

struct Calibration {
  Mat2 K = Mat2::Identity();
  Vec2 b{0, 0};
  // Optional azimuth-dependent offset: with a known heading psi, b(psi) = b + m cos psi + n sin psi.
  bool has_azimuth_offset = false;
  Vec2 m{0, 0}, n{0, 0};
  // Applied to every roll out of apply_calibration and RollTracker.
  RollCorrection correction;
};

Calibration calibration_of(const CalibrationReport& r);

// The rule every calibration from outside (C API, JSON, JS) must pass, so
// that applying it to any sample within limits::max_abs_sample gives finite
// output that still holds the roll angle: K, b, m and n finite; b, m and n
// within the sample limit; K's largest singular value at most 1e12 and its
// condition number at most 1e8 (a singular or nearly singular K maps the
// plane onto a line and the roll is lost); a correction of order 0 to
// limits::max_roll_correction_order with finite terms within +-180 deg and a
// slope within limits::max_roll_correction_slope (the corrected roll stays
// one-to-one). non_finite or singular (K), or
// invalid_argument, naming the field.
Error validate(const Calibration& c);

// The correction's part of validate(): order 0 to
// limits::max_roll_correction_order, finite terms within +-180 deg, a slope
// within limits::max_roll_correction_slope. The device protocol's version 2
// sends only a correction that passes it.
Error validate_correction(const RollCorrection& c);

// Writes calibrated x, y (interleaved, 2*count) and roll in degrees (-180, 180]
// to caller-owned arrays (either may be null). The roll has the
// calibration's correction applied; x, y are K (p - b) only. `heading_deg` is used only
// when the calibration has an azimuth offset; NaN means "not known".
// invalid_argument (and nothing written) for an infinite heading or one
// beyond limits::max_abs_angle_deg. Non-finite samples give non-finite
// outputs for that sample only. Thread safe.
Error apply_calibration(const Calibration& c, const PointSpan& in, double* out_xy, double* out_roll_deg,
                        double heading_deg = std::numeric_limits<double>::quiet_NaN());

// The roll `roll_deg` with the correction applied, (-180, 180]; NaN stays NaN.
double corrected_roll(const RollCorrection& c, double roll_deg);

// invalid_argument unless `deg` is NaN (unknown) or within limits::max_abs_angle_deg.
Error check_heading(double deg, const char* what = "heading");

// Smallest signed difference a - b of two angles in degrees, in [-180, 180).
double angle_diff_deg(double a, double b);

}  // namespace magcal
