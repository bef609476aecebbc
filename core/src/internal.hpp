// Pieces of calibrate() that live in their own files. Not installed.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "magcal/calibration.hpp"

namespace magcal::detail {

// A sample's place in its set, -1/2 (first) to 1/2 (last): the clock of a
// centre that drifts linearly over the set.
inline double set_time(std::size_t i, std::size_t count) { return (double(i) + 0.5) / double(count) - 0.5; }

// Every k-th used sample of `p` (k chosen so that at most about `most`
// remain), interleaved: the coarse stage of the long-capture fits, which
// converge on it and then finish on all samples. `time` (may be null):
// each kept sample's set_time.
inline std::vector<double> strided_used(const PointSpan& p, std::size_t used, std::size_t most,
                                        std::vector<double>* time = nullptr) {
  const std::size_t stride = (used + most - 1) / most;
  std::vector<double> sub;
  sub.reserve(2 * (used / stride + 1));
  if (time) time->clear();
  for (std::size_t i = 0, u = 0; i < p.count; ++i)
    if (p.used(i) && u++ % stride == 0) {
      sub.push_back(p.xy[2 * i]), sub.push_back(p.xy[2 * i + 1]);
      if (time) time->push_back(set_time(i, p.count));
    }
  return sub;
}

// Marks clipped samples (core/src/saturation.cpp): explicit limits when
// low < high, else a plateau at a channel's extreme value that the ellipse
// fitted to the other samples would go beyond (a natural, quantised extreme
// repeats its value too, but the curve turns there). Samples the span
// excludes are set in `mask` as well and never count. Returns how many
// samples were marked as clipped.
std::size_t mark_saturated(const PointSpan& p, double low, double high, std::vector<std::uint8_t>& mask);

// Robust refit: drops samples whose Sampson distance exceeds sigma_k robust
// sigmas (MAD) and refits, until nothing changes (at most 5 rounds).
Result<EllipseFit> robust_fit(const PointSpan& p, std::vector<std::uint8_t>& mask, FitMethod method,
                              double sigma_k, int max_iterations, std::size_t* rejected);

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

// c_i = b + m cos(psi_i) + n sin(psi_i), least squares; with `cov` (one
// centre covariance per azimuth, all positive definite) weighted by their
// inverses (generalised least squares), else unweighted.
AzimuthOffset fit_azimuth_offset(const std::vector<double>& azimuth_deg, const std::vector<Vec2>& centres,
                                 const std::vector<Mat2>* cov = nullptr);

// What the centres say about b's two estimators and about a new turn's
// centre (core/src/prediction.cpp). Covariances in input units^2.
struct BiasStatistics {
  Mat2 scatter = Mat2::Zero();   // the centres' scatter about their mean beyond their noise
  int scatter_dof = 0;
  Mat2 mean_cov = Mat2::Zero();  // the mean's covariance from its noise and that scatter
  Mat2 mean_cov_total = Mat2::Zero();  // the mean's squared error, the coupling it keeps included (less its noise)
  Mat2 mean_cov_expected = Mat2::Zero();  // the same as the prediction expects it (the coupling's uncertainty in)
  double turn_var = 0;           // drift between turns of a set, per axis
  double tau2 = 0;               // excess scatter about the harmonic model, per axis (drift)
  int tau_dof = 0;
  bool harmonic_valid = false;
  Vec2 b{0, 0}, m{0, 0}, n{0, 0};
  Eigen::Matrix<double, 6, 6> harmonic_cov = Eigen::Matrix<double, 6, 6>::Zero();  // of [b; m; n]
  Mat2 coupling = Mat2::Zero();  // the coupling offset's covariance over a new, uniform azimuth
  // The field's geometry (docs/method.md, section 9): the calibrated radius^2
  // over the azimuth, rho^2 = r0 + rc cos 2psi + rs sin 2psi, and where its
  // 2psi term shows the north, the coupling as one vector u cos(psi - psi_n).
  bool radius_model = false, radius_full = false;  // full: both 2psi terms seen
  double r0 = 0, rc = 0, rs = 0, rho2_mean = 0, rho2_min = 0, rho2_max = 0;
  double w0 = 1;                 // mean over a new azimuth of rho_mean^2 / rho^2 (1: one radius)
  bool constrained = false;
  double psi_n = 0;              // radians
  Vec2 u{0, 0};
  Mat2 u_cov = Mat2::Zero();
  double coupling_rel_sd = 0;    // relative standard error of the coupling's variance
};

// One set's turns fitted on their own: the spread of their centres and the
// residual about them (not about the set's one ellipse, which drift between
// turns inflates). spread and residual_ms are 0 with fewer than two turns.
struct TurnStatistics {
  double spread = 0;       // RMS distance of the turn centres from their mean
  double residual_ms = 0;  // mean square geometric residual about each turn's ellipse, input units^2
  std::size_t samples = 0;
  // (1.4826 MAD)^2 of the Sampson distances about the set's final ellipse:
  // the typical noise, which spikes the outlier rule kept do not inflate.
  double robust_ms = 0;
  // The lag-1 autocorrelation of those Sampson distances in sample order
  // (signed), clamped to [0, 0.99]; CalibrationReport::residual_correlation.
  double correlation = 0;
};

// radius2: each set's calibrated radius^2 (its ellipse through K).
BiasStatistics bias_statistics(const std::vector<double>& azimuth_deg, const std::vector<Vec2>& centres,
                               const std::vector<Mat2>& centre_cov, const std::vector<double>& turn_spread,
                               const std::vector<double>& radius2);
// Whether the harmonic model's b has the lower expected squared error.
bool harmonic_b_is_better(const BiasStatistics& s);
// Fills the report's predicted errors and their budget (needs K, b,
// output_radius, azimuth_offset and the per-set residuals in place).
// CalibrationReport::along_circle_unseen from the sets' headings and arcs.
bool along_circle_unseen(const CalibrationReport& r);
void predict_error(CalibrationReport& rep, const std::vector<EllipseUncertainty>& unc, const BiasStatistics& s,
                   const std::vector<TurnStatistics>& turns);
// Angle of the rotation in K's polar decomposition, degrees.
double frame_rotation_deg(const Mat2& K);

Quality grade(const CalibrationReport& r);

// "set 3 (azimuth 135 deg)", "set 3 (north)" for a label, "set 3 (azimuth unknown)".
std::string set_label(std::size_t i, double azimuth_deg, const std::string& label = {});

}  // namespace magcal::detail
