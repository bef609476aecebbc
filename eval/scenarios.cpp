// The scenarios of `magcal evaluate` and the methods it runs on each
// (eval/evaluation.hpp): the fixed suite, the partial-noise sweep and the
// captures that break the calibration's assumptions.
#include "evaluation.hpp"

#include <cmath>

#include "magcal/limits.hpp"

namespace magcal::eval {
namespace {

SimOptions base() {
  SimOptions o;
  o.noise = 4;
  o.drift_per_turn = 0;
  return o;
}

}  // namespace

std::vector<Scenario> scenarios(bool fast, bool no_coupling) {
  std::vector<Scenario> v;
  auto add = [&](const char* name, SimOptions o, std::vector<double> cov = {}) { v.push_back({name, o, cov}); };
  SimOptions o = base();
  { SimOptions c = o; c.noise = 1; c.axial_coupling = Vec2::Zero(); add("clean", c); }
  { SimOptions c = o; c.drift_per_turn = 20; add("typical", c); }
  { SimOptions c = o; c.axial_coupling = Vec2(0.3, -0.15); c.drift_per_turn = 60; add("strong drift", c); }
  { SimOptions c = o; c.hard_iron = Vec2(9000, -6000); add("hard iron 3x field", c); }
  { SimOptions c = o; c.hard_iron = Vec2(2300, -1300); add("hard iron ~ field", c); }
  { SimOptions c = o; add("partial turns 120-270", c, {120, 270, 180, 150, 240, 200, 130, 260}); }
  // The same arcs where they matter: noisier, and without the axial
  // coupling whose azimuth-dependent offset otherwise sets the floor.
  // Noise 11 counts is 0.39% of the mean calibrated radius (2860 counts),
  // the mean sample noise of the three HMC5883L recordings that
  // tests/core/test_real_data.cpp reads (0.28-0.61%); the default 4 is 0.14%.
  { SimOptions c = o; c.noise = 11; c.axial_coupling = Vec2::Zero();
    add("partial turns, HMC5883L noise (11), no coupling", c, {120, 270, 180, 150, 240, 200, 130, 260}); }
  { SimOptions c = o; c.noise = 30; c.axial_coupling = Vec2::Zero();
    add("partial turns, noise 30, no coupling", c, {120, 270, 180, 150, 240, 200, 130, 260}); }
  { SimOptions c = o; c.outlier_fraction = 0.03; add("outliers 3%", c); }
  { SimOptions c = o; c.saturation = 4200; add("ADC saturation", c); }
  { SimOptions c = o; c.azimuths_deg = {0, 120, 240}; add("3 azimuths", c); }
  { SimOptions c = o; c.azimuths_deg = {0, 90, 180, 270}; add("4 azimuths", c); }
  { SimOptions c = o; c.azimuths_deg = {0, 20, 40, 60, 80, 100, 120}; add("uneven azimuths", c); }
  // Bunched on one side with drift between turns: extrapolating the offset
  // model to the far side amplifies the drift (its b about twice as far off
  // as the mean's), where the mean only keeps the coupling.
  { SimOptions c = o; c.azimuths_deg = {0, 15, 30, 45, 60, 75}; c.drift_per_turn = 40;
    add("bunched azimuths, drift", c); }
  { SimOptions c = o; c.noise = 60; add("high noise", c); }
  { SimOptions c = o; c.turns_per_azimuth = 3; c.drift_per_turn = 20; add("3 turns per azimuth", c); }
  { SimOptions c = o; c.scale_y = 0.995; c.non_orthogonality_deg = 0.2; add("near-circular", c); }
  { SimOptions c = o; c.scale_x = 0.8; c.scale_y = 1.0; c.soft_iron_angle_deg = 0.5; c.non_orthogonality_deg = 0.3;
    add("major axis near y", c); }
  if (no_coupling)
    for (auto& s : v) s.sim.axial_coupling = Vec2::Zero();
  if (fast) {
    std::vector<Scenario> f;
    for (auto& s : v)
      if (s.name == "clean" || s.name == "typical" || s.name == "outliers 3%" || s.name == "partial turns 120-270" ||
          s.name == "partial turns, noise 30, no coupling" || s.name == "ADC saturation" ||
          s.name == "partial turns, HMC5883L noise (11), no coupling" ||
          s.name == "major axis near y")
        f.push_back(s);
    return f;
  }
  return v;
}

std::vector<Scenario> partial_noise_sweep() {
  std::vector<Scenario> v;
  for (int noise : {4, 8, 12, 16, 24, 30}) {
    SimOptions c = base();
    c.noise = noise;
    c.axial_coupling = Vec2::Zero();
    v.push_back({"partial turns 120-270, no coupling, noise " + std::to_string(noise), c,
                 {120, 270, 180, 150, 240, 200, 130, 260}});
  }
  return v;
}

std::vector<Scenario> systematic_scenarios(bool no_coupling) {
  std::vector<Scenario> v;
  auto add = [&](const char* name, SimOptions o) { v.push_back({name, o, {}}); };
  const SimOptions o = base();
  // The noise level of the HMC5883L recordings (11 counts,
  // tests/core/test_real_data.cpp), correlated over about 20 samples
  // (1 / (1 - 0.95)): their calibrated radius less a 4th-order series in the
  // roll has a lag-1 autocorrelation of 0.84-0.99 (docs/evaluation.md).
  { SimOptions c = o; c.noise = 11; c.noise_correlation = 0.95; add("coloured noise (AR(1) 0.95, noise 11)", c); }
  { SimOptions c = o; c.wobble_deg = 2; add("wobbling roll axis (2 deg)", c); }
  { SimOptions c = o; c.pauses_per_turn = 3; c.pause_fraction = 0.3; add("pauses (3 per turn, 30% still)", c); }
  { SimOptions c = o; c.distortion_deg = 1; add("field distortion (1 deg RMS)", c); }
  { SimOptions c = o; c.temperature_drift_pct = 2; add("temperature drift (2% over the capture)", c); }
  { SimOptions c = o; c.samples_per_turn = 24; c.xy_skew = 0.5; add("x/y skew (0.5 sample, 24 samples a turn)", c); }
  if (no_coupling)
    for (auto& s : v) s.sim.axial_coupling = Vec2::Zero();
  return v;
}

std::vector<MethodSpec> methods() {
  std::vector<MethodSpec> v;
  v.push_back({"truth (floor)", {}, 1});
  v.push_back({"oracle (true K, mean true centre)", {}, 2});
  v.push_back({"best the data allow", {}, 3});
  CalibrationOptions d = document_options();
  CalibrationOptions t = d;
  t.method = Method::traditional;
  v.push_back({"traditional (lsq)", t, 0});
  CalibrationOptions raw = d;
  raw.k_form = KForm::document_raw;
  v.push_back({"document as printed (raw eigenvectors)", raw, 0});
  v.push_back({"document (mse, lsq)", d, 0});
  CalibrationOptions lit = d;
  lit.fit = FitMethod::lsq_origin;
  v.push_back({"document literal (lsq at origin)", lit, 0});
  CalibrationOptions ds = d;
  ds.k_form = KForm::symmetric;
  v.push_back({"mse lsq symmetric K", ds, 0});
  CalibrationOptions dir = ds;
  dir.fit = FitMethod::direct;
  v.push_back({"mse direct", dir, 0});
  CalibrationOptions tau = ds;
  tau.fit = FitMethod::taubin;
  v.push_back({"mse taubin", tau, 0});
  CalibrationOptions geo = CalibrationOptions();
  geo.method = Method::mse;
  v.push_back({"mse geometric robust", geo, 0});
  CalibrationOptions mean_b = CalibrationOptions();
  mean_b.bias = BiasModel::mean;
  v.push_back({"joint robust, bias mean", mean_b, 0});
  v.push_back({"joint robust (default)", CalibrationOptions(), 0});
  return v;
}

}  // namespace magcal::eval
