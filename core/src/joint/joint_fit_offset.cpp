// The joint fit with the centres on the azimuth-offset model (see
// joint_fit_terms.hpp). The model's centres are linear in its 6 parameters
// beta = (b, m, n): set i's centre in its frame is z_i = G_i beta + d_i, so
// the free fit's per-set terms (accumulate) give the model's system by the
// chain rule, and the passes over the samples are the free fit's own.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "util/dense_least_squares.hpp"
#include "joint/joint_fit_terms.hpp"

namespace magcal::detail {

namespace {

using MatX = Eigen::MatrixXd;
using VecX = Eigen::VectorXd;
using Mat26 = Eigen::Matrix<double, 2, 6>;
using Vec6 = Eigen::Matrix<double, 6, 1>;
// The longest Gauss-Newton step from a start taken as near (frame units):
// the free fit's centres are next to the model's where the model holds.
constexpr double kNearModelStep = 1e-2;

// z_i = G_i beta + d_i: beta in frame units about the sets' mean start
// centre o, d_i = (o - c0_i) / s (small: no digits lost to a large hard iron).
struct OffsetModel {
  std::vector<Mat26> G;
  std::vector<Vec2> d;
};

bool model_of(const std::vector<JointSet>& sets, const JointFrames& fr, OffsetModel* m) {
  const std::size_t n = sets.size();
  if (n < 5 || n > kOffsetModelMaxSets) return false;
  Vec2 o = Vec2::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(sets[i].azimuth_deg)) return false;
    o += fr.c0[i];
  }
  o /= double(n);
  m->G.resize(n), m->d.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double psi = sets[i].azimuth_deg * M_PI / 180.0;
    m->G[i] << 1, 0, std::cos(psi), 0, std::sin(psi), 0, 0, 1, 0, std::cos(psi), 0, std::sin(psi);
    m->d[i] = (o - fr.c0[i]) / fr.s;
  }
  return true;
}

// beta from centres z by least squares; false where the azimuths do not
// separate b, m and n. The x and y rows of G share one regressor
// u = (1, cos psi, sin psi), so the normal equations are two 3x3 systems
// with the same Gram matrix W = sum u u^T.
bool project(const OffsetModel& m, const std::vector<Vec2>& z, Vec6* beta) {
  Eigen::Matrix3d W = Eigen::Matrix3d::Zero();
  Eigen::Matrix<double, 3, 2> r = Eigen::Matrix<double, 3, 2>::Zero();
  for (std::size_t i = 0; i < m.G.size(); ++i) {
    const Eigen::Vector3d u(m.G[i](0, 0), m.G[i](0, 2), m.G[i](0, 4));
    W += u * u.transpose(), r += u * (z[i] - m.d[i]).transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(W, Eigen::EigenvaluesOnly);
  if (!(es.eigenvalues()(0) > 1e-3 * es.eigenvalues()(2))) return false;
  const Eigen::Matrix<double, 3, 2> x = W.inverse() * r;
  for (int k = 0; k < 3; ++k) (*beta)(2 * k) = x(k, 0), (*beta)(2 * k + 1) = x(k, 1);
  return beta->allFinite();
}

// Parameters (p, q, beta, e_0 .. e_n-1) and the JointParams they stand for.
JointParams params_of(const OffsetModel& m, const VecX& x) {
  const std::size_t n = m.G.size();
  JointParams t;
  t.p = x(0), t.q = x(1);
  const Vec6 beta = x.segment<6>(2);
  for (std::size_t i = 0; i < n; ++i) t.z.push_back(m.G[i] * beta + m.d[i]), t.e.push_back(x(8 + Eigen::Index(i)));
  return t;
}

// The model's Gauss-Newton system from the free fit's blocks.
void model_system(const OffsetModel& m, const JointSystem& H, MatX& A, VecX& g) {
  const std::size_t n = m.G.size();
  const Eigen::Index dim = 8 + Eigen::Index(n);
  A.setZero(dim, dim), g.setZero(dim);
  A.block<2, 2>(0, 0) = H.shared;
  g.head<2>() = H.shared_grad;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Index e = 8 + Eigen::Index(i);
    const Mat26& G = m.G[i];
    const Eigen::Matrix<double, 2, 3>& C = H.coupling[i];
    const Eigen::Matrix3d& B = H.block[i];
    A.block<2, 6>(0, 2) += C.leftCols<2>() * G;
    A.block<2, 1>(0, e) = C.col(2);
    A.block<6, 6>(2, 2) += G.transpose() * B.topLeftCorner<2, 2>() * G;
    A.block<6, 1>(2, e) = G.transpose() * B.topRightCorner<2, 1>();
    A(e, e) = B(2, 2);
    g.segment<6>(2) += G.transpose() * H.grad[i].head<2>();
    g(e) = H.grad[i](2);
  }
  A = A.selfadjointView<Eigen::Upper>();
}

bool valid_offset(const VecX& x) {
  if (!x.allFinite() || !(x(0) > 0)) return false;
  for (Eigen::Index k = 8; k < x.size(); ++k)
    if (!(x(k) > 0)) return false;
  return true;
}

}  // namespace

bool fit_on_offset_model(const std::vector<JointSet>& sets, const JointFrames& fr, int max_iterations, bool near,
                         JointParams& t, double* cost) {
  OffsetModel m;
  Vec6 beta;
  if (!model_of(sets, fr, &m) || !project(m, t.z, &beta)) return false;
  const std::size_t n = sets.size();
  VecX x(8 + Eigen::Index(n));
  x(0) = t.p, x(1) = t.q, x.segment<6>(2) = beta;
  for (std::size_t i = 0; i < n; ++i) x(8 + Eigen::Index(i)) = t.e[i];
  if (!valid_offset(x)) return false;
  const DenseSystem system = [&](const VecX& at, MatX* A, VecX* g) {
    if (!A) return accumulate(sets, fr, params_of(m, at), nullptr);
    JointSystem H;
    const double c = accumulate(sets, fr, params_of(m, at), &H);
    model_system(m, H, *A, *g);
    return c;
  };
  if (near) {
    if (!gauss_newton_dense(system, valid_offset, x, kNearModelStep)) return false;
    t = params_of(m, x);
    if (cost) *cost = accumulate(sets, fr, t, nullptr);
    return true;
  }
  const double c = levenberg_marquardt_dense(system, valid_offset, x, std::max(1, max_iterations));
  if (!std::isfinite(c)) return false;
  t = params_of(m, x);
  if (cost) *cost = c;
  return true;
}

bool refit_on_offset_model(const std::vector<JointSet>& sets, const JointFrames& fr, int max_iterations,
                           JointParams& t, CentreModelTest* test) {
  *test = CentreModelTest();
  OffsetModel m;
  Vec6 beta;
  if (!model_of(sets, fr, &m) || !project(m, t.z, &beta)) return false;
  const std::size_t n = sets.size();
  const double free_cost = accumulate(sets, fr, t, nullptr);
  const double noise = robust_noise_variance(sets, fr, t, 3 * n + 2);  // the free fit's
  if (!(double(frame_samples_used(sets, fr)) > double(2 + 3 * n)) || !(noise > 0)) return false;
  JointParams on = t;
  double cost = 0;
  if (!fit_on_offset_model(sets, fr, max_iterations, true, on, &cost) &&
      !fit_on_offset_model(sets, fr, max_iterations, false, on, &cost))
    return false;
  test->tried = true;
  test->dof = int(2 * n - 6);
  test->limit = chi2_95(test->dof);
  // The free fit is the model's minimum with 2 n - 6 constraints released:
  // its cost can only be lower (to rounding), and the difference over the
  // noise variance is chi-square with that many degrees of freedom where the
  // model holds.
  test->ratio = std::max(0.0, cost - free_cost) / noise;
  test->accepted = test->ratio <= test->limit;
  if (test->accepted) t = on;
  return test->accepted;
}

}  // namespace magcal::detail
