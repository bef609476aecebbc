// The tracker's recursive circle fit: an extended Kalman filter on the
// calibrated circle's centre c, the centre's drift rate v (per turn) and the
// radius r. Each sample h gives one radial residual |h - c| - r; the time
// step is the roll swept since the last sample, in turns, so drift is
// modelled per turn (a carrier's offset drifts with what it does, and the
// roll is the only clock the samples carry). The drift rate is a random walk
// (white "acceleration" of the centre), the radius a slow random walk.
//
// Why a filter and not a windowed circle fit: a window fit lags a drifting
// centre by half its window, and shortening the window raises the noise;
// the filter weighs every sample by what it tells about the centre's
// current position and rate (steady-state error ~ drift^(1/4) noise^(3/4)).
#include <algorithm>
#include <cmath>
#include <cstring>

#include "util/fast_atan2.hpp"
#include "magcal/tracker.hpp"

namespace magcal {

namespace {

constexpr int kN = 5;  // cx, cy, vx, vy, r
constexpr std::size_t kGateRun = 32;  // consecutive gated samples that mean a real jump

}  // namespace

void RollTracker::watch_innovation(double z) {
  const double alpha = std::max(1.0 / kInnovationMemory, 1.0 / double(innovations_ + 1));
  innov_sq_ = (1 - alpha) * innov_sq_ + alpha * z * z;
  if (innovations_ > 0) innov_lag_ = (1 - alpha) * innov_lag_ + alpha * z * innov_prev_;
  innov_prev_ = z;
  if (++innovations_ < kMinInnovations || !(innov_sq_ > 0)) return;
  const double rho = innov_lag_ / innov_sq_;
  if (rho > kMaxInnovationCorrelation) correlated_ = true;
  else if (rho < kWhiteInnovationCorrelation) correlated_ = false;
}

bool RollTracker::residuals_correlated() const {
  if (!correlated_ || !started_ || !(r_var_ > kMinCorrelatedOfRadius * kMinCorrelatedOfRadius * x_[4] * x_[4]))
    return false;
  const double moved2 = x_[0] * x_[0] + x_[1] * x_[1];
  return moved2 < kShapePull * kShapePull * r_var_;
}

double RollTracker::kalman_angle(const Vec2& h) { return detail::fast_atan2(h.y() - x_[1], h.x() - x_[0]); }

double RollTracker::push_kalman(const Vec2& h) {
  if (!started_) {
    const double r0 = h.norm();
    if (!(r0 > 0)) {
      const double roll = detail::fast_atan2(h.y(), h.x()) * 180.0 / M_PI;
      if (opt_.smooth_lag_deg > 0) record(h, kGated, 0, nullptr, roll);
      return roll;
    }
    started_ = true;
    for (auto& row : P_)
      for (double& v : row) v = 0;
    x_[0] = x_[1] = x_[2] = x_[3] = 0;  // the calibration's centre, no drift yet
    x_[4] = r0;
    const double pos = 0.05 * r0, rate = 2 * opt_.drift_per_turn * r0;
    P_[0][0] = P_[1][1] = pos * pos;
    P_[2][2] = P_[3][3] = rate * rate;
    P_[4][4] = pos * pos;
    r_var_ = opt_.noise > 0 ? opt_.noise * opt_.noise : (0.002 * r0) * (0.002 * r0);
    last_angle_ = kalman_angle(h);
    have_last_ = true;
    ++count_;
    if (opt_.smooth_lag_deg > 0) record(h, kUsed, -1, &P_[0][0], last_angle_ * 180.0 / M_PI);  // dt -1: the start
    return last_angle_ * 180.0 / M_PI;
  }
  // Predict over the roll swept since the last used sample. A sample the
  // gate rejects leaves no trace: a spike's apparent sweep would otherwise
  // count as time and loosen the filter twice (there and back).
  double x0[kN], P0[kN][kN];
  std::memcpy(x0, x_, sizeof x0);
  std::memcpy(P0, P_, sizeof P0);
  const double d = detail::angle_step(last_angle_, kalman_angle(h));
  // Time is the net roll, released once it stands out of the angle's
  // noise: a carrier standing still jitters by about sigma / r a sample,
  // which counted as roll would loosen the filter turn after turn while
  // every sample pins the centre from one side. A steady roll releases it
  // at every sample, as before.
  const double pending_before = pending_sweep_;
  pending_sweep_ += d;
  const double jitter = 3 * std::sqrt(r_var_) / x_[4];
  const double dt = std::abs(pending_sweep_) > jitter ? std::abs(pending_sweep_) / (2 * M_PI) : 0.0;
  if (dt > 0) {
    x_[0] += x_[2] * dt;
    x_[1] += x_[3] * dt;
    // P = F P F^T with F = I + dt (e_0 e_2^T + e_1 e_3^T): rows first, then columns.
    for (int a = 0; a < 2; ++a)
      for (int k = 0; k < kN; ++k) P_[a][k] += dt * P_[a + 2][k];
    for (int a = 0; a < 2; ++a)
      for (int k = 0; k < kN; ++k) P_[k][a] += dt * P_[k][a + 2];
    const double dr = opt_.drift_per_turn * x_[4];
    const double q = 2 * dr * dr;  // the rate's variance per turn (the drift per turn changes by that much)
    for (int a = 0; a < 2; ++a) {
      P_[a][a] += q * dt * dt * dt / 3;
      P_[a][a + 2] += q * dt * dt / 2;
      P_[a + 2][a] += q * dt * dt / 2;
      P_[a + 2][a + 2] += q * dt;
    }
    // The radius changes only with the carrier's heading: a tenth of the
    // centre's drift (a faster radius makes the filter trade centre for
    // radius on every partial turn; measured with `magcal evaluate`).
    P_[4][4] += 0.01 * dr * dr * dt;
  }
  double P_pred[kN][kN];
  if (opt_.smooth_lag_deg > 0) std::memcpy(P_pred, P_, sizeof P_pred);
  // Update with the radial residual.
  const double ex = h.x() - x_[0], ey = h.y() - x_[1];
  // sqrt, not hypot: an IEEE operation, so native and wasm agree bit for bit
  // (libm hypots differ); the squares cannot overflow within max_abs_calibrated.
  const double rho = std::sqrt(ex * ex + ey * ey);
  bool used = false;
  if (rho > 1e-9 * x_[4]) {
    const double H[kN] = {-ex / rho, -ey / rho, 0, 0, -1};
    const double y = x_[4] - rho;  // innovation: 0 - h(x), with h(x) = |h - c| - r
    double PH[kN];
    double hph = 0;
    for (int a = 0; a < kN; ++a) {
      PH[a] = 0;
      for (int k = 0; k < kN; ++k) PH[a] += P_[a][k] * H[k];
      hph += H[a] * PH[a];
    }
    const double S = hph + r_var_;
    if (!(y * y > opt_.gate_sigma * opt_.gate_sigma * S)) {
      used = true;
      gated_ = 0;
      watch_innovation(y / std::sqrt(S));
      for (int a = 0; a < kN; ++a) x_[a] += PH[a] / S * y;
      for (int a = 0; a < kN; ++a)
        for (int k = 0; k < kN; ++k) P_[a][k] -= PH[a] * PH[k] / S;
      for (int a = 0; a < kN; ++a)
        for (int k = a + 1; k < kN; ++k) P_[a][k] = P_[k][a] = 0.5 * (P_[a][k] + P_[k][a]);
      if (opt_.noise <= 0) {
        // The innovation's variance is hph + r: its excess over hph estimates r
        // (an exponential average over about 256 samples, faster at the start).
        const double alpha = std::max(1.0 / 256.0, 1.0 / double(refits_ + 2));
        const double floor = 1e-12 * x_[4] * x_[4];
        r_var_ = std::max(floor, (1 - alpha) * r_var_ + alpha * std::max(y * y - hph, 0.0));
      }
      ++refits_;
    }
  }
  ++count_;
  if (used && dt > 0) pending_sweep_ = 0;
  if (!used) {
    pending_sweep_ = pending_before;
    std::memcpy(x_, x0, sizeof x0);
    std::memcpy(P_, P0, sizeof P0);
    // A spike, or the centre really jumped: after a long run, reopen the
    // centre's and the radius's uncertainty so that the filter follows.
    if (++gated_ >= kGateRun) {
      const double pos = 0.05 * x_[4];
      P_[0][0] += pos * pos, P_[1][1] += pos * pos, P_[4][4] += pos * pos;
      gated_ = 0;
    }
    const double roll = kalman_angle(h) * 180.0 / M_PI;
    if (opt_.smooth_lag_deg > 0) record(h, kGated, 0, nullptr, roll);
    return roll;
  }
  total_sweep_ += d;
  offset_ = Vec2(x_[0], x_[1]);
  last_angle_ = kalman_angle(h);
  if (opt_.smooth_lag_deg > 0) {
    abs_sweep_ += std::abs(d);
    since_pass_ += std::abs(d);
    record(h, kUsed, dt, &P_pred[0][0], last_angle_ * 180.0 / M_PI);
    if (since_pass_ >= 0.5 * opt_.smooth_lag_deg * M_PI / 180.0) smooth_pass(0);
  }
  return last_angle_ * 180.0 / M_PI;
}

}  // namespace magcal
