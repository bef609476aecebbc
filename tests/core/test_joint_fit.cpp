// The joint fit's block solve (Schur complement onto the shared shape, then
// back-substitution per set) against a dense LDLT of the same system, and the
// joint fit on many short sets (linear in their number).
#include <doctest/doctest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <vector>

#include "helpers.hpp"
#include "joint/joint_fit.hpp"

using namespace magcal;
using detail::JointSystem;

namespace {

// An arrow-shaped system as accumulate() builds one: per set, `m` rank-1
// updates of random 5-vectors (p, q, z.x, z.y, e) with gradient pieces, the
// shared (p, q) block summed over sets. `scale` spreads the magnitudes of the
// parameters' columns, as the real problem has them.
JointSystem random_system(std::size_t n, int m, unsigned seed, double scale, Eigen::MatrixXd* dense,
                          Eigen::VectorXd* g) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> N(0, 1);
  JointSystem s;
  s.coupling.resize(n), s.block.resize(n), s.grad.resize(n);
  const int np = 2 + 3 * static_cast<int>(n);
  dense->setZero(np, np);
  g->setZero(np);
  const double col[5] = {1, scale, 1 / scale, 1, scale * scale};
  for (std::size_t i = 0; i < n; ++i) {
    Eigen::Matrix<double, 5, 5> h = Eigen::Matrix<double, 5, 5>::Zero();
    Eigen::Matrix<double, 5, 1> gl = Eigen::Matrix<double, 5, 1>::Zero();
    for (int k = 0; k < m; ++k) {
      Eigen::Matrix<double, 5, 1> j;
      for (int a = 0; a < 5; ++a) j(a) = N(rng) * col[a];
      const double r = N(rng);
      h += j * j.transpose();
      gl += j * r;
    }
    s.shared += h.topLeftCorner<2, 2>();
    s.shared_grad += gl.head<2>();
    s.coupling[i] = h.topRightCorner<2, 3>();
    s.block[i] = h.bottomRightCorner<3, 3>();
    s.grad[i] = gl.tail<3>();
    const int base = 2 + 3 * static_cast<int>(i);
    const int idx[5] = {0, 1, base, base + 1, base + 2};
    for (int a = 0; a < 5; ++a) {
      (*g)(idx[a]) += gl(a);
      for (int b = 0; b < 5; ++b) (*dense)(idx[a], idx[b]) += h(a, b);
    }
  }
  return s;
}

// The solve the joint fit had before: damped dense LDLT.
Eigen::VectorXd dense_step(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, double lambda) {
  Eigen::MatrixXd A = H;
  if (lambda != 0) A.diagonal() += lambda * H.diagonal().cwiseMax(1e-12);
  return A.ldlt().solve(-g);
}

}  // namespace

TEST_CASE("joint fit: the block solve matches a dense LDLT to 1e-12 relative") {
  for (std::size_t n : {1u, 2u, 7u, 40u})
    for (int m : {5, 12})
      for (double scale : {1.0, 30.0})
        for (double lambda : {0.0, 1e-3, 1.0, 512.0}) {
          CAPTURE(n);
          CAPTURE(m);
          CAPTURE(scale);
          CAPTURE(lambda);
          Eigen::MatrixXd H;
          Eigen::VectorXd g;
          const JointSystem s = random_system(n, m, static_cast<unsigned>(n * 31 + m), scale, &H, &g);
          const Eigen::VectorXd ref = dense_step(H, g, lambda);
          Eigen::VectorXd step;
          std::vector<Eigen::Matrix<double, 3, 2>> work;
          detail::solve_joint_system(s, lambda, step, &work);
          REQUIRE(step.size() == ref.size());
          REQUIRE(step.allFinite());
          // Relative to the dense step, and the residual of the system itself.
          CHECK((step - ref).norm() <= 1e-12 * ref.norm());
          Eigen::MatrixXd A = H;
          if (lambda != 0) A.diagonal() += lambda * H.diagonal().cwiseMax(1e-12);
          CHECK((A * step + g).norm() <= 1e-12 * (A.norm() * step.norm() + g.norm()));
          // Without scratch: the same bits.
          Eigen::VectorXd again;
          detail::solve_joint_system(s, lambda, again);
          CHECK((again.array() == step.array()).all());
        }
}

TEST_CASE("joint fit: a singular set block gives a non-finite or finite step, never a crash") {
  Eigen::MatrixXd H;
  Eigen::VectorXd g;
  JointSystem s = random_system(3, 5, 7, 1.0, &H, &g);
  s.block[1].setZero();
  s.coupling[1].setZero();
  s.grad[1].setZero();
  Eigen::VectorXd step;
  detail::solve_joint_system(s, 0, step);
  CHECK(step.size() == 11);
  detail::solve_joint_system(s, 1e-3, step);
  CHECK(step.allFinite());
}

TEST_CASE("joint fit: thousands of five-sample sets share one shape") {
  // Full turns of 5 samples on one ellipse, the centre moving with azimuth:
  // the shared shape is recovered, each set keeps its own centre.
  const std::size_t n = 3000;
  Ellipse e;
  e.semi_major = 500, e.semi_minor = 400, e.angle_deg = 25;
  std::vector<std::vector<double>> xy(n);
  std::vector<detail::JointSet> sets(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double az = 360.0 * double(i) / double(n) * M_PI / 180;
    e.centre = Vec2(100 + 20 * std::cos(az), -50 + 20 * std::sin(az));
    xy[i] = test::ellipse_points(e, 5, 7.0 * double(i % 13));
    sets[i] = {PointSpan{xy[i].data(), 5}, e.centre + Vec2(3, -2)};
  }
  auto r = detail::joint_fit(sets, {50});
  REQUIRE(r.ok());
  const Mat2 Q = r.value.shape;
  CHECK(Q.determinant() == doctest::Approx(1).epsilon(1e-9));
  // The true shape with det 1: axes 500 and 400 at 25 degrees.
  const double t = 25 * M_PI / 180;
  Mat2 R;
  R << std::cos(t), -std::sin(t), std::sin(t), std::cos(t);
  const Mat2 D = Vec2(1 / (500.0 * 500.0), 1 / (400.0 * 400.0)).asDiagonal();
  Mat2 Qt = R * D * R.transpose();
  Qt /= std::sqrt(Qt.determinant());
  CHECK((Q - Qt).norm() < 1e-8);
  for (std::size_t i = 0; i < n; i += 97) {
    const double az = 360.0 * double(i) / double(n) * M_PI / 180;
    CHECK((r.value.centres[i] - Vec2(100 + 20 * std::cos(az), -50 + 20 * std::sin(az))).norm() < 1e-6);
    CHECK(r.value.radii[i] == doctest::Approx(std::sqrt(500.0 * 400.0)).epsilon(1e-9));
  }
}
