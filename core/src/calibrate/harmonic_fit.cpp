// c_i = b + m cos psi_i + n sin psi_i by generalised least squares with the
// excess scatter tau^2, one fit for the report and the prediction
// (docs/method.md, "One harmonic fit").
#include "calibrate/harmonic_fit.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace magcal::detail {

namespace {

// Smallest singular value over the largest below which the fit is not
// computed: the covariance inverts A^T W A, whose condition number is the
// square of this ratio's inverse (1e12 keeps about 4 digits in a double).
constexpr double kFitLimit = 1e-6;
// Below this ratio the azimuths are bunched on one side: the terms are an
// extrapolation, kept for the prediction (their covariance says how poor),
// not offered as the azimuth offset or as b (bias harmonic refuses them).
constexpr double kSpreadLimit = 0.1;

// A covariance that was computed: finite and positive definite (the fit's
// uncertainty is left at zero where it could not be computed).
bool known(const Mat2& C) { return C.allFinite() && C(0, 0) > 0 && C.determinant() > 0; }

// Lt with Lt^T Lt = C^-1, for C positive definite: W = C^-1 = [[a, b], [b, d]],
// its Cholesky factor L = [[sqrt a, 0], [b / sqrt a, sqrt(d - b^2 / a)]].
Mat2 whitener(const Mat2& C) {
  const double det = C.determinant();
  const double a = C(1, 1) / det, b = -C(0, 1) / det, d = C(0, 0) / det;
  const double l11 = std::sqrt(a), l21 = b / l11, l22 = std::sqrt(std::max(d - l21 * l21, 0.0));
  Mat2 Lt;
  Lt << l11, l21, 0, l22;
  return Lt;
}

// The GLS solve on whitened rows (minimise sum |L_i^T (c_i - A_i x)|^2,
// x = [b; m; n], A_i = [I, cos psi_i I, sin psi_i I]) and x's covariance
// (A_w^T A_w)^-1 = V S^-2 V^T from the same SVD. Dynamic sizes: the same
// SVD the other fits use, no second instantiation in the wasm build.
bool solve_whitened(const std::vector<double>& az, const std::vector<Vec2>& c, const std::vector<Mat2>& C,
                    double tau2, HarmonicFit& h) {
  const std::size_t n = az.size();
  Eigen::MatrixXd Aw(2 * n, 6), Yw(2 * n, 1);
  for (std::size_t i = 0; i < n; ++i) {
    Mat2 Ci = C[i] + tau2 * Mat2::Identity();
    // No known covariance and no excess scatter: a tiny ridge keeps the
    // (equal) weights finite.
    if (!(Ci.determinant() > 0)) Ci += (1e-12 * (1 + c[i].squaredNorm())) * Mat2::Identity();
    const Mat2 Lt = whitener(Ci);
    const double psi = az[i] * M_PI / 180.0;
    Eigen::Matrix<double, 2, 6> Ai;
    Ai << Mat2::Identity(), std::cos(psi) * Mat2::Identity(), std::sin(psi) * Mat2::Identity();
    Aw.middleRows(2 * i, 2) = Lt * Ai;
    Yw.middleRows(2 * i, 2) = Lt * c[i];
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> w(Aw, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const auto s = w.singularValues();
  if (!(s(5) > kFitLimit * s(0))) return false;
  const Eigen::MatrixXd x = w.solve(Yw);
  // Plain loops: no new product expression in the wasm build.
  const Eigen::MatrixXd& Vs = w.matrixV();
  Eigen::Matrix<double, 6, 6> V;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) {
      double v = 0;
      for (int k = 0; k < 6; ++k) v += Vs(i, k) * Vs(j, k) / (s(k) * s(k));
      V(i, j) = v;
    }
  if (!x.allFinite() || !V.allFinite()) return false;
  h.b = Vec2(x(0, 0), x(1, 0)), h.m = Vec2(x(2, 0), x(3, 0)), h.n = Vec2(x(4, 0), x(5, 0));
  h.cov = V;
  return true;
}

}  // namespace

HarmonicFit fit_harmonic_centres(const std::vector<double>& az, const std::vector<Vec2>& c,
                                 const std::vector<Mat2>& cov, double turn_var) {
  HarmonicFit h;
  const std::size_t n = az.size();
  if (n < 3 || c.size() != n || cov.size() != n) return h;
  for (double a : az)
    if (!std::isfinite(a)) return h;
  Eigen::MatrixXd A(n, 3), Y(n, 2);
  for (std::size_t i = 0; i < n; ++i) {
    const double psi = az[i] * M_PI / 180.0;
    A(i, 0) = 1, A(i, 1) = std::cos(psi), A(i, 2) = std::sin(psi);
    Y(i, 0) = c[i].x(), Y(i, 1) = c[i].y();
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const auto sv = svd.singularValues();
  if (!(sv(2) > kFitLimit * sv(0))) return h;
  // A centre whose covariance could not be computed has no known weight:
  // rather than trust it most, every centre gets the known ones' mean, so
  // the weights are equal (the unweighted fit's b) and the covariance is
  // that of centres of the typical noise.
  std::vector<Mat2> C(cov);
  Mat2 mean = Mat2::Zero();
  std::size_t n_known = 0;
  for (const Mat2& Ci : cov)
    if (known(Ci)) mean += Ci, ++n_known;
  if (n_known) mean /= double(n_known);
  const bool all_known = n_known == n;
  if (!all_known) std::fill(C.begin(), C.end(), mean);
  // tau^2 by the method of moments from the unweighted residuals (4+
  // centres); three centres fit exactly and leave none, so the drift
  // between turns is the one measure of the excess there is.
  double tau2 = std::max(turn_var, 0.0);
  if (n > 3) {
    const Eigen::MatrixXd R = Y - A * svd.solve(Y);
    const double dof = double(n - 3);
    double tr = 0;
    for (const Mat2& Ci : C) tr += Ci.trace();
    tau2 = std::max(0.0, (R.squaredNorm() - tr * dof / double(n)) / (2 * dof));
    h.tau_dof = int(n - 3);
  }
  h.tau2 = tau2;
  if (solve_whitened(az, c, C, tau2, h)) {
    // Three centres are fitted exactly whatever the weights.
    h.weighted = all_known && n > 3;
  } else {
    // Weights so uneven that the whitened rows lose the conditioning the
    // azimuths have: equal weights, as for an unknown covariance.
    if (!all_known) return h;
    std::fill(C.begin(), C.end(), mean);
    if (!solve_whitened(az, c, C, tau2, h)) return h;
  }
  h.fitted = true;
  h.spread = sv(2) > kSpreadLimit * sv(0);
  return h;
}

}  // namespace magcal::detail
