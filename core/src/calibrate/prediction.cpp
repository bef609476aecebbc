// The roll error a user will see (docs/method.md, section 9): a budget of
// variances, each from what the capture itself shows, and the choice of b's
// model by the same figures.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "calibrate/prediction.hpp"

namespace magcal::detail {

namespace {

constexpr double kDeg = 180.0 / M_PI;

// A centre offset with covariance C (input units) seen through K on a circle
// of radius r: the roll error it causes, once per turn, RMS in radians^2.
double roll_var(const Mat2& K, const Mat2& C, double r) {
  if (!(r > 0)) return 0;
  return std::max(0.0, (K * C * K.transpose()).trace()) / (2 * r * r);
}

// New azimuths for the averages over the circle.
constexpr int kGrid = 72;

// rho_mean^2 / rho(psi)^2: an offset's roll error scales with 1 / rho at the
// azimuth it is seen at, and the in-plane field is smaller where the roll
// axis points north (the horizontal field is then along the axis).
double radius_weight(const BiasStatistics& s, double psi) {
  if (!s.radius_model) return 1;
  double v = s.r0 + s.rc * std::cos(2 * psi) + s.rs * std::sin(2 * psi);
  v = std::min(std::max(v, 0.5 * s.rho2_min), 2 * s.rho2_max);
  return s.rho2_mean / v;
}

// The mean over a new azimuth of f(psi) * radius_weight(psi).
template <class F>
double over_circle(const BiasStatistics& s, F f) {
  double sum = 0;
  for (int k = 0; k < kGrid; ++k) {
    const double psi = 2 * M_PI * (k + 0.5) / kGrid;
    sum += f(psi) * radius_weight(s, psi);
  }
  return sum / kGrid;
}

// rho^2 = r0 + rc cos 2psi + rs sin 2psi over the sets' azimuths (least
// squares): with the roll axis horizontal at azimuth psi, the in-plane field
// is the vertical field and the horizontal one across the axis, so rho^2 =
// V^2 + H^2 sin^2(psi - psi_n). Needs 3 azimuths that separate the 2psi terms.
void fit_radius_model(const std::vector<double>& az, const std::vector<double>& rho2, BiasStatistics& s) {
  const std::size_t n = az.size();
  double sum = 0;
  s.rho2_min = std::numeric_limits<double>::infinity(), s.rho2_max = 0;
  for (double r : rho2) sum += r, s.rho2_min = std::min(s.rho2_min, r), s.rho2_max = std::max(s.rho2_max, r);
  s.rho2_mean = n ? sum / double(n) : 0;
  if (n < 3 || !(s.rho2_min > 0)) return;
  Eigen::MatrixXd A(n, 3), y(n, 1);
  for (std::size_t i = 0; i < n; ++i) {
    const double psi = az[i] * M_PI / 180.0;
    A(i, 0) = 1, A(i, 1) = std::cos(2 * psi), A(i, 2) = std::sin(2 * psi), y(i, 0) = rho2[i];
  }
  // Azimuths 90 degrees apart see one of the two 2psi terms only: the
  // minimum-norm solution leaves the other at 0 (rank 2), and the north
  // (the constrained coupling below) is then not known.
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeThinU | Eigen::ComputeThinV);
  svd.setThreshold(0.05);
  if (svd.rank() < 2) return;
  const Eigen::MatrixXd x = svd.solve(y);
  if (!x.allFinite() || !(x(0, 0) > 0)) return;
  s.radius_model = true;
  s.radius_full = svd.rank() == 3;
  s.r0 = x(0, 0), s.rc = x(1, 0), s.rs = x(2, 0);
  s.w0 = over_circle(s, [](double) { return 1.0; });
}

// c_i = b + u cos(psi_i - psi_n), generalised least squares with the excess
// scatter tau^2 (per axis) that makes the residuals fit: the coupling is a
// share of the field along the roll axis, H cos(psi - psi_n), the same
// vector u at every azimuth. psi_n comes from the radius model, so this needs
// 2 parameters where b + m cos psi + n sin psi needs 4, and on azimuths
// bunched on one side it is what pins the coupling at all. False where the
// radius does not show the north; tau^2 goes to *tau2_out.
bool fit_constrained_coupling(const std::vector<double>& az, const std::vector<Vec2>& c, const std::vector<Mat2>& cov,
                              BiasStatistics& s, double* tau2_out) {
  const std::size_t n = az.size();
  if (!s.radius_full || n < 3) return false;
  const double amp = std::hypot(s.rc, s.rs);
  // The radius must vary enough over the azimuth to show the north (0.2% of rho^2).
  if (!(amp > 2e-3 * s.r0)) return false;
  s.psi_n = 0.5 * std::atan2(-s.rs, -s.rc);
  Eigen::MatrixXd A(n, 2), Y(n, 2);
  double tr = 0;
  for (std::size_t i = 0; i < n; ++i) {
    A(i, 0) = 1, A(i, 1) = std::cos(az[i] * M_PI / 180.0 - s.psi_n);
    Y(i, 0) = c[i].x(), Y(i, 1) = c[i].y();
    tr += cov[i].allFinite() ? cov[i].trace() : 0;
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeThinU | Eigen::ComputeThinV);
  if (!(svd.singularValues()(1) > 1e-3 * svd.singularValues()(0))) return false;
  const Eigen::MatrixXd R = Y - A * svd.solve(Y);
  const double dof = double(n - 2);
  const double tau2 = std::max(0.0, (R.squaredNorm() - tr * dof / double(n)) / (2 * dof));
  Eigen::MatrixXd info = Eigen::MatrixXd::Zero(4, 4), rhs = Eigen::MatrixXd::Zero(4, 1);
  for (std::size_t i = 0; i < n; ++i) {
    Mat2 C = (cov[i].allFinite() ? cov[i] : Mat2::Zero()) + tau2 * Mat2::Identity();
    if (!(C.determinant() > 0)) C += (1e-12 * (1 + c[i].squaredNorm())) * Mat2::Identity();
    Eigen::MatrixXd Ai(2, 4);
    Ai << Mat2::Identity(), std::cos(az[i] * M_PI / 180.0 - s.psi_n) * Mat2::Identity();
    const Eigen::MatrixXd AtW = Ai.transpose() * Eigen::MatrixXd(Mat2(C.inverse()));
    info += AtW * Ai;
    rhs += AtW * Eigen::MatrixXd(c[i]);
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> w(info, Eigen::ComputeThinU | Eigen::ComputeThinV);
  if (!(w.singularValues()(3) > 1e-12 * w.singularValues()(0))) return false;
  const Eigen::MatrixXd V = w.solve(Eigen::MatrixXd::Identity(4, 4));
  const Eigen::MatrixXd x = w.solve(rhs);
  if (!V.allFinite() || !x.allFinite()) return false;
  s.constrained = true;
  s.u = Vec2(x(2, 0), x(3, 0));
  s.u_cov = V.block(2, 2, 2, 2);
  *tau2_out = tau2;
  return true;
}

}  // namespace

double turn_variance(const std::vector<double>& turn_spread) {
  // Drift between the turns of a set, per axis: what a set of one turn
  // cannot show and a harmonic fit of three azimuths has no residual for.
  double turn_var = 0;
  int nt = 0;
  for (double t : turn_spread)
    if (t > 0) turn_var += t * t / 2, ++nt;
  return nt ? turn_var / nt : 0;
}

BiasStatistics bias_statistics(const std::vector<double>& az, const std::vector<Vec2>& c,
                               const std::vector<Mat2>& cov, double turn_var, const HarmonicFit& h,
                               const std::vector<double>& radius2) {
  BiasStatistics s;
  const std::size_t n = az.size();
  if (n == 0) return s;
  bool known = true;
  for (double a : az) known = known && std::isfinite(a);
  if (known) fit_radius_model(az, radius2, s);
  else fit_radius_model({}, radius2, s);
  Mat2 mean_cov = Mat2::Zero();
  Vec2 cbar = Vec2::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const Mat2 C = cov[i].allFinite() ? cov[i] : Mat2::Zero();
    mean_cov += C, cbar += c[i];
  }
  mean_cov /= double(n), cbar /= double(n);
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
  s.mean_cov_total = s.mean_cov_expected = s.mean_cov;
  // The harmonic model (fitted once, harmonic_fit.cpp): its b's covariance,
  // and the coupling (m, n) with theirs.
  if (!h.fitted) return s;
  s.harmonic = h;
  s.tau2 = h.tau2, s.tau_dof = h.tau_dof;
  const double tau2 = h.tau2;
  const Eigen::MatrixXd V = h.cov;
  Eigen::MatrixXd x(6, 1);
  x << h.b, h.m, h.n;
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
  // What the prediction expects of the mean's error: its noise and the
  // coupling it keeps, the latter as its expected square given the
  // estimate, beta beta^T + its covariance (the mean over what the coupling
  // may be; where the azimuths do not pin the coupling, that uncertainty is
  // part of the error to expect). The choice above keeps the estimate less
  // its noise, which is unbiased for the comparison of the two estimators.
  s.mean_cov_expected = mean_noise / double(n * n) + Mat2(beta * beta.transpose()) + beta_noise;
  // A new azimuth, uniform on the circle: the coupling's expected variance
  // there, E[m m^T] cos^2 + E[n n^T] sin^2 + (E[m n^T] + E[n m^T]) sin cos with
  // E[m m^T] = m m^T + V_m (as for beta), weighed by the radius there.
  const Mat2 Vm = V.block<2, 2>(2, 2), Vn = V.block<2, 2>(4, 4), Vmn = V.block<2, 2>(2, 4);
  const Vec2 &m = h.m, &nn = h.n;
  const double wc = over_circle(s, [](double p) { return 2 * std::cos(p) * std::cos(p); });
  const double ws = over_circle(s, [](double p) { return 2 * std::sin(p) * std::sin(p); });
  const double wcs = over_circle(s, [](double p) { return 2 * std::sin(p) * std::cos(p); });
  s.coupling = (wc * (m * m.transpose() + Vm) + ws * (nn * nn.transpose() + Vn) +
                wcs * (m * nn.transpose() + nn * m.transpose() + Vmn + Vmn.transpose()) / 2) /
               2;
  const double q = (m.squaredNorm() + nn.squaredNorm()) / 2, vq = (Vm.trace() + Vn.trace()) / 2;
  s.coupling_rel_sd = q + vq > 0 ? std::sqrt(2 * q * vq + vq * vq) / (q + vq) : 0;
  // Where the radius shows the north, the coupling as one vector: on
  // azimuths bunched on one side m and n are an extrapolation each, the one
  // vector u much less so. It replaces both the coupling and what the mean
  // keeps of it (beta = u mean(cos(psi_i - psi_n))), and the drift.
  double tau2c = 0;
  if (fit_constrained_coupling(az, c, cov, s, &tau2c)) {
    double mcos = 0;
    for (double a : az) mcos += std::cos(a * M_PI / 180.0 - s.psi_n);
    mcos /= double(n);
    const Vec2 bc = s.u * mcos;
    Mat2 noise_c = Mat2::Zero();
    for (std::size_t i = 0; i < n; ++i)
      noise_c += (cov[i].allFinite() ? cov[i] : Mat2::Zero()) + tau2c * Mat2::Identity();
    s.mean_cov_expected = noise_c / double(n * n) + Mat2(bc * bc.transpose()) + mcos * mcos * s.u_cov;
    const double psi_n = s.psi_n;
    const double wu = over_circle(s, [psi_n](double p) { return 2 * std::pow(std::cos(p - psi_n), 2); });
    s.coupling = wu * (s.u * s.u.transpose() + s.u_cov) / 2;
    s.tau2 = tau2c;
    s.tau_dof = int(n - 2);
    const double uu = s.u.squaredNorm(), vu = s.u_cov.trace();
    s.coupling_rel_sd = uu + vu > 0 ? std::sqrt(4 * uu * vu / 2 + vu * vu / 2) / (uu + vu) : 0;
  }
  return s;
}

bool harmonic_b_is_better(const BiasStatistics& s) {
  if (!s.harmonic.fitted) return false;
  return s.harmonic.cov.block<2, 2>(0, 0).trace() < s.mean_cov_total.trace();
}

void predict_error(CalibrationReport& rep, const std::vector<EllipseUncertainty>& unc, const BiasStatistics& s,
                   const std::vector<TurnStatistics>& turns) {
  const std::size_t n = rep.azimuths.size();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  double r = rep.output_radius;
  // Sample noise: the residual relative to the radius, pooled by samples. A
  // new turn's roll is read from such samples. Where a set holds several
  // turns, the residual about each turn's own ellipse: the set's one ellipse
  // also has the drift between its turns in its residual, which the drift
  // terms below count already.
  double ss = 0, w = 0, inv_shape = 0, sum_shape2 = 0;
  bool shape_known = true;
  for (std::size_t i = 0; i < n; ++i) {
    const AzimuthReport& a = rep.azimuths[i];
    const bool own_turns = i < turns.size() && turns[i].samples > 0 && turns[i].residual_ms > 0;
    double ms = own_turns ? std::min(turns[i].residual_ms, a.rms_geometric * a.rms_geometric)
                          : a.rms_geometric * a.rms_geometric;
    // Heavy tails (a mean square more than twice the robust one) are spikes
    // the outlier rule kept: a new turn's roll is read from typical samples
    // (and the tracker gates spikes), so the robust scale stands for them.
    if (i < turns.size() && turns[i].robust_ms > 0 && ms > 2 * turns[i].robust_ms) ms = turns[i].robust_ms;
    if (a.radius > 0) ss += double(a.used) * ms / (a.radius * a.radius), w += double(a.used);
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
  // Correlated residuals: a covariance computed as if each residual were
  // independent is too small by (1 + rho) / (1 - rho) (an AR(1) series of
  // m terms carries about m (1 - rho) / (1 + rho) independent ones).
  double rho = 0, rho_w = 0;
  for (std::size_t i = 0; i < n && i < turns.size(); ++i)
    rho += turns[i].correlation * double(rep.azimuths[i].used), rho_w += double(rep.azimuths[i].used);
  rep.residual_correlation = rho_w > 0 ? rho / rho_w : 0;
  const double widen = (1 + rep.residual_correlation) / (1 - rep.residual_correlation);
  const double k_var = shape_known ? widen * shape_var / 8 : nan;
  // b: its estimator's covariance (the model's or the mean's), a constant
  // offset seen on the radius of each new azimuth (w0).
  const Mat2 Cb = rep.azimuth_offset.used_for_b ? Mat2(s.harmonic.cov.block<2, 2>(0, 0)) : s.mean_cov_expected;
  // With one set b's covariance is the ellipse fit's alone, which the
  // correlation widens like K's; with several it holds the centres' own
  // scatter, measured as it is.
  const double b_var = (n == 1 ? widen : 1.0) * s.w0 * roll_var(rep.K, Cb, r);
  // A new turn's centre off the true b: the coupling at a new azimuth and
  // the drift of a turn, from the harmonic fit where there is one, else
  // from the centres' scatter about their mean (which then is all there is
  // to know of it: one set shows neither and the prediction leaves it out).
  const Mat2 drift = (s.w0 * ((s.harmonic.fitted ? s.tau2 : 0.0) + s.turn_var)) * Mat2::Identity();
  const Mat2 Cs = s.harmonic.fitted ? Mat2(s.coupling + drift) : Mat2(s.w0 * s.scatter + drift);
  const double scatter_var = roll_var(rep.K, Cs, r);
  const double coupling_var = s.harmonic.fitted ? roll_var(rep.K, s.coupling, r) : 0;
  rep.roll_error_noise_deg = std::sqrt(noise_var) * kDeg;
  rep.roll_error_k_deg = std::sqrt(k_var) * kDeg;
  rep.roll_error_b_deg = std::sqrt(b_var) * kDeg;
  rep.roll_error_scatter_deg = std::sqrt(scatter_var) * kDeg;
  const double total = noise_var + k_var + b_var + scatter_var;
  rep.predicted_roll_rms_deg = std::sqrt(total) * kDeg;
  // Its uncertainty: each variance measured from few numbers has a relative
  // error of about sqrt(2 / dof); the noise from many samples is known well;
  // the coupling's from the standard error of its estimate.
  auto rel = [](int dof) { return dof > 0 ? std::sqrt(2.0 / dof) : 1.0; };
  const int dof_s = s.harmonic.fitted ? std::max(s.tau_dof, 0) + 2 : s.scatter_dof;
  const double u2 = std::pow(0.1 * noise_var, 2) + std::pow(0.3 * (std::isfinite(k_var) ? k_var : 0), 2) +
                    std::pow(rel(s.scatter_dof) * b_var, 2) + std::pow(rel(dof_s) * (scatter_var - coupling_var), 2) +
                    std::pow(std::max(s.coupling_rel_sd, rel(dof_s)) * coupling_var, 2);
  rep.predicted_roll_sigma_deg =
      total > 0 ? std::max(0.5 * std::sqrt(u2) / total, 0.1) * rep.predicted_roll_rms_deg : 0;
  // Heading known: the offset model applied, so what is left of the centre
  // is the model's own error (b, m, n averaged over a new azimuth) and the drift.
  if (rep.azimuth_offset.valid && s.harmonic.fitted) {
    const auto& V = s.harmonic.cov;
    const Mat2 Ch = s.w0 * (V.block<2, 2>(0, 0) + (V.block<2, 2>(2, 2) + V.block<2, 2>(4, 4)) / 2) + drift;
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
  // per axis for three turns); else, where the joint fit found the centres
  // drifting within their sets, from that motion (one turn's step per
  // set); else from the scatter between one-turn sets (a set's centre is
  // 1.25 steps' variance away from the start), which also holds whatever
  // the centre model leaves unexplained.
  double step2 = s.tau2 / 1.25;
  if (s.turn_var > 0) {
    step2 = 1.5 * s.turn_var;
  } else if (rep.centre_drift.accepted && n > 0) {
    double v2 = 0;
    for (const AzimuthReport& a : rep.azimuths) v2 += a.centre_drift.squaredNorm();
    step2 = v2 / double(2 * n);
  }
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
