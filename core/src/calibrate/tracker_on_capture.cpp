// The tracker's own rule, run on the capture it would be used after: where
// the run-time tracker would keep the fixed calibration (its residuals say
// its model does not hold), its predicted error is the fixed calibration's.
#include <cmath>

#include "calibrate/calibrate_stages.hpp"
#include "magcal/apply.hpp"
#include "magcal/tracker.hpp"

namespace magcal::detail {

namespace {

// Enough to see the rule settle (it needs a turn and 64 innovations) on any
// capture, and a bounded cost on a large one.
constexpr std::size_t kMaxSamplesTracked = 1 << 16;

// Consecutive sets of an unlabelled log's turns are one stream, as the
// tracker would see it; a set at a heading of its own is a stream of its own.
bool continues(const AzimuthInput& prev, const AzimuthInput& next) {
  return std::isnan(prev.azimuth_deg) && std::isnan(next.azimuth_deg) && prev.last_line > 0 &&
         next.first_line > prev.last_line;
}

}  // namespace

void predict_tracker_on_capture(const std::vector<AzimuthInput>& sets, CalibrationReport& rep) {
  if (!std::isfinite(rep.predicted_tracker_rms_deg) || !std::isfinite(rep.predicted_roll_rms_deg)) return;
  RollTracker tracker(calibration_of(rep));
  std::size_t pushed = 0, observed = 0, held = 0;
  for (std::size_t s = 0; s < sets.size() && pushed < kMaxSamplesTracked; ++s) {
    if (s > 0 && !continues(sets[s - 1], sets[s])) tracker.reset();
    const PointSpan& p = sets[s].points;
    for (std::size_t i = 0; i < p.count && pushed < kMaxSamplesTracked; ++i, ++pushed) {
      if (!p.used(i)) continue;
      tracker.push(p.xy[2 * i], p.xy[2 * i + 1]);
      const TrackerState st = tracker.state();
      if (st == TrackerState::not_observable) continue;
      ++observed;
      if (st != TrackerState::recentring) ++held;
    }
  }
  rep.tracker_holds_fixed = observed > 0 && 2 * held > observed;
  if (rep.tracker_holds_fixed) rep.predicted_tracker_rms_deg = rep.predicted_roll_rms_deg;
}

}  // namespace magcal::detail
