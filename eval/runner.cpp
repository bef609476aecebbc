// Running the evaluation (eval/evaluation.hpp): each scenario simulated per
// seed, every method fitted, scored on held-out turns and averaged into rows.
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
  SimOptions o;  // every field below is set from the scenario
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

}  // namespace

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
      for (const auto& set : sim.sets) {
        AzimuthInput a;
        a.azimuth_deg = set.azimuth_deg;
        a.points = PointSpan{set.xy.data(), set.xy.size() / 2};
        in.push_back(a);
      }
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

}  // namespace magcal::eval
