// Stages 2 and 3 of calibrate(): the optimal centre and each set's
// translation (steps 23-24), then the shape, K_i and b_i of each azimuth
// (steps 25-26, or the traditional or joint fit) and their averages (step 27).
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "calibrate/calibrate_stages.hpp"
#include "util/parallel.hpp"

namespace magcal::detail {

namespace {

// Each azimuth's own ellipse: the first fit, or for MSE a refit of the
// translated samples.
Error per_azimuth_shapes(const CalibrationOptions& o, CalibrationReport& rep, CalibrationWork& w) {
  const std::size_t n = rep.azimuths.size();
  w.translated_centres.resize(n);
  std::vector<Error> failed(n);
  for_each_index(n, total_samples(w), [&](std::size_t i) {
    AzimuthReport& a = rep.azimuths[i];
    EllipseFit fit = w.first[i];
    Vec2 shift = Vec2::Zero();
    if (o.method == Method::mse) {
      shift = -a.translation;
      auto f = fit_ellipse(w.spans[i], o.fit, shift, o.max_iterations);
      if (!f.ok()) {
        failed[i] = {f.error.status, set_label(i, a.azimuth_deg, a.label) + " after translation: " + f.error.message};
        return;
      }
      fit = f.value;
    }
    a.ellipse = fit.ellipse;
    a.radius = fit.ellipse.mean_radius();
    a.K = compensation_matrix(fit.ellipse.Q, radius_for(o, a.radius), o.k_form);
    a.b = fit.ellipse.centre;
    // The joint fit replaces this ellipse and measures its own residuals.
    if (o.method != Method::joint) ellipse_residuals(w.spans[i], fit.ellipse, shift, &a.rms_algebraic, &a.rms_geometric);
    w.translated_centres[i] = fit.ellipse.centre + (o.method == Method::mse ? Vec2::Zero() : Vec2(-a.translation));
  });
  for (const Error& e : failed)
    if (e.status != Status::ok) return e;
  w.raw_centres.resize(n);
  for (std::size_t i = 0; i < n; ++i) w.raw_centres[i] = rep.azimuths[i].raw_centre;
  return {};
}

// One shape shared by every set, each with its own centre and radius.
Error joint_shape(const CalibrationOptions& o, CalibrationReport& rep, CalibrationWork& w) {
  const std::size_t n = rep.azimuths.size();
  std::vector<JointSet> js(n);
  // The azimuths let the joint fit test the offset model for its centres;
  // with bias=mean they are labels only, and the fit stays the free one.
  const bool azimuths = o.bias != BiasModel::mean;
  for (std::size_t i = 0; i < n; ++i)
    js[i] = {w.spans[i], rep.azimuths[i].raw_centre,
             azimuths ? rep.azimuths[i].azimuth_deg : std::numeric_limits<double>::quiet_NaN()};
  auto jr = joint_fit(js, {o.max_iterations, o.offset_model, o.centre_drift});
  if (!jr.ok()) return {jr.error.status, "joint fit: " + jr.error.message};
  rep.joint_iterations = jr.value.iterations;
  rep.centre_model = jr.value.centre_model;
  rep.centre_drift = jr.value.centre_drift;
  for_each_index(n, total_samples(w), [&](std::size_t i) {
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
    a.centre_drift = jr.value.drifts.empty() ? Vec2::Zero() : jr.value.drifts[i];
    // About the moving centre where the fit found it drifting: the noise, not the drift.
    ellipse_residuals(w.spans[i], a.ellipse, Vec2::Zero(), &a.rms_algebraic, &a.rms_geometric, a.centre_drift);
    w.raw_centres[i] = a.b;
    w.translated_centres[i] = a.b - a.translation;
  });
  return {};
}

// K and b as the averages of the K_i and b_i (eq. 36).
void average_k_and_b(CalibrationReport& rep) {
  Mat2 Ksum = Mat2::Zero();
  Vec2 bsum = Vec2::Zero();
  for (auto& a : rep.azimuths) Ksum += a.K, bsum += a.b;
  rep.K = Ksum / double(rep.azimuths.size());
  rep.b = bsum / double(rep.azimuths.size());
}

// Coverage is measured around the final ellipse of each azimuth: a poor
// single-set fit of a short noisy arc (a much larger ellipse) would make the
// arc look shorter than it is.
Error check_coverage(const CalibrationOptions& o, CalibrationReport& rep, const CalibrationWork& w) {
  const std::size_t n = rep.azimuths.size();
  for_each_index(n, total_samples(w), [&](std::size_t i) {
    AzimuthReport& a = rep.azimuths[i];
    a.coverage = measure_coverage(w.spans[i], a.ellipse, sample_shift(o, a));
  });
  for (std::size_t i = 0; i < n; ++i) {
    const AzimuthReport& a = rep.azimuths[i];
    if (a.coverage.covered_deg < o.min_coverage_deg) {
      char buf[160];
      std::snprintf(buf, sizeof buf,
                    ": covers only %.1f degrees of the turn (minimum %.1f); no samples from phase %.1f to %.1f deg",
                    a.coverage.covered_deg, o.min_coverage_deg, a.coverage.gap_start_deg,
                    std::fmod(a.coverage.gap_start_deg + a.coverage.largest_gap_deg, 360.0));
      return {Status::insufficient_coverage, set_label(i, a.azimuth_deg, a.label) + buf};
    }
  }
  return {};
}

Error check_k(const Mat2& K) {
  if (!K.allFinite())
    return {Status::non_finite, "the averaged K is not finite (the samples' scale and the radius are too far apart)"};
  if (!(std::abs(K.determinant()) > 1e-12 * K.squaredNorm()))
    return {Status::singular, "the averaged K is singular (the per-azimuth K_i cancel out)"};
  return {};
}

}  // namespace

void centre_and_translate(CalibrationReport& rep) {
  Vec2 cstar = Vec2::Zero();
  for (auto& a : rep.azimuths) cstar += a.raw_centre;
  cstar /= double(rep.azimuths.size());
  rep.optimal_centre = cstar;
  for (auto& a : rep.azimuths) a.translation = a.raw_centre - cstar;
}

Error fit_shape(const CalibrationOptions& o, CalibrationReport& rep, CalibrationWork& w) {
  Error e = per_azimuth_shapes(o, rep, w);
  if (e.status != Status::ok) return e;
  if (o.method == Method::joint) {
    e = joint_shape(o, rep, w);
    if (e.status != Status::ok) return e;
  }
  average_k_and_b(rep);
  e = check_coverage(o, rep, w);
  if (e.status != Status::ok) return e;
  return check_k(rep.K);
}

}  // namespace magcal::detail
