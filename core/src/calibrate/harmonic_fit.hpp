// The harmonic centre model, fitted once (calibrate/harmonic_fit.cpp). Not installed.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "magcal/geometry.hpp"

namespace magcal::detail {

// c_i = b + m cos psi_i + n sin psi_i over the sets' centres: the one fit
// behind both the report's azimuth offset (and b where the model's is
// chosen) and the prediction, so the b used and the covariance that chose
// it are the same fit's (docs/method.md, "One harmonic fit").
struct HarmonicFit {
  bool fitted = false;    // the azimuths separate b, m and n: the terms and their covariance exist
  bool spread = false;    // ... and spread enough around the circle to stand for b and the heading
  bool weighted = false;  // each centre weighed by its own covariance (4+ centres, every covariance known)
  Vec2 b{0, 0}, m{0, 0}, n{0, 0};  // input units
  double tau2 = 0;  // excess scatter per axis added to every centre's covariance, input units^2
  int tau_dof = 0;  // its degrees of freedom (0: taken from the drift between turns)
  Eigen::Matrix<double, 6, 6> cov = Eigen::Matrix<double, 6, 6>::Zero();  // of [b; m; n], input units^2
};

// azimuth_deg: one per centre, all finite (else nothing is fitted);
// centre_cov: each centre's covariance from its fit (zero, non-finite or
// not positive definite where it could not be computed); turn_var: the drift between
// the turns of a set, per axis (TurnStatistics), the excess scatter with
// three azimuths, which leave no residual to measure it. Thread safe.
HarmonicFit fit_harmonic_centres(const std::vector<double>& azimuth_deg, const std::vector<Vec2>& centres,
                                 const std::vector<Mat2>& centre_cov, double turn_var);

}  // namespace magcal::detail
