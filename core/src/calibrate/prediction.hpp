// What the centres say about b, the predicted error and the grade (calibrate/diagnostics.cpp, calibrate/prediction.cpp). Not installed.
#pragma once

#include <cstddef>
#include <vector>

#include "calibrate/harmonic_fit.hpp"
#include "magcal/calibration.hpp"

namespace magcal::detail {

// What the centres say about b's two estimators and about a new turn's
// centre (calibrate/prediction.cpp). Covariances in input units^2.
struct BiasStatistics {
  Mat2 scatter = Mat2::Zero();   // the centres' scatter about their mean beyond their noise
  int scatter_dof = 0;
  Mat2 mean_cov = Mat2::Zero();  // the mean's covariance from its noise and that scatter
  Mat2 mean_cov_total = Mat2::Zero();  // the mean's squared error, the coupling it keeps included (less its noise)
  Mat2 mean_cov_expected = Mat2::Zero();  // the same as the prediction expects it (the coupling's uncertainty in)
  double turn_var = 0;           // drift between turns of a set, per axis
  double tau2 = 0;               // excess scatter about the centre model, per axis (drift)
  int tau_dof = 0;
  HarmonicFit harmonic;          // the harmonic model (harmonic.fitted: there is one)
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

// Drift between the turns of a set, per axis, from the sets' turn centre
// spreads (0 where no set holds two turns).
double turn_variance(const std::vector<double>& turn_spread);
// harmonic: the one fit of the centres' harmonic model (harmonic_fit.hpp);
// radius2: each set's calibrated radius^2 (its ellipse through K).
BiasStatistics bias_statistics(const std::vector<double>& azimuth_deg, const std::vector<Vec2>& centres,
                               const std::vector<Mat2>& centre_cov, double turn_var, const HarmonicFit& harmonic,
                               const std::vector<double>& radius2);
// Whether the harmonic model's b has the lower expected squared error.
bool harmonic_b_is_better(const BiasStatistics& s);
// CalibrationReport::along_circle_unseen from the sets' headings and arcs.
bool along_circle_unseen(const CalibrationReport& r);
// Fills the report's predicted errors and their budget (needs K, b,
// output_radius, azimuth_offset and the per-set residuals in place).
void predict_error(CalibrationReport& rep, const std::vector<EllipseUncertainty>& unc, const BiasStatistics& s,
                   const std::vector<TurnStatistics>& turns);
// Angle of the rotation in K's polar decomposition, degrees.
double frame_rotation_deg(const Mat2& K);

// The quality grade A..E from the report's figures.
Quality grade(const CalibrationReport& r);

}  // namespace magcal::detail
