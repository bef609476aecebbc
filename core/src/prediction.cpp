// The roll error a user will see (docs/method.md, section 9): a budget of
// variances, each from what the capture itself shows, and the choice of b's
// model by the same figures.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "internal.hpp"

namespace magcal::detail {

namespace {

constexpr double kDeg = 180.0 / M_PI;

// A centre offset with covariance C (input units) seen through K on a circle
// of radius r: the roll error it causes, once per turn, RMS in radians^2.
double roll_var(const Mat2& K, const Mat2& C, double r) {
  if (!(r > 0)) return 0;
  return std::max(0.0, (K * C * K.transpose()).trace()) / (2 * r * r);
}

}  // namespace

BiasStatistics bias_statistics(const std::vector<double>& az, const std::vector<Vec2>& c,
                               const std::vector<Mat2>& cov, const std::vector<double>& turn_spread) {
  BiasStatistics s;
  const std::size_t n = az.size();
  if (n == 0) return s;
  Mat2 mean_cov = Mat2::Zero();
  Vec2 cbar = Vec2::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const Mat2 C = cov[i].allFinite() ? cov[i] : Mat2::Zero();
    mean_cov += C, cbar += c[i];
  }
  mean_cov /= double(n), cbar /= double(n);
  // Drift between the turns of a set, per axis: what a set of one turn
  // cannot show and a harmonic fit of three azimuths has no residual for.
  double turn_var = 0;
  int nt = 0;
  for (double t : turn_spread)
    if (t > 0) turn_var += t * t / 2, ++nt;
  if (nt) turn_var /= nt;
  s.turn_var = turn_var;
  // The centres' scatter about their mean beyond their own noise (2-D).
  if (n >= 2) {
    Mat2 S = Mat2::Zero();
    for (std::size_t i = 0; i < n; ++i) S += (c[i] - cbar) * (c[i] - cbar).transpose();
    S /= double(n - 1);
    S -= mean_cov;
    const double tr = S.trace();
    s.scatter = tr > 0 ? S : Mat2::Zero();
    s.scatter_dof = int(n - 1);
  }
  // The mean's own error: its noise, the scatter's share, and (below) the
  // coupling the azimuths leave in it.
  s.mean_cov = (mean_cov + s.scatter) / double(n);
  s.mean_cov_total = s.mean_cov;
  // Harmonic model, generalised least squares with the excess scatter tau^2
  // (per axis) that makes the residuals fit: its b's covariance, and the
  // coupling (m, n) with theirs.
  if (n < 3) return s;
  for (double a : az)
    if (!std::isfinite(a)) return s;  // unknown azimuths: no model
  Eigen::MatrixXd A(n, 3);
  for (std::size_t i = 0; i < n; ++i) {
    const double psi = az[i] * M_PI / 180.0;
    A(i, 0) = 1, A(i, 1) = std::cos(psi), A(i, 2) = std::sin(psi);
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeThinU | Eigen::ComputeThinV);
  if (!(svd.singularValues()(2) > 1e-6 * svd.singularValues()(0))) return s;
  double tau2 = turn_var;
  if (n > 3) {
    Eigen::MatrixXd Y(n, 2);
    for (std::size_t i = 0; i < n; ++i) Y(i, 0) = c[i].x(), Y(i, 1) = c[i].y();
    const Eigen::MatrixXd X = svd.solve(Y);
    const Eigen::MatrixXd R = Y - A * X;
    const double dof = double(n - 3);
    tau2 = std::max(0.0, (R.squaredNorm() - mean_cov.trace() * dof) / (2 * dof));
    s.tau_dof = int(n - 3);
  }
  s.tau2 = tau2;
  // Dynamic sizes throughout: the same SVD the offset model uses, no second
  // instantiation in the wasm build.
  Eigen::MatrixXd info = Eigen::MatrixXd::Zero(6, 6), rhs = Eigen::MatrixXd::Zero(6, 1);
  for (std::size_t i = 0; i < n; ++i) {
    Mat2 C = (cov[i].allFinite() ? cov[i] : Mat2::Zero()) + tau2 * Mat2::Identity();
    if (!(C.determinant() > 0)) C += (1e-12 * (1 + c[i].squaredNorm())) * Mat2::Identity();
    const Mat2 W = C.inverse();
    const double psi = az[i] * M_PI / 180.0;
    Eigen::MatrixXd Ai(2, 6);
    Ai << Mat2::Identity(), std::cos(psi) * Mat2::Identity(), std::sin(psi) * Mat2::Identity();
    const Eigen::MatrixXd AtW = Ai.transpose() * Eigen::MatrixXd(W);
    info += AtW * Ai;
    rhs += AtW * Eigen::MatrixXd(c[i]);
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> w(info, Eigen::ComputeThinU | Eigen::ComputeThinV);
  if (!(w.singularValues()(5) > 1e-12 * w.singularValues()(0))) return s;
  const Eigen::MatrixXd V = w.solve(Eigen::MatrixXd::Identity(6, 6));
  const Eigen::MatrixXd x = w.solve(rhs);
  if (!V.allFinite() || !x.allFinite()) return s;
  s.harmonic_valid = true;
  s.harmonic_cov = V;
  s.b = Vec2(x(0, 0), x(1, 0)), s.m = Vec2(x(2, 0), x(3, 0)), s.n = Vec2(x(4, 0), x(5, 0));
  // The mean of the centres carries the coupling the azimuths do not cancel:
  // beta = mean(cos) m + mean(sin) n, estimated from (m, n) less their noise.
  double mc = 0, ms = 0;
  for (double a : az) mc += std::cos(a * M_PI / 180.0), ms += std::sin(a * M_PI / 180.0);
  mc /= double(n), ms /= double(n);
  Eigen::MatrixXd U = Eigen::MatrixXd::Zero(2, 6);
  U(0, 2) = U(1, 3) = mc;
  U(0, 4) = U(1, 5) = ms;
  const Eigen::MatrixXd bx = U * x;
  const Vec2 beta(bx(0, 0), bx(1, 0));
  const Mat2 beta_noise = U * V * U.transpose();
  const double b2 = std::max(0.0, beta.squaredNorm() - beta_noise.trace());
  const double bn = beta.norm();
  // The mean's noise with the harmonic model's tau^2 (the scatter about the
  // mean above holds the coupling, which beta now counts).
  Mat2 mean_noise = Mat2::Zero();
  for (std::size_t i = 0; i < n; ++i)
    mean_noise += (cov[i].allFinite() ? cov[i] : Mat2::Zero()) + tau2 * Mat2::Identity();
  s.mean_cov_total = mean_noise / double(n * n) +
                     (bn > 0 ? Mat2(beta * beta.transpose() * (b2 / (bn * bn))) : Mat2::Zero());
  // A new azimuth, uniform on the circle: the coupling's variance there,
  // (|m|^2 + |n|^2) / 2 per turn, less the noise of the estimates of m, n.
  const Mat2 Vm = V.block<2, 2>(2, 2), Vn = V.block<2, 2>(4, 4);
  Mat2 coup = (s.m * s.m.transpose() + s.n * s.n.transpose() - Vm - Vn) / 2;
  if (coup.trace() < 0) coup = Mat2::Zero();
  s.coupling = coup;
  return s;
}

bool harmonic_b_is_better(const BiasStatistics& s) {
  if (!s.harmonic_valid) return false;
  return s.harmonic_cov.block<2, 2>(0, 0).trace() < s.mean_cov_total.trace();
}

void predict_error(CalibrationReport& rep, const std::vector<EllipseUncertainty>& unc, const BiasStatistics& s) {
  const std::size_t n = rep.azimuths.size();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  double r = rep.output_radius;
  // Sample noise: the residual about each set's ellipse relative to its
  // radius, pooled by samples. A new turn's roll is read from such samples.
  double ss = 0, w = 0, inv_shape = 0, sum_shape2 = 0;
  bool shape_known = true;
  for (std::size_t i = 0; i < n; ++i) {
    const AzimuthReport& a = rep.azimuths[i];
    if (a.radius > 0) ss += double(a.used) * std::pow(a.rms_geometric / a.radius, 2), w += double(a.used);
    if (unc[i].shape > 0) inv_shape += 1 / (unc[i].shape * unc[i].shape), sum_shape2 += unc[i].shape * unc[i].shape;
    else shape_known = false;
  }
  const double noise_var = w > 0 ? ss / w : 0;  // rad^2 (tangential noise / radius)
  // K: the log axis ratio's error e moves the roll by e/2 twice per turn
  // (RMS e / (2 sqrt 2)). One shared shape pools every set's information;
  // an average of K_i has the mean of their errors.
  double shape_var = 0;
  if (shape_known && n > 0)
    shape_var = rep.options.method == Method::joint ? 1 / inv_shape : sum_shape2 / double(n * n);
  const double k_var = shape_known ? shape_var / 8 : nan;
  // b: its estimator's covariance (the model's or the mean's).
  const Mat2 Cb = rep.azimuth_offset.used_for_b ? Mat2(s.harmonic_cov.block<2, 2>(0, 0)) : s.mean_cov_total;
  const double b_var = roll_var(rep.K, Cb, r);
  // A new turn's centre off the true b: the coupling at a new azimuth and
  // the drift of a turn, from the harmonic fit where there is one, else
  // from the centres' scatter about their mean (which then is all there is
  // to know of it: one set shows neither and the prediction leaves it out).
  Mat2 Cs = s.harmonic_valid ? Mat2(s.coupling + (s.tau2 + s.turn_var) * Mat2::Identity())
                             : Mat2(s.scatter + s.turn_var * Mat2::Identity());
  const double scatter_var = roll_var(rep.K, Cs, r);
  rep.roll_error_noise_deg = std::sqrt(noise_var) * kDeg;
  rep.roll_error_k_deg = std::sqrt(k_var) * kDeg;
  rep.roll_error_b_deg = std::sqrt(b_var) * kDeg;
  rep.roll_error_scatter_deg = std::sqrt(scatter_var) * kDeg;
  const double total = noise_var + k_var + b_var + scatter_var;
  rep.predicted_roll_rms_deg = std::sqrt(total) * kDeg;
  // Its uncertainty: each variance measured from few numbers has a relative
  // error of about sqrt(2 / dof); the noise from many samples is known well.
  auto rel = [](int dof) { return dof > 0 ? std::sqrt(2.0 / dof) : 1.0; };
  const int dof_s = s.harmonic_valid ? std::max(s.tau_dof, 0) + 2 : s.scatter_dof;
  const double u2 = std::pow(0.1 * noise_var, 2) + std::pow(0.3 * (std::isfinite(k_var) ? k_var : 0), 2) +
                    std::pow(rel(s.scatter_dof) * b_var, 2) + std::pow(rel(dof_s) * scatter_var, 2);
  rep.predicted_roll_sigma_deg =
      total > 0 ? std::max(0.5 * std::sqrt(u2) / total, 0.1) * rep.predicted_roll_rms_deg : 0;
  // Heading known: the offset model applied, so what is left of the centre
  // is the model's own error (b, m, n averaged over a new azimuth) and the drift.
  if (rep.azimuth_offset.valid && s.harmonic_valid) {
    const auto& V = s.harmonic_cov;
    const Mat2 Ch = V.block<2, 2>(0, 0) + (V.block<2, 2>(2, 2) + V.block<2, 2>(4, 4)) / 2 +
                    (s.tau2 + s.turn_var) * Mat2::Identity();
    rep.predicted_heading_rms_deg = std::sqrt(noise_var + k_var + roll_var(rep.K, Ch, r)) * kDeg;
  } else {
    rep.predicted_heading_rms_deg = nan;
  }
  // The tracker re-centres every turn: b, coupling and drift go, its own
  // lag and noise come in. Both terms were measured on the simulator
  // (docs/evaluation.md): the filter's centre error adds about half the
  // noise variance, and it trails a drifting centre by about a tenth of the
  // drift per turn.
  // The drift per turn (a random walk's step, 2-D): from the spread of a
  // set's own turns where it has several (about 2/3 of a step's variance
  // per axis for three turns), else from the scatter between one-turn sets
  // (a set's centre is 1.25 steps' variance away from the start).
  const double step2 = s.turn_var > 0 ? 1.5 * s.turn_var : s.tau2 / 1.25;
  const double drift_turn = std::sqrt(2 * step2);
  const double lag = r > 0 ? 0.1 * drift_turn * std::sqrt(std::abs(rep.K.determinant())) / r : 0;
  rep.predicted_tracker_rms_deg = std::sqrt(1.5 * noise_var + k_var + lag * lag) * kDeg;
  if (!std::isfinite(rep.predicted_roll_rms_deg)) rep.predicted_roll_sigma_deg = nan;
}

double frame_rotation_deg(const Mat2& K) {
  // K = R P with P symmetric: K00 + K11 = cos(t) tr P, K10 - K01 = sin(t) tr P.
  return std::atan2(K(1, 0) - K(0, 1), K(0, 0) + K(1, 1)) * kDeg;
}

}  // namespace magcal::detail
