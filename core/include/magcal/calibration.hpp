// Multi-azimuth calibration: the document's MSE centre translation (steps
// 21-27), the traditional method, and a joint fit with one shared shape.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "magcal/compensation.hpp"
#include "magcal/coverage.hpp"
#include "magcal/ellipse_fit.hpp"
#include "magcal/geometry.hpp"
#include "magcal/line_counts.hpp"
#include "magcal/status.hpp"

namespace magcal {

enum class Method : int {
  mse = 0,          // the document: fit, mean centre, translate, refit, average K_i and b_i
  traditional = 1,  // fit each set, average K_i and b_i (no translation)
  joint = 2,        // one shape shared by all azimuths, per-azimuth centre and radius
};
constexpr int method_count = 3;  // values 0 .. method_count - 1; every layer loops over these

const char* method_name(Method m) noexcept;
bool parse_method(const char* name, Method* out) noexcept;

// How b is formed from the per-azimuth centres.
enum class BiasModel : int {
  mean = 0,      // b = mean of the b_i (the document, eq. 36)
  harmonic = 1,  // b from c_i = b + m cos(psi_i) + n sin(psi_i) (needs >= 3 distinct azimuths);
                 // with 4 or more, each c_i weighted by its covariance plus the scatter the
                 // noise does not explain (short noisy arcs weigh less, drift evens it out)
  automatic = 2, // harmonic where its predicted error of b (the centres' noise and their scatter,
                 // drift included) is lower than the mean's, else mean; for evenly spread
                 // azimuths and equal arcs the two agree
};
constexpr int bias_model_count = 3;

const char* bias_model_name(BiasModel b) noexcept;  // "mean", "harmonic", "automatic"
bool parse_bias_model(const char* name, BiasModel* out) noexcept;

struct CalibrationOptions {
  Method method = Method::joint;
  FitMethod fit = FitMethod::geometric;  // per-azimuth estimator (the start of the joint fit)
  KForm k_form = KForm::symmetric;
  RadiusMode radius = RadiusMode::mean;
  double reference_radius = 1.0;       // used when radius == reference; > 0
  BiasModel bias = BiasModel::automatic;
  double min_coverage_deg = 90.0;      // a set covering less fails with insufficient_coverage; [0, 360]
  bool reject_outliers = true;         // robust refit; rejected samples reported per azimuth
  double outlier_sigma = 5.0;          // rejection threshold in robust sigmas (MAD); > 0
  bool exclude_saturated = true;       // drop clipped samples (plateaus at the extremes)
  double saturation_low = 0, saturation_high = 0;  // explicit ADC limits when low < high; else auto
  int max_iterations = 100;            // geometric and joint refinement; 1..10000
  bool offset_model = true;            // joint: test the centres against the azimuth-offset model
  bool centre_drift = true;            // joint: test each set's centre for a drift during the set
  bool compute_uncertainty = true;    // standard errors and predicted roll error in the report (the
                                      // centre covariances the offset model weighs by are always computed)
};

// The document's configuration, kept by name: MSE translation, its least
// squares fit, its K form, the ellipse's own radius, b = mean.
CalibrationOptions document_options();
// Checks ranges; invalid_argument with the option's name.
Error validate(const CalibrationOptions& o);

// One azimuth's data as given to calibrate().
struct AzimuthInput {
  // Heading; only used by BiasModel::harmonic and reports. NaN: unknown (a
  // labelled set or a turn of an unlabelled log): the bias model is then
  // mean (automatic says so in the quality reasons; harmonic fails).
  double azimuth_deg = 0;
  PointSpan points;
  std::string label;                         // the set's name in reports and errors ("north", "turn 3"); may be empty
  std::uint64_t first_line = 0, last_line = 0;  // the source rows it came from (0: not from text)
};

struct AzimuthReport {
  double azimuth_deg = 0;  // NaN: unknown (see AzimuthInput)
  std::string label;
  std::uint64_t first_line = 0, last_line = 0;  // source rows, as given in AzimuthInput
  std::size_t samples = 0, used = 0;
  std::vector<std::uint32_t> outliers;   // indices into this set's samples
  std::vector<std::uint32_t> saturated;  // indices into this set's samples
  Vec2 raw_centre{0, 0};     // step 22
  Vec2 translation{0, 0};    // d_i = c_i - c* (step 24)
  Mat2 K = Mat2::Identity();  // K_i (step 26)
  Vec2 b{0, 0};              // b_i (step 26)
  Ellipse ellipse;           // the fit that produced K_i, b_i (translated data for mse)
  double radius = 0;         // mean radius of this azimuth's ellipse, input units
  double rms_algebraic = 0, rms_geometric = 0;
  Coverage coverage;
  double turn_centre_spread = 0;  // RMS distance of per-turn centres from their mean (turns >= 2)
  Vec2 centre_stderr{0, 0};       // standard error of this azimuth's centre
  Vec2 centre_drift{0, 0};        // the centre's motion from the set's first sample to its last (report.centre_drift accepted; else 0)
  double predicted_roll_rms_deg = 0;  // roll error the centre's uncertainty predicts
};

// One of the joint fit's tests of a model for its centres against the free
// fit (a constant centre per set), by the likelihood ratio of the two nested
// fits (docs/method.md, section 4):
// - centre_model: the centres on c(psi) = b + m cos psi + n sin psi (joint
//   fit, azimuths known, 5 to 64 sets, bias not mean); accepted where the
//   ratio is at most the limit (the centres follow it within their noise);
// - centre_drift: each set's centre moving linearly over the set (joint
//   fit, 1 to 64 sets each covering 300 degrees or more, residuals not
//   heavy-tailed, tried where the first is not accepted); accepted
//   where the ratio exceeds the limit (the drift is real) and the largest
//   drift over a set is at most drift_limit of the radius (a motion no
//   hard iron makes in one turn is the tilt of a hand-held turn, not a
//   drift) and the drift model's shape fits held-out sets better than the
//   free fit's (two or more sets). Real residuals are correlated (a tilting hand, a bent field):
//   the noise variance is widened by (1 + rho) / (1 - rho), rho their
//   lag-1 autocorrelation about the drift model, so that a test built for
//   white noise does not take every systematic residual for a drift.
struct CentreModelTest {
  bool tried = false;
  bool accepted = false;  // the fit is the model's
  double ratio = 0;       // the cost difference (>= 0) over the residuals' robust noise variance
  int dof = 0;            // its degrees of freedom: 2 sets - 6, or 2 sets
  double limit = 0;       // the 95% point of chi-square with dof degrees of freedom
  double correlation = 0; // centre_drift: the residuals' lag-1 autocorrelation (0 where not positive)
  double largest = 0;     // centre_drift: the largest drift over a set, a fraction of its radius
  double largest_limit = 0;  // centre_drift: the plausibility bound on `largest`
  // centre_drift, where the two tests above pass: the cost of the held-out
  // sets under the free fit's shape and under the drift model's (k-fold
  // over the sets); accepted only where the drift model's is lower.
  double held_out_free = 0, held_out_drift = 0;
};

struct AzimuthOffset {
  bool valid = false;  // needs >= 3 distinct azimuths that span the circle
  Vec2 b{0, 0}, m{0, 0}, n{0, 0};  // c(psi) = b + m cos psi + n sin psi
  bool weighted = false;  // fitted with each centre's covariance (short arcs weigh less), else unweighted
  bool used_for_b = false;  // b is the model's (harmonic, or automatic where its predicted error is lower)
  std::vector<double> roll_error_deg;  // per azimuth: the largest roll error the offset causes
};

struct Quality {
  char grade = 'A';  // A best .. E worst (limits::grade_band_deg: beyond 2 deg)
  std::vector<std::string> reasons;
};

struct CalibrationReport {
  Mat2 K = Mat2::Identity();
  Vec2 b{0, 0};
  CalibrationOptions options;
  std::vector<AzimuthReport> azimuths;  // input order
  Vec2 optimal_centre{0, 0};            // c* (step 23)
  // The document's figure: spread (max pairwise distance) of the calibrated
  // circle centres K (c_i - b), on the raw data and on the translated data.
  double centre_spread_raw = 0, centre_spread_translated = 0;
  Vec2 b_stderr{0, 0};
  Mat2 K_stderr = Mat2::Zero();  // one set: from the fit's covariance; several: from the spread of the K_i
  // The roll error a user will see, degrees RMS, on new turns at other
  // azimuths taken like this capture (its noise, its turns, its drift), with
  // the calibration applied as it is (no heading): sample noise, the
  // uncertainty of K and b, and the scatter of the centres across azimuths
  // and turns (axial coupling, drift). docs/method.md, section 9.
  double predicted_roll_rms_deg = 0;
  double predicted_roll_sigma_deg = 0;     // 1-sigma uncertainty of that prediction
  double predicted_heading_rms_deg = 0;    // the same with the heading known at run time (offset model
                                           // applied); NaN when no offset model was fitted
  double predicted_tracker_rms_deg = 0;    // the same with the run-time tracker (RollTracker, kalman)
  // The tracker's own rule, run on this capture, keeps the fixed calibration
  // for most of it (residuals not white, or above 2% of the radius): then
  // predicted_tracker_rms_deg is predicted_roll_rms_deg.
  bool tracker_holds_fixed = false;
  // The budget: predicted_roll_rms_deg is the root sum of squares of these.
  double roll_error_noise_deg = 0;    // a new turn's roll read from noisy samples (the residual)
  double roll_error_k_deg = 0;        // K's uncertainty (fit covariance, pooled over the sets)
  double roll_error_b_deg = 0;        // b's uncertainty (its estimator's covariance, scatter included)
  double roll_error_scatter_deg = 0;  // a new turn's own centre off b: coupling across azimuths, drift
  // The lag-1 autocorrelation of the residuals about each set's final
  // ellipse, in sample order, pooled by samples ([0, 0.99]). The
  // covariances behind roll_error_k_deg (and, with one set, b's) assume
  // independent residuals; where they are correlated (a tilting hand, a
  // field bent with the heading, coloured noise) those variances are
  // widened by (1 + it) / (1 - it).
  double residual_correlation = 0;
  // What the magnetometer alone cannot show here: an error that keeps the
  // calibrated circle round and bends the angle along it (a field bent
  // with the heading by a building or the rig's steel, a reference that
  // lags). Set where the capture cannot tell such an error apart at all:
  // one heading (a single arc) or headings unknown. The quality
  // reasons then say so and name what shows it (a reference: verify); the
  // grade is at best C.
  bool along_circle_unseen = false;
  // Angle of the rotation in K's polar decomposition K = R P (R a rotation,
  // P symmetric positive definite), degrees: every roll moves by it against
  // a frame-preserving K. 0 for the symmetric K form.
  double frame_rotation_deg = 0;
  double output_radius = 0;  // radius of the calibrated circle (mean over azimuths)
  AzimuthOffset azimuth_offset;
  Quality quality;
  int joint_iterations = 0;
  CentreModelTest centre_model;
  CentreModelTest centre_drift;
  // The text input the sets came from, when the caller parsed one (the
  // grade counts its rejected share); input_known false otherwise.
  bool input_known = false;
  LineCounts input;
};

// Calibrates from one set per azimuth (a set may hold several turns).
// Errors name the set ("set 3 (azimuth 135 deg): ..."). Thread safe;
// safe on untrusted input; no exception escapes.
Result<CalibrationReport> calibrate(const std::vector<AzimuthInput>& sets,
                                    const CalibrationOptions& options);
// The same, for sets parsed from text: `input` (the parser's counts) goes
// into the report, and the share of rejected lines into the grade.
Result<CalibrationReport> calibrate(const std::vector<AzimuthInput>& sets, const CalibrationOptions& options,
                                    const LineCounts& input);

}  // namespace magcal
