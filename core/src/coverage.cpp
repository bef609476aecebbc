#include "magcal/coverage.hpp"

#include <Eigen/Dense>
#include <cmath>

#include "magcal/compensation.hpp"

namespace magcal {
namespace {

constexpr int kBins = 720;  // 0.5 degree

// Phase around the ellipse: the angle in the frame where it is a circle.
struct Phaser {
  Mat2 W;
  Vec2 c;
  explicit Phaser(const Ellipse& e) : W(compensation_matrix(e.Q, 1.0, KForm::symmetric)), c(e.centre) {}
  double operator()(const Vec2& p) const {
    const Vec2 h = W * (p - c);
    return std::atan2(h.y(), h.x());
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
