#include "magcal/apply.hpp"
#include "magcal/tracker.hpp"

#include "util/fast_atan2.hpp"
#include "magcal/limits.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace magcal {

RollTracker::RollTracker(const Calibration& c, TrackerOptions o) : cal_(c), opt_(o) {
  opt_.max_window = std::max<std::size_t>(opt_.max_window, 16);
  if (!(opt_.refit_sweep_deg > 0 && opt_.refit_sweep_deg <= 3600)) opt_.refit_sweep_deg = 45;
  if (!(opt_.smoothing > 0 && opt_.smoothing <= 1)) opt_.smoothing = 1;
  if (!(opt_.window_deg >= 90 && opt_.window_deg <= 3600)) opt_.window_deg = 270;
  if (!(opt_.min_arc_deg >= 0 && opt_.min_arc_deg <= opt_.window_deg)) opt_.min_arc_deg = 200;
  if (opt_.method != TrackerMethod::kalman && opt_.method != TrackerMethod::window) opt_.method = TrackerMethod::kalman;
  if (!(opt_.drift_per_turn > 0 && opt_.drift_per_turn <= 1)) opt_.drift_per_turn = 0.01;
  if (!(opt_.noise >= 0 && std::isfinite(opt_.noise))) opt_.noise = 0;
  if (!(opt_.gate_sigma >= 2 && std::isfinite(opt_.gate_sigma))) opt_.gate_sigma = 5;
  if (!(opt_.smooth_lag_deg >= 0 && opt_.smooth_lag_deg <= 3600)) opt_.smooth_lag_deg = 0;
  if (opt_.method != TrackerMethod::kalman) opt_.smooth_lag_deg = 0;  // the window method keeps no filter history
  opt_.smooth_max_samples = std::clamp<std::size_t>(opt_.smooth_max_samples, 64, std::size_t{1} << 20);
  if (opt_.method == TrackerMethod::window) {  // the filter keeps no samples
    ring_.assign(2 * opt_.max_window, 0.0);
    sweep_.assign(opt_.max_window, 0.0);
  }
}

void RollTracker::reset() {
  // Samples pushed before the reset still get their smoothed roll.
  if (hist_size_ > 0) smooth_pass(hist_size_);
  abs_sweep_ = since_pass_ = 0;
  last_used_ = 0;
  head_ = size_ = count_ = refits_ = 0;
  offset_ = centre_ = velocity_ = last_centre_ = Vec2::Zero();
  mid_ = last_mid_ = total_sweep_ = since_refit_ = last_angle_ = 0;
  have_last_ = false;
  for (double& v : x_) v = 0;
  for (auto& row : P_)
    for (double& v : row) v = 0;
  r_var_ = 0;
  gated_ = 0;
  innov_prev_ = innov_sq_ = innov_lag_ = 0;
  innovations_ = 0;
  correlated_ = false;
  started_ = false;
  fixed_sweep_ = fixed_angle_ = 0;
  pending_sweep_ = 0;
  have_fixed_ = recentring_ = false;
}

double RollTracker::watch_fixed_roll(const Vec2& h) {
  const double a = detail::fast_atan2(h.y(), h.x());
  if (have_fixed_) {
    fixed_sweep_ += detail::angle_step(fixed_angle_, a);
  }
  fixed_angle_ = a, have_fixed_ = true;
  if (std::abs(fixed_sweep_) >= kRecentreAfterDeg * M_PI / 180) recentring_ = true;
  return a * 180.0 / M_PI;
}

double RollTracker::push(double x, double y) {
  const Vec2 h = cal_.K * (Vec2(x, y) - cal_.b);
  // A bad sample never enters the window or the filter: not finite, past the
  // sample limit, or calibrated past what the estimators square without
  // overflow (a calibration that magcal::validate would refuse).
  const bool in_range = std::abs(x) <= limits::max_abs_sample && std::abs(y) <= limits::max_abs_sample &&
                        std::abs(h.x()) <= limits::max_abs_calibrated && std::abs(h.y()) <= limits::max_abs_calibrated;
  if (!in_range) {
    if (opt_.smooth_lag_deg > 0) record(h, kBad, 0, nullptr, NAN);
    return NAN;
  }
  const double fixed = watch_fixed_roll(h);
  const double tracked = opt_.method == TrackerMethod::kalman ? push_kalman(h) : push_window(h);
  return corrected_roll(cal_.correction, !holds_fixed() || std::isnan(tracked) ? tracked : fixed);
}

bool RollTracker::too_noisy() const {
  return opt_.method == TrackerMethod::kalman && started_ && r_var_ > kMaxNoiseOfRadius * kMaxNoiseOfRadius * x_[4] * x_[4];
}

bool RollTracker::holds_fixed() const { return state() != TrackerState::recentring; }

TrackerState RollTracker::state() const {
  if (!recentring_) return TrackerState::not_observable;
  if (too_noisy()) return TrackerState::residuals_large;
  if (opt_.method == TrackerMethod::kalman && residuals_correlated()) return TrackerState::residuals_correlated;
  return TrackerState::recentring;
}


double RollTracker::push_window(const Vec2& h) {
  if (opt_.predict_drift && refits_ >= 2) offset_ = centre_ + velocity_ * (double(count_) - mid_);
  const Vec2 c = h - offset_;
  const double a = detail::fast_atan2(c.y(), c.x());
  if (have_last_) {
    const double d = detail::angle_step(last_angle_, a);
    total_sweep_ += d;
    since_refit_ += std::abs(d);
  }
  last_angle_ = a;
  have_last_ = true;
  ring_[2 * head_] = h.x();
  ring_[2 * head_ + 1] = h.y();
  sweep_[head_] = total_sweep_;
  head_ = (head_ + 1) % opt_.max_window;
  size_ = std::min(size_ + 1, opt_.max_window);
  ++count_;
  if (since_refit_ * 180.0 / M_PI >= opt_.refit_sweep_deg) refit();
  return a * 180.0 / M_PI;
}

void RollTracker::refit() {
  since_refit_ = 0;
  // The samples of the last window_deg of roll, newest first.
  const double newest = sweep_[(head_ + opt_.max_window - 1) % opt_.max_window];
  const double window = opt_.window_deg * M_PI / 180.0;
  std::size_t n = 0;
  double arc = 0;
  while (n < size_) {
    const std::size_t i = (head_ + opt_.max_window - 1 - n) % opt_.max_window;
    arc = std::abs(newest - sweep_[i]);
    ++n;
    if (arc >= window) break;
  }
  if (n < 8 || arc * 180.0 / M_PI < opt_.min_arc_deg) return;
  // Kasa's algebraic circle fit, centred on the samples' mean:
  // x^2 + y^2 + D x + E y + F = 0.
  Vec2 mean = Vec2::Zero();
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = (head_ + opt_.max_window - 1 - k) % opt_.max_window;
    mean += Vec2(ring_[2 * i], ring_[2 * i + 1]);
  }
  mean /= double(n);
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d r = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = (head_ + opt_.max_window - 1 - k) % opt_.max_window;
    const double u = ring_[2 * i] - mean.x(), v = ring_[2 * i + 1] - mean.y();
    const Eigen::Vector3d row(u, v, 1);
    A += row * row.transpose();
    r += row * -(u * u + v * v);
  }
  Eigen::LDLT<Eigen::Matrix3d> l(A);
  if (l.info() != Eigen::Success || !(l.rcond() > 1e-12)) return;
  const Eigen::Vector3d s = l.solve(r);
  const Vec2 fitted = mean + Vec2(-s(0) / 2, -s(1) / 2);
  if (!fitted.allFinite()) return;
  // The fit describes the centre in the middle of its window.
  const double mid = double(count_) - 0.5 * double(n + 1);
  last_centre_ = centre_, last_mid_ = mid_;
  centre_ = refits_ == 0 ? fitted : centre_ + opt_.smoothing * (fitted - centre_);
  mid_ = mid;
  if (refits_ >= 1 && mid_ > last_mid_) velocity_ = (centre_ - last_centre_) / (mid_ - last_mid_);
  ++refits_;
  offset_ = opt_.predict_drift && refits_ >= 2 ? centre_ + velocity_ * (double(count_) - mid_) : centre_;
}

}  // namespace magcal
