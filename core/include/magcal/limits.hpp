// Every numeric limit of the library, in one place. The C API, the wasm
// binding, the JS package and the CLIs read these (the JS package through
// the binding's limits()), so a limit changes here and nowhere else.
#pragma once

#include <cstddef>

namespace magcal::limits {

// A sample coordinate's magnitude, in the input's units. Beyond 2^53
// (about 9e15) integer counts lose their resolution, and squares of larger
// values (moment sums, conic coefficients) leave the range where the fits'
// rounding stays below the noise.
inline constexpr double max_abs_sample = 1e15;

// A calibrated coordinate K (h_m - b) the run-time tracker takes: its
// estimators square and sum these, and stay finite below this.
inline constexpr double max_abs_calibrated = 1e100;

// An azimuth or heading, in degrees. Far past any real heading, and small
// enough that the conversion to radians and every harmonic of it stay exact
// to well below a microdegree.
inline constexpr double max_abs_angle_deg = 1e6;
// A calibration's roll correction (RollCorrection, magcal/apply.hpp): its
// highest harmonic, and the most its slope may take from the roll's
// (sum of k |c_k| in degrees per degree), so the corrected roll still turns
// once, one-to-one, per turn of the carrier.
inline constexpr int max_roll_correction_order = 8;
inline constexpr double max_roll_correction_slope = 0.5;

// The parser's line length bounds (bytes) and its default.
inline constexpr std::size_t min_line_length = 16;
inline constexpr std::size_t max_line_length = std::size_t(1) << 24;
inline constexpr std::size_t default_line_length = 4096;

// Samples a parser keeps before it stops with limit_exceeded, and the
// rejected lines it keeps in detail (all of them are counted).
inline constexpr std::size_t default_max_samples = 50'000'000;
inline constexpr std::size_t default_max_rejects_kept = 1000;

// Sets (azimuths) in one calibration. A turntable stepped by one degree
// gives 360; a log whose azimuth column is really a timestamp gives one set
// per line, which this cap turns into a clear error instead of hours of work.
inline constexpr std::size_t max_sets = 10'000;

// A capture session ("magcal.session", docs/usage.md, "Capture sessions"): the
// default caps on its samples per azimuth and in total (24 bytes a sample:
// 12 MB and 96 MB; a document may lower or raise them in its options), and
// the largest document a reader parses (base64 columns: about 32 characters
// a sample).
inline constexpr std::size_t session_max_samples_per_azimuth = 500'000;
inline constexpr std::size_t session_max_total_samples = 4'000'000;
inline constexpr std::size_t session_max_text_bytes = std::size_t(256) << 20;

// Bytes of one azimuth label (text in the azimuth column, "north"); the
// distinct labels a parser keeps are capped by max_sets.
inline constexpr std::size_t max_label_length = 64;

// A time value's magnitude (any unit): the bound of an open time selection.
inline constexpr double max_time_value = 1.7976931348623157e308;

// Splitting a log into roll turns: a turn belongs to the same rotation plane
// as the others when its own ellipse's shape (Q scaled to determinant 1)
// lies within this Frobenius distance of the median turn's, its centre
// within turn_centre_step_tolerance of the median radius from the turn
// before and within turn_centre_tolerance of it from the median centre.
// One plane's turns differ in shape by noise only; their centres move with
// the heading (the azimuth offset: about 10%, up to 15%, of the radius from
// one heading to the next, so 8 headings' centres lie on a circle up to
// 0.4 radii across). Another plane's ellipse differs in shape by tens of
// percent, or its centre jumps.
inline constexpr double turn_shape_tolerance = 0.15;
// A turn's samples lie within this RMS distance of its own ellipse, as a
// fraction of its radius: noise and a hand-held wobble leave up to about 9%
// (the sunsided z-up recording, direct fit); a run of a 3-D tumble is no
// ellipse at all (the other checks refuse the recorded tumbles even at 20%).
inline constexpr double turn_residual_tolerance = 0.12;
inline constexpr double turn_centre_step_tolerance = 0.2;
inline constexpr double turn_centre_tolerance = 0.5;

// Iterations of the geometric and joint refinements.
inline constexpr int max_iterations = 10'000;

// The run-time tracker's memory bounds: samples in the window method's
// circle fit (16 bytes each) and samples of smoother history (about 300
// bytes each), so untrusted options cannot ask for gigabytes.
inline constexpr std::size_t min_tracker_window = 16;
inline constexpr std::size_t max_tracker_window = std::size_t(1) << 24;
inline constexpr std::size_t min_smooth_samples = 64;
inline constexpr std::size_t max_smooth_samples = std::size_t(1) << 20;

// Clipped-sample detection without explicit ADC limits (core/src/fit/saturation.cpp):
// a candidate plateau holds at least this many samples (and 1% of the set)
// at a channel's extreme value, with a run of this many in a row; it counts
// as clipped when the ellipse fitted to the other samples reaches past it by
// more than this many residual sigmas plus one quantisation step.
inline constexpr std::size_t saturation_min_samples = 5;
inline constexpr std::size_t saturation_min_run = 3;
inline constexpr double saturation_margin_sigma = 3.0;

// The grade (core/src/calibrate/diagnostics.cpp) follows the predicted roll error RMS
// on new turns, degrees: A up to the first bound, B up to the second, C, D,
// and E beyond the last. A share of rejected input lines beyond these caps
// the grade at B, D and E (the prediction trusts the accepted lines), and
// more outliers than this share in a set caps it at C.
inline constexpr double grade_band_deg[4] = {0.25, 0.5, 1.0, 2.0};
inline constexpr double grade_rejected_share[3] = {0.01, 0.1, 0.5};
inline constexpr double grade_outlier_share = 0.1;

}  // namespace magcal::limits
