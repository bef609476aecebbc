// The options table (magcal/option_table.hpp): one row per option.
#include "magcal/option_table.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <type_traits>


#include "magcal/limits.hpp"
#include "magcal/number_text.hpp"

namespace magcal {
namespace {

constexpr double kInf = std::numeric_limits<double>::max();  // "no bound": finite values only

// get/set through a member pointer, whatever the field's type (an enum, bool,
// int, size_t or double); values reach set() only after check_option().
template <class Options, auto Member>
double get_field(const void* p) {
  const auto v = static_cast<const Options*>(p)->*Member;
  if constexpr (std::is_enum_v<decltype(v)>) return static_cast<double>(static_cast<int>(v));
  else return static_cast<double>(v);
}

template <class Options, auto Member>
void set_field(void* p, double value) {
  auto& field = static_cast<Options*>(p)->*Member;
  using T = std::remove_reference_t<decltype(field)>;
  if constexpr (std::is_enum_v<T>) field = static_cast<T>(static_cast<int>(value));
  else if constexpr (std::is_same_v<T, bool>) field = value != 0;
  else field = static_cast<T>(value);
}

template <class E, const char* (*Name)(E)>
const char* choice(int v) {
  return Name(static_cast<E>(v));
}

bool reference_radius_applies(const void* p) {
  return static_cast<const CalibrationOptions*>(p)->radius == RadiusMode::reference;
}

#define MAGCAL_CAL(member) &get_field<CalibrationOptions, &CalibrationOptions::member>, \
                           &set_field<CalibrationOptions, &CalibrationOptions::member>
#define MAGCAL_TRK(member) &get_field<TrackerOptions, &TrackerOptions::member>, \
                           &set_field<TrackerOptions, &TrackerOptions::member>

constexpr auto C = OptionFamily::calibration;
constexpr auto T = OptionFamily::tracker;
constexpr auto choice_k = OptionKind::choice;
constexpr auto flag_k = OptionKind::flag;
constexpr auto int_k = OptionKind::integer;
constexpr auto real_k = OptionKind::real;

// Append-only: a new option takes the next id of its family. The order is
// the JSON's and the documentation's.
const OptionSpec kCalibration[] = {
    {100, C, "method", choice_k, 0, method_count - 1, false, 0, "", &choice<Method, method_name>, true, nullptr,
     "the multi-azimuth method: mse (the document), traditional, joint", MAGCAL_CAL(method)},
    {101, C, "fit", choice_k, 0, fit_method_count - 1, false, 0, "", &choice<FitMethod, fit_method_name>, true,
     nullptr, "the per-azimuth ellipse estimator (the joint fit's start)", MAGCAL_CAL(fit)},
    {102, C, "k_form", choice_k, 0, k_form_public_count - 1, false, k_form_count - k_form_public_count, "",
     &choice<KForm, k_form_name>, true, nullptr, "the form of K: symmetric (no frame rotation) or document",
     MAGCAL_CAL(k_form)},
    {103, C, "radius", choice_k, 0, radius_mode_count - 1, false, 0, "", &choice<RadiusMode, radius_mode_name>,
     true, nullptr, "the calibrated circle's radius: the ellipse's own mean, 1, or reference_radius",
     MAGCAL_CAL(radius)},
    // K scales with the reference radius; past these bounds K itself leaves
    // the range in which a calibration can be applied (magcal::validate).
    {104, C, "reference_radius", real_k, 1e-12, 1e12, false, 0, "input units", nullptr, true,
     &reference_radius_applies, "the output radius with radius = reference", MAGCAL_CAL(reference_radius)},
    {105, C, "bias", choice_k, 0, bias_model_count - 1, false, 0, "", &choice<BiasModel, bias_model_name>, true,
     nullptr, "how b is formed from the per-azimuth centres: mean, harmonic, automatic", MAGCAL_CAL(bias)},
    {106, C, "min_coverage_deg", real_k, 0, 360, false, 0, "deg", nullptr, true, nullptr,
     "a set covering less of the turn fails with INSUFFICIENT_COVERAGE", MAGCAL_CAL(min_coverage_deg)},
    {107, C, "reject_outliers", flag_k, 0, 1, false, 0, "", nullptr, true, nullptr,
     "robust refit; rejected samples are reported per azimuth", MAGCAL_CAL(reject_outliers)},
    {108, C, "outlier_sigma", real_k, 0, kInf, true, 0, "sigma", nullptr, true, nullptr,
     "outlier threshold in robust standard deviations (MAD)", MAGCAL_CAL(outlier_sigma)},
    {109, C, "exclude_saturated", flag_k, 0, 1, false, 0, "", nullptr, true, nullptr,
     "drop clipped samples (plateaus at the ADC's limits)", MAGCAL_CAL(exclude_saturated)},
    {110, C, "saturation_low", real_k, -kInf, kInf, false, 0, "input units", nullptr, true, nullptr,
     "the ADC's lower limit when saturation_low < saturation_high; else found from the data",
     MAGCAL_CAL(saturation_low)},
    {111, C, "saturation_high", real_k, -kInf, kInf, false, 0, "input units", nullptr, true, nullptr,
     "the ADC's upper limit (see saturation_low)", MAGCAL_CAL(saturation_high)},
    {112, C, "max_iterations", int_k, 1, limits::max_iterations, false, 0, "", nullptr, true, nullptr,
     "iterations of the geometric and joint refinements", MAGCAL_CAL(max_iterations)},
    {113, C, "compute_uncertainty", flag_k, 0, 1, false, 0, "", nullptr, false, nullptr,
     "standard errors and the predicted roll error in the report", MAGCAL_CAL(compute_uncertainty)},
    {114, C, "offset_model", flag_k, 0, 1, false, 0, "", nullptr, false, nullptr,
     "joint: test the centres against the azimuth-offset model (off: each set keeps its own centre)",
     MAGCAL_CAL(offset_model)},
    {115, C, "centre_drift", flag_k, 0, 1, false, 0, "", nullptr, false, nullptr,
     "joint: test each set's centre for a drift during the set (off: constant centres)", MAGCAL_CAL(centre_drift)},
};

const OptionSpec kTracker[] = {
    {200, T, "method", choice_k, 0, tracker_method_count - 1, false, 0, "",
     &choice<TrackerMethod, tracker_method_name>, true, nullptr,
     "kalman (a recursive circle fit with drift) or window (Kasa's fit over the last window_deg)",
     MAGCAL_TRK(method)},
    {201, T, "drift_per_turn", real_k, 0, 1, true, 0, "radius", nullptr, true, nullptr,
     "kalman: the expected change of the centre per turn, a fraction of the radius", MAGCAL_TRK(drift_per_turn)},
    {202, T, "noise", real_k, 0, kInf, false, 0, "calibrated units", nullptr, true, nullptr,
     "kalman: the samples' noise (std dev); 0 estimates it from the residuals", MAGCAL_TRK(noise)},
    {203, T, "gate_sigma", real_k, 2, kInf, false, 0, "sigma", nullptr, true, nullptr,
     "kalman: residuals beyond this many standard deviations do not update the centre", MAGCAL_TRK(gate_sigma)},
    {204, T, "max_window", int_k, double(limits::min_tracker_window), double(limits::max_tracker_window), false, 0,
     "samples", nullptr, true, nullptr, "window: samples kept for the circle fit", MAGCAL_TRK(max_window)},
    {205, T, "refit_sweep_deg", real_k, 0, 3600, true, 0, "deg", nullptr, true, nullptr,
     "window: refit after the roll has swept this much", MAGCAL_TRK(refit_sweep_deg)},
    {206, T, "min_arc_deg", real_k, 0, 3600, false, 0, "deg", nullptr, true, nullptr,
     "window: a window covering less roll is not used (at most window_deg)", MAGCAL_TRK(min_arc_deg)},
    {207, T, "smoothing", real_k, 0, 1, true, 0, "", nullptr, true, nullptr,
     "window: new offset = old + smoothing (fit - old)", MAGCAL_TRK(smoothing)},
    {208, T, "window_deg", real_k, 90, 3600, false, 0, "deg", nullptr, true, nullptr,
     "window: the circle fit uses the samples of the last window_deg of roll", MAGCAL_TRK(window_deg)},
    {209, T, "predict_drift", flag_k, 0, 1, false, 0, "", nullptr, true, nullptr,
     "window: extrapolate the centre's motion between refits", MAGCAL_TRK(predict_drift)},
    {210, T, "smooth_lag_deg", real_k, 0, 3600, false, 0, "deg", nullptr, true, nullptr,
     "kalman: refine each roll with the next smooth_lag_deg of roll (0: off)", MAGCAL_TRK(smooth_lag_deg)},
    {211, T, "smooth_max_samples", int_k, double(limits::min_smooth_samples), double(limits::max_smooth_samples),
     false, 0, "samples", nullptr, true, nullptr, "kalman with smoothing: samples of history kept",
     MAGCAL_TRK(smooth_max_samples)},
};

#undef MAGCAL_CAL
#undef MAGCAL_TRK

}  // namespace

const char* option_kind_name(OptionKind k) noexcept {
  switch (k) {
    case OptionKind::choice: return "choice";
    case OptionKind::flag: return "flag";
    case OptionKind::integer: return "integer";
    case OptionKind::real: return "real";
  }
  return "unknown";
}

const OptionSpec* option_specs(OptionFamily family, std::size_t* count) noexcept {
  if (family == OptionFamily::tracker) {
    if (count) *count = sizeof kTracker / sizeof kTracker[0];
    return kTracker;
  }
  if (count) *count = sizeof kCalibration / sizeof kCalibration[0];
  return kCalibration;
}

const OptionSpec* find_option(int id) noexcept {
  for (OptionFamily f : {OptionFamily::calibration, OptionFamily::tracker}) {
    std::size_t n = 0;
    const OptionSpec* s = option_specs(f, &n);
    for (std::size_t i = 0; i < n; ++i)
      if (s[i].id == id) return &s[i];
  }
  return nullptr;
}

const OptionSpec* find_option(OptionFamily family, const char* name) noexcept {
  if (!name) return nullptr;
  std::size_t n = 0;
  const OptionSpec* s = option_specs(family, &n);
  for (std::size_t i = 0; i < n; ++i) {
    if (std::strcmp(s[i].name, name) == 0) return &s[i];
    try {
      if (camel_case(s[i].name) == name) return &s[i];
    } catch (...) {
      return nullptr;
    }
  }
  return nullptr;
}

std::string camel_case(const char* snake) {
  std::string out;
  bool upper = false;
  for (const char* c = snake; *c; ++c) {
    if (*c == '_') {
      upper = true;
      continue;
    }
    out += upper ? static_cast<char>(std::toupper(static_cast<unsigned char>(*c))) : *c;
    upper = false;
  }
  return out;
}

std::string option_range_text(const OptionSpec& s) {
  if (s.kind == OptionKind::choice) {
    std::string names;
    for (int v = static_cast<int>(s.lowest); v <= static_cast<int>(s.highest); ++v)
      names += (names.empty() ? "" : ", ") + std::string(s.choice_name(v));
    return names;
  }
  if (s.kind == OptionKind::flag) return "0 or 1";
  if (s.lowest == -kInf && s.highest == kInf) return "finite";
  if (s.highest == kInf) return (s.lowest_open ? "> " : ">= ") + number_text(s.lowest);
  return (s.lowest_open ? "(" : "[") + number_text(s.lowest) + ", " + number_text(s.highest) + "]";
}

Error choice_from_name(const OptionSpec& s, const std::string& name, int* value) {
  if (s.kind == OptionKind::choice)
    for (int v = static_cast<int>(s.lowest); v <= static_cast<int>(s.highest); ++v)
      if (name == s.choice_name(v)) {
        *value = v;
        return {};
      }
  if (s.kind != OptionKind::choice)
    return {Status::invalid_argument, std::string("option ") + s.name + ": takes a number, not a name ('" + name + "')"};
  return {Status::invalid_argument,
          std::string("option ") + s.name + ": unknown value '" + name + "' (" + option_range_text(s) + ")"};
}

Error check_option(const OptionSpec& s, double v, bool hidden_ok) {
  const auto bad = [&](const std::string& what) {
    return Error{Status::invalid_argument, std::string("option ") + s.name + ": " + what};
  };
  if (s.kind == OptionKind::choice) {
    const double top = s.highest + (hidden_ok ? s.hidden_choices : 0);
    if (!(v >= s.lowest && v <= top) || v != std::floor(v))
      return bad("unknown value " + number_text(v) + " (" + option_range_text(s) + ")");
    return {};
  }
  if (!std::isfinite(v)) return bad("must be finite, got " + number_text(v));
  if (s.kind != OptionKind::real && v != std::floor(v)) return bad("must be a whole number, got " + number_text(v));
  const bool low_ok = s.lowest_open ? v > s.lowest : v >= s.lowest;
  if (!low_ok || v > s.highest) return bad("must be " + option_range_text(s) + ", got " + number_text(v));
  return {};
}

double get_option(const CalibrationOptions& o, const OptionSpec& s) {
  return s.family == OptionFamily::calibration ? s.get(&o) : NAN;
}
double get_option(const TrackerOptions& o, const OptionSpec& s) {
  return s.family == OptionFamily::tracker ? s.get(&o) : NAN;
}

Error set_option(CalibrationOptions& o, const OptionSpec& s, double v) {
  if (s.family != OptionFamily::calibration)
    return {Status::invalid_argument, std::string("option ") + s.name + " is a tracker option"};
  Error e = check_option(s, v);
  if (e.status == Status::ok) s.set(&o, v);
  return e;
}

Error set_option(TrackerOptions& o, const OptionSpec& s, double v) {
  if (s.family != OptionFamily::tracker)
    return {Status::invalid_argument, std::string("option ") + s.name + " is a calibration option"};
  Error e = check_option(s, v);
  if (e.status == Status::ok) s.set(&o, v);
  return e;
}

}  // namespace magcal
