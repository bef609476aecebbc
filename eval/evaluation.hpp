// A fixed, seeded suite of simulated scenarios run through every method, so
// that accuracy claims can be reproduced by anyone (`magcal evaluate`).
// Not part of the library: it depends on the simulator's ground truth.
#pragma once

#include <string>
#include <vector>

#include "magcal/apply.hpp"
#include "magcal/calibration.hpp"
#include "magcal/simulator.hpp"

namespace magcal::eval {

struct Scenario {
  std::string name;
  SimOptions sim;                      // the fitting capture
  std::vector<double> coverage_deg;    // per-azimuth arc when not empty (partial turns)
};

struct MethodSpec {
  std::string name;
  CalibrationOptions options;
  // 0: calibrate(); 1: true K and b (the floor); 2: true K, mean of true fitting centres (an oracle);
  // 3: draws from the Cramér-Rao bound of the joint model (cramer_rao.hpp)
  int kind = 0;
};

struct RollError {
  double rms = 0, max = 0;
};

struct Row {
  std::string scenario, method;
  bool ok = false;
  std::string error;
  int failures = 0;  // seeds whose calibration failed
  RollError drift, nodrift, tracked, tracked_nodrift;
  RollError smoothed, smoothed_nodrift;  // the tracker's fixed-lag smoother (kSmoothLagDeg)
  RollError heading;  // no drift, with the fitted azimuth-dependent offset and a known heading
  RollError k_only;   // no drift, each held-out turn's true centre as b: the error of K alone
  double b_error = 0, k_shape = 0, spread_raw = 0, spread_translated = 0;
  // The report's prediction against what held-out turns taken like the
  // capture show (its noise, drift and turns; full turns at 8 new azimuths,
  // no outliers or clipping): means over seeds, in degrees RMS. Only for
  // calibrate() rows. heading: the offset model applied at the known
  // heading; tracker: the run-time tracker, turns 2-3 of 3.
  double pred_fixed = 0, obs_fixed = 0, pred_heading = 0, obs_heading = 0, pred_tracker = 0, obs_tracker = 0;
  int heading_runs = 0;               // seeds with an offset model (pred_heading, obs_heading over these)
  std::vector<double> ratio;          // per seed: observed / predicted, fixed
  std::vector<double> ratio_heading, ratio_tracker;
  int inside_band = 0;                // seeds whose observed lies within predicted +- its 1-sigma
  int grade_right = 0;                // seeds whose grade is the band of the observed error
  int runs = 0;                       // seeds with a report
  // calibrate() rows: per seed, which of the joint fit's optional models
  // the report took (CentreModelTest, AzimuthOffset::used_for_b).
  int centre_model_tried = 0, centre_model_accepted = 0;
  int centre_drift_tried = 0, centre_drift_accepted = 0;
  int bias_from_offset_model = 0;     // b from the harmonic offset model, not the mean of the centres
};

// The calibration summary over rows (predicted against observed).
std::string format_prediction_summary(
    const std::vector<Row>& rows,
    const std::string& title = "Predicted against observed (the default, held-out turns taken like the capture)");
// Every scenario of `magcal evaluate` (and its --no-coupling): the fixed
// suite, then, unless `fast`, the systematic ones; the model choices and a
// summary per group.
std::string run_suite(bool fast, bool no_coupling, bool systematic_only, int seeds);

// fast: the reduced set of the test suite. no_coupling: every scenario with
// the axial field coupling removed, so that the no-drift column measures the
// calibration and not the azimuth-dependent offset no fixed (K, b) removes.
std::vector<Scenario> scenarios(bool fast, bool no_coupling = false);
// The partial-turn arcs of "partial turns 120-270" without the axial
// coupling at rising noise: where averaging per-azimuth fits falls behind.
std::vector<Scenario> partial_noise_sweep();
// Captures that break the calibration's own assumptions (coloured noise, a
// wobbling roll axis, pauses, a heading-dependent field distortion, a
// temperature drift, x and y read one after the other at a fast spin). Their
// held-out turns carry the same condition, so the truth row shows what no
// 2-D calibration removes.
std::vector<Scenario> systematic_scenarios(bool no_coupling = false);
// Per scenario, the default against the document and the best methods and
// the bound, and which optional models the default's fit took.
std::string format_model_choices(const std::vector<Row>& rows);
std::vector<MethodSpec> methods();

// Held-out roll error of a calibration on turns at azimuths not used for
// fitting (22.5 degrees off the fitting ones), after removing one fixed
// reference offset. Scores turns 2.. of each held-out azimuth.
enum class Mode { fixed, tracked, smoothed, heading, true_centre };
RollError held_out_error(const Calibration& cal, const Simulation& held, Mode mode);

// Runs every method on every scenario over `seeds` seeds (means of the figures).
// Lag of the tracker's smoother in the evaluation, degrees of roll.
constexpr double kSmoothLagDeg = 180;
// Draws from the Cramér-Rao bound per seed for "best the data allow".
constexpr int kCramerRaoDraws = 40;

std::vector<Row> run(const std::vector<Scenario>& sc, const std::vector<MethodSpec>& ms, int seeds);

std::string format_table(const std::vector<Row>& rows);

}  // namespace magcal::eval
