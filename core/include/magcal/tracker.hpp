// Run-time re-centring for a carrier that keeps rolling: applies K and
// re-estimates the calibrated circle's centre in operation, so slow offset
// drift that no fixed calibration removes is removed. Two methods:
// - kalman (default): a recursive circle fit, an extended Kalman filter on
//   the centre, its drift rate and the radius, updated by every sample's
//   radial residual; "time" is the roll swept, so the drift is per turn.
//   O(1) memory and time per sample; outliers beyond gate_sigma are not used.
// - window: Kasa's circle fit over the last window_deg of roll every
//   refit_sweep_deg, with linear extrapolation of the centre; memory is
//   bounded by max_window samples.
// Not thread safe (one tracker per sensor stream); safe on untrusted input
// (non-finite samples return NaN and never enter the estimate).
#pragma once

#include <cstddef>
#include <vector>

#include "magcal/apply.hpp"
#include "magcal/geometry.hpp"

namespace magcal {

enum class TrackerMethod { kalman = 0, window = 1 };

struct TrackerOptions {
  TrackerMethod method = TrackerMethod::kalman;
  // kalman: expected change of the centre per turn (std dev, per axis) as a
  // fraction of the radius; the filter's accuracy depends on it only weakly
  // (error ~ drift^(1/4)), so overstating it is cheap. (0, 1]
  double drift_per_turn = 0.01;
  // kalman: the samples' noise in calibrated units (std dev); 0 = estimated
  // from the residuals as they come. >= 0
  double noise = 0;
  // kalman: a sample whose residual exceeds gate_sigma standard deviations
  // does not update the centre (a spike); a long run of them resets the
  // centre's uncertainty (a real jump). >= 2
  double gate_sigma = 5;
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
  // Centre updates so far: window refits, or samples that updated the filter.
  std::size_t refits() const { return refits_; }
  void reset();

 private:
  void refit();
  double push_kalman(const Vec2& h);
  double kalman_angle(const Vec2& h);
  // kalman state: [cx, cy, vx, vy, r] (centre, drift per turn, radius) and its covariance.
  double x_[5] = {0, 0, 0, 0, 0};
  double P_[5][5] = {};
  double r_var_ = 0;        // measurement variance, counts^2
  std::size_t gated_ = 0;   // consecutive samples outside the gate
  bool started_ = false;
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
