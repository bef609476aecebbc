// The quality grade of a calibration and what a capture cannot show.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "calibrate/prediction.hpp"
#include "magcal/compensation.hpp"
#include "magcal/limits.hpp"

namespace magcal::detail {

bool along_circle_unseen(const CalibrationReport& r) {
  // Turns at several known headings show how the centre and the radius
  // move with the heading, and a calibration that is wrong along the circle
  // shows as centres off their model. One heading (one arc, however long)
  // or turns whose headings are unknown show nothing of it.
  if (r.azimuths.size() < 2) return true;
  for (const AzimuthReport& a : r.azimuths)
    if (std::isnan(a.azimuth_deg)) return true;
  return false;
}

Quality grade(const CalibrationReport& r) {
  // The grade follows the predicted roll error on new turns (the calibration
  // applied without a heading): bands in limits::grade_band_deg. Each reason
  // says what it costs there: how much the prediction would fall without it.
  Quality q;
  int score = 0;  // 0 = A; each step down adds 1
  auto add = [&](int severity, std::string why) {
    score = std::max(score, severity);
    q.reasons.push_back(std::move(why));
  };
  char buf[320];
  const double total = r.predicted_roll_rms_deg;
  auto cost = [&](double part) {
    return std::isfinite(total) && std::isfinite(part) ? total - std::sqrt(std::max(total * total - part * part, 0.0))
                                                       : 0.0;
  };
  if (std::isfinite(total)) {
    int band = 0;
    while (band < 4 && total > limits::grade_band_deg[band]) ++band;
    char head[40] = "(no offset model)";
    if (std::isfinite(r.predicted_heading_rms_deg)) std::snprintf(head, sizeof head, "%.2f", r.predicted_heading_rms_deg);
    std::snprintf(buf, sizeof buf,
                  "predicted roll error %.2f +- %.2f deg RMS on new turns at other azimuths (no heading); "
                  "with the heading known %s, with the tracker %.2f",
                  total, r.predicted_roll_sigma_deg, head, r.predicted_tracker_rms_deg);
    add(band, buf);
  } else if (r.options.compute_uncertainty) {
    add(4, "the predicted roll error is unknown: a set too small to measure its noise");
  }
  // The budget's parts, each with its cost.
  const double statistical = std::hypot(r.roll_error_k_deg, r.roll_error_b_deg);
  double worst_cov = 360;
  std::string worst_who;
  for (std::size_t i = 0; i < r.azimuths.size(); ++i) {
    const AzimuthReport& a = r.azimuths[i];
    const std::string who = !a.label.empty()            ? a.label
                            : std::isnan(a.azimuth_deg) ? "set " + std::to_string(i)
                                                        : "azimuth " + std::to_string(static_cast<long long>(std::lround(a.azimuth_deg)));
    if (a.coverage.covered_deg < worst_cov) worst_cov = a.coverage.covered_deg, worst_who = who;
    const double frac = a.samples ? double(a.outliers.size()) / double(a.samples) : 0;
    if (frac > 0.02) {
      std::snprintf(buf, sizeof buf, "%s: %zu outliers rejected (%.1f%%)%s", who.c_str(), a.outliers.size(), 100 * frac,
                    frac > limits::grade_outlier_share ? ": so many that the rest may share their cause" : "");
      add(frac > limits::grade_outlier_share ? 2 : 0, buf);
    }
    if (!a.saturated.empty()) {
      std::snprintf(buf, sizeof buf, "%s: %zu clipped (saturated) samples excluded", who.c_str(), a.saturated.size());
      add(0, buf);
    }
  }
  if (worst_cov < 300 && std::isfinite(statistical)) {
    std::snprintf(buf, sizeof buf, "coverage %.0f deg (%s, the shortest arc): K and b from partial turns: +%.2f deg",
                  worst_cov, worst_who.c_str(), cost(statistical));
    add(0, buf);
  } else if (std::isfinite(statistical) && cost(statistical) > 0.05) {
    std::snprintf(buf, sizeof buf, "uncertainty of K and b: +%.2f deg", cost(statistical));
    add(0, buf);
  }
  if (r.roll_error_noise_deg > 0 && cost(r.roll_error_noise_deg) > 0.05) {
    double res = 0;
    for (const AzimuthReport& a : r.azimuths)
      if (a.radius > 0) res = std::max(res, a.rms_geometric / a.radius);
    std::snprintf(buf, sizeof buf, "sample noise and residual (up to %.2f%% of the radius): +%.2f deg", 100 * res,
                  cost(r.roll_error_noise_deg));
    add(0, buf);
  }
  if (r.roll_error_scatter_deg > 0 && cost(r.roll_error_scatter_deg) > 0.05) {
    std::snprintf(buf, sizeof buf,
                  "centres spread %.1f%% of the radius across azimuths and turns (axial coupling, drift): +%.2f deg; "
                  "the tracker or a known heading removes most of it",
                  r.output_radius > 0 ? 100 * r.centre_spread_raw / r.output_radius : 0.0, cost(r.roll_error_scatter_deg));
    add(0, buf);
  }
  if (r.residual_correlation > 0.5 && std::isfinite(statistical)) {
    std::snprintf(buf, sizeof buf,
                  "residuals correlated from sample to sample (lag-1 %.2f): a shape the ellipse does not have "
                  "(a tilting hand, a field bent with the heading) or coloured noise; K's uncertainty is widened "
                  "%.1fx for it",
                  r.residual_correlation, std::sqrt((1 + r.residual_correlation) / (1 - r.residual_correlation)));
    add(0, buf);
  }
  if (r.azimuths.size() == 1)
    add(1, "only 1 azimuth: how the centre moves with the heading (axial coupling) is not measured; the "
           "prediction counts only the drift between its turns (grade at best B)");
  else if (r.azimuths.size() < 4) {
    std::snprintf(buf, sizeof buf, "only %zu azimuths: the scatter across azimuths rests on few centres (+- %.2f deg)",
                  r.azimuths.size(), r.predicted_roll_sigma_deg);
    add(0, buf);
  }
  if (std::abs(r.frame_rotation_deg) > 0.5) {
    std::snprintf(buf, sizeof buf,
                  "K rotates the output frame by %.1f deg (K form %s): every roll moves by that much against the "
                  "symmetric K",
                  r.frame_rotation_deg, k_form_name(r.options.k_form));
    add(0, buf);
  }
  for (const AzimuthReport& a : r.azimuths)
    if (std::isnan(a.azimuth_deg)) {
      add(0, "azimuth angles unknown (labelled sets or turns): b is the mean of the centres (bias mean), "
             "which needs no angle; no azimuth-offset model");
      break;
    }
  if (r.along_circle_unseen)
    add(2, "what this capture cannot show: an error that keeps the calibrated circle round and bends the angle "
           "along it (a field bent with the heading by a building or the rig's steel; the reference's lag). "
           "It is not in the predicted error; only a reference shows it (magcal verify --reference COL). "
           "Grade at best C");
  if (r.input_known && r.input.rejected > 0) {
    // Lines that were rejected are lines the device sent: a large share means
    // a wrong format or a bad link, and the samples that passed share its
    // cause; the prediction assumes they are good, so the grade is capped.
    const double share = double(r.input.rejected) / double(r.input.rejected + r.input.samples);
    if (share > limits::grade_rejected_share[0]) {
      const int sev = share > limits::grade_rejected_share[2] ? 4 : share > limits::grade_rejected_share[1] ? 3 : 1;
      std::snprintf(buf, sizeof buf,
                    "%llu of %llu data lines rejected (%.1f%%): wrong format or a bad serial link? The prediction "
                    "trusts the accepted lines; grade at most %c",
                    static_cast<unsigned long long>(r.input.rejected),
                    static_cast<unsigned long long>(r.input.rejected + r.input.samples), 100 * share, char('A' + sev));
      add(sev, buf);
    }
  }
  q.grade = static_cast<char>('A' + std::min(score, 4));
  return q;
}

}  // namespace magcal::detail
