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
// With smooth_lag_deg > 0 (kalman only) the tracker also refines each
// sample's roll once the carrier has rolled smooth_lag_deg further: a
// fixed-lag Rauch-Tung-Striebel smoother over the filter's own history, so
// the centre at a sample is estimated from the samples on both sides of it.
// push() still returns the immediate (causal) roll; pop_smoothed() returns
// the refined rolls in push order, one per pushed sample, later. Rolls wait
// there until popped (8 bytes each): pop after every push batch.
// The tracker re-centres only once its centre is observable: until the
// carrier has rolled a turn (300 degrees) about the fixed calibration's
// centre (net, so a carrier standing still or rocking to and fro never counts),
// push() returns the fixed calibration's roll and recentring() is false.
// Over a short arc a circle's centre and radius trade against each other,
// and a filter started there follows the noise: a hand-held capture whose
// first seconds stood still put the tracked roll 4-6 degrees off the
// fixed one. The same rule holds for the smoothed rolls. The kalman
// method also returns the fixed roll while its residuals say that its model
// (a circle whose centre drifts, white noise about it) does not hold: while
// they exceed 2% of the radius, or while consecutive innovations are
// correlated (a tilting hand, a pause, a bent field: systematic residuals
// the filter would chase with its centre). recentring() stays true there:
// the estimate goes on, and state() says which rule holds the fixed roll.
// Not thread safe (one tracker per sensor stream); safe on untrusted input
// (non-finite samples return NaN and never enter the estimate).
#pragma once

#include <cstddef>
#include <deque>
#include <vector>

#include "magcal/apply.hpp"
#include "magcal/geometry.hpp"
#include "magcal/status.hpp"

namespace magcal {

enum class TrackerMethod : int { kalman = 0, window = 1 };

// Where push()'s roll comes from, and why.
enum class TrackerState : int {
  not_observable = 0,        // the fixed calibration's: less than a turn rolled yet
  recentring = 1,            // the re-estimated centre's
  residuals_large = 2,       // the fixed calibration's: residuals above 2% of the radius
  residuals_correlated = 3,  // the fixed calibration's: innovations not white
};
constexpr int tracker_state_count = 4;
// "not_observable", "recentring", "residuals_large", "residuals_correlated".
const char* tracker_state_name(TrackerState s) noexcept;
constexpr int tracker_method_count = 2;
const char* tracker_method_name(TrackerMethod m) noexcept;  // "kalman", "window"
bool parse_tracker_method(const char* name, TrackerMethod* out) noexcept;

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
  // kalman: refine each roll with the samples of the next smooth_lag_deg of
  // roll (0 = off, no history kept). [0, 3600]
  double smooth_lag_deg = 0;
  // kalman with smoothing: samples of history kept (about 300 bytes each);
  // a lag needs about 1.5 lag's worth of samples. When full (a slow or
  // stalled roll, or a lag longer than this holds), the older half is
  // smoothed with the data there is. [64, 1 << 20]
  std::size_t smooth_max_samples = 4096;
};

// invalid_argument naming the first option out of its range
// (magcal/option_table.hpp) or a combination the tracker cannot run
// (smoothing with the window method, min_arc_deg past window_deg).
Error validate(const TrackerOptions& o);

// Give it options that validate() accepts: every layer checks them first
// and reports the error; the constructor only keeps an unchecked caller's
// out-of-range values from breaking the estimator (it clamps them).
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
  // Whether the rolls now come from the re-estimated centre (a full turn
  // has been swept since the start or the last reset) rather than from
  // the fixed calibration.
  bool recentring() const { return recentring_; }
  // Where the last push()'s roll came from (see the comment at the top).
  TrackerState state() const;
  void reset();

  // Smoothed rolls (degrees, (-180, 180]; NaN for a non-finite sample) ready
  // to be taken, oldest first; each pushed sample gets exactly one.
  std::size_t smoothed_available() const { return ready_.size(); }
  // Moves up to cap ready smoothed rolls to out; returns how many.
  std::size_t pop_smoothed(double* out, std::size_t cap);
  // End of the stream (a log's last sample): smooths every sample pushed so
  // far with the data there is and makes them all ready. Pushing may go on.
  void finish_smoothing();

 private:
  enum EntryKind : int { kUsed = 0, kGated = 1, kBad = 2 };
  struct SmoothEntry {
    double h[2];      // calibrated sample
    double x[5];      // filtered state after this sample (kUsed)
    double G[25];     // smoother gain towards the next used sample, once it has come (has_gain)
    double dt = 0;    // turns from the previous used sample (-1: none, the filter started here)
    double sweep = 0; // roll swept (absolute) when it arrived, radians
    double roll = 0;  // the causal roll until smoothed, degrees
    bool fixed = false;  // came before recentring(): its roll stays the fixed calibration's
    int kind = kUsed;
    bool has_gain = false;
  };
  SmoothEntry& entry(std::size_t i) { return hist_[(hist_head_ + i) % hist_.size()]; }
  void record(const Vec2& h, int kind, double dt, const double* P_pred, double roll);
  // Smooths and releases the entries at least one lag old, and at least the
  // oldest `at_least` of them.
  void smooth_pass(std::size_t at_least);
  void refit();
  double push_kalman(const Vec2& h);
  double push_window(const Vec2& h);
  double watch_fixed_roll(const Vec2& h);  // updates recentring(); the fixed calibration's roll
  // kalman: the residuals about the tracked circle exceed kMaxNoiseOfRadius
  // of its radius. A sensor's noise is a fraction of a percent; residuals
  // of several percent are a shape the circle does not have (a tilting
  // hand-held turn, a bent field), which the filter would chase with its
  // centre, turn by turn.
  bool too_noisy() const;
  static constexpr double kMaxNoiseOfRadius = 0.02;
  // kalman: the lag-1 autocorrelation of the normalised innovations, an
  // exponential average over about kInnovationMemory used samples. White
  // noise about a tracked circle keeps it near 0 (within 0.12 in 99% of the
  // simulated captures' samples); real hand-held and robot captures show
  // 0.4-0.95. Above kMaxInnovationCorrelation the fixed roll is returned,
  // until it falls below kWhiteInnovationCorrelation again (hysteresis: a
  // roll that switched on every excursion would jump by the centre's
  // change each time).
  // Only residuals above kMinCorrelatedOfRadius of the radius count: a
  // noise-free capture's innovations are the filter's own (correlated but
  // vanishing) convergence, not a shape it chases. And only while the
  // tracked centre stays within kShapePull residual RMS of the fixed one: a
  // shape of residuals of RMS s pulls a circle's centre by about s (its
  // first harmonic is a centre shift), so a centre that moved several
  // times further is a real drift, which the tracker is there to follow
  // (real hand-held captures: at most 3.4 s; a drift of 6% of the radius
  // under a 0.2% shape: 30 s).
  void watch_innovation(double normalised);
  bool residuals_correlated() const;
  bool holds_fixed() const;  // push()'s roll is the fixed calibration's
  static constexpr double kInnovationMemory = 256;
  static constexpr double kMaxInnovationCorrelation = 0.3;
  static constexpr double kWhiteInnovationCorrelation = 0.2;
  static constexpr std::size_t kMinInnovations = 64;
  static constexpr double kMinCorrelatedOfRadius = 0.002;
  static constexpr double kShapePull = 5;
  // The net roll after which the centre counts as observable: a turn, as
  // the joint fit counts one (a drifting turn seen from a fixed centre can
  // show as little as 327 degrees).
  static constexpr double kRecentreAfterDeg = 300;
  double kalman_angle(const Vec2& h);
  // kalman state: [cx, cy, vx, vy, r] (centre, drift per turn, radius) and its covariance.
  double x_[5] = {0, 0, 0, 0, 0};
  double P_[5][5] = {};
  double r_var_ = 0;        // measurement variance, counts^2
  double innov_prev_ = 0, innov_sq_ = 0, innov_lag_ = 0;  // watch_innovation's averages
  std::size_t innovations_ = 0;
  bool correlated_ = false;
  std::size_t gated_ = 0;   // consecutive samples outside the gate
  bool started_ = false;
  double pending_sweep_ = 0;  // kalman: net roll not yet counted as time (radians)
  // The net roll about the fixed centre since the start (radians) and the
  // fixed roll of the last sample: what recentring() is decided by.
  double fixed_sweep_ = 0, fixed_angle_ = 0;
  bool have_fixed_ = false, recentring_ = false;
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
  // Smoother history: a ring of samples not yet smoothed, oldest at
  // hist_head_, grown by doubling up to smooth_max_samples; smoothed rolls
  // wait in ready_ until popped.
  std::vector<SmoothEntry> hist_;
  std::size_t hist_head_ = 0;                  // ring index of the oldest entry
  std::size_t hist_base_ = 0, hist_size_ = 0;  // sequence number of the oldest entry; entries held
  std::size_t last_used_ = 0;                  // sequence number + 1 of the newest used entry (0: none)
  double last_P_[25] = {};                     // its filtered covariance, for its gain
  std::deque<double> ready_;
  double abs_sweep_ = 0;   // roll swept in either direction, radians
  double since_pass_ = 0;  // roll swept since the last smoothing pass, radians
};

}  // namespace magcal
