// Verifying a calibration against a reference angle (an encoder, a
// turntable's index, a gyro integral with its bias removed): the calibrated
// roll minus the reference, per azimuth and overall, as a deviation card
// (the error in bins of the calibrated roll), as the classic deviation
// coefficients A + B sin r + C cos r + D sin 2r + E cos 2r, and, where the
// samples carry time stamps and the roll rate varies, the reference's lag
// behind the magnetometer. The calibrated roll is apply_calibration's.
//
// Thread safety: verify() is stateless and thread safe. Untrusted input:
// every value may be anything (NaN, infinities, huge numbers); a sample
// whose roll or reference is not finite is skipped and counted, a bad
// option or calibration is an Error naming it, never a crash.
#pragma once

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "magcal/apply.hpp"
#include "magcal/status.hpp"

namespace magcal {

// Which offset is removed from the errors before their RMS and largest
// value: the overall mean (a reference whose zero is not the sensor's),
// each azimuth's mean (a reference re-zeroed per azimuth, such as a gyro
// integrated per run), or none (a reference aligned with the sensor's zero).
enum class VerifyZero : int { overall = 0, azimuth = 1, none = 2 };
const char* verify_zero_name(VerifyZero z) noexcept;  // "overall", "azimuth", "none"
bool parse_verify_zero(const char* name, VerifyZero* out) noexcept;

inline constexpr int verify_max_bins = 3600;
inline constexpr int verify_max_correction_order = limits::max_roll_correction_order;

struct VerifyOptions {
  // reference angle (deg) = reference_scale * value + reference_offset_deg:
  // -1 for a reference turning the other way, 360/N for N counts a turn.
  // Finite; the scale not 0.
  double reference_scale = 1;
  double reference_offset_deg = 0;
  VerifyZero zero = VerifyZero::overall;
  int bins = 12;  // deviation card bins over [0, 360), [1, verify_max_bins]
  // The heading for a calibration with an azimuth offset; NaN: each
  // sample's azimuth (none known: no offset). Degrees, as check_heading().
  double heading_deg = std::numeric_limits<double>::quiet_NaN();
  // Fit a deviation correction (DeviationCorrection below).
  bool fit_correction = false;
};
// invalid_argument naming the option ("option bins: must be in [1, 3600], got 0").
Error validate(const VerifyOptions& o);
// Sets one option by its name, for the layers that pass options by name (the
// C API): "reference_scale", "reference_offset_deg", "zero" (0 overall,
// 1 azimuth, 2 none), "bins" (a whole number), "heading_deg" (NaN: each
// sample's azimuth). invalid_argument naming an unknown name or a value that
// is not a whole number where one is needed; the range is validate()'s.
Error set_verify_option(VerifyOptions* o, const char* name, double value);

// The samples, caller-owned, read only during the call. Samples of one
// azimuth value form a set (in order of first appearance; a non-finite or
// absent azimuth is one set of unknown azimuth); a set's samples are in
// time order for the lag.
struct VerifySamples {
  const double* xy = nullptr;           // raw x0, y0, x1, y1, ... (input units), 2*count
  const double* azimuth_deg = nullptr;  // optional, count values, degrees
  const double* reference = nullptr;    // count values, in the reference's units (see reference_scale)
  const double* time = nullptr;         // optional time stamps, any unit (the lag comes in it)
  std::size_t count = 0;
};

// Statistics of a group of errors, degrees. mean_deg: the circular mean of
// the errors (the mounting offset between sensor and reference); rms_deg and
// max_deg: of the errors after the zero; raw_*: without a zero. NaN when the
// group is empty (count 0).
struct ErrorStats {
  std::size_t count = 0;
  double mean_deg = std::numeric_limits<double>::quiet_NaN();
  double rms_deg = std::numeric_limits<double>::quiet_NaN();
  double max_deg = std::numeric_limits<double>::quiet_NaN();
  double raw_rms_deg = std::numeric_limits<double>::quiet_NaN();
  double raw_max_deg = std::numeric_limits<double>::quiet_NaN();
};

struct AzimuthCheck {
  double azimuth_deg = 0;  // NaN: unknown
  ErrorStats stats;
};

struct CardBin {
  double from_deg = 0, to_deg = 0;  // calibrated roll in [from, to)
  ErrorStats stats;
};

// The reference's time offset behind the magnetometer: the reference at
// time t reads the angle the carrier had at t - lag. Estimated by least
// squares of the error (after the zero) on the roll rate, together with the
// four harmonic deviation terms, so that neither a deviation nor an offset
// is read as a lag; refined by re-reading the reference at t + lag until the
// step is below a thousandth of the standard error. Needs time stamps that
// increase within each set and a roll rate that varies independently of
// the roll angle and of the zero; otherwise `determined` is false and
// `reason` says why.
struct LagEstimate {
  bool determined = false;
  std::string reason;  // why not determined (empty when determined)
  double lag = std::numeric_limits<double>::quiet_NaN();             // time units
  double standard_error = std::numeric_limits<double>::quiet_NaN();  // time units, residual autocorrelation allowed for
  double rate_rms = std::numeric_limits<double>::quiet_NaN();        // RMS roll rate, degrees per time unit
  std::size_t time_skipped = 0;  // samples without a finite time stamp (not used for the lag)
  // The errors with the reference re-read at t + lag (samples whose t + lag
  // lies outside their set's time span are left out), zeroed as the rest.
  ErrorStats removed;
};

// A correction of the calibrated roll for the deviation that is left:
// error(r) ~ c0 + sum_k (a_k sin kr + b_k cos kr), k = 1..order, r the
// calibrated roll, fitted by least squares to the errors after the zero; the
// order (0, the constant alone: no correction, or 2 to
// verify_max_correction_order) is the one with the smallest RMS on held-out
// samples (each azimuth's samples predicted from the others' fit; with one
// azimuth, five contiguous blocks); a harmonic order is taken only where it
// predicts them better than order 0 (otherwise fitted is false, with the
// reason). corrected roll = roll - correction(roll).
struct DeviationCorrection {
  bool fitted = false;
  std::string reason;  // why not fitted (empty when fitted)
  int order = 0;
  double constant_deg = 0;
  std::vector<double> sin_deg, cos_deg;  // a_k, b_k for k = 1..order
  std::vector<int> held_out_order;       // the orders tried
  std::vector<double> held_out_rms_deg;  // their held-out RMS (NaN: singular)
  ErrorStats overall;                    // the errors after the correction
  std::vector<CardBin> card;             // the deviation card after it
  // Fitted to (and scored on) the errors with the reference's lag removed
  // (LagEstimate::removed), as it is whenever the lag was determined.
  bool lag_removed = false;
};

struct Verification {
  std::size_t samples = 0;              // samples scored
  std::size_t skipped = 0;              // samples whose calibrated roll or reference is not finite
  std::size_t reference_not_finite = 0;  // of skipped: a reference angle (after scale and offset) not finite or past +-limits::max_abs_angle_deg
  VerifyZero zero = VerifyZero::overall;
  ErrorStats overall;
  std::vector<AzimuthCheck> azimuths;  // in order of first appearance
  std::vector<CardBin> card;           // `bins` bins of calibrated roll
  // A..E of error = A + B sin r + C cos r + D sin 2r + E cos 2r (r the
  // calibrated roll), degrees; not determined when the rolls do not span
  // enough of a turn.
  bool has_coefficients = false;
  double coefficients[5] = {0, 0, 0, 0, 0};
  double residual_rms_deg = std::numeric_limits<double>::quiet_NaN();  // after removing the fitted deviation
  LagEstimate lag;
  bool correction_asked = false;  // options.fit_correction
  DeviationCorrection correction;
  // Per input sample: calibrated roll (-180, 180] and raw error, degrees; NaN where skipped.
  std::vector<double> roll_deg, error_deg;
};

// error_i = wrap(roll_i - reference_i) in (-180, 180]. The card bins the
// errors by calibrated roll; the coefficients are fitted to the errors
// unwrapped around the overall mean (with per-azimuth zeros: the overall
// mean plus the error after the zero). invalid_argument for bad options, a
// null pointer or a heading beyond the limit (naming the sample);
// validate(c)'s status for a bad calibration; too_few_samples when no sample
// has a finite roll and reference.
Result<Verification> verify(const Calibration& c, const VerifySamples& samples, const VerifyOptions& options = {});

// `c` with the correction `v` fitted (VerifyOptions::fit_correction) as its
// RollCorrection, so that apply, the tracker and every binding give the
// corrected roll. invalid_argument naming why when none was fitted, or
// validate()'s error when the fitted one is too large to keep the roll
// one-to-one (limits::max_roll_correction_slope).
Result<Calibration> corrected_calibration(const Calibration& c, const Verification& v);

// An angle difference wrapped to (-180, 180] degrees.
double wrap_deg(double d);

}  // namespace magcal
