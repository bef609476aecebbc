// Levenberg-Marquardt and Gauss-Newton on a small dense least-squares
// problem given by its normal equations: the joint fit's refits on the
// azimuth-offset and centre-drift models (at most a few hundred
// parameters). One out-of-line copy for both, so that the wasm module
// carries the dense solver once. Not installed.
#pragma once

#include <Eigen/Core>
#include <functional>

namespace magcal::detail {

// The cost at x and, where A and g are given, the normal equations there:
// A = J^T J, g = J^T r (cost = r^T r).
using DenseSystem = std::function<double(const Eigen::VectorXd& x, Eigen::MatrixXd* A, Eigen::VectorXd* g)>;
// Whether x is inside the parameters' domain (finite, radii positive, ...).
using DenseValid = std::function<bool(const Eigen::VectorXd& x)>;

// Levenberg-Marquardt from x (at most max_iterations accepted steps, stop on
// a step below 1e-10), then up to six Gauss-Newton steps below 1e-6 to
// polish. Returns the cost at the x left; x stays valid.
double levenberg_marquardt_dense(const DenseSystem& system, const DenseValid& valid, Eigen::VectorXd& x,
                                 int max_iterations);

// Undamped Gauss-Newton from a start next to the minimum. Convergence is
// linear with a rate of about 1e-3 (see joint_fit.cpp's gauss_newton), so a
// step below 1e-6 is taken without another pass: what is left is about 1e-9
// relative, four orders below the statistical error of K on a million
// samples, and a full-data pass saved (2 instead of 3 on 8 x 100,000).
// False, x unchanged, when a step is longer than `max_step` (the start was
// not near enough), leaves `valid`, raises the cost, or ten steps do not
// bring it below 1e-6.
bool gauss_newton_dense(const DenseSystem& system, const DenseValid& valid, Eigen::VectorXd& x, double max_step);

}  // namespace magcal::detail
