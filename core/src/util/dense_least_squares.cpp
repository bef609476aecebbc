#include "util/dense_least_squares.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <utility>

namespace magcal::detail {

using MatX = Eigen::MatrixXd;
using VecX = Eigen::VectorXd;

double levenberg_marquardt_dense(const DenseSystem& system, const DenseValid& valid, VecX& x, int max_iterations) {
  MatX A, An;
  VecX g, gn;
  double cost = system(x, &A, &g);
  double lambda = 1e-3;
  for (int it = 0; it < max_iterations; ++it) {
    bool improved = false, done = false;
    for (int tries = 0; tries < 12 && !improved; ++tries) {
      MatX D = A;
      D.diagonal() += lambda * A.diagonal().cwiseMax(1e-12);
      const VecX step = D.ldlt().solve(-g);
      const VecX xn = x + step;
      if (!step.allFinite() || !valid(xn)) { lambda *= 8; continue; }
      const double cn = system(xn, &An, &gn);
      if (cn <= cost) {
        done = step.norm() < 1e-10;
        x = xn, cost = cn;
        std::swap(A, An), std::swap(g, gn);
        lambda = std::max(lambda / 4, 1e-12);
        improved = true;
      } else {
        lambda *= 8;
      }
    }
    if (!improved || done) break;
  }
  // Polish as the free fit does: stop on the step, not on a flat cost.
  for (int k = 0; k < 6; ++k) {
    const VecX step = A.ldlt().solve(-g);
    if (!step.allFinite() || step.norm() > 1e-6 || !valid(x + step)) break;
    x += step;
    cost = system(x, &A, &g);
    if (step.norm() < 1e-15) break;
  }
  return cost;
}

bool gauss_newton_dense(const DenseSystem& system, const DenseValid& valid, VecX& x, double max_step) {
  MatX A, An;
  VecX g, gn, cur = x;
  double cost = system(cur, &A, &g);
  for (int k = 0; k < 10; ++k) {
    const VecX step = A.ldlt().solve(-g);
    if (!step.allFinite() || step.norm() > max_step || !valid(cur + step)) return false;
    if (step.norm() < 1e-6) {
      x = cur + step;
      return true;
    }
    const double cn = system(cur + step, &An, &gn);
    if (!(cn <= cost * (1 + 1e-9))) return false;
    cur += step, cost = cn;
    std::swap(A, An), std::swap(g, gn);
  }
  return false;  // not near after all: ten steps without converging
}

}  // namespace magcal::detail
