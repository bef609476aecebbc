// The run-time re-centring tracker handle.
#include <limits>

#include "boundary.hpp"

using namespace magcal_capi;

namespace magcal_capi {

magcal_status create_tracker(const char* fn, const magcal_calibration* c, const magcal::TrackerOptions& o,
                             magcal_tracker** out) {
  MAGCAL_REQUIRE(fn, out != nullptr, "out is NULL");
  *out = nullptr;
  MAGCAL_REQUIRE(fn, c != nullptr, "calibration is NULL");
  const magcal::Error e = magcal::validate(o);
  if (e.status != magcal::Status::ok) return fail(fn, e);
  *out = new magcal_tracker{magcal::RollTracker(c->cal, o)};
  return MAGCAL_OK;
}

}  // namespace magcal_capi

extern "C" {

magcal_tracker_options magcal_tracker_default_options(void) {
  const magcal::TrackerOptions d;
  magcal_tracker_options o;
  o.max_window = d.max_window;
  o.refit_sweep_deg = d.refit_sweep_deg;
  o.min_arc_deg = d.min_arc_deg;
  o.smoothing = d.smoothing;
  o.window_deg = d.window_deg;
  o.predict_drift = d.predict_drift ? 1 : 0;
  o.method = static_cast<int>(d.method);
  o.drift_per_turn = d.drift_per_turn;
  o.noise = d.noise;
  o.gate_sigma = d.gate_sigma;
  o.smooth_lag_deg = d.smooth_lag_deg;
  o.smooth_max_samples = d.smooth_max_samples;
  return o;
}

magcal_status magcal_tracker_create(const magcal_calibration* c, const magcal_tracker_options* options,
                                    magcal_tracker** out) {
  static const char* fn = "magcal_tracker_create";
  return guard(fn, [&]() -> magcal_status {
    MAGCAL_REQUIRE(fn, out != nullptr, "out is NULL");
    *out = nullptr;
    if (options == nullptr) return create_tracker(fn, c, magcal::TrackerOptions{}, out);
    const magcal_tracker_options& o = *options;
    // Every field as given: the core's validate() names what is out of range.
    magcal::TrackerOptions to;
    to.method = static_cast<magcal::TrackerMethod>(o.method);
    to.drift_per_turn = o.drift_per_turn;
    to.noise = o.noise;
    to.gate_sigma = o.gate_sigma;
    to.max_window = o.max_window;
    to.refit_sweep_deg = o.refit_sweep_deg;
    to.min_arc_deg = o.min_arc_deg;
    to.smoothing = o.smoothing;
    to.window_deg = o.window_deg;
    to.predict_drift = o.predict_drift != 0;
    to.smooth_lag_deg = o.smooth_lag_deg;
    to.smooth_max_samples = o.smooth_max_samples;
    return create_tracker(fn, c, to, out);
  });
}

void magcal_tracker_free(magcal_tracker* t) { delete t; }

magcal_status magcal_tracker_push(magcal_tracker* t, const double* xy, size_t n, double* out_roll_deg) {
  static const char* fn = "magcal_tracker_push";
  MAGCAL_REQUIRE(fn, t != nullptr, "tracker is NULL");
  MAGCAL_REQUIRE(fn, xy != nullptr, "xy is NULL");
  MAGCAL_REQUIRE(fn, n != 0, "n is 0");
  MAGCAL_REQUIRE(fn, out_roll_deg != nullptr, "out_roll_deg is NULL");
  MAGCAL_REQUIRE(fn, n <= std::numeric_limits<std::size_t>::max() / (2 * sizeof(double)), "n is too large");
  // With smoothing on, a push may allocate (the refined rolls wait in the
  // tracker): a failure ends the call with the samples before it pushed.
  return guard(fn, [&]() -> magcal_status {
    for (std::size_t i = 0; i < n; ++i) {
      // Read both coordinates before writing: out_roll_deg may alias xy.
      const double x = xy[2 * i], y = xy[2 * i + 1];
      out_roll_deg[i] = t->tracker.push(x, y);
    }
    clear_last_error();
    return MAGCAL_OK;
  });
}

magcal_status magcal_tracker_offset(const magcal_tracker* t, double offset[2]) {
  static const char* fn = "magcal_tracker_offset";
  MAGCAL_REQUIRE(fn, t != nullptr, "tracker is NULL");
  MAGCAL_REQUIRE(fn, offset != nullptr, "offset is NULL");
  const magcal::Vec2 o = t->tracker.offset();
  offset[0] = o.x();
  offset[1] = o.y();
  clear_last_error();
  return MAGCAL_OK;
}

size_t magcal_tracker_refits(const magcal_tracker* t) { return t ? t->tracker.refits() : 0; }

const char* magcal_tracker_state(const magcal_tracker* t) {
  return t ? magcal::tracker_state_name(t->tracker.state()) : nullptr;
}

magcal_status magcal_tracker_reset(magcal_tracker* t) {
  MAGCAL_REQUIRE("magcal_tracker_reset", t != nullptr, "tracker is NULL");
  return guard("magcal_tracker_reset", [&]() -> magcal_status {
    t->tracker.reset();
    clear_last_error();
    return MAGCAL_OK;
  });
}

magcal_status magcal_tracker_smoothed(magcal_tracker* t, double* out_roll_deg, size_t cap, size_t* count) {
  static const char* fn = "magcal_tracker_smoothed";
  MAGCAL_REQUIRE(fn, count != nullptr, "count is NULL");
  MAGCAL_REQUIRE(fn, t != nullptr, "tracker is NULL");
  MAGCAL_REQUIRE(fn, out_roll_deg != nullptr || cap == 0, "out_roll_deg is NULL and cap is not 0");
  *count = t->tracker.pop_smoothed(out_roll_deg, cap);
  clear_last_error();
  return MAGCAL_OK;
}

size_t magcal_tracker_smoothed_available(const magcal_tracker* t) { return t ? t->tracker.smoothed_available() : 0; }

magcal_status magcal_tracker_finish(magcal_tracker* t) {
  static const char* fn = "magcal_tracker_finish";
  MAGCAL_REQUIRE(fn, t != nullptr, "tracker is NULL");
  return guard(fn, [&]() -> magcal_status {
    t->tracker.finish_smoothing();
    clear_last_error();
    return MAGCAL_OK;
  });
}

}  // extern "C"
