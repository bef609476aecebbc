// Stage 5 of calibrate(): the standard errors of each centre, of b and of K,
// and the predicted roll errors (prediction.cpp) that the grade follows.
#include <cmath>
#include <limits>

#include "calibrate/calibrate_stages.hpp"

namespace magcal::detail {

namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

// Per-azimuth centre errors from the fit covariance, and each set's own
// predicted roll error from them and its shape error.
void per_set_errors(CalibrationReport& rep, const CalibrationWork& w) {
  for (std::size_t i = 0; i < rep.azimuths.size(); ++i) {
    AzimuthReport& a = rep.azimuths[i];
    const EllipseUncertainty& u = w.unc[i];
    a.centre_stderr = u.centre;
    const double rad = a.radius > 0 ? a.radius : 1;
    const double shape_deg = u.shape / 2 * 180.0 / M_PI;  // axis-ratio error -> roll error amplitude
    const double centre_deg = u.centre.norm() / rad * 180.0 / M_PI;
    a.predicted_roll_rms_deg = std::sqrt(centre_deg * centre_deg + shape_deg * shape_deg) / std::sqrt(2.0);
  }
}

// b's error from the centres' errors, as the mean of them. A set of 5
// samples fits its ellipse exactly: its residuals say nothing about its
// noise, so b's error is unknown (NaN, written as null), not 0.
Vec2 b_stderr(const CalibrationReport& rep, const CalibrationWork& w) {
  Vec2 bvar = Vec2::Zero();
  for (std::size_t i = 0; i < rep.azimuths.size(); ++i) bvar += w.unc[i].centre.cwiseProduct(w.unc[i].centre);
  Vec2 s = bvar.cwiseSqrt() / double(rep.azimuths.size());
  for (const auto& a : rep.azimuths)
    if (a.used <= 5) s = Vec2::Constant(kNan);
  return s;
}

// One set has no spread of K_i to measure K's error by: its fit's
// covariance does (a short arc pins the shape far less than a turn). The
// log axis ratio's error e, split between the two anisotropic directions,
// moves K by K P_k e_k (P_1 = diag(1, -1)/2, P_2 = [[0, 1], [1, 0]]/2).
Mat2 k_stderr_one_set(const Mat2& K, double e) {
  if (!(e > 0)) return Mat2::Constant(kNan);
  Mat2 P1, P2;
  P1 << 0.5, 0, 0, -0.5;
  P2 << 0, 0.5, 0.5, 0;
  const Mat2 d1 = K * P1, d2 = K * P2;
  return ((d1.cwiseProduct(d1) + d2.cwiseProduct(d2)) * (e * e / 2)).cwiseSqrt();
}

// The spread of independent per-azimuth K_i: for the joint fit, whose K_i
// are equal by construction, those of the per-azimuth start fits.
Mat2 k_stderr_spread(const CalibrationOptions& o, const CalibrationReport& rep, const CalibrationWork& w) {
  const std::size_t n = rep.azimuths.size();
  std::vector<Mat2> Ks(n);
  for (std::size_t i = 0; i < n; ++i)
    Ks[i] = o.method == Method::joint
                ? compensation_matrix(w.first[i].ellipse.Q, radius_for(o, w.first[i].ellipse.mean_radius()), o.k_form)
                : rep.azimuths[i].K;
  Mat2 mean = Mat2::Zero(), var = Mat2::Zero();
  for (auto& K : Ks) mean += K;
  mean /= double(n);
  for (auto& K : Ks) var += (K - mean).cwiseProduct(K - mean);
  return (var / double(n - 1)).cwiseSqrt() / std::sqrt(double(n));
}

// Whether the standard errors of b and K are known (a set too small to
// show its noise leaves them, and so the prediction, unknown).
bool stderrs_known(const CalibrationReport& rep) {
  const std::size_t n = rep.azimuths.size();
  double rad = 0;
  for (auto& a : rep.azimuths) rad += a.radius;
  rad /= double(n);
  const double b_deg = rad > 0 ? rep.b_stderr.norm() / rad * 180.0 / M_PI / std::sqrt(2.0) : 0;
  const double k_rel = rep.K.norm() > 0 ? rep.K_stderr.norm() / rep.K.norm() : 0;
  const double k_deg = k_rel / 2 * 180.0 / M_PI / std::sqrt(2.0);
  return std::isfinite(std::sqrt(b_deg * b_deg + k_deg * k_deg));
}

}  // namespace

void estimate_uncertainty(const CalibrationOptions& o, CalibrationReport& rep, const CalibrationWork& w) {
  if (!o.compute_uncertainty) return;
  per_set_errors(rep, w);
  rep.b_stderr = b_stderr(rep, w);
  rep.K_stderr = rep.azimuths.size() < 2 ? k_stderr_one_set(rep.K, w.unc[0].shape) : k_stderr_spread(o, rep, w);
  predict_error(rep, w.unc, w.bias, w.turns);
  if (!stderrs_known(rep)) rep.predicted_roll_rms_deg = kNan;
}

}  // namespace magcal::detail
