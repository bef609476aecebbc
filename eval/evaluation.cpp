#include "evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <map>

#include "cramer_rao.hpp"
#include "magcal/compensation.hpp"
#include "magcal/limits.hpp"
#include "magcal/tracker.hpp"

namespace magcal::eval {
namespace {

SimOptions base() {
  SimOptions o;
  o.noise = 4;
  o.drift_per_turn = 0;
  return o;
}

Simulation simulate_scenario(const Scenario& s, std::uint64_t seed) {
  SimOptions o = s.sim;
  o.seed = seed;
  if (s.coverage_deg.empty()) return simulate(o).value;
  Simulation all;
  for (std::size_t i = 0; i < o.azimuths_deg.size(); ++i) {
    SimOptions one = o;
    one.azimuths_deg = {o.azimuths_deg[i]};
    one.coverage_deg = s.coverage_deg[i % s.coverage_deg.size()];
    one.seed = seed * 1000 + i;
    auto r = simulate(one).value;
    all.truth = r.truth;
    all.sets.push_back(std::move(r.sets[0]));
  }
  return all;
}

Simulation held_out(const Scenario& s, std::uint64_t seed, bool drift) {
  SimOptions o = base();
  const SimOptions& f = s.sim;
  o.scale_x = f.scale_x, o.scale_y = f.scale_y, o.soft_iron_angle_deg = f.soft_iron_angle_deg;
  o.non_orthogonality_deg = f.non_orthogonality_deg, o.hard_iron = f.hard_iron, o.axial_coupling = f.axial_coupling;
  o.field_horizontal = f.field_horizontal, o.field_vertical = f.field_vertical;
  o.noise = std::min(f.noise, 4.0);
  // Conditions of the sensor and of how it is turned, which a user's later
  // turns have too (the spin rate with them: the x/y skew is per sample).
  o.samples_per_turn = f.samples_per_turn;
  o.noise_correlation = f.noise_correlation, o.wobble_deg = f.wobble_deg;
  o.pauses_per_turn = f.pauses_per_turn, o.pause_fraction = f.pause_fraction;
  o.distortion_deg = f.distortion_deg, o.temperature_drift_pct = f.temperature_drift_pct, o.xy_skew = f.xy_skew;
  o.drift_per_turn = drift ? std::max(f.drift_per_turn, 20.0) : 0.0;
  o.azimuths_deg.clear();
  for (int k = 0; k < 8; ++k) o.azimuths_deg.push_back(22.5 + 45.0 * k);
  o.turns_per_azimuth = 3;
  o.seed = seed + 7777;
  return simulate(o).value;
}

// Held-out turns taken like the capture: its noise, drift, turns per set
// and roll rate, full turns at 8 azimuths 22.5 degrees off the usual
// fitting ones, without outliers or clipping (sample defects, not
// conditions). `turns` overrides the capture's turns per set when > 0.
Simulation held_like(const Scenario& s, std::uint64_t seed, int turns) {
  SimOptions o = s.sim;
  o.azimuths_deg.clear();
  for (int k = 0; k < 8; ++k) o.azimuths_deg.push_back(22.5 + 45.0 * k);
  o.coverage_deg = 360;
  o.outlier_fraction = 0;
  o.saturation = 0;
  if (turns > 0) o.turns_per_azimuth = turns;
  o.seed = seed + 9999;
  return simulate(o).value;
}

// The grade band an error falls in (limits::grade_band_deg).
char band_of(double deg) {
  int b = 0;
  while (b < 4 && deg > limits::grade_band_deg[b]) ++b;
  return static_cast<char>('A' + b);
}

// Roll error of every turn (no warm-up turn skipped): one fixed reference offset.
RollError all_turns_error(const Calibration& cal, const Simulation& held, bool heading) {
  Simulation h = held;
  for (auto& set : h.sets) {
    // A leading empty turn makes held_out_error score from the first real one.
    SimTurn t0;
    t0.first = 0, t0.count = 0;
    set.turns.insert(set.turns.begin(), t0);
  }
  return held_out_error(cal, h, heading ? Mode::heading : Mode::fixed);
}

// A ratio to two places, or "-" where there is none (no run had it).
std::string ratio_text(double v) {
  char b[32] = "-";
  if (std::isfinite(v)) std::snprintf(b, sizeof b, "%.2f", v);
  return b;
}

double median_of(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : (v[m - 1] + v[m]) / 2;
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

RollError held_out_error(const Calibration& cal, const Simulation& held, Mode mode) {
  std::vector<double> err;
  std::vector<double> roll;
  for (const auto& set : held.sets) {
    const std::size_t n = set.xy.size() / 2;
    roll.assign(n, 0);
    if (mode == Mode::tracked) {
      RollTracker tr(cal);
      for (std::size_t i = 0; i < n; ++i) roll[i] = tr.push(set.xy[2 * i], set.xy[2 * i + 1]);
    } else if (mode == Mode::smoothed) {
      TrackerOptions to;
      to.smooth_lag_deg = kSmoothLagDeg;
      RollTracker tr(cal, to);
      std::size_t got = 0;
      for (std::size_t i = 0; i < n; ++i) {
        tr.push(set.xy[2 * i], set.xy[2 * i + 1]);
        got += tr.pop_smoothed(roll.data() + got, n - got);
      }
      tr.finish_smoothing();
      got += tr.pop_smoothed(roll.data() + got, n - got);
      if (got != n) std::fprintf(stderr, "evaluation: the smoother returned %zu rolls for %zu samples\n", got, n);
    } else if (mode == Mode::true_centre) {
      for (const auto& t : set.turns) {
        Calibration c = cal;
        c.b = t.true_centre;
        c.has_azimuth_offset = false;
        apply_calibration(c, PointSpan{set.xy.data() + 2 * t.first, t.count}, nullptr, roll.data() + t.first);
      }
    } else {
      apply_calibration(cal, PointSpan{set.xy.data(), n}, nullptr, roll.data(),
                        mode == Mode::heading ? set.azimuth_deg : NAN);
    }
    const std::size_t from = set.turns.size() > 1 ? set.turns[1].first : 0;
    for (std::size_t i = from; i < n; ++i) err.push_back(angle_diff_deg(roll[i], set.true_roll_deg[i]));
  }
  // One fixed reference offset: the circular mean of the error.
  double sx = 0, sy = 0;
  for (double e : err) sx += std::cos(e * M_PI / 180), sy += std::sin(e * M_PI / 180);
  const double off = std::atan2(sy, sx) * 180 / M_PI;
  RollError r;
  double ss = 0;
  for (double e : err) {
    const double d = angle_diff_deg(e, off);
    ss += d * d;
    r.max = std::max(r.max, std::abs(d));
  }
  r.rms = err.empty() ? 0 : std::sqrt(ss / double(err.size()));
  return r;
}

namespace {

// The fixed calibration's figures on the held-out turns, added with weight w.
void add_fixed_figures(Row& row, const Calibration& cal, const Simulation& sim, const Simulation& hd,
                       const Simulation& hn, double w) {
  const RollError ed = held_out_error(cal, hd, Mode::fixed), en = held_out_error(cal, hn, Mode::fixed);
  const RollError eh = held_out_error(cal, hn, cal.has_azimuth_offset ? Mode::heading : Mode::fixed);
  const RollError ek = held_out_error(cal, hn, Mode::true_centre);
  row.drift.rms += w * ed.rms, row.drift.max += w * ed.max, row.nodrift.rms += w * en.rms, row.nodrift.max += w * en.max;
  row.heading.rms += w * eh.rms, row.heading.max += w * eh.max, row.k_only.rms += w * ek.rms, row.k_only.max += w * ek.max;
  row.b_error += w * (cal.b - sim.truth.b).norm();
  row.k_shape += w * shape_error(cal.K, sim.truth.S);
}

}  // namespace

std::vector<Row> run(const std::vector<Scenario>& sc, const std::vector<MethodSpec>& ms, int seeds) {
  std::vector<Row> rows;
  for (const auto& s : sc) {
    std::vector<Row> acc(ms.size());
    for (int seed = 1; seed <= seeds; ++seed) {
      const Simulation sim = simulate_scenario(s, static_cast<std::uint64_t>(seed));
      const Simulation hd = held_out(s, seed, true), hn = held_out(s, seed, false);
      const Simulation hl = held_like(s, seed, 0), hl3 = held_like(s, seed, 3);
      std::vector<AzimuthInput> in;
      for (const auto& set : sim.sets) in.push_back({set.azimuth_deg, PointSpan{set.xy.data(), set.xy.size() / 2}});
      for (std::size_t k = 0; k < ms.size(); ++k) {
        Row& row = acc[k];
        Calibration cal;
        double spread_raw = 0, spread_tr = 0;
        if (ms[k].kind == 0) {
          auto r = calibrate(in, ms[k].options);
          if (!r.ok()) {
            ++row.failures;
            row.error = r.error.message;
            continue;
          }
          cal = calibration_of(r.value);
          spread_raw = r.value.centre_spread_raw, spread_tr = r.value.centre_spread_translated;
          const CalibrationReport& rep = r.value;
          if (std::isfinite(rep.predicted_roll_rms_deg) && rep.predicted_roll_rms_deg > 0) {
            const double obs = all_turns_error(cal, hl, false).rms;
            row.pred_fixed += rep.predicted_roll_rms_deg, row.obs_fixed += obs;
            row.ratio.push_back(obs / rep.predicted_roll_rms_deg);
            row.inside_band += std::abs(obs - rep.predicted_roll_rms_deg) <= rep.predicted_roll_sigma_deg;
            row.grade_right += rep.quality.grade == band_of(obs);
            ++row.runs;
            row.centre_model_tried += rep.centre_model.tried, row.centre_model_accepted += rep.centre_model.accepted;
            row.centre_drift_tried += rep.centre_drift.tried, row.centre_drift_accepted += rep.centre_drift.accepted;
            row.bias_from_offset_model += rep.azimuth_offset.used_for_b;
            if (cal.has_azimuth_offset && std::isfinite(rep.predicted_heading_rms_deg)) {
              const double oh = all_turns_error(cal, hl, true).rms;
              row.pred_heading += rep.predicted_heading_rms_deg, row.obs_heading += oh;
              row.ratio_heading.push_back(oh / rep.predicted_heading_rms_deg);
              ++row.heading_runs;
            }
            if (k + 1 == ms.size()) {
              const double ot = held_out_error(cal, hl3, Mode::tracked).rms;
              row.pred_tracker += rep.predicted_tracker_rms_deg, row.obs_tracker += ot;
              row.ratio_tracker.push_back(ot / rep.predicted_tracker_rms_deg);
            }
          }
        } else {
          cal.K = sim.truth.K;
          cal.b = sim.truth.b;
          cal.has_azimuth_offset = true;
          cal.m = sim.truth.m;
          cal.n = sim.truth.n;
          if (ms[k].kind == 2) {
            Vec2 m = Vec2::Zero();
            std::size_t c = 0;
            for (const auto& set : sim.sets)
              for (const auto& t : set.turns) m += t.true_centre, ++c;
            cal.b = m / double(c);
          }
        }
        if (ms[k].kind == 3) {
          // The mean of each figure over draws from the Cramér-Rao bound.
          // Coloured noise: the bound of white noise with the AR(1) spectral
          // density at one cycle per turn, where the ellipse's parameters
          // sit (Whittle's approximation; an idealised, not an exact, bound).
          double noise = s.sim.noise;
          if (s.sim.noise_correlation > 0) {
            const double r = s.sim.noise_correlation, w = 2 * M_PI / double(s.sim.samples_per_turn);
            noise *= std::sqrt((1 - r * r) / (1 - 2 * r * std::cos(w) + r * r));
          }
          const auto cr = cramer_rao_draws(sim, noise, s.sim.quantisation, s.sim.saturation,
                                           s.sim.drift_per_turn > 0, kCramerRaoDraws,
                                           static_cast<std::uint64_t>(seed) * 7919 + 17);
          if (cr.empty()) {
            ++row.failures;
            row.error = "the Fisher information of the capture is singular";
            continue;
          }
          for (const Calibration& c : cr) add_fixed_figures(row, c, sim, hd, hn, 1.0 / double(cr.size()));
          continue;
        }
        add_fixed_figures(row, cal, sim, hd, hn, 1.0);
        if (k + 1 == ms.size()) {
          const RollError et = held_out_error(cal, hd, Mode::tracked);
          const RollError etn = held_out_error(cal, hn, Mode::tracked);
          row.tracked.rms += et.rms, row.tracked.max += et.max;
          row.tracked_nodrift.rms += etn.rms, row.tracked_nodrift.max += etn.max;
          const RollError es = held_out_error(cal, hd, Mode::smoothed);
          const RollError esn = held_out_error(cal, hn, Mode::smoothed);
          row.smoothed.rms += es.rms, row.smoothed.max += es.max;
          row.smoothed_nodrift.rms += esn.rms, row.smoothed_nodrift.max += esn.max;
        }
        row.spread_raw += spread_raw, row.spread_translated += spread_tr;
      }
    }
    for (std::size_t k = 0; k < ms.size(); ++k) {
      Row r = acc[k];
      const int ok = seeds - r.failures;
      r.scenario = s.name, r.method = ms[k].name, r.ok = ok > 0;
      if (ok > 0) {
        const double d = ok;
        r.drift.rms /= d, r.drift.max /= d, r.nodrift.rms /= d, r.nodrift.max /= d, r.tracked.rms /= d;
        r.tracked.max /= d, r.tracked_nodrift.rms /= d, r.tracked_nodrift.max /= d;
        r.smoothed.rms /= d, r.smoothed.max /= d, r.smoothed_nodrift.rms /= d, r.smoothed_nodrift.max /= d;
        r.heading.rms /= d, r.heading.max /= d, r.k_only.rms /= d, r.k_only.max /= d;
        r.b_error /= d, r.k_shape /= d, r.spread_raw /= d, r.spread_translated /= d;
      }
      if (r.runs > 0) {
        r.pred_fixed /= r.runs, r.obs_fixed /= r.runs;
        if (!r.ratio_tracker.empty()) r.pred_tracker /= r.runs, r.obs_tracker /= r.runs;
      }
      if (r.heading_runs > 0) r.pred_heading /= r.heading_runs, r.obs_heading /= r.heading_runs;
      rows.push_back(r);
    }
  }
  return rows;
}

std::string format_table(const std::vector<Row>& rows) {
  std::string out;
  char buf[512];
  std::string last;
  for (const auto& r : rows) {
    if (r.scenario != last) {
      std::snprintf(buf, sizeof buf,
                    "\n### %s\n\n| method | drift: RMS / max | no drift: RMS / max | heading known | K only | "
                    "\\|b - b_true\\| | K shape err | spread raw | spread transl. | like the capture: predicted / "
                    "observed |\n"
                    "|---|---|---|---|---|---|---|---|---|---|\n",
                    r.scenario.c_str());
      out += buf;
      last = r.scenario;
    }
    if (!r.ok) {
      std::snprintf(buf, sizeof buf, "| %s | failed: %s | | | | | | | | |\n", r.method.c_str(), r.error.c_str());
    } else {
      char pv[96] = "";
      if (r.runs > 0) {
        std::snprintf(pv, sizeof pv, "%.3f / %.3f", r.pred_fixed, r.obs_fixed);
        if (r.heading_runs > 0)
          std::snprintf(pv + std::strlen(pv), sizeof pv - std::strlen(pv), "; heading %.3f / %.3f", r.pred_heading,
                        r.obs_heading);
      }
      std::snprintf(buf, sizeof buf,
                    "| %s%s | %.3f / %.2f | %.3f / %.2f | %.3f / %.2f | %.3f / %.2f | %.1f | %.4f | %.1f | %.1f | %s |\n",
                    r.method.c_str(), r.failures ? " (some seeds failed)" : "", r.drift.rms, r.drift.max,
                    r.nodrift.rms, r.nodrift.max, r.heading.rms, r.heading.max, r.k_only.rms, r.k_only.max,
                    r.b_error, r.k_shape, r.spread_raw, r.spread_translated, pv);
    }
    out += buf;
    if (r.tracked.rms > 0) {
      char pv[64] = "";
      if (!r.ratio_tracker.empty()) std::snprintf(pv, sizeof pv, "%.3f / %.3f", r.pred_tracker, r.obs_tracker);
      std::snprintf(buf, sizeof buf, "| + run-time tracker | %.3f / %.2f | %.3f / %.2f | | | | | | | %s |\n", r.tracked.rms,
                    r.tracked.max, r.tracked_nodrift.rms, r.tracked_nodrift.max, pv);
      out += buf;
    }
    if (r.smoothed.rms > 0) {
      std::snprintf(buf, sizeof buf, "| + tracker, smoothed (lag %.0f deg) | %.3f / %.2f | %.3f / %.2f | | | | | | | |\n",
                    kSmoothLagDeg, r.smoothed.rms, r.smoothed.max, r.smoothed_nodrift.rms, r.smoothed_nodrift.max);
      out += buf;
    }
  }
  return out;
}

std::string format_model_choices(const std::vector<Row>& rows) {
  std::map<std::string, std::map<std::string, const Row*>> by;
  std::vector<std::string> order;
  for (const Row& r : rows) {
    if (by.find(r.scenario) == by.end()) order.push_back(r.scenario);
    by[r.scenario][r.method] = &r;
  }
  std::string out =
      "\n### The default's optional models, per scenario\n\n"
      "| scenario | truth (floor) | best the data allow | document (mse, lsq) | best method | default (joint) | "
      "default / best | centre model taken | centre drift taken | b from the offset model | tracker: drift / no "
      "drift | smoothed: drift / no drift | predicted / observed |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  char buf[900];
  auto fig = [](const Row* r) { return r && r->ok ? r->nodrift.rms : NAN; };
  for (const std::string& sc : order) {
    const auto& m = by[sc];
    auto get = [&](const char* name) -> const Row* {
      auto it = m.find(name);
      return it == m.end() ? nullptr : it->second;
    };
    const Row* def = get("joint robust (default)");
    if (!def || !def->ok) continue;
    // The best of the methods a user can run (calibrate() rows).
    const Row* best_m = nullptr;
    for (const auto& [name, r] : m)
      if (r->ok && r->runs > 0 && r->failures == 0 && (!best_m || r->nodrift.rms < best_m->nodrift.rms)) best_m = r;
    auto num = [](double v) {
      char b[32];
      if (std::isfinite(v)) std::snprintf(b, sizeof b, "%.3f", v);
      else std::snprintf(b, sizeof b, "-");
      return std::string(b);
    };
    const double bound = fig(get("best the data allow"));
    std::snprintf(buf, sizeof buf,
                  "| %s | %s | %s | %s | %s (%s) | %s | %s | %d/%d | %d/%d | %d/%d | %.3f / %.3f | %.3f / %.3f | %.3f / "
                  "%.3f |\n",
                  sc.c_str(), num(fig(get("truth (floor)"))).c_str(), num(bound).c_str(),
                  num(fig(get("document (mse, lsq)"))).c_str(), best_m ? best_m->method.c_str() : "-",
                  num(fig(best_m)).c_str(), num(def->nodrift.rms).c_str(),
                  num(bound > 0 ? def->nodrift.rms / bound : NAN).c_str(), def->centre_model_accepted,
                  def->centre_model_tried, def->centre_drift_accepted, def->centre_drift_tried,
                  def->bias_from_offset_model, def->runs, def->tracked.rms, def->tracked_nodrift.rms, def->smoothed.rms,
                  def->smoothed_nodrift.rms, def->pred_fixed, def->obs_fixed);
    out += buf;
  }
  out +=
      "\nNo drift column, degrees RMS, means over seeds. Centre model: the centres on b + m cos psi + n sin psi; "
      "centre drift: each set's centre moving during the set; taken / tried over the seeds. b from the offset "
      "model: in how many seeds b is the harmonic model's rather than the mean of the centres.\n";
  return out;
}

std::string run_suite(bool fast, bool no_coupling, bool systematic_only, int seeds) {
  const std::vector<Scenario> fixed = systematic_only ? std::vector<Scenario>() : scenarios(fast, no_coupling);
  const std::vector<Scenario> sys = fast ? std::vector<Scenario>() : systematic_scenarios(no_coupling);
  const auto rf = run(fixed, methods(), seeds), rs = run(sys, methods(), seeds);
  std::vector<Row> all = rf;
  all.insert(all.end(), rs.begin(), rs.end());
  std::string out = format_table(all);
  if (!rf.empty()) out += format_prediction_summary(rf);
  if (!rs.empty())
    out += format_prediction_summary(
        rs, "Predicted against observed: the scenarios that break the simulator's assumptions");
  out += format_model_choices(all);
  return out;
}

std::string format_prediction_summary(const std::vector<Row>& rows, const std::string& title) {
  // Rows of calibrate() with predictions: per scenario the default's median
  // ratio observed / predicted in each mode, then totals over every such row.
  std::string out =
      "\n### " + title + "\n\n"
      "| scenario | predicted | observed | median observed/predicted | inside 1-sigma | grade right | heading: "
      "median ratio | tracker: median ratio |\n|---|---|---|---|---|---|---|---|\n";
  char buf[400];
  std::vector<double> all;
  int inside = 0, right = 0, runs = 0, scen = 0, scen_in = 0;
  std::vector<double> all_h, all_t;
  for (const Row& r : rows) {
    if (r.runs == 0 || r.method != "joint robust (default)") continue;
    const double med = median_of(r.ratio);
    std::snprintf(buf, sizeof buf, "| %s | %.3f | %.3f | %s | %d/%d | %d/%d | %s | %s |\n", r.scenario.c_str(),
                  r.pred_fixed, r.obs_fixed, ratio_text(med).c_str(), r.inside_band, r.runs, r.grade_right, r.runs,
                  ratio_text(median_of(r.ratio_heading)).c_str(), ratio_text(median_of(r.ratio_tracker)).c_str());
    out += buf;
    all.insert(all.end(), r.ratio.begin(), r.ratio.end());
    all_h.insert(all_h.end(), r.ratio_heading.begin(), r.ratio_heading.end());
    all_t.insert(all_t.end(), r.ratio_tracker.begin(), r.ratio_tracker.end());
    inside += r.inside_band, right += r.grade_right, runs += r.runs;
    ++scen, scen_in += med >= 0.67 && med <= 1.5;
  }
  std::snprintf(buf, sizeof buf,
                "\nOver %d scenarios and %d runs: median observed/predicted %s (heading %s, tracker %s); "
                "scenarios with their median ratio in [0.67, 1.5]: %d/%d; runs inside the predicted 1-sigma band "
                "%.0f%%; grade in the band of the observed error %.0f%% (target 90%%).\n",
                scen, runs, ratio_text(median_of(all)).c_str(), ratio_text(median_of(all_h)).c_str(),
                ratio_text(median_of(all_t)).c_str(), scen_in, scen,
                runs ? 100.0 * inside / runs : 0.0, runs ? 100.0 * right / runs : 0.0);
  out += buf;
  return out;
}

}  // namespace magcal::eval
