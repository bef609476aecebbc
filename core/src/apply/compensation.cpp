#include "magcal/compensation.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <cstring>

namespace magcal {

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
