#include "magcal/coverage.hpp"

#include <Eigen/Dense>
#include <cmath>

#include "fast_atan2.hpp"
#include "magcal/compensation.hpp"

namespace magcal {
namespace {

constexpr int kBins = 720;  // 0.5 degree

// Phase around the ellipse: the angle in the frame where it is a circle
// (detail::fast_atan2: within 1e-11 rad, a pass over every sample without
// a libm call per sample).
struct Phaser {
  Mat2 W;
  Vec2 c;
  explicit Phaser(const Ellipse& e) : W(compensation_matrix(e.Q, 1.0, KForm::symmetric)), c(e.centre) {}
  double operator()(const Vec2& p) const {
    const Vec2 h = W * (p - c);
    return detail::fast_atan2(h.y(), h.x());
  }
};

}  // namespace

Coverage measure_coverage(const PointSpan& p, const Ellipse& e, const Vec2& shift) {
  Coverage cov;
  const Phaser phase(e);
  bool bins[kBins] = {};
  double prev = 0, swept = 0;
  bool first = true;
  std::size_t any = 0;
  for (std::size_t i = 0; i < p.count; ++i) {
    if (!p.used(i)) continue;
    const double a = phase(p.at(i) + shift);
    if (!std::isfinite(a)) continue;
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
  }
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
  // A turn that closes to within 10 degrees counts: a hand-held or braked
  // carrier rarely stops exactly where it started.
  cov.turns = static_cast<std::size_t>(std::floor((std::abs(cov.swept_deg) + 10.0) / 360.0));
  return cov;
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
  const Phaser phase(e);
  double prev = 0, swept = 0;
  bool first = true;
  for (std::size_t i = 0; i < p.count; ++i) {
    if (!p.used(i)) continue;
    const double a = phase(p.at(i));
    if (!std::isfinite(a)) continue;
    if (first) {
      starts.push_back(i);
      first = false;
    } else {
      double d = a - prev;
      if (d > M_PI) d -= 2 * M_PI;
      if (d < -M_PI) d += 2 * M_PI;
      swept += d;
      if (std::abs(swept) >= 2 * M_PI) {
        starts.push_back(i);
        swept -= std::copysign(2 * M_PI, swept);
      }
    }
    prev = a;
  }
  return starts;
}

}  // namespace magcal
