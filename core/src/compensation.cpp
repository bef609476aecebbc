#include "magcal/compensation.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <cstring>

namespace magcal {

const char* k_form_name(KForm f) noexcept {
  switch (f) {
    case KForm::symmetric: return "symmetric";
    case KForm::document: return "document";
    case KForm::document_raw: return "document_raw";
  }
  return "unknown";
}

bool parse_k_form(const char* name, KForm* out) noexcept {
  if (!name || !out) return false;
  if (std::strcmp(name, "symmetric") == 0) return *out = KForm::symmetric, true;
  if (std::strcmp(name, "document") == 0) return *out = KForm::document, true;
  if (std::strcmp(name, "document_raw") == 0) return *out = KForm::document_raw, true;
  return false;
}

const char* radius_mode_name(RadiusMode r) noexcept {
  switch (r) {
    case RadiusMode::mean: return "mean";
    case RadiusMode::unit: return "unit";
    case RadiusMode::reference: return "reference";
  }
  return "unknown";
}

bool parse_radius_mode(const char* name, RadiusMode* out) noexcept {
  if (!name || !out) return false;
  for (RadiusMode r : {RadiusMode::mean, RadiusMode::unit, RadiusMode::reference})
    if (std::strcmp(name, radius_mode_name(r)) == 0) return *out = r, true;
  return false;
}

void canonical_eigen(const Mat2& Q, Mat2* U, Vec2* lambda) {
  Eigen::SelfAdjointEigenSolver<Mat2> es(Q);
  Vec2 lam = es.eigenvalues();
  Mat2 V = es.eigenvectors();
  if (V.determinant() < 0) V.col(1) = -V.col(1);  // a proper rotation, never a reflection
  // Among the four proper rotations that diagonalise Q, take the one closest
  // to the identity (angle in (-45, 45]); a 90 degree step swaps the eigenvalues.
  double theta = std::atan2(V(1, 0), V(0, 0));
  const double quarter = M_PI / 2;
  long k = std::lround(theta / quarter);
  double t = theta - k * quarter;
  if (t <= -M_PI / 4) t += quarter, --k;
  if (k % 2 != 0) std::swap(lam(0), lam(1));
  Mat2 R;
  R << std::cos(t), -std::sin(t), std::sin(t), std::cos(t);
  *U = R;
  *lambda = lam;
}

Mat2 compensation_matrix(const Mat2& Q, double R, KForm form) {
  if (form == KForm::document_raw) {
    Eigen::SelfAdjointEigenSolver<Mat2> es(Q);
    return R * es.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal() * es.eigenvectors().transpose();
  }
  Mat2 U;
  Vec2 lam;
  canonical_eigen(Q, &U, &lam);
  const Mat2 root = lam.cwiseMax(0.0).cwiseSqrt().asDiagonal();
  if (form == KForm::document) return R * root * U.transpose();
  return R * U * root * U.transpose();
}

Mat2 rotation_part(const Mat2& K) {
  Eigen::JacobiSVD<Mat2> svd(K, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat2 W = svd.matrixU() * svd.matrixV().transpose();
  return W;
}

double shape_error(const Mat2& K, const Mat2& S_true) {
  const Mat2 M0 = K * S_true;
  const double d = std::abs(M0.determinant());
  if (!(d > 0)) return INFINITY;
  const Mat2 M = M0 / std::sqrt(d);
  return (M.transpose() * M - Mat2::Identity()).norm();
}

}  // namespace magcal
