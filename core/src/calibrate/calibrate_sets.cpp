// Stage 1 of calibrate(): the inputs checked, and each set fitted on its own
// (steps 21-22), its clipped samples and outliers masked.
#include <cmath>
#include <cstdio>
#include <string>

#include "calibrate/calibrate_stages.hpp"
#include "magcal/limits.hpp"
#include "util/parallel.hpp"

namespace magcal::detail {

namespace {

// The set's own exclusions, then the clipped samples (recorded in the report).
void mask_set(const AzimuthInput& in, const CalibrationOptions& o, AzimuthReport& a, std::vector<std::uint8_t>& mask) {
  mask.assign(in.points.count, 0);
  if (in.points.excluded)
    for (std::size_t k = 0; k < in.points.count; ++k) mask[k] = in.points.excluded[k] ? 1 : 0;
  if (o.exclude_saturated) {
    std::vector<std::uint8_t> sat(in.points.count, 0);
    mark_saturated(in.points, o.saturation_low, o.saturation_high, sat);
    for (std::size_t k = 0; k < in.points.count; ++k)
      if (sat[k] && !mask[k]) mask[k] = 1, a.saturated.push_back(static_cast<std::uint32_t>(k));
  }
}

// A failed fit of a short arc is reported as what it is: too little of the
// turn (measured around a circle fit, which any arc has).
Error explain_failed_fit(const PointSpan& span, const CalibrationOptions& o, const Error& fit_error,
                         const std::string& who) {
  auto c = circle_fit(span);
  if (c.ok() && fit_error.status != Status::non_finite && fit_error.status != Status::too_few_samples) {
    const Coverage cov = measure_coverage(span, c.value);
    if (cov.covered_deg < o.min_coverage_deg) {
      char buf[200];
      std::snprintf(buf, sizeof buf, ": covers only %.1f degrees of the turn (minimum %.1f), and %s", cov.covered_deg,
                    o.min_coverage_deg, fit_error.message.c_str());
      return {Status::insufficient_coverage, who + buf};
    }
  }
  return {fit_error.status, who + ": " + fit_error.message};
}

// One set's fit (robust when asked), its outliers added to its mask.
Result<EllipseFit> fit_one_set(const CalibrationOptions& o, AzimuthReport& a, std::vector<std::uint8_t>& mask,
                               PointSpan& span) {
  // The joint fit's own refinement is geometric over all sets, so its
  // per-azimuth start need not be.
  const FitMethod per_set = o.method == Method::joint && o.fit == FitMethod::geometric ? FitMethod::taubin : o.fit;
  if (!o.reject_outliers) return fit_ellipse(span, per_set, Vec2::Zero(), o.max_iterations);
  std::vector<std::uint8_t> m = mask;
  std::size_t rej = 0;
  Result<EllipseFit> f = robust_fit(span, m, per_set, o.outlier_sigma, o.max_iterations, &rej);
  if (f.ok()) {
    for (std::size_t k = 0; k < m.size(); ++k)
      if (m[k] && !mask[k]) a.outliers.push_back(static_cast<std::uint32_t>(k));
    mask = m;
    span.excluded = mask.data();
  }
  return f;
}

}  // namespace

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
    // The set's name, formatted only for an error.
    auto who = [&] { return set_label(i, std::isfinite(in.azimuth_deg) ? in.azimuth_deg : NAN, in.label); };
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
    if (in.points.count > 0 && in.points.xy == nullptr) return {Status::invalid_argument, who() + ": null sample pointer"};
    Error fe = check_finite(in.points);
    if (fe.status != Status::ok) return {fe.status, who() + ": " + fe.message};
    for (std::size_t k = 0; k < 2 * in.points.count; ++k)
      if (!(std::abs(in.points.xy[k]) <= limits::max_abs_sample)) {
        char b[160];
        std::snprintf(b, sizeof b, ": sample %zu: %s = %g is beyond the limit +-%g", k / 2, k % 2 ? "y" : "x",
                      in.points.xy[k], limits::max_abs_sample);
        return {Status::invalid_argument, who() + b};
      }
  }
  return {};
}

Error fit_sets(const std::vector<AzimuthInput>& sets, const CalibrationOptions& o, CalibrationReport& rep,
               CalibrationWork& w) {
  const std::size_t n = sets.size();
  rep.azimuths.resize(n);
  w.masks.resize(n);
  w.spans.resize(n);
  w.first.resize(n);
  std::vector<Error> failed(n);
  std::size_t samples = 0;
  for (const auto& in : sets) samples += in.points.count;
  for_each_index(n, samples, [&](std::size_t i) {
    const AzimuthInput& in = sets[i];
    AzimuthReport& a = rep.azimuths[i];
    a.azimuth_deg = in.azimuth_deg;
    a.label = in.label;
    a.first_line = in.first_line, a.last_line = in.last_line;
    a.samples = in.points.count;
    mask_set(in, o, a, w.masks[i]);
    w.spans[i] = PointSpan{in.points.xy, in.points.count, w.masks[i].data()};
    const Result<EllipseFit> f = fit_one_set(o, a, w.masks[i], w.spans[i]);
    if (!f.ok()) {
      failed[i] = explain_failed_fit(w.spans[i], o, f.error, set_label(i, in.azimuth_deg, in.label));
      return;
    }
    w.first[i] = f.value;
    a.used = f.value.used;
    a.raw_centre = f.value.ellipse.centre;
  });
  // The first set that failed, as the loop in order would have stopped at.
  for (const Error& e : failed)
    if (e.status != Status::ok) return e;
  return {};
}

}  // namespace magcal::detail
