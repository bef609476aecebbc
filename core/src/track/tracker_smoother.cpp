// The tracker's fixed-lag smoother: a Rauch-Tung-Striebel backward pass over
// the Kalman filter's own history (tracker_kalman.cpp), run in blocks.
//
// Why: a causal filter knows the centre's component across the current
// field direction only from samples a quarter turn back, so a centre that
// drifts turn by turn shows up in the roll however the filter is tuned
// (docs/evaluation.md). With the samples of the next half turn as well, the
// centre at each sample is pinned from both sides.
//
// Why in blocks: smoothing one sample with lag L costs L backward steps;
// a pass every L/2 of roll smooths every sample at least L behind the newest
// at once, so each sample costs about three backward steps, and every
// sample is smoothed with a lag between L and 1.5 L.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstring>

#include "util/fast_atan2.hpp"
#include "magcal/tracker.hpp"

namespace magcal {

namespace {

using Vec5 = Eigen::Matrix<double, 5, 1>;
using Mat5 = Eigen::Matrix<double, 5, 5>;

double roll_about(const double* h, const Vec5& x) { return detail::fast_atan2(h[1] - x(1), h[0] - x(0)) * 180.0 / M_PI; }

}  // namespace

void RollTracker::record(const Vec2& h, int kind, double dt, const double* P_pred, double roll) {
  if (hist_size_ == hist_.size()) {
    if (hist_.size() < opt_.smooth_max_samples) {
      // Grow on demand: the history a lag needs depends on the sample rate.
      std::vector<SmoothEntry> grown;
      grown.reserve(std::min(opt_.smooth_max_samples, std::max<std::size_t>(64, 2 * hist_.size())));
      for (std::size_t i = 0; i < hist_size_; ++i) grown.push_back(entry(i));
      grown.resize(grown.capacity());
      hist_ = std::move(grown);
      hist_head_ = 0;
    } else {
      // Full: the roll is slow or stalled, or the lag is longer than the
      // history holds. The older half goes with the data there is, so the
      // newer half still has half a history of samples after it.
      smooth_pass(hist_size_ / 2);
    }
  }
  if (kind == kUsed && dt >= 0 && last_used_ > hist_base_) {
    // The previous used sample's gain G = P F^T Pp^-1 depends on filtered
    // quantities only, so it is computed once, here, not on every pass.
    SmoothEntry& k = entry(last_used_ - 1 - hist_base_);
    const Mat5 Pk = Eigen::Map<const Eigen::Matrix<double, 5, 5, Eigen::RowMajor>>(last_P_);
    const Mat5 Pp = Eigen::Map<const Eigen::Matrix<double, 5, 5, Eigen::RowMajor>>(P_pred);
    Mat5 F = Mat5::Identity();
    F(0, 2) = F(1, 3) = dt;
    const Eigen::LDLT<Mat5> l(Pp);  // G^T = Pp^-1 F Pk (both covariances symmetric)
    const Mat5 G = l.solve(F * Pk).transpose();
    k.has_gain = l.info() == Eigen::Success && G.allFinite();
    if (k.has_gain) Eigen::Map<Eigen::Matrix<double, 5, 5, Eigen::RowMajor>>(k.G) = G;
  }
  SmoothEntry& e = entry(hist_size_++);
  e.h[0] = h.x(), e.h[1] = h.y();
  e.kind = kind;
  e.dt = dt;
  e.sweep = abs_sweep_;
  e.roll = roll;
  e.fixed = holds_fixed();
  e.has_gain = false;
  if (kind == kUsed) {
    std::memcpy(e.x, x_, sizeof e.x);
    std::memcpy(last_P_, P_, sizeof last_P_);
    last_used_ = hist_base_ + hist_size_;
  }
}

void RollTracker::smooth_pass(std::size_t at_least) {
  since_pass_ = 0;
  if (hist_size_ == 0) return;
  const double lag = opt_.smooth_lag_deg * M_PI / 180.0;
  const double newest = entry(hist_size_ - 1).sweep;
  std::size_t done = std::min(at_least, hist_size_);  // the oldest `done` entries are released
  while (done < hist_size_ && newest - entry(done).sweep >= lag) ++done;
  if (done == 0) return;
  // Backward from the newest used sample: x_s(k) = x(k) + G (x_s(j) - F x(k)),
  // j the next used sample after k. Only the means are needed, so the
  // smoothed covariances are not carried.
  Vec5 xs = Vec5::Zero();
  bool have = false;
  const SmoothEntry* next = nullptr;
  for (std::size_t i = hist_size_; i-- > 0;) {
    SmoothEntry& e = entry(i);
    if (e.kind == kUsed) {
      const Vec5 xk = Eigen::Map<const Vec5>(e.x);
      if (have && e.has_gain && next->dt >= 0) {
        Vec5 pred = xk;
        pred(0) += next->dt * xk(2);
        pred(1) += next->dt * xk(3);
        xs = xk + Eigen::Map<const Eigen::Matrix<double, 5, 5, Eigen::RowMajor>>(e.G) * (xs - pred);
      } else {
        xs = xk;  // the newest, or nothing links it to the later samples
      }
      have = true;
      next = &e;
      if (i < done) e.roll = roll_about(e.h, xs);
    } else if (e.kind == kGated && have && i < done) {
      e.roll = roll_about(e.h, xs);  // a spike: measured about the next used sample's centre
    }
  }
  for (std::size_t i = 0; i < done; ++i) {
    const SmoothEntry& e = entry(i);
    ready_.push_back(e.kind == kBad ? NAN : e.fixed ? roll_about(e.h, Vec5::Zero()) : e.roll);
  }
  hist_base_ += done;
  hist_head_ = (hist_head_ + done) % hist_.size();
  hist_size_ -= done;
}

std::size_t RollTracker::pop_smoothed(double* out, std::size_t cap) {
  const std::size_t n = std::min(cap, ready_.size());
  for (std::size_t i = 0; i < n; ++i) {
    out[i] = corrected_roll(cal_.correction, ready_.front());
    ready_.pop_front();
  }
  return n;
}

void RollTracker::finish_smoothing() {
  if (hist_size_ > 0) smooth_pass(hist_size_);
}

}  // namespace magcal
