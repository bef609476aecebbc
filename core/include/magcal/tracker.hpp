// Run-time re-centring for a carrier that keeps rolling: applies K and
// re-estimates the centre from the last 3/4 turn with a circle fit in
// calibrated space, every 1/8 turn, and extrapolates the centre's drift
// linearly (windows and steps measured with `magcal evaluate`), so
// slow offset drift that no fixed calibration removes is removed in
// operation. Memory is bounded by max_window samples. Not thread safe (one
// tracker per sensor stream); safe on untrusted input (non-finite samples
// return NaN and never enter the window).
#pragma once

#include <cstddef>
#include <vector>

#include "magcal/apply.hpp"
#include "magcal/geometry.hpp"

namespace magcal {

struct TrackerOptions {
  std::size_t max_window = 4096;  // samples kept for the circle fit; >= 16
  double refit_sweep_deg = 45;     // refit after the roll has swept this much; (0, 3600]
  double min_arc_deg = 200;       // a window covering less is not used
  double smoothing = 1.0;         // new offset = old + smoothing * (fit - old); (0, 1]
  double window_deg = 270;        // the circle fit uses the samples of the last window_deg of roll
  bool predict_drift = true;      // extrapolate the centre's motion between refits
};

class RollTracker {
 public:
  RollTracker(const Calibration& c, TrackerOptions o = {});
  // Pushes one raw sample; returns the roll in degrees (-180, 180] with the
  // current centre estimate.
  double push(double x, double y);
  // Current offset estimate in calibrated space (subtracted after K).
  Vec2 offset() const { return offset_; }
  std::size_t refits() const { return refits_; }
  void reset();

 private:
  void refit();
  Calibration cal_;
  TrackerOptions opt_;
  std::vector<double> ring_;   // calibrated samples, interleaved, capacity 2*max_window
  std::vector<double> sweep_;  // cumulative roll swept at each sample, radians
  std::size_t head_ = 0, size_ = 0;
  std::size_t count_ = 0;      // samples pushed since reset
  Vec2 offset_{0, 0};          // centre used for the next sample
  Vec2 centre_{0, 0}, velocity_{0, 0};  // last fitted centre (at sample mid_) and its drift per sample
  double mid_ = 0, last_mid_ = 0;
  Vec2 last_centre_{0, 0};
  double total_sweep_ = 0, since_refit_ = 0, last_angle_ = 0;
  bool have_last_ = false;
  std::size_t refits_ = 0;
};

}  // namespace magcal
