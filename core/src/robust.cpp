#include <algorithm>
#include <cmath>

#include "internal.hpp"
#include "magcal/ellipse_fit.hpp"
#include "magcal/moments.hpp"

namespace magcal::detail {

std::size_t mark_saturated(const PointSpan& p, double low, double high, std::vector<std::uint8_t>& mask) {
  std::size_t marked = 0;
  if (low < high) {
    for (std::size_t i = 0; i < p.count; ++i) {
      const double x = p.xy[2 * i], y = p.xy[2 * i + 1];
      if (x <= low || x >= high || y <= low || y >= high) marked += mask[i] == 0, mask[i] = 1;
    }
    return marked;
  }
  // A clipped channel shows as a plateau: many samples at exactly its
  // extreme, with runs of consecutive ones (the signal stays past the rail).
  // Noise alone repeats an extreme value a few times, rarely in a row.
  const std::size_t min_total = std::max<std::size_t>(5, p.count / 100);
  for (int axis = 0; axis < 2; ++axis) {
    double lo = INFINITY, hi = -INFINITY;
    for (std::size_t i = 0; i < p.count; ++i) lo = std::min(lo, p.xy[2 * i + axis]), hi = std::max(hi, p.xy[2 * i + axis]);
    std::size_t nlo = 0, nhi = 0, run_lo = 0, run_hi = 0, best_lo = 0, best_hi = 0;
    for (std::size_t i = 0; i < p.count; ++i) {
      const double v = p.xy[2 * i + axis];
      nlo += v == lo, nhi += v == hi;
      run_lo = v == lo ? run_lo + 1 : 0, run_hi = v == hi ? run_hi + 1 : 0;
      best_lo = std::max(best_lo, run_lo), best_hi = std::max(best_hi, run_hi);
    }
    if (best_lo < 3) nlo = 0;
    if (best_hi < 3) nhi = 0;
    const std::size_t min_run = min_total;
    for (std::size_t i = 0; i < p.count; ++i) {
      const double v = p.xy[2 * i + axis];
      if ((v == lo && nlo >= min_run) || (v == hi && nhi >= min_run)) marked += mask[i] == 0, mask[i] = 1;
    }
  }
  return marked;
}

namespace {

// One rejection round's fit: moments and solve, without fit_ellipse's
// residual pass (only the final fit's residuals are reported).
Result<EllipseFit> round_fit(const PointSpan& p, FitMethod method) {
  Moments m;
  m.add(p);
  if (!m.finite()) {
    Error e = check_finite(p);
    if (e.status != Status::ok) return Result<EllipseFit>::failure(e);
  }
  return fit_ellipse_moments(m, method);
}

}  // namespace

Result<EllipseFit> robust_fit(const PointSpan& p0, std::vector<std::uint8_t>& mask, FitMethod method, double sigma_k,
                              int max_iterations, std::size_t* rejected) {
  PointSpan p = p0;
  p.excluded = mask.data();
  std::vector<std::uint8_t> base = mask;  // samples excluded for other reasons stay excluded
  std::vector<double> d, dist(p.count);
  d.reserve(p.count);
  // Rejection rounds use a moment fit (one pass each); the geometric fit, if
  // asked for, refines once on the final inliers.
  const FitMethod round_method = method == FitMethod::geometric ? FitMethod::taubin : method;
  Result<EllipseFit> fit = fit_ellipse(p, round_method, Vec2::Zero(), max_iterations);
  if (!fit.ok() && round_method != method) fit = fit_ellipse(p, method, Vec2::Zero(), max_iterations);
  bool have_residuals = true;
  if (rejected) *rejected = 0;
  for (int round = 0; round < 5 && fit.ok(); ++round) {
    // Distances of every candidate sample, including ones rejected earlier, so
    // that a sample wrongly rejected by a bad first fit comes back. One
    // Sampson distance per sample and round: the median needs the current
    // inliers' ones, the new mask all of them.
    d.clear();
    for (std::size_t i = 0; i < p.count; ++i) {
      if (base[i]) continue;
      dist[i] = std::abs(sampson_distance(fit.value.ellipse, p.at(i)));
      if (!mask[i]) d.push_back(dist[i]);
    }
    if (d.size() < 5) break;
    auto mid = d.begin() + d.size() / 2;
    std::nth_element(d.begin(), mid, d.end());
    const double mad = *mid;
    // 1.4826 * MAD of |d| estimates sigma for Gaussian noise; the floor keeps
    // exact data from rejecting rounding noise.
    const double sigma = std::max(1.4826 * mad, 1e-9 * fit.value.ellipse.mean_radius());
    const double limit = sigma_k * sigma;
    bool changed = false;
    std::size_t count = 0;
    for (std::size_t i = 0; i < p.count; ++i) {
      if (base[i]) continue;
      const bool out = dist[i] > limit;
      if (out != (mask[i] != 0)) changed = true;
      mask[i] = out ? 1 : 0;
      count += out;
    }
    if (rejected) *rejected = count;
    if (!changed) break;
    fit = round_fit(p, round_method);
    have_residuals = false;
  }
  if (fit.ok() && round_method != method) {
    auto g = refine_geometric(p, fit.value.ellipse, Vec2::Zero(), max_iterations);
    if (g.ok()) {
      ellipse_residuals(p, g.value.ellipse, Vec2::Zero(), &g.value.rms_algebraic, &g.value.rms_geometric);
      fit = g;
      have_residuals = true;
    }
  }
  if (fit.ok() && !have_residuals)
    ellipse_residuals(p, fit.value.ellipse, Vec2::Zero(), &fit.value.rms_algebraic, &fit.value.rms_geometric);
  return fit;
}

}  // namespace magcal::detail
