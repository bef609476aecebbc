// The joint fit: one shape shared by every set (joint/joint_fit.cpp). Not installed.
#pragma once

#include <Eigen/Dense>
#include <limits>
#include <vector>

#include "magcal/calibration.hpp"

namespace magcal::detail {

struct JointSet {
  PointSpan points;  // with the mask of the set
  Vec2 start_centre;
  double azimuth_deg = std::numeric_limits<double>::quiet_NaN();  // NaN: unknown
};

struct JointResult {
  Mat2 shape = Mat2::Identity();  // symmetric, det 1: (p - c_i)^T shape (p - c_i) = r_i^2
  std::vector<Vec2> centres;
  std::vector<double> radii;
  int iterations = 0;
  CentreModelTest centre_model;
  CentreModelTest centre_drift;
  std::vector<Vec2> drifts;  // per set, input units, when centre_drift.accepted (else empty)
};

// The joint fit's Gauss-Newton system (J^T J, J^T r), arrow-shaped: 2 shared
// shape parameters (p, q) and 3 per set (centre z_i, squared radius e_i)
// that couple only to the shared two. Stored as blocks, linear in the number
// of sets; a step is laid out as (p, q, z_0, e_0, z_1, e_1, ...).
struct JointSystem {
  Mat2 shared = Mat2::Zero();                         // (p, q) x (p, q)
  Vec2 shared_grad = Vec2::Zero();                    // (p, q)
  std::vector<Eigen::Matrix<double, 2, 3>> coupling;  // (p, q) x set i
  std::vector<Eigen::Matrix3d> block;                 // set i x set i
  std::vector<Eigen::Vector3d> grad;                  // set i
};

// Solves (H + lambda diag(max(diag H, 1e-12))) step = -g (lambda = 0: the
// undamped H) by eliminating each set's 3x3 block (LDLT): a 2x2 Schur
// complement onto (p, q), then back-substitution per set. O(sets) time and
// memory. `step` is resized to 2 + 3 sets; it may come out non-finite, which
// the caller checks. `work` (optional) is reused scratch.
void solve_joint_system(const JointSystem& s, double lambda, Eigen::VectorXd& step,
                        std::vector<Eigen::Matrix<double, 3, 2>>* work = nullptr);

// One shape shared by all sets, each with its own centre and radius: a
// linear (direct, ellipse-specific) pass over every set's moments, then
// Levenberg-Marquardt on Sampson distances of all samples together; then
// the centre models that `models` allows are tested (joint_fit_terms.hpp).
struct JointModels {
  int max_iterations = 100;
  bool offset_model = true;  // CalibrationOptions::offset_model
  bool centre_drift = true;  // CalibrationOptions::centre_drift
};
Result<JointResult> joint_fit(const std::vector<JointSet>& sets, const JointModels& models);

}  // namespace magcal::detail
