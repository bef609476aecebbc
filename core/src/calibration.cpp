// The multi-azimuth calibration (docs/method.md) and its report.
#include "magcal/calibration.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>

#include "magcal/limits.hpp"

#include "internal.hpp"

namespace magcal {

using detail::set_label;

namespace {

// Every input checked where it enters: the number of sets, each azimuth
// (its conversion to radians and its harmonics must stay exact) and each
// coordinate (squares and moment sums must stay finite).
Error check_inputs(const std::vector<AzimuthInput>& sets) {
  if (sets.empty()) return {Status::too_few_samples, "no data sets: calibration needs at least one azimuth"};
  if (sets.size() > limits::max_sets)
    return {Status::limit_exceeded, std::to_string(sets.size()) + " sets: more than the cap of " +
                                        std::to_string(limits::max_sets) + " azimuths in one calibration"};
  for (std::size_t i = 0; i < sets.size(); ++i) {
    const AzimuthInput& in = sets[i];
    const std::string who = set_label(i, std::isfinite(in.azimuth_deg) ? in.azimuth_deg : NAN, in.label);
    if (std::isinf(in.azimuth_deg)) return {Status::non_finite, "set " + std::to_string(i) + ": the azimuth is infinite"};
    if (in.label.size() > limits::max_label_length)
      return {Status::invalid_argument, "set " + std::to_string(i) + ": label longer than " +
                                            std::to_string(limits::max_label_length) + " bytes"};
    if (std::abs(in.azimuth_deg) > limits::max_abs_angle_deg) {
      char b[160];
      std::snprintf(b, sizeof b, "set %zu: azimuth %g deg is beyond the limit +-%g deg", i, in.azimuth_deg,
                    limits::max_abs_angle_deg);
      return {Status::invalid_argument, b};
    }
    if (in.points.count > 0 && in.points.xy == nullptr) return {Status::invalid_argument, who + ": null sample pointer"};
    Error fe = check_finite(in.points);
    if (fe.status != Status::ok) return {fe.status, who + ": " + fe.message};
    for (std::size_t k = 0; k < 2 * in.points.count; ++k)
      if (!(std::abs(in.points.xy[k]) <= limits::max_abs_sample)) {
        char b[160];
        std::snprintf(b, sizeof b, ": sample %zu: %s = %g is beyond the limit +-%g", k / 2, k % 2 ? "y" : "x",
                      in.points.xy[k], limits::max_abs_sample);
        return {Status::invalid_argument, who + b};
      }
  }
  return {};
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


double radius_for(const CalibrationOptions& o, double own) {
  switch (o.radius) {
    case RadiusMode::unit: return 1.0;
    case RadiusMode::reference: return o.reference_radius;
    case RadiusMode::mean: return own;
  }
  return own;
}

// RMS distance of per-turn centres from their mean, when a set holds >= 2 turns.
double turn_spread(const PointSpan& p, const Ellipse& e, FitMethod fit, int iters) {
  const auto starts = turn_starts(p, e);
  if (starts.size() < 3) return 0;  // fewer than two complete turns
  std::vector<Vec2> c;
  for (std::size_t k = 0; k + 1 < starts.size(); ++k) {
    PointSpan t{p.xy + 2 * starts[k], starts[k + 1] - starts[k], p.excluded ? p.excluded + starts[k] : nullptr};
    auto f = fit_ellipse(t, fit == FitMethod::geometric ? FitMethod::taubin : fit, Vec2::Zero(), iters);
    if (f.ok()) c.push_back(f.value.ellipse.centre);
  }
  if (c.size() < 2) return 0;
  Vec2 m = Vec2::Zero();
  for (auto& x : c) m += x;
  m /= double(c.size());
  double s = 0;
  for (auto& x : c) s += (x - m).squaredNorm();
  return std::sqrt(s / double(c.size()));
}

}  // namespace

Result<CalibrationReport> calibrate(const std::vector<AzimuthInput>& sets, const CalibrationOptions& o,
                                    const LineCounts& input) {
  Result<CalibrationReport> r = calibrate(sets, o);
  if (!r.ok()) return r;
  r.value.input_known = true;
  r.value.input = input;
  r.value.quality = detail::grade(r.value);
  return r;
}

Result<CalibrationReport> calibrate(const std::vector<AzimuthInput>& sets, const CalibrationOptions& o) {
  using R = Result<CalibrationReport>;
  Error e = validate(o);
  if (e.status != Status::ok) return R::failure(e);
  e = check_inputs(sets);
  if (e.status != Status::ok) return R::failure(e);
  const std::size_t n = sets.size();
  CalibrationReport rep;
  rep.options = o;
  rep.azimuths.resize(n);
  std::vector<std::vector<std::uint8_t>> masks(n);
  std::vector<PointSpan> spans(n);
  std::vector<EllipseFit> first(n);

  // Steps 21-22: validate and fit each set (robustly when asked).
  for (std::size_t i = 0; i < n; ++i) {
    const AzimuthInput& in = sets[i];
    AzimuthReport& a = rep.azimuths[i];
    const std::string who = set_label(i, in.azimuth_deg, in.label);
    a.azimuth_deg = in.azimuth_deg;
    a.label = in.label;
    a.first_line = in.first_line, a.last_line = in.last_line;
    a.samples = in.points.count;
    masks[i].assign(in.points.count, 0);
    if (in.points.excluded)
      for (std::size_t k = 0; k < in.points.count; ++k) masks[i][k] = in.points.excluded[k] ? 1 : 0;
    if (o.exclude_saturated) {
      std::vector<std::uint8_t> sat(in.points.count, 0);
      detail::mark_saturated(in.points, o.saturation_low, o.saturation_high, sat);
      for (std::size_t k = 0; k < in.points.count; ++k)
        if (sat[k] && !masks[i][k]) masks[i][k] = 1, a.saturated.push_back(static_cast<std::uint32_t>(k));
    }
    spans[i] = PointSpan{in.points.xy, in.points.count, masks[i].data()};
    Result<EllipseFit> f;
    // The joint fit's own refinement is geometric over all sets, so its
    // per-azimuth start need not be.
    const FitMethod per_set = o.method == Method::joint && o.fit == FitMethod::geometric ? FitMethod::taubin : o.fit;
    if (o.reject_outliers) {
      std::vector<std::uint8_t> m = masks[i];
      std::size_t rej = 0;
      f = detail::robust_fit(spans[i], m, per_set, o.outlier_sigma, o.max_iterations, &rej);
      if (f.ok()) {
        for (std::size_t k = 0; k < m.size(); ++k)
          if (m[k] && !masks[i][k]) a.outliers.push_back(static_cast<std::uint32_t>(k));
        masks[i] = m;
        spans[i].excluded = masks[i].data();
      }
    } else {
      f = fit_ellipse(spans[i], per_set, Vec2::Zero(), o.max_iterations);
    }
    if (!f.ok()) {
      // A failed fit of a short arc is reported as what it is: too little of
      // the turn (measured around a circle fit, which any arc has).
      auto c = circle_fit(spans[i]);
      if (c.ok() && f.error.status != Status::non_finite && f.error.status != Status::too_few_samples) {
        const Coverage cov = measure_coverage(spans[i], c.value);
        if (cov.covered_deg < o.min_coverage_deg) {
          char buf[200];
          std::snprintf(buf, sizeof buf, ": covers only %.1f degrees of the turn (minimum %.1f), and %s",
                        cov.covered_deg, o.min_coverage_deg, f.error.message.c_str());
          return R::failure(Status::insufficient_coverage, who + buf);
        }
      }
      return R::failure(f.error.status, who + ": " + f.error.message);
    }
    first[i] = f.value;
    a.used = f.value.used;
    a.raw_centre = f.value.ellipse.centre;
  }

  // Steps 23-24: the optimal centre and each set's translation.
  Vec2 cstar = Vec2::Zero();
  for (auto& a : rep.azimuths) cstar += a.raw_centre;
  cstar /= double(n);
  rep.optimal_centre = cstar;
  for (auto& a : rep.azimuths) a.translation = a.raw_centre - cstar;

  // Steps 25-26 (or the traditional or joint fit): per-azimuth K_i and b_i.
  std::vector<Vec2> translated_centres(n);
  for (std::size_t i = 0; i < n; ++i) {
    AzimuthReport& a = rep.azimuths[i];
    EllipseFit fit = first[i];
    Vec2 shift = Vec2::Zero();
    if (o.method == Method::mse) {
      shift = -a.translation;
      auto f = fit_ellipse(spans[i], o.fit, shift, o.max_iterations);
      if (!f.ok()) return R::failure(f.error.status, set_label(i, a.azimuth_deg, a.label) + " after translation: " + f.error.message);
      fit = f.value;
    }
    a.ellipse = fit.ellipse;
    a.radius = fit.ellipse.mean_radius();
    a.K = compensation_matrix(fit.ellipse.Q, radius_for(o, a.radius), o.k_form);
    a.b = fit.ellipse.centre;
    // The joint fit replaces this ellipse and measures its own residuals.
    if (o.method != Method::joint) ellipse_residuals(spans[i], fit.ellipse, shift, &a.rms_algebraic, &a.rms_geometric);
    translated_centres[i] = fit.ellipse.centre + (o.method == Method::mse ? Vec2::Zero() : Vec2(-a.translation));
  }

  std::vector<Vec2> raw_centres(n);
  for (std::size_t i = 0; i < n; ++i) raw_centres[i] = rep.azimuths[i].raw_centre;

  if (o.method == Method::joint) {
    std::vector<detail::JointSet> js(n);
    for (std::size_t i = 0; i < n; ++i) js[i] = {spans[i], rep.azimuths[i].raw_centre};
    auto jr = detail::joint_fit(js, o.max_iterations);
    if (!jr.ok()) return R::failure(jr.error.status, "joint fit: " + jr.error.message);
    rep.joint_iterations = jr.value.iterations;
    Mat2 Ksum = Mat2::Zero();
    Vec2 bsum = Vec2::Zero();
    for (std::size_t i = 0; i < n; ++i) {
      AzimuthReport& a = rep.azimuths[i];
      const double r = jr.value.radii[i];
      const Mat2 Qn = jr.value.shape / (r * r);
      a.ellipse.centre = jr.value.centres[i];
      a.ellipse.Q = Qn;
      // Axes and angle from Q through the conic, about the ellipse's own
      // centre: at a hard-iron offset of 1e12 the conic about the origin
      // has coefficients of 1e24 and no digits left for the shape.
      Ellipse shaped = a.ellipse;
      shaped.centre = Vec2::Zero();
      {
        auto tmp = ellipse_from_conic(conic_from_ellipse(shaped));
        if (tmp.ok()) {
          a.ellipse = tmp.value;
          a.ellipse.centre = jr.value.centres[i];
        }
      }
      a.radius = r;
      a.K = compensation_matrix(Qn, radius_for(o, r), o.k_form);
      a.b = jr.value.centres[i];
      ellipse_residuals(spans[i], a.ellipse, Vec2::Zero(), &a.rms_algebraic, &a.rms_geometric);
      raw_centres[i] = a.b;
      translated_centres[i] = a.b - a.translation;
      Ksum += a.K;
      bsum += a.b;
    }
    rep.K = Ksum / double(n);
    rep.b = bsum / double(n);
  } else {
    // Step 27: the averages (eq. 36).
    Mat2 Ksum = Mat2::Zero();
    Vec2 bsum = Vec2::Zero();
    for (auto& a : rep.azimuths) Ksum += a.K, bsum += a.b;
    rep.K = Ksum / double(n);
    rep.b = bsum / double(n);
  }
  // Coverage is measured around the final ellipse of each azimuth: a poor
  // single-set fit of a short noisy arc (a much larger ellipse) would make
  // the arc look shorter than it is.
  for (std::size_t i = 0; i < n; ++i) {
    AzimuthReport& a = rep.azimuths[i];
    const Vec2 shift = o.method == Method::mse ? Vec2(-a.translation) : Vec2::Zero();
    a.coverage = measure_coverage(spans[i], a.ellipse, shift);
    if (a.coverage.covered_deg < o.min_coverage_deg) {
      char buf[160];
      std::snprintf(buf, sizeof buf,
                    ": covers only %.1f degrees of the turn (minimum %.1f); no samples from phase %.1f to %.1f deg",
                    a.coverage.covered_deg, o.min_coverage_deg, a.coverage.gap_start_deg,
                    std::fmod(a.coverage.gap_start_deg + a.coverage.largest_gap_deg, 360.0));
      return R::failure(Status::insufficient_coverage, set_label(i, a.azimuth_deg, a.label) + buf);
    }
  }
  if (!rep.K.allFinite())
    return R::failure(Status::non_finite, "the averaged K is not finite (the samples' scale and the radius are too far apart)");
  if (!(std::abs(rep.K.determinant()) > 1e-12 * rep.K.squaredNorm()))
    return R::failure(Status::singular, "the averaged K is singular (the per-azimuth K_i cancel out)");

  std::vector<double> az(n);
  std::vector<Vec2> bs(n);
  // The offset model uses the untranslated centres: translation (steps 24-25)
  // erases exactly the per-azimuth information the model needs.
  for (std::size_t i = 0; i < n; ++i) az[i] = rep.azimuths[i].azimuth_deg, bs[i] = raw_centres[i];
  // Each centre's covariance (shape shared, as the joint fit has it): a
  // 120-degree arc pins its centre far less than a full turn, and the
  // offset model weighs the centres by that (generalised least squares).
  std::vector<EllipseUncertainty> unc(n);
  std::vector<Mat2> cov(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 shift = o.method == Method::mse ? Vec2(-rep.azimuths[i].translation) : Vec2::Zero();
    unc[i] = ellipse_uncertainty(spans[i], rep.azimuths[i].ellipse, shift);
    cov[i] = unc[i].centre_cov_shared_shape;
  }
  // Unknown azimuths (labels, turns) leave only the mean, which needs no angle.
  std::size_t unknown = n;
  for (std::size_t i = 0; i < n && unknown == n; ++i)
    if (std::isnan(az[i])) unknown = i;
  if (unknown == n) rep.azimuth_offset = detail::fit_azimuth_offset(az, bs, &cov);
  if (o.bias == BiasModel::harmonic && unknown < n)
    return R::failure(Status::invalid_argument, "option bias=harmonic needs the azimuth angles; " +
                                                    set_label(unknown, az[unknown], rep.azimuths[unknown].label) +
                                                    " has none (use bias mean or automatic)");
  std::vector<double> spreads(n);
  for (std::size_t i = 0; i < n; ++i)
    spreads[i] = rep.azimuths[i].turn_centre_spread = turn_spread(spans[i], first[i].ellipse, o.fit, o.max_iterations);
  // What the centres say about b's two estimators (their noise, the scatter
  // between azimuths that drift adds, the coupling the mean keeps).
  const detail::BiasStatistics bstat = detail::bias_statistics(az, bs, cov, spreads);
  // The model's b replaces the mean where it is asked for, or, for
  // automatic, where its expected error is lower: with azimuths bunched on
  // one side and drift, extrapolating b + m cos psi + n sin psi to the far
  // side amplifies the drift by more than the mean's coupling bias.
  bool use_model = false;
  if (o.bias == BiasModel::harmonic) {
    if (!rep.azimuth_offset.valid)
      return R::failure(Status::invalid_argument,
                        "option bias=harmonic needs at least 3 distinct azimuths spread around the circle");
    use_model = true;
  } else if (o.bias == BiasModel::automatic && rep.azimuth_offset.valid) {
    use_model = detail::harmonic_b_is_better(bstat);
  }
  if (use_model) {
    // The model's b is fitted to the same centres the mean would use; it
    // differs from the mean only where the azimuths are unevenly spread.
    Vec2 shift = Vec2::Zero();
    for (std::size_t i = 0; i < n; ++i) shift += bs[i] - rep.azimuths[i].b;
    rep.b = rep.azimuth_offset.b - shift / double(n);
    rep.azimuth_offset.used_for_b = true;
  }

  // The document's figure: where the calibrated circles' centres land.
  double rsum = 0;
  std::vector<Vec2> cal_raw(n), cal_tr(n);
  for (std::size_t i = 0; i < n; ++i) {
    cal_raw[i] = rep.K * (raw_centres[i] - rep.b);
    cal_tr[i] = rep.K * (translated_centres[i] - rep.b);
    rsum += (rep.K * rep.azimuths[i].ellipse.Q.inverse() * rep.K.transpose()).trace() / 2;
  }
  rep.centre_spread_raw = max_pairwise(cal_raw);
  rep.centre_spread_translated = max_pairwise(cal_tr);
  rep.output_radius = std::sqrt(std::max(rsum / double(n), 0.0));
  if (rep.azimuth_offset.valid) {
    for (std::size_t i = 0; i < n; ++i) {
      const double psi = az[i] * M_PI / 180.0;
      const Vec2 off = rep.K * (rep.azimuth_offset.m * std::cos(psi) + rep.azimuth_offset.n * std::sin(psi));
      const double ratio = rep.output_radius > 0 ? std::min(1.0, off.norm() / rep.output_radius) : 0;
      rep.azimuth_offset.roll_error_deg.push_back(std::asin(ratio) * 180.0 / M_PI);
    }
  }

  // Uncertainty: per-azimuth centre errors from the fit covariance; b's from
  // their mean; K's from the spread of the K_i.
  Vec2 bvar = Vec2::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    AzimuthReport& a = rep.azimuths[i];
    if (!o.compute_uncertainty) continue;
    // For MSE the azimuth's ellipse was fitted to the translated samples.
    const EllipseUncertainty& u = unc[i];
    a.centre_stderr = u.centre;
    const double rad = a.radius > 0 ? a.radius : 1;
    const double shape_deg = u.shape / 2 * 180.0 / M_PI;  // axis-ratio error -> roll error amplitude
    const double centre_deg = u.centre.norm() / rad * 180.0 / M_PI;
    a.predicted_roll_rms_deg = std::sqrt(centre_deg * centre_deg + shape_deg * shape_deg) / std::sqrt(2.0);
    bvar += u.centre.cwiseProduct(u.centre);
  }
  if (o.compute_uncertainty) {
    rep.b_stderr = bvar.cwiseSqrt() / double(n);
    // A set of 5 samples fits its ellipse exactly: its residuals say nothing
    // about its noise, so b's error is unknown (NaN, written as null), not 0.
    for (const auto& a : rep.azimuths)
      if (a.used <= 5) rep.b_stderr = Vec2::Constant(std::numeric_limits<double>::quiet_NaN());
    // One set has no spread of K_i to measure K's error by: its fit's
    // covariance does (a short arc pins the shape far less than a turn).
    // The log axis ratio's error e, split between the two anisotropic
    // directions, moves K by K P_k e_k (P_1 = diag(1, -1)/2, P_2 = [[0, 1], [1, 0]]/2).
    if (n < 2) {
      const double e = unc[0].shape;
      if (e > 0) {
        Mat2 P1, P2;
        P1 << 0.5, 0, 0, -0.5;
        P2 << 0, 0.5, 0.5, 0;
        const Mat2 d1 = rep.K * P1, d2 = rep.K * P2;
        rep.K_stderr = ((d1.cwiseProduct(d1) + d2.cwiseProduct(d2)) * (e * e / 2)).cwiseSqrt();
      } else {
        rep.K_stderr = Mat2::Constant(std::numeric_limits<double>::quiet_NaN());
      }
    }
    if (n >= 2) {
      // The spread of independent per-azimuth K_i: for the joint fit, whose
      // K_i are equal by construction, those of the per-azimuth start fits.
      std::vector<Mat2> Ks(n);
      for (std::size_t i = 0; i < n; ++i)
        Ks[i] = o.method == Method::joint
                    ? compensation_matrix(first[i].ellipse.Q, radius_for(o, first[i].ellipse.mean_radius()), o.k_form)
                    : rep.azimuths[i].K;
      Mat2 mean = Mat2::Zero(), var = Mat2::Zero();
      for (auto& K : Ks) mean += K;
      mean /= double(n);
      for (auto& K : Ks) var += (K - mean).cwiseProduct(K - mean);
      rep.K_stderr = (var / double(n - 1)).cwiseSqrt() / std::sqrt(double(n));
    }
    double rad = 0;
    for (auto& a : rep.azimuths) rad += a.radius;
    rad /= double(n);
    const double b_deg = rad > 0 ? rep.b_stderr.norm() / rad * 180.0 / M_PI / std::sqrt(2.0) : 0;
    const double k_rel = rep.K.norm() > 0 ? rep.K_stderr.norm() / rep.K.norm() : 0;
    const double k_deg = k_rel / 2 * 180.0 / M_PI / std::sqrt(2.0);
    const double statistical_deg = std::sqrt(b_deg * b_deg + k_deg * k_deg);
    detail::predict_error(rep, unc, bstat);
    // A set too small to show its noise leaves the prediction unknown.
    if (!std::isfinite(statistical_deg)) rep.predicted_roll_rms_deg = std::numeric_limits<double>::quiet_NaN();
  }
  rep.frame_rotation_deg = detail::frame_rotation_deg(rep.K);
  rep.quality = detail::grade(rep);
  return R::success(std::move(rep));
}

}  // namespace magcal
