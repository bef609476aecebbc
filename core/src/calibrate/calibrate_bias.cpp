// Stage 4 of calibrate(): b's model. The centres' azimuth-offset model, what
// they say about b's two estimators (prediction.cpp), the choice between
// the model's b and the mean, and where the calibrated centres then land.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "calibrate/calibrate_stages.hpp"
#include "util/parallel.hpp"

namespace magcal::detail {

namespace {

// Each complete turn of a set fitted on its own, when the set holds >= 2.
TurnStatistics turn_statistics(const PointSpan& p, const Ellipse& e, FitMethod fit, int iters) {
  TurnStatistics ts;
  const auto starts = turn_starts(p, e);
  if (starts.size() < 3) return ts;  // fewer than two complete turns
  std::vector<Vec2> c;
  double ss = 0;
  std::size_t used = 0;
  for (std::size_t k = 0; k + 1 < starts.size(); ++k) {
    PointSpan t{p.xy + 2 * starts[k], starts[k + 1] - starts[k], p.excluded ? p.excluded + starts[k] : nullptr};
    auto f = fit_ellipse(t, fit == FitMethod::geometric ? FitMethod::taubin : fit, Vec2::Zero(), iters);
    if (!f.ok()) continue;
    c.push_back(f.value.ellipse.centre);
    const double geo = f.value.rms_geometric;
    // Five parameters fitted per turn: the residual's degrees of freedom.
    if (f.value.used > 5 && std::isfinite(geo))
      ss += geo * geo * double(f.value.used) * double(f.value.used) / double(f.value.used - 5), used += f.value.used;
  }
  if (c.size() < 2) return ts;
  Vec2 m = Vec2::Zero();
  for (auto& x : c) m += x;
  m /= double(c.size());
  double s = 0;
  for (auto& x : c) s += (x - m).squaredNorm();
  ts.spread = std::sqrt(s / double(c.size()));
  if (used > 0) ts.residual_ms = ss / double(used), ts.samples = used;
  return ts;
}

// (1.4826 median |d|)^2 of the used samples' Sampson distances d, about
// the centre moving by `drift` over the set (AzimuthReport::centre_drift).
double robust_residual_ms(const PointSpan& p, const Ellipse& e, const Vec2& shift, const Vec2& drift) {
  std::vector<double> d;
  d.reserve(p.count);
  for (std::size_t i = 0; i < p.count; ++i)
    if (p.used(i)) d.push_back(std::abs(sampson_distance(e, p.at(i) + shift - set_time(i, p.count) * drift)));
  if (d.size() < 6) return 0;
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
  const double s = 1.4826 * d[d.size() / 2];
  return std::isfinite(s) ? s * s : 0;
}

// The lag-1 autocorrelation of the used samples' signed Sampson distances
// about the same ellipse, in sample order, clamped to [0, 0.99].
double residual_correlation(const PointSpan& p, const Ellipse& e, const Vec2& shift, const Vec2& drift) {
  double lagged = 0, square = 0, previous = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t i = 0; i < p.count; ++i) {
    if (!p.used(i)) continue;
    const double d = sampson_distance(e, p.at(i) + shift - set_time(i, p.count) * drift);
    if (!std::isfinite(d)) continue;
    if (std::isfinite(previous)) lagged += d * previous;
    square += d * d, previous = d;
  }
  return square > 0 ? std::clamp(lagged / square, 0.0, 0.99) : 0.0;
}

double cross(const Vec2& o, const Vec2& a, const Vec2& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// The largest distance between two of the points: on their convex hull
// (monotone chain), between antipodal vertices (rotating calipers), so
// O(n log n) for any number of sets. The distance of the winning pair is
// the same expression as a scan over all pairs gives.
double max_pairwise(std::vector<Vec2> v) {
  if (v.size() < 2) return 0;
  std::sort(v.begin(), v.end(), [](const Vec2& a, const Vec2& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  std::vector<Vec2> h(2 * v.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], v[i]) <= 0) --k;
    h[k++] = v[i];
  }
  for (std::size_t i = v.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 2], h[k - 1], v[i]) <= 0) --k;
    h[k++] = v[i];
  }
  h.resize(k > 1 ? k - 1 : k);
  const std::size_t m = h.size();
  if (m == 1) return (v.front() - v.back()).norm();
  if (m == 2) return (h[0] - h[1]).norm();
  double best = 0;
  for (std::size_t i = 0, j = 1; i < m; ++i) {
    const std::size_t ni = (i + 1) % m;
    while (cross(h[i], h[ni], h[(j + 1) % m]) > cross(h[i], h[ni], h[j])) j = (j + 1) % m;
    best = std::max({best, (h[i] - h[j]).norm(), (h[ni] - h[j]).norm()});
  }
  return best;
}

// Each centre's covariance (shape shared, as the joint fit has it): a
// 120-degree arc pins its centre far less than a full turn, and the offset
// model weighs the centres by that (generalised least squares).
void centre_uncertainties(const CalibrationOptions& o, const CalibrationReport& rep, CalibrationWork& w) {
  const std::size_t n = rep.azimuths.size();
  w.unc.resize(n);
  for_each_index(n, total_samples(w), [&](std::size_t i) {
    w.unc[i] = ellipse_uncertainty(w.spans[i], rep.azimuths[i].ellipse, sample_shift(o, rep.azimuths[i]));
  });
}

// The model's b replaces the mean where it is asked for, or, for automatic,
// where its expected error is lower: with azimuths bunched on one side and
// drift, extrapolating b + m cos psi + n sin psi to the far side amplifies
// the drift by more than the mean's coupling bias.
Result<bool> use_harmonic_b(const CalibrationOptions& o, const CalibrationReport& rep, const BiasStatistics& s) {
  if (o.bias == BiasModel::harmonic) {
    if (!rep.azimuth_offset.valid)
      return Result<bool>::failure(Status::invalid_argument,
                                   "option bias=harmonic needs at least 3 distinct azimuths spread around the circle");
    return Result<bool>::success(true);
  }
  return Result<bool>::success(o.bias == BiasModel::automatic && rep.azimuth_offset.valid && harmonic_b_is_better(s));
}

// The model as the report's azimuth offset, where the azimuths are spread
// enough for it to stand for b and the heading.
AzimuthOffset azimuth_offset(const HarmonicFit& h) {
  AzimuthOffset o;
  if (!h.fitted || !h.spread) return o;
  o.valid = true;
  o.b = h.b, o.m = h.m, o.n = h.n;
  o.weighted = h.weighted;
  return o;
}

}  // namespace

Error choose_bias(const CalibrationOptions& o, CalibrationReport& rep, CalibrationWork& w) {
  const std::size_t n = rep.azimuths.size();
  std::vector<double> az(n);
  // The offset model uses the untranslated centres: translation (steps 24-25)
  // erases exactly the per-azimuth information the model needs.
  for (std::size_t i = 0; i < n; ++i) az[i] = rep.azimuths[i].azimuth_deg;
  const std::vector<Vec2>& bs = w.raw_centres;
  centre_uncertainties(o, rep, w);
  std::vector<Mat2> cov(n);
  for (std::size_t i = 0; i < n; ++i) cov[i] = w.unc[i].centre_cov_shared_shape;
  // Unknown azimuths (labels, turns) leave only the mean, which needs no angle.
  std::size_t unknown = n;
  for (std::size_t i = 0; i < n && unknown == n; ++i)
    if (std::isnan(az[i])) unknown = i;
  if (o.bias == BiasModel::harmonic && unknown < n)
    return {Status::invalid_argument, "option bias=harmonic needs the azimuth angles; " +
                                          set_label(unknown, az[unknown], rep.azimuths[unknown].label) +
                                          " has none (use bias mean or automatic)"};
  std::vector<double> spreads(n), radius2(n);
  w.turns.resize(n);
  for_each_index(n, total_samples(w), [&](std::size_t i) {
    w.turns[i] = turn_statistics(w.spans[i], w.first[i].ellipse, o.fit, o.max_iterations);
    w.turns[i].robust_ms = robust_residual_ms(w.spans[i], rep.azimuths[i].ellipse, sample_shift(o, rep.azimuths[i]),
                                             rep.azimuths[i].centre_drift);
    w.turns[i].correlation = residual_correlation(w.spans[i], rep.azimuths[i].ellipse, sample_shift(o, rep.azimuths[i]),
                                                  rep.azimuths[i].centre_drift);
    spreads[i] = rep.azimuths[i].turn_centre_spread = w.turns[i].spread;
    // The calibrated radius of this azimuth (the same as output_radius's terms).
    radius2[i] = (rep.K * rep.azimuths[i].ellipse.Q.inverse() * rep.K.transpose()).trace() / 2;
  });
  // One fit of the harmonic model: the azimuth offset the report carries
  // and the covariance that decides whether its b is used.
  const double turn_var = turn_variance(spreads);
  const HarmonicFit h = fit_harmonic_centres(az, bs, cov, turn_var);
  rep.azimuth_offset = azimuth_offset(h);
  // What the centres say about b's two estimators (their noise, the scatter
  // between azimuths that drift adds, the coupling the mean keeps).
  w.bias = bias_statistics(az, bs, cov, turn_var, h, radius2);
  const Result<bool> use_model = use_harmonic_b(o, rep, w.bias);
  if (!use_model.ok()) return use_model.error;
  if (use_model.value) {
    // The model's b is fitted to the same centres the mean would use; it
    // differs from the mean only where the azimuths are unevenly spread.
    Vec2 shift = Vec2::Zero();
    for (std::size_t i = 0; i < n; ++i) shift += bs[i] - rep.azimuths[i].b;
    rep.b = rep.azimuth_offset.b - shift / double(n);
    rep.azimuth_offset.used_for_b = true;
  }
  return {};
}

void calibrated_centres(CalibrationReport& rep, const CalibrationWork& w) {
  const std::size_t n = rep.azimuths.size();
  double rsum = 0;
  std::vector<Vec2> cal_raw(n), cal_tr(n);
  for (std::size_t i = 0; i < n; ++i) {
    cal_raw[i] = rep.K * (w.raw_centres[i] - rep.b);
    cal_tr[i] = rep.K * (w.translated_centres[i] - rep.b);
    rsum += (rep.K * rep.azimuths[i].ellipse.Q.inverse() * rep.K.transpose()).trace() / 2;
  }
  rep.centre_spread_raw = max_pairwise(cal_raw);
  rep.centre_spread_translated = max_pairwise(cal_tr);
  rep.output_radius = std::sqrt(std::max(rsum / double(n), 0.0));
  // The roll error the offset model's coupling term causes at each azimuth.
  if (rep.azimuth_offset.valid) {
    for (std::size_t i = 0; i < n; ++i) {
      const double psi = rep.azimuths[i].azimuth_deg * M_PI / 180.0;
      const Vec2 off = rep.K * (rep.azimuth_offset.m * std::cos(psi) + rep.azimuth_offset.n * std::sin(psi));
      const double ratio = rep.output_radius > 0 ? std::min(1.0, off.norm() / rep.output_radius) : 0;
      rep.azimuth_offset.roll_error_deg.push_back(std::asin(ratio) * 180.0 / M_PI);
    }
  }
}

}  // namespace magcal::detail
