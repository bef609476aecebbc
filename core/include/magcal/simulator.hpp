// A dual-axis magnetometer on a rolling carrier, with ground truth
// (docs/method.md, section 1). Seeded and reproducible: the same options give the
// same samples on every platform (its own PRNG and Gaussian, no <random>
// distributions, whose output differs between standard libraries).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "magcal/geometry.hpp"
#include "magcal/status.hpp"

namespace magcal {

struct SimOptions {
  std::uint64_t seed = 1;
  std::vector<double> azimuths_deg{0, 45, 90, 135, 180, 225, 270, 315};
  int turns_per_azimuth = 1;        // 1..1000
  int samples_per_turn = 360;       // 8..1e7
  double sample_rate_hz = 100;      // timestamps only
  // Earth field in the sensor's units (counts before the sensitivity matrix).
  double field_horizontal = 2000, field_vertical = 2500;
  // Sensitivity S = Rot(soft_iron_angle) diag(scale_x, scale_y) Rot(-soft_iron_angle) * N(non_orthogonality).
  double scale_x = 1.0, scale_y = 0.8, soft_iron_angle_deg = 25, non_orthogonality_deg = 3;
  Vec2 hard_iron{1500, -900};        // the true b, counts
  Vec2 axial_coupling{0.06, -0.04};  // fraction of the axial field H_h cos(psi) seen in x, y
  double drift_per_turn = 0;         // std dev of the random walk of the offset per turn, counts
  double noise = 4;                  // Gaussian noise std dev, counts
  double quantisation = 1;           // ADC step, counts (0 = none)
  double roll_rate_variation = 0.3;  // roll rate = mean * (1 + v sin(phase)); 0 <= v < 1
  double coverage_deg = 360;         // arc per turn (a partial turn when < 360)
  double outlier_fraction = 0;       // share of samples replaced by spikes
  double outlier_magnitude = 3000;   // spike size, counts
  double saturation = 0;             // clip |h_m| per axis at this level when > 0
  double start_roll_deg = -1;        // roll at the start of each set; < 0: random
  // Systematic departures from the calibration's own model, as real
  // hand-held recordings have them; each off by default (docs/evaluation.md,
  // "Scenarios that break the simulator's assumptions").
  // Each axis's noise is AR(1): e_j = r e_(j-1) + sqrt(1 - r^2) w_j, the same
  // marginal std `noise`, restarted (stationary) at each set. [0, 0.999]
  double noise_correlation = 0;
  // The roll axis tilts in the world, its two tilt components W sin(360 t + a)
  // and W cos(540 t + c) degrees (t in turns of time, a and c random per set),
  // mixing the field along the axis into the plane. [0, 20] deg
  double wobble_deg = 0;
  // Stretches per turn where the roll stands still (evenly spread over the
  // turn's motion); together they hold pause_fraction of the turn's samples.
  int pauses_per_turn = 0;           // [0, 100]
  double pause_fraction = 0.25;      // (0, 0.9]
  // The in-plane field's direction is bent by d = D (sin r + cos(2r + psi))
  // at roll r and azimuth psi, its length kept (the calibrated circle stays
  // round): D is the RMS of d over an even turn. [0, 10] deg
  double distortion_deg = 0;
  // Gain and zero offset change linearly with time over the whole capture:
  // each sample is (1 + P/100 (u - 1/2)) (S h + b), u from 0 at its first
  // sample to 1 at its last; the truth is the capture's middle. [-20, 20] %
  double temperature_drift_pct = 0;
  // y is read this fraction of a sample period after x: at a fast spin the
  // two axes see the field at different rolls. [0, 1]
  double xy_skew = 0;
};

struct SimTurn {
  double azimuth_deg = 0;
  int turn = 0;            // 0-based turn index within the azimuth
  std::size_t first = 0;   // index of its first sample in the set
  std::size_t count = 0;
  Vec2 true_centre{0, 0};  // centre of this turn's ellipse (mean over the turn's drift; without wobble)
};

struct SimSet {
  double azimuth_deg = 0;
  std::vector<double> xy;          // interleaved measured samples
  std::vector<double> t_s;         // timestamps, seconds
  // The carrier's roll, degrees: the angle the in-plane field has in an
  // ideal turn. Wobble and distortion move the measured field's angle off
  // it by what no 2-D calibration removes.
  std::vector<double> true_roll_deg;
  std::vector<SimTurn> turns;
  double true_radius = 0;          // |h| in the sensor plane (field units)
};

struct SimTruth {
  // h_m = S (h + axial + drift) + b; with the x/y skew S also holds the
  // skew's mean phase lag of y (its row 2 times a rotation), which a
  // calibration absorbs: there h_m = S h + S0 (axial + drift) + b.
  Mat2 S = Mat2::Identity();
  Mat2 K = Mat2::Identity();  // S^-1
  Vec2 b{0, 0};               // zero bias (hard iron + offset)
  Vec2 m{0, 0}, n{0, 0};      // centre(psi) = b + m cos psi + n sin psi
};

struct Simulation {
  SimTruth truth;
  std::vector<SimSet> sets;
};

Error validate(const SimOptions& o);
Result<Simulation> simulate(const SimOptions& o);

// Deterministic generator used by the simulator and the evaluation
// (xoshiro256**, seeded by splitmix64).
class Rng {
 public:
  explicit Rng(std::uint64_t seed);
  std::uint64_t next();
  double uniform();   // [0, 1)
  double gaussian();  // N(0, 1), Box-Muller with its own sin/cos-free polar form
 private:
  std::uint64_t s_[4];
};

}  // namespace magcal
