// The run-time re-centring tracker (magcal::RollTracker) and its C API
// (magcal_tracker_*), side by side on the same fuzzed calibration, options
// and sample stream. Everything comes from the fuzz input (fuzz_input.hpp):
// K and b (sane or any doubles, singular included), every TrackerOptions
// field (method out of range, the smoother's lag and history size, window
// sizes, doubles out of range), and a sequence of operations: push a batch
// of samples (a drifting circle through K^-1, stalls, reversals, spikes,
// raw doubles), take smoothed rolls with a fuzzed capacity, reset, finish.
//
// Invariants (abort() on violation):
// - push returns NaN exactly for a sample whose K (h_m - b) is not finite,
//   otherwise a finite roll in [-180, 180]; offset() stays finite;
// - with the smoother on, each pushed sample gets exactly one smoothed roll
//   (all of them after finish), NaN exactly where the causal roll was NaN,
//   otherwise finite in [-180, 180]; with it off, none;
// - the C API's parameters accept exactly the values in the core's ranges
//   and its tracker exactly the options validate() accepts; when it accepts
//   the calibration and the options, it gives bit-identical rolls, offsets
//   and smoothed rolls.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <vector>

#include "fuzz_input.hpp"
#include "magcal.h"
#include "magcal/apply.hpp"
#include "magcal/limits.hpp"
#include "magcal/option_table.hpp"
#include "magcal/tracker.hpp"

namespace {

using fuzz::fin;

constexpr std::size_t kMaxSamples = 2500;

std::size_t draw_size(fuzz::Input& in, std::size_t lo, std::size_t hi, std::size_t dflt) {
  const std::uint8_t b = in.byte();
  if (b < 200) return in.size_in_range(lo, hi);
  if (b < 230) return dflt;
  static const std::size_t kOdd[] = {0, 1, 15, 16, 17, 63, 64, 65, (std::size_t{1} << 20) + 1,
                                     (std::size_t{1} << 24) + 1, std::numeric_limits<std::size_t>::max(), 2};
  return kOdd[b % 12];
}

bool roll_ok(double r) { return fin(r) && r >= -180 && r <= 180; }

bool same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0 || (std::isnan(a) && std::isnan(b)); }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  fuzz::Input in(data, size);

  // The calibration.
  magcal::Calibration cal;
  const std::uint8_t kmode = in.byte() % 4;
  if (kmode == 0) {  // a plausible soft-iron K and hard-iron b
    const double s = in.uniform(1e-4, 1e1), q = in.uniform(0.3, 3), a = in.uniform(-M_PI, M_PI);
    const double sh = in.uniform(-0.3, 0.3);
    cal.K << s * std::cos(a), s * (-std::sin(a) + sh), s * q * std::sin(a), s * q * std::cos(a);
    cal.b << in.uniform(-1e4, 1e4), in.uniform(-1e4, 1e4);
  } else if (kmode == 1) {  // identity, b fuzzed
    cal.b << in.any_double(), in.any_double();
  } else {  // anything
    cal.K << in.any_double(), in.any_double(), in.any_double(), in.any_double();
    cal.b << in.any_double(), in.any_double();
  }

  // The options, raw: the core's validate() decides, in every layer.
  magcal::TrackerOptions o;
  o.method = static_cast<magcal::TrackerMethod>(in.enum_value(2));
  o.max_window = draw_size(in, 16, 8192, 4096);
  o.refit_sweep_deg = in.option_double(1, 720);
  o.min_arc_deg = in.option_double(0, 400);
  o.smoothing = in.option_double(0.01, 1);
  o.window_deg = in.option_double(90, 1000);
  o.predict_drift = in.boolean();
  o.drift_per_turn = in.option_double(1e-5, 1);
  o.noise = in.byte() < 128 ? 0 : in.option_double(0, 100);
  o.gate_sigma = in.option_double(2, 20);
  {
    const std::uint8_t b = in.byte();
    o.smooth_lag_deg = b < 96 ? 0 : b < 224 ? in.uniform(1, 720) : in.any_double();
  }
  o.smooth_max_samples = draw_size(in, 0, 8192, 4096);
  // The window method allocates max_window up front: keep a run small.
  if (o.max_window > (std::size_t{1} << 16) && o.max_window <= (std::size_t{1} << 24)) o.max_window = 1 << 16;
  const bool valid = magcal::validate(o).status == magcal::Status::ok;
  // The core's constructor only keeps an unchecked caller's values from
  // breaking it; a window past the limit would still be allocated whole.
  magcal::TrackerOptions core_o = o;
  if (core_o.max_window > (std::size_t{1} << 24)) core_o.max_window = 4096;
  const bool kalman = static_cast<int>(o.method) != 1;  // an unknown method runs as kalman
  const bool smoothing = kalman && o.smooth_lag_deg > 0 && o.smooth_lag_deg <= 3600;

  magcal::RollTracker t(cal, core_o);
  if (std::getenv("FUZZ_VERBOSE"))
    std::fprintf(stderr,
                 "K %g %g %g %g b %g %g; method %d max_window %zu refit_sweep %g min_arc %g smoothing %g window %g "
                 "predict %d drift %g noise %g gate %g lag %g smooth_max %zu\n",
                 cal.K(0, 0), cal.K(0, 1), cal.K(1, 0), cal.K(1, 1), cal.b(0), cal.b(1), static_cast<int>(o.method),
                 o.max_window, o.refit_sweep_deg, o.min_arc_deg, o.smoothing, o.window_deg, int(o.predict_drift),
                 o.drift_per_turn, o.noise, o.gate_sigma, o.smooth_lag_deg, o.smooth_max_samples);

  // The same options through the C API's parameters, one per row of the
  // core's option table: each set succeeds exactly when its value is in
  // range, and the tracker is made exactly when validate() accepts them.
  magcal_options* co = nullptr;
  FUZZ_CHECK(magcal_options_create(MAGCAL_OPTIONS_TRACKER, &co) == MAGCAL_OK);
  std::size_t n_specs = 0;
  const magcal::OptionSpec* specs = magcal::option_specs(magcal::OptionFamily::tracker, &n_specs);
  bool all_set = true;
  for (std::size_t i = 0; i < n_specs; ++i) {
    const double v = magcal::get_option(o, specs[i]);
    const bool in_range = magcal::check_option(specs[i], v).status == magcal::Status::ok;
    const magcal_status s = magcal_options_set(co, specs[i].id, v);
    FUZZ_CHECK((s == MAGCAL_OK) == in_range);
    all_set = all_set && in_range;
  }
  magcal_calibration* cc = nullptr;
  const double Kr[4] = {cal.K(0, 0), cal.K(0, 1), cal.K(1, 0), cal.K(1, 1)}, br[2] = {cal.b(0), cal.b(1)};
  magcal_tracker* ct = nullptr;
  if (magcal_calibration_create(Kr, br, &cc) == MAGCAL_OK) {
    if (all_set) {
      const magcal_status s = magcal_tracker_create_with(cc, co, &ct);
      FUZZ_CHECK((s == MAGCAL_OK) == valid);
      if (s != MAGCAL_OK) FUZZ_CHECK(ct == nullptr && s == MAGCAL_INVALID_ARGUMENT && magcal_last_error()[0] != '\0');
    }
    magcal_calibration_free(cc);  // the tracker keeps a copy
  } else {
    FUZZ_CHECK(cc == nullptr && magcal_last_error()[0] != '\0');
  }
  magcal_options_free(co);

  // The stream: a circle of radius r in calibrated space around a drifting
  // centre, mapped back through K^-1 when K is invertible.
  const double det = cal.K.determinant();
  const bool invertible = std::isfinite(det) && det != 0;
  const magcal::Mat2 Kinv = invertible ? magcal::Mat2(cal.K.inverse()) : magcal::Mat2::Identity();
  const double radius = in.byte() < 224 ? in.uniform(0.1, 5000) : in.any_double();
  double cx = in.uniform(-0.5, 0.5) * radius, cy = in.uniform(-0.5, 0.5) * radius;
  const double drift = in.uniform(-0.01, 0.01) * radius, noise = in.uniform(0, 0.05) * radius;
  double phase = in.uniform(-M_PI, M_PI), rate = in.uniform(-0.3, 0.3);

  std::vector<double> causal;  // every causal roll, in push order
  std::vector<double> smoothed;
  std::vector<double> xy, roll, croll, sbuf, csbuf;
  std::size_t pushed = 0;
  auto take = [&](std::size_t cap) {
    sbuf.assign(cap + 1, 0.0);
    const std::size_t avail = t.smoothed_available();
    const std::size_t got = t.pop_smoothed(cap ? sbuf.data() : nullptr, cap);
    FUZZ_CHECK(got <= cap && got <= avail);
    FUZZ_CHECK(t.smoothed_available() == avail - got);
    if (!smoothing) FUZZ_CHECK(got == 0);
    if (ct) {
      csbuf.assign(cap + 1, 0.0);
      FUZZ_CHECK(magcal_tracker_smoothed_available(ct) == avail);
      std::size_t cgot = 12345;
      FUZZ_CHECK(magcal_tracker_smoothed(ct, cap ? csbuf.data() : nullptr, cap, &cgot) == MAGCAL_OK);
      FUZZ_CHECK(cgot == got);
      for (std::size_t k = 0; k < got; ++k) FUZZ_CHECK(same(sbuf[k], csbuf[k]));
    }
    for (std::size_t k = 0; k < got; ++k) {
      const std::size_t seq = smoothed.size();
      FUZZ_CHECK(seq < pushed);
      const double c = causal[seq];
      FUZZ_CHECK(std::isnan(sbuf[k]) == std::isnan(c));
      if (!std::isnan(sbuf[k])) FUZZ_CHECK(roll_ok(sbuf[k]));
      smoothed.push_back(sbuf[k]);
    }
    FUZZ_CHECK(smoothed.size() + t.smoothed_available() <= pushed);
  };

  const int n_ops = 1 + static_cast<int>(in.in_range(0, 40));
  for (int op = 0; op < n_ops && pushed < kMaxSamples; ++op) {
    const std::uint8_t kind = in.byte();
    if (kind < 170) {  // push a batch
      std::size_t n = 1 + in.size_in_range(0, 400);
      if (pushed + n > kMaxSamples) n = kMaxSamples - pushed;
      const std::uint8_t style = in.byte();
      if (style >= 200) rate = in.uniform(-0.5, 0.5);  // a new roll rate: stalls and reversals
      xy.resize(2 * n);
      for (std::size_t j = 0; j < n; ++j) {
        double x, y;
        if (style >= 240) {  // raw doubles
          x = in.any_double();
          y = in.any_double();
        } else {
          phase += rate;
          cx += drift / 64, cy -= drift / 128;
          const std::uint8_t e = in.byte();
          const double r = radius + noise * (static_cast<std::int8_t>(e) / 128.0) * ((e & 0x0f) == 0x0f ? 50 : 1);
          const magcal::Vec2 h(cx + r * std::cos(phase), cy + r * std::sin(phase));
          const magcal::Vec2 m = Kinv * h + cal.b;
          x = m.x(), y = m.y();
          if (style >= 224 && (e & 0x3f) == 0x3f) x = in.any_double();
        }
        xy[2 * j] = x, xy[2 * j + 1] = y;
      }
      roll.resize(n);
      for (std::size_t j = 0; j < n; ++j) {
        const magcal::Vec2 h = cal.K * (magcal::Vec2(xy[2 * j], xy[2 * j + 1]) - cal.b);
        roll[j] = t.push(xy[2 * j], xy[2 * j + 1]);
        // The tracker takes a sample only within the library's limits (magcal/limits.hpp); others give NaN.
        const bool takes = h.allFinite() && std::abs(xy[2 * j]) <= magcal::limits::max_abs_sample &&
                           std::abs(xy[2 * j + 1]) <= magcal::limits::max_abs_sample &&
                           std::abs(h.x()) <= magcal::limits::max_abs_calibrated &&
                           std::abs(h.y()) <= magcal::limits::max_abs_calibrated;
        if (takes != roll_ok(roll[j]) || (!takes && !std::isnan(roll[j]))) {
          std::fprintf(stderr, "sample %zu: raw %.17g %.17g, K (h_m - b) = %.17g %.17g, roll %.17g, offset %g %g\n",
                       pushed + j, xy[2 * j], xy[2 * j + 1], h.x(), h.y(), roll[j], t.offset().x(), t.offset().y());
          fuzz::fail(takes ? "RollTracker::push: a finite calibrated sample gives a roll that is not finite in [-180, 180]"
                                   : "RollTracker::push: a non-finite calibrated sample gives a roll that is not NaN");
        }
        causal.push_back(roll[j]);
      }
      pushed += n;
      FUZZ_CHECK(fuzz::all_finite(t.offset()));
      if (ct) {
        croll = xy;  // out_roll_deg may alias xy: push in place
        FUZZ_CHECK(magcal_tracker_push(ct, croll.data(), n, croll.data()) == MAGCAL_OK);
        for (std::size_t j = 0; j < n; ++j) FUZZ_CHECK(same(roll[j], croll[j]));
        double off[2];
        FUZZ_CHECK(magcal_tracker_offset(ct, off) == MAGCAL_OK);
        FUZZ_CHECK(same(off[0], t.offset().x()) && same(off[1], t.offset().y()));
        FUZZ_CHECK(magcal_tracker_refits(ct) == t.refits());
      }
    } else if (kind < 220) {
      take(in.size_in_range(0, 700));
    } else if (kind < 235) {
      t.reset();
      if (ct) FUZZ_CHECK(magcal_tracker_reset(ct) == MAGCAL_OK);
      FUZZ_CHECK(t.refits() == 0 && t.offset().isZero());
    } else {
      t.finish_smoothing();
      if (ct) FUZZ_CHECK(magcal_tracker_finish(ct) == MAGCAL_OK);
      if (smoothing) FUZZ_CHECK(smoothed.size() + t.smoothed_available() == pushed);
    }
  }
  // End of the log: every sample has its smoothed roll.
  t.finish_smoothing();
  if (ct) FUZZ_CHECK(magcal_tracker_finish(ct) == MAGCAL_OK);
  take(t.smoothed_available());
  if (smoothing) FUZZ_CHECK(smoothed.size() == pushed);
  else FUZZ_CHECK(smoothed.empty());
  magcal_tracker_free(ct);
  return 0;
}
