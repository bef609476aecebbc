#include "magcal/tracker.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace magcal {

RollTracker::RollTracker(const Calibration& c, TrackerOptions o) : cal_(c), opt_(o) {
  opt_.max_window = std::max<std::size_t>(opt_.max_window, 16);
  if (!(opt_.refit_sweep_deg > 0 && opt_.refit_sweep_deg <= 3600)) opt_.refit_sweep_deg = 360;
  if (!(opt_.smoothing > 0 && opt_.smoothing <= 1)) opt_.smoothing = 1;
  ring_.assign(2 * opt_.max_window, 0.0);
}

void RollTracker::reset() {
  head_ = size_ = since_ = refits_ = 0;
  offset_ = Vec2::Zero();
  swept_ = last_angle_ = 0;
  have_last_ = false;
}

double RollTracker::push(double x, double y) {
  const Vec2 h = cal_.K * (Vec2(x, y) - cal_.b);
  if (!h.allFinite()) return NAN;  // a bad sample never enters the window
  ring_[2 * head_] = h.x();
  ring_[2 * head_ + 1] = h.y();
  head_ = (head_ + 1) % opt_.max_window;
  size_ = std::min(size_ + 1, opt_.max_window);
  const Vec2 c = h - offset_;
  const double a = std::atan2(c.y(), c.x());
  if (have_last_) {
    double d = a - last_angle_;
    if (d > M_PI) d -= 2 * M_PI;
    if (d < -M_PI) d += 2 * M_PI;
    swept_ += d;
  }
  last_angle_ = a;
  have_last_ = true;
  since_ = std::min(since_ + 1, opt_.max_window);
  if (std::abs(swept_) * 180.0 / M_PI >= opt_.refit_sweep_deg) refit();
  return a * 180.0 / M_PI;
}

void RollTracker::refit() {
  // Kasa's algebraic circle fit over the samples of the last sweep, centred
  // on their mean: x^2 + y^2 + D x + E y + F = 0.
  const std::size_t n = since_;
  swept_ = 0;
  since_ = 0;
  if (n < 8) return;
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
  const Vec2 centre = mean + Vec2(-s(0) / 2, -s(1) / 2);
  if (!centre.allFinite()) return;
  offset_ += opt_.smoothing * (centre - offset_);
  ++refits_;
}

}  // namespace magcal
