#include "magcal/coverage.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "util/fast_atan2.hpp"
#include "util/simd_clones.hpp"
#include "util/turn_counter.hpp"
#include "magcal/compensation.hpp"

namespace magcal {
namespace {

constexpr int kBins = 720;  // 0.5 degree

// Phase around the ellipse: the angle in the frame where it is a circle,
// atan2 of W (p - c) (detail::fast_atan2: within 1e-11 rad, no libm call).
struct Phaser {
  double w00, w01, w10, w11, cx, cy;
  explicit Phaser(const Ellipse& e) {
    const Mat2 W = compensation_matrix(e.Q, 1.0, KForm::symmetric);
    w00 = W(0, 0), w01 = W(0, 1), w10 = W(1, 0), w11 = W(1, 1);
    cx = e.centre.x(), cy = e.centre.y();
  }
};

// The phases of n samples into `out`, in scalars with the same operations
// in the same order as Eigen's W * ((p + shift) - c); without a shift the
// addition is left out (it would turn a -0 into +0). A straight loop of
// selects (fast_atan2), so the compiler vectorises it: this file is built
// without trapping math, like apply.cpp.
template <bool SHIFTED>
inline __attribute__((always_inline)) void phase_loop(const Phaser& ph, const double* xy, std::size_t n, double sx,
                                                      double sy, double* out) {
  for (std::size_t i = 0; i < n; ++i) {
    const double px = SHIFTED ? xy[2 * i] + sx : xy[2 * i], py = SHIFTED ? xy[2 * i + 1] + sy : xy[2 * i + 1];
    const double dx = px - ph.cx, dy = py - ph.cy;
    out[i] = detail::fast_atan2(ph.w10 * dx + ph.w11 * dy, ph.w00 * dx + ph.w01 * dy);
  }
}

MAGCAL_SIMD_CLONES void phase_block(const Phaser& ph, const double* xy, std::size_t n, const Vec2* shift, double* out) {
  if (shift) phase_loop<true>(ph, xy, n, shift->x(), shift->y(), out);
  else phase_loop<false>(ph, xy, n, 0, 0, out);
}

// Calls visit(i, phase) for every used sample with a finite phase, in
// order, the phases computed a block at a time.
template <typename Visit>
void for_each_phase(const PointSpan& p, const Ellipse& e, const Vec2* shift, Visit visit) {
  constexpr std::size_t kBlock = 512;
  const Phaser ph(e);
  double a[kBlock];
  for (std::size_t from = 0; from < p.count; from += kBlock) {
    const std::size_t n = std::min(kBlock, p.count - from);
    phase_block(ph, p.xy + 2 * from, n, shift, a);
    for (std::size_t k = 0; k < n; ++k)
      if (p.used(from + k) && std::isfinite(a[k])) visit(from + k, a[k]);
  }
}

}  // namespace

Coverage measure_coverage(const PointSpan& p, const Ellipse& e, const Vec2& shift) {
  Coverage cov;
  bool bins[kBins] = {};
  double prev = 0, swept = 0;
  bool first = true;
  std::size_t any = 0;
  for_each_phase(p, e, &shift, [&](std::size_t, double a) {
    double deg = a * 180.0 / M_PI;
    if (deg < 0) deg += 360;
    int b = static_cast<int>(deg * kBins / 360.0);
    if (b >= kBins) b = kBins - 1;
    bins[b] = true;
    ++any;
    if (!first) {
      double d = a - prev;
      if (d > M_PI) d -= 2 * M_PI;
      if (d < -M_PI) d += 2 * M_PI;
      swept += d;
    }
    prev = a, first = false;
  });
  if (any == 0) return cov;
  // Longest circular run of empty bins.
  int best = 0, best_start = 0, run = 0, run_start = 0;
  for (int k = 0; k < 2 * kBins; ++k) {
    if (!bins[k % kBins]) {
      if (run == 0) run_start = k;
      if (++run > best) best = std::min(run, kBins), best_start = run_start % kBins;
    } else {
      run = 0;
    }
  }
  cov.largest_gap_deg = best * 360.0 / kBins;
  cov.gap_start_deg = best_start * 360.0 / kBins;
  cov.covered_deg = 360.0 - cov.largest_gap_deg;
  cov.swept_deg = swept * 180.0 / M_PI;
  const double step_deg = any > 1 ? std::abs(cov.swept_deg) / static_cast<double>(any - 1) : 0;
  cov.turns = static_cast<std::size_t>(std::floor((std::abs(cov.swept_deg) + turn_closure_deg(step_deg)) / 360.0));
  return cov;
}

double turn_closure_deg(double step_deg) noexcept {
  const double by_step = 1.5 * step_deg;
  return by_step > 10.0 ? std::min(by_step, 90.0) : 10.0;  // a step of a quarter turn closes nothing
}

Result<Ellipse> circle_fit(const PointSpan& p) {
  Vec2 mean = Vec2::Zero();
  double n = 0;
  for (std::size_t i = 0; i < p.count; ++i)
    if (p.used(i)) mean += p.at(i), n += 1;
  if (n < 3) return Result<Ellipse>::failure(Status::too_few_samples, "a circle needs at least 3 samples");
  mean /= n;
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d r = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < p.count; ++i) {
    if (!p.used(i)) continue;
    const Vec2 q = p.at(i) - mean;
    const Eigen::Vector3d row(q.x(), q.y(), 1);
    A += row * row.transpose();
    r -= row * q.squaredNorm();
  }
  Eigen::LDLT<Eigen::Matrix3d> l(A);
  if (l.info() != Eigen::Success || !(l.rcond() > 1e-13))
    return Result<Ellipse>::failure(Status::degenerate, "the samples are collinear or equal");
  const Eigen::Vector3d s = l.solve(r);
  const Vec2 c(-s(0) / 2, -s(1) / 2);
  const double rad2 = c.squaredNorm() - s(2);
  if (!(rad2 > 0) || !std::isfinite(rad2)) return Result<Ellipse>::failure(Status::degenerate, "no circle fits");
  return Result<Ellipse>::success(make_ellipse(mean + c, std::sqrt(rad2), std::sqrt(rad2), 0));
}

std::vector<std::size_t> turn_starts(const PointSpan& p, const Ellipse& e) {
  std::vector<std::size_t> starts;
  TurnCounter turns;
  for_each_phase(p, e, nullptr, [&](std::size_t i, double a) {
    if (turns.start(a)) starts.push_back(i);
  });
  return starts;
}

}  // namespace magcal
