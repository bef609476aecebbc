// Options by parameter: the magcal_options handle over the core's option
// table (magcal/option_table.hpp), and the calls that take it.
#include <cmath>

#include "boundary.hpp"
#include "magcal/option_table.hpp"

using namespace magcal_capi;

namespace {

magcal::OptionFamily family_of(const magcal_options& o) {
  return o.tracker ? magcal::OptionFamily::tracker : magcal::OptionFamily::calibration;
}

const char* family_name(magcal::OptionFamily f) {
  return f == magcal::OptionFamily::tracker ? "tracker" : "calibration";
}

// The parameter's spec, or a failure naming why it does not apply here.
magcal_status find_param(const char* fn, int param, const magcal_options* o, const magcal::OptionSpec** out) {
  const magcal::OptionSpec* s = magcal::find_option(param);
  if (s == nullptr) return fail(fn, MAGCAL_INVALID_ARGUMENT, "unknown parameter " + std::to_string(param));
  if (o != nullptr && s->family != family_of(*o))
    return fail(fn, MAGCAL_INVALID_ARGUMENT,
                "parameter " + std::to_string(param) + " (" + family_name(s->family) + " option " + s->name +
                    ") does not apply to " + family_name(family_of(*o)) + " options");
  *out = s;
  return MAGCAL_OK;
}

}  // namespace

extern "C" {

magcal_status magcal_options_create(int preset, magcal_options** out) {
  static const char* fn = "magcal_options_create";
  return guard(fn, [&]() -> magcal_status {
    MAGCAL_REQUIRE(fn, out != nullptr, "out is NULL");
    *out = nullptr;
    if (preset != MAGCAL_OPTIONS_DEFAULT && preset != MAGCAL_OPTIONS_DOCUMENT && preset != MAGCAL_OPTIONS_TRACKER)
      return fail(fn, MAGCAL_INVALID_ARGUMENT, "unknown preset " + std::to_string(preset));
    auto* o = new magcal_options;
    o->tracker = preset == MAGCAL_OPTIONS_TRACKER;
    if (preset == MAGCAL_OPTIONS_DOCUMENT) o->cal = magcal::document_options();
    *out = o;
    return MAGCAL_OK;
  });
}

void magcal_options_free(magcal_options* o) { delete o; }

magcal_status magcal_options_set(magcal_options* o, int param, double value) {
  static const char* fn = "magcal_options_set";
  return guard(fn, [&]() -> magcal_status {
    MAGCAL_REQUIRE(fn, o != nullptr, "options is NULL");
    const magcal::OptionSpec* s = nullptr;
    if (magcal_status st = find_param(fn, param, o, &s); st != MAGCAL_OK) return st;
    const magcal::Error e = o->tracker ? magcal::set_option(o->track, *s, value) : magcal::set_option(o->cal, *s, value);
    if (e.status != magcal::Status::ok) return fail(fn, e);
    return MAGCAL_OK;
  });
}

magcal_status magcal_options_get(const magcal_options* o, int param, double* value) {
  static const char* fn = "magcal_options_get";
  return guard(fn, [&]() -> magcal_status {
    MAGCAL_REQUIRE(fn, o != nullptr, "options is NULL");
    MAGCAL_REQUIRE(fn, value != nullptr, "value is NULL");
    const magcal::OptionSpec* s = nullptr;
    if (magcal_status st = find_param(fn, param, o, &s); st != MAGCAL_OK) return st;
    *value = o->tracker ? magcal::get_option(o->track, *s) : magcal::get_option(o->cal, *s);
    return MAGCAL_OK;
  });
}

magcal_status magcal_param_bounds(int param, double* lowest, double* highest) {
  static const char* fn = "magcal_param_bounds";
  return guard(fn, [&]() -> magcal_status {
    MAGCAL_REQUIRE(fn, lowest != nullptr && highest != nullptr, "lowest or highest is NULL");
    const magcal::OptionSpec* s = nullptr;
    if (magcal_status st = find_param(fn, param, nullptr, &s); st != MAGCAL_OK) return st;
    *lowest = s->lowest;
    *highest = s->highest;
    return MAGCAL_OK;
  });
}

const char* magcal_param_name(int param) {
  const magcal::OptionSpec* s = magcal::find_option(param);
  return s ? s->name : nullptr;
}

const char* magcal_param_value_name(int param, int value) {
  const magcal::OptionSpec* s = magcal::find_option(param);
  if (s == nullptr || s->kind != magcal::OptionKind::choice) return nullptr;
  if (value < s->lowest || value > s->highest) return nullptr;
  return s->choice_name(value);
}

magcal_status magcal_param_choice(int param, const char* name, int* value) {
  static const char* fn = "magcal_param_choice";
  return guard(fn, [&]() -> magcal_status {
    MAGCAL_REQUIRE(fn, name != nullptr, "name is NULL");
    MAGCAL_REQUIRE(fn, value != nullptr, "value is NULL");
    const magcal::OptionSpec* s = magcal::find_option(param);
    if (s == nullptr) return fail(fn, MAGCAL_INVALID_ARGUMENT, "no parameter " + std::to_string(param));
    int v = 0;
    if (magcal::Error e = magcal::choice_from_name(*s, name, &v); e.status != magcal::Status::ok) return fail(fn, e);
    *value = v;
    return MAGCAL_OK;
  });
}

int magcal_param_id(int preset, const char* name) {
  if (preset != MAGCAL_OPTIONS_DEFAULT && preset != MAGCAL_OPTIONS_DOCUMENT && preset != MAGCAL_OPTIONS_TRACKER)
    return -1;
  const magcal::OptionSpec* s = magcal::find_option(
      preset == MAGCAL_OPTIONS_TRACKER ? magcal::OptionFamily::tracker : magcal::OptionFamily::calibration, name);
  return s ? s->id : -1;
}

magcal_status magcal_calibrate_with(const double* xy, size_t n_points, const size_t* set_counts,
                                    const double* azimuths_deg, size_t n_sets, const magcal_options* options,
                                    magcal_report** out) {
  static const char* fn = "magcal_calibrate_with";
  return guard(fn, [&]() -> magcal_status {
    if (options != nullptr && options->tracker)
      return fail(fn, MAGCAL_INVALID_ARGUMENT, "options are tracker options; calibration options needed");
    const magcal::CalibrationOptions opt = options ? options->cal : magcal::CalibrationOptions{};
    return calibrate_sets(fn, xy, &n_points, set_counts, azimuths_deg, n_sets, opt, out);
  });
}

magcal_status magcal_tracker_create_with(const magcal_calibration* c, const magcal_options* options,
                                         magcal_tracker** out) {
  static const char* fn = "magcal_tracker_create_with";
  return guard(fn, [&]() -> magcal_status {
    if (options != nullptr && !options->tracker)
      return fail(fn, MAGCAL_INVALID_ARGUMENT, "options are calibration options; tracker options needed");
    return create_tracker(fn, c, options ? options->track : magcal::TrackerOptions{}, out);
  });
}

}  // extern "C"
