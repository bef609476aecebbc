#include <algorithm>
#include <cmath>

#include "fit/robust.hpp"
#include "fit/subsample.hpp"
#include "magcal/ellipse_fit.hpp"
#include "magcal/moments.hpp"

namespace magcal::detail {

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

// The median of v (reordered).
double median(std::vector<double>& v) {
  auto mid = v.begin() + v.size() / 2;
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

struct Rounds {
  Result<EllipseFit> fit;
  std::vector<std::uint8_t> mask;
  double sigma = 0;  // the last round's robust sigma
  std::size_t rejected = 0;
  bool have_residuals = true;
};

// MAD rejection rounds from a start fit: drop samples beyond sigma_k robust
// sigmas, refit, until nothing changes (at most 5 rounds). `base` holds the
// samples excluded for other reasons; they stay excluded.
Rounds rejection_rounds(const PointSpan& p0, const std::vector<std::uint8_t>& base, std::vector<std::uint8_t> mask,
                        Result<EllipseFit> fit, bool have_residuals, FitMethod method, double sigma_k) {
  Rounds out;
  out.mask = std::move(mask);
  PointSpan p = p0;
  p.excluded = out.mask.data();
  std::vector<double> d, dist(p.count);
  d.reserve(p.count);
  for (int round = 0; round < 5 && fit.ok(); ++round) {
    // Distances of every candidate sample, including ones rejected earlier, so
    // that a sample wrongly rejected by a bad first fit comes back. One
    // Sampson distance per sample and round: the median needs the current
    // inliers' ones, the new mask all of them.
    d.clear();
    for (std::size_t i = 0; i < p.count; ++i) {
      if (base[i]) continue;
      dist[i] = std::abs(sampson_distance(fit.value.ellipse, p.at(i)));
      if (!out.mask[i]) d.push_back(dist[i]);
    }
    if (d.size() < 5) break;
    // 1.4826 * MAD of |d| estimates sigma for Gaussian noise; the floor keeps
    // exact data from rejecting rounding noise.
    out.sigma = std::max(1.4826 * median(d), 1e-9 * fit.value.ellipse.mean_radius());
    const double limit = sigma_k * out.sigma;
    bool changed = false;
    std::size_t count = 0;
    for (std::size_t i = 0; i < p.count; ++i) {
      if (base[i]) continue;
      const bool o = dist[i] > limit;
      if (o != (out.mask[i] != 0)) changed = true;
      out.mask[i] = o ? 1 : 0;
      count += o;
    }
    out.rejected = count;
    if (!changed) break;
    fit = round_fit(p, method);
    have_residuals = false;
  }
  out.fit = fit;
  out.have_residuals = have_residuals;
  return out;
}

// Candidate samples within `limit` of the fit: the consensus that decides
// between starts (one common threshold, so a loose fit gains nothing).
std::size_t consensus(const PointSpan& p, const std::vector<std::uint8_t>& base, const Ellipse& e, double limit) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < p.count; ++i)
    if (!base[i] && std::abs(sampson_distance(e, p.at(i))) <= limit) ++n;
  return n;
}

// A start that gross outliers cannot pull: the samples in a robust annulus
// around the median point, |p - med| within 4 MADs of the median radius.
// Spikes land far outside it; an ellipse of moderate eccentricity fits in it.
std::vector<std::uint8_t> annulus_mask(const PointSpan& p, const std::vector<std::uint8_t>& base) {
  std::vector<double> xs, ys;
  for (std::size_t i = 0; i < p.count; ++i)
    if (!base[i]) xs.push_back(p.xy[2 * i]), ys.push_back(p.xy[2 * i + 1]);
  std::vector<std::uint8_t> m = base;
  if (xs.size() < 5) return m;
  const Vec2 med(median(xs), median(ys));
  std::vector<double> r;
  for (std::size_t i = 0; i < p.count; ++i)
    if (!base[i]) r.push_back((p.at(i) - med).norm());
  std::vector<double> rr = r;
  const double mr = median(rr);
  for (double& v : rr) v = std::abs(v - mr);
  const double mad = median(rr);
  const double limit = 4 * 1.4826 * mad + 1e-9 * mr;
  for (std::size_t i = 0, k = 0; i < p.count; ++i)
    if (!base[i]) m[i] = std::abs(r[k++] - mr) > limit ? 1 : 0;
  return m;
}

// The rejection rounds from a plain fit and, when they look wrong, from a
// robust annulus. Gross outliers can pull the first fit so far that the
// rounds reject good samples and keep the spikes: when the rounds failed or
// rejected more than 5%, start again from the annulus and keep whichever
// result explains more samples within one common threshold.
Rounds robust_rounds(const PointSpan& p0, const std::vector<std::uint8_t>& base, FitMethod round_method,
                     FitMethod method, double sigma_k, int max_iterations) {
  std::size_t candidates = 0;
  for (std::uint8_t b : base) candidates += b == 0;
  PointSpan p = p0;
  p.excluded = base.data();
  Result<EllipseFit> fit = fit_ellipse(p, round_method, Vec2::Zero(), max_iterations);
  if (!fit.ok() && round_method != method) fit = fit_ellipse(p, method, Vec2::Zero(), max_iterations);
  Rounds best = rejection_rounds(p0, base, base, fit, true, round_method, sigma_k);
  if (!best.fit.ok() || best.rejected * 20 > candidates) {
    std::vector<std::uint8_t> am = annulus_mask(p0, base);
    PointSpan pa = p0;
    pa.excluded = am.data();
    Result<EllipseFit> start = round_fit(pa, round_method);
    if (start.ok()) {
      Rounds alt = rejection_rounds(p0, base, am, start, false, round_method, sigma_k);
      if (alt.fit.ok()) {
        bool take = !best.fit.ok();
        if (!take) {
          const double limit = sigma_k * std::min(best.sigma, alt.sigma);
          take = consensus(p0, base, alt.fit.value.ellipse, limit) > consensus(p0, base, best.fit.value.ellipse, limit);
        }
        if (take) best = std::move(alt);
      }
    }
  }
  return best;
}

}  // namespace

Result<EllipseFit> robust_fit(const PointSpan& p0, std::vector<std::uint8_t>& mask, FitMethod method, double sigma_k,
                              int max_iterations, std::size_t* rejected) {
  PointSpan p = p0;
  p.excluded = mask.data();
  const std::vector<std::uint8_t> base = mask;  // samples excluded for other reasons stay excluded
  std::size_t candidates = 0;
  for (std::uint8_t b : base) candidates += b == 0;
  // Rejection rounds use a moment fit (one pass each); the geometric fit, if
  // asked for, refines once on the final inliers.
  const FitMethod round_method = method == FitMethod::geometric ? FitMethod::taubin : method;
  constexpr std::size_t kCoarse = 16384;
  Rounds best;
  if (candidates > 2 * kCoarse) {
    // Long captures: the rounds run on every k-th candidate (the same share
    // of outliers, the same noise), then one pass over all samples applies
    // the limit found there, and one refit follows: the rounds then cost the
    // same on any length of capture, and the subsample still pins the limit.
    const std::vector<double> sub = strided_used(p, candidates, kCoarse);  // p.excluded is base here
    const std::vector<std::uint8_t> sub_base(sub.size() / 2, 0);
    const Rounds coarse =
        robust_rounds(PointSpan{sub.data(), sub.size() / 2, nullptr}, sub_base, round_method, method, sigma_k,
                      max_iterations);
    best.mask = base;
    best.fit = coarse.fit;
    best.have_residuals = false;
    if (coarse.fit.ok()) {
      if (coarse.sigma > 0) {
        const double limit = sigma_k * coarse.sigma;
        for (std::size_t i = 0; i < p0.count; ++i) {
          if (base[i]) continue;
          const bool o = std::abs(sampson_distance(coarse.fit.value.ellipse, p0.at(i))) > limit;
          best.mask[i] = o ? 1 : 0;
          best.rejected += o;
        }
      }
      PointSpan pm = p0;
      pm.excluded = best.mask.data();
      best.fit = round_fit(pm, round_method);
    }
  } else {
    best = robust_rounds(p0, base, round_method, method, sigma_k, max_iterations);
  }
  mask = best.mask;
  p.excluded = mask.data();
  Result<EllipseFit> fit = best.fit;
  bool have_residuals = best.have_residuals;
  if (rejected) *rejected = fit.ok() ? best.rejected : 0;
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
