// The simulator's systematic departures from the calibration's model
// (coloured noise, a wobbling roll axis, pauses, a heading-dependent field
// distortion, a temperature drift, x/y read skew): each does what it says,
// is off by default without changing a byte, and its evaluation scenario
// gives finite figures.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include "evaluation.hpp"
#include "helpers.hpp"

using namespace magcal;

namespace {

// FNV-1a over the CSV body `magcal simulate` writes (azimuth_deg,x,y at %.17g).
std::uint64_t csv_hash(const Simulation& sim) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  char line[128];
  for (const SimSet& s : sim.sets)
    for (std::size_t i = 0; i + 1 < s.xy.size(); i += 2) {
      const int n = std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g\n", s.azimuth_deg, s.xy[i], s.xy[i + 1]);
      for (int k = 0; k < n; ++k) h = (h ^ static_cast<unsigned char>(line[k])) * 0x100000001b3ull;
    }
  return h;
}

SimOptions exact() {
  SimOptions o;
  o.noise = 0, o.quantisation = 0;
  o.axial_coupling = Vec2::Zero();
  return o;
}

double lag1(const std::vector<double>& e, std::size_t first, std::size_t count, std::size_t stride) {
  double s01 = 0, s00 = 0;
  for (std::size_t i = first + stride; i < first + count * stride; i += stride) s01 += e[i] * e[i - stride];
  for (std::size_t i = first; i < first + count * stride; i += stride) s00 += e[i] * e[i];
  return s01 / s00;
}

}  // namespace

TEST_CASE("the new options are off by default: earlier captures are the same bytes") {
  // Hashes of the CSV bodies written before these options existed
  // (examples/data/capture.csv is `simulate --seed 42 --drift 3`).
  SimOptions a;
  a.seed = 42, a.drift_per_turn = 3;
  CHECK(csv_hash(simulate(a).value) == 0xb0394ae7afe5eabbull);
  SimOptions b;
  b.seed = 24, b.drift_per_turn = 40, b.turns_per_azimuth = 3, b.outlier_fraction = 0.05, b.quantisation = 0;
  b.start_roll_deg = 1e5;
  CHECK(csv_hash(simulate(b).value) == 0x6a5a491f16c231e9ull);
  SimOptions d;
  d.seed = 22, d.noise = 3.5, d.quantisation = 0, d.azimuths_deg = {0, 33.3, 200}, d.roll_rate_variation = 0.7;
  CHECK(csv_hash(simulate(d).value) == 0xd3e92debcafe361aull);
}

TEST_CASE("noise correlation: AR(1) noise with the stated lag-1 correlation and the same marginal deviation") {
  SimOptions o = exact();
  o.turns_per_azimuth = 4;
  const Simulation clean = simulate(o).value;  // the same draws with zero noise: the same rolls and drift
  for (double r : {0.0, 0.5, 0.95}) {
    CAPTURE(r);
    SimOptions c = o;
    c.noise = 10, c.noise_correlation = r;
    const Simulation s = simulate(c).value;
    double sum_r = 0, ss = 0;
    std::size_t n = 0;
    for (std::size_t k = 0; k < s.sets.size(); ++k) {
      std::vector<double> e(s.sets[k].xy.size());
      for (std::size_t i = 0; i < e.size(); ++i) e[i] = s.sets[k].xy[i] - clean.sets[k].xy[i];
      const std::size_t m = e.size() / 2;
      sum_r += lag1(e, 0, m, 2) + lag1(e, 1, m, 2);
      for (double v : e) ss += v * v;
      n += e.size();
      // The axes are independent.
      double sxy = 0;
      for (std::size_t i = 0; i < m; ++i) sxy += e[2 * i] * e[2 * i + 1];
      CHECK(std::abs(sxy / (ss / double(n) * double(m))) < 0.35);
    }
    const double lag = sum_r / double(2 * s.sets.size());
    MESSAGE("requested " << r << ": lag-1 autocorrelation " << lag << ", std " << std::sqrt(ss / double(n)));
    CHECK(std::abs(lag - r) < 0.02);
    CHECK(std::sqrt(ss / double(n)) == doctest::Approx(10).epsilon(0.1));
  }
}

TEST_CASE("pauses: the roll stands still for the stated stretches, and each turn still covers its arc") {
  SimOptions o = exact();
  o.pauses_per_turn = 3, o.pause_fraction = 0.3, o.turns_per_azimuth = 2;
  const Simulation s = simulate(o).value;
  const std::size_t hold = 36;  // 0.3 * 360 / 3 samples
  for (const SimSet& set : s.sets) {
    for (const SimTurn& t : set.turns) {
      // Runs of one roll (hold + 1 samples: `hold` sample periods still).
      std::vector<std::size_t> runs;
      std::size_t len = 1;
      for (std::size_t i = t.first + 1; i < t.first + t.count; ++i) {
        if (set.true_roll_deg[i] == set.true_roll_deg[i - 1]) {
          ++len;
        } else {
          if (len > 1) runs.push_back(len);
          len = 1;
        }
      }
      if (len > 1) runs.push_back(len);
      REQUIRE(runs.size() == 3);
      for (std::size_t r : runs) CHECK(r == hold + 1);
      // The samples stand still with the roll (no noise here).
      for (std::size_t i = t.first + 1; i < t.first + t.count; ++i)
        if (set.true_roll_deg[i] == set.true_roll_deg[i - 1]) {
          CHECK(set.xy[2 * i] == set.xy[2 * i - 2]);
          CHECK(set.xy[2 * i + 1] == set.xy[2 * i - 1]);
        }
    }
    // The turn's arc: 360 degrees from one turn's first sample to the next's.
    CHECK(std::abs(angle_diff_deg(set.true_roll_deg[set.turns[1].first], set.true_roll_deg[0])) < 1e-9);
  }
  // The calibration is still exact: every sample on the true circle.
  Calibration truth;
  truth.K = s.truth.K, truth.b = s.truth.b;
  CHECK(test::roll_rms(truth, s) < 1e-6);
}

TEST_CASE("xy skew: y is read the stated fraction of a sample after x (a phase lag of skew * 360 / samples)") {
  SimOptions o = exact();
  o.roll_rate_variation = 0, o.start_roll_deg = 10, o.samples_per_turn = 24;
  o.xy_skew = 0.5;
  const Simulation s = simulate(o).value;
  // At twice the rate without skew, sample 2j is x's moment and 2j + 1 y's.
  SimOptions f = o;
  f.xy_skew = 0, f.samples_per_turn = 48;
  const Simulation fine = simulate(f).value;
  for (std::size_t k = 0; k < s.sets.size(); ++k)
    for (std::size_t j = 0; j < 24; ++j) {
      CHECK(s.sets[k].xy[2 * j] == doctest::Approx(fine.sets[k].xy[4 * j]).epsilon(1e-12));
      CHECK(s.sets[k].xy[2 * j + 1] == doctest::Approx(fine.sets[k].xy[4 * j + 3]).epsilon(1e-12));
    }
  // At a steady rate the lag is a linear map, which the truth's K holds (a
  // calibration absorbs it); a varying rate leaves what none removes.
  Calibration truth;
  truth.K = s.truth.K, truth.b = s.truth.b;
  CHECK(test::roll_rms(truth, s) < 1e-6);
  SimOptions v = o;
  v.roll_rate_variation = 0.3;
  const Simulation sv = simulate(v).value;
  CHECK(test::roll_rms(truth, sv) > 0.3);
  // In the sensor's own frame (no soft iron) y leads by 7.5 degrees of roll.
  SimOptions u = o;
  u.scale_x = u.scale_y = 1, u.non_orthogonality_deg = 0, u.hard_iron = Vec2::Zero();
  const Simulation su = simulate(u).value;
  for (const SimSet& set : su.sets)
    for (std::size_t j = 0; j < 24; ++j) {
      const double r = set.true_radius;
      CHECK(set.xy[2 * j] / r == doctest::Approx(std::cos(set.true_roll_deg[j] * M_PI / 180)).scale(1));
      CHECK(set.xy[2 * j + 1] / r == doctest::Approx(std::sin((set.true_roll_deg[j] + 7.5) * M_PI / 180)).scale(1));
    }
}

TEST_CASE("distortion: the calibrated circle stays round while the roll is off by the stated bend") {
  SimOptions o = exact();
  o.distortion_deg = 1.5, o.roll_rate_variation = 0;
  const Simulation s = simulate(o).value;
  double ss = 0;
  std::size_t n = 0;
  for (const SimSet& set : s.sets)
    for (std::size_t i = 0; i < set.xy.size() / 2; ++i) {
      const Vec2 h = s.truth.K * (Vec2(set.xy[2 * i], set.xy[2 * i + 1]) - s.truth.b);
      CHECK(h.norm() == doctest::Approx(set.true_radius).epsilon(1e-9));
      const double r = set.true_roll_deg[i] * M_PI / 180, psi = set.azimuth_deg * M_PI / 180;
      const double bend = 1.5 * (std::sin(r) + std::cos(2 * r + psi));
      const double got = angle_diff_deg(std::atan2(h.y(), h.x()) * 180 / M_PI, set.true_roll_deg[i]);
      CHECK(got == doctest::Approx(bend).scale(1).epsilon(1e-9));
      ss += got * got, ++n;
    }
  // D is the RMS of the bend over an even turn.
  CHECK(std::sqrt(ss / double(n)) == doctest::Approx(1.5).epsilon(0.01));
  // And every ellipse fit sees a perfect ellipse: the true calibration's
  // residual radius is zero, yet its roll error is the bend's.
  Calibration truth;
  truth.K = s.truth.K, truth.b = s.truth.b;
  CHECK(test::roll_rms(truth, s) == doctest::Approx(1.5).epsilon(0.02));
}

TEST_CASE("wobble: the tilt mixes the field along the roll axis into the plane, in proportion to it") {
  SimOptions o = exact();
  o.wobble_deg = 2, o.roll_rate_variation = 0, o.azimuths_deg = {0, 90};
  const Simulation s = simulate(o).value;
  double err[2] = {0, 0}, rad[2] = {0, 0};
  for (int k = 0; k < 2; ++k) {
    const SimSet& set = s.sets[std::size_t(k)];
    double ss = 0, sr = 0;
    const std::size_t n = set.xy.size() / 2;
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2 h = s.truth.K * (Vec2(set.xy[2 * i], set.xy[2 * i + 1]) - s.truth.b);
      ss += std::pow(angle_diff_deg(std::atan2(h.y(), h.x()) * 180 / M_PI, set.true_roll_deg[i]), 2);
      sr += std::pow(h.norm() / set.true_radius - 1, 2);
    }
    err[k] = std::sqrt(ss / double(n)), rad[k] = std::sqrt(sr / double(n));
  }
  MESSAGE("azimuth 0: roll error " << err[0] << " deg, radius " << rad[0] << "; azimuth 90: " << err[1] << ", " << rad[1]);
  // Azimuth 0: the axial field (2000) leaks in at the tilt (RMS 2 deg) onto a
  // radius of 2500: about 2000/2500 * 2 / sqrt(2) = 1.1 deg across the field.
  CHECK(err[0] > 0.5);
  CHECK(err[0] < 2.0);
  CHECK(rad[0] > 0.005);
  // Azimuth 90: no field along the axis, only the tilt's second order.
  CHECK(err[1] < 0.1);
  CHECK(rad[1] < 1e-3);
}

TEST_CASE("temperature drift: gain and zero offset change linearly over the whole capture") {
  SimOptions o = exact();
  o.temperature_drift_pct = 4;
  const Simulation s = simulate(o).value;
  std::size_t total = 0;
  for (const SimSet& set : s.sets) total += set.xy.size() / 2;
  std::size_t g = 0;
  double worst_scaled = 0, worst_plain = 0;
  for (const SimSet& set : s.sets)
    for (std::size_t i = 0; i < set.xy.size() / 2; ++i, ++g) {
      const double gain = 1 + 0.04 * (double(g) / double(total - 1) - 0.5);
      const Vec2 m(set.xy[2 * i], set.xy[2 * i + 1]);
      worst_scaled = std::max(worst_scaled, std::abs((s.truth.K * (m / gain - s.truth.b)).norm() / set.true_radius - 1));
      worst_plain = std::max(worst_plain, std::abs((s.truth.K * (m - s.truth.b)).norm() / set.true_radius - 1));
    }
  CHECK(worst_scaled < 1e-12);
  CHECK(worst_plain > 0.02);  // +-2% of gain and of b at the ends
  // The truth is the capture's middle; the turn centres follow the offset.
  CHECK(s.sets.front().turns[0].true_centre.x() < s.truth.b.x());
  CHECK(s.sets.back().turns[0].true_centre.x() > s.truth.b.x());
}

TEST_CASE("the new options' ranges are checked by name") {
  const struct {
    const char* name;
    void (*set)(SimOptions&);
  } bad[] = {
      {"noise_correlation", [](SimOptions& o) { o.noise_correlation = 1; }},
      {"noise_correlation", [](SimOptions& o) { o.noise_correlation = -0.1; }},
      {"wobble_deg", [](SimOptions& o) { o.wobble_deg = 21; }},
      {"pauses_per_turn", [](SimOptions& o) { o.pauses_per_turn = -1; }},
      {"pauses_per_turn", [](SimOptions& o) { o.pauses_per_turn = 101; }},
      {"pauses_per_turn", [](SimOptions& o) { o.pauses_per_turn = 10, o.samples_per_turn = 20, o.pause_fraction = 0.2; }},
      {"pause_fraction", [](SimOptions& o) { o.pause_fraction = 0; }},
      {"pause_fraction", [](SimOptions& o) { o.pause_fraction = 0.95; }},
      {"distortion_deg", [](SimOptions& o) { o.distortion_deg = 10.5; }},
      {"temperature_drift_pct", [](SimOptions& o) { o.temperature_drift_pct = -25; }},
      {"xy_skew", [](SimOptions& o) { o.xy_skew = 1.5; }},
      {"values", [](SimOptions& o) { o.xy_skew = NAN; }},
  };
  for (const auto& b : bad) {
    CAPTURE(b.name);
    SimOptions o;
    b.set(o);
    const auto r = simulate(o);
    CHECK(r.error.status == Status::invalid_argument);
    CHECK(r.error.message.find(b.name) != std::string::npos);
  }
}

TEST_CASE("the systematic scenarios run, with and without the coupling, and give finite figures") {
  for (bool no_coupling : {false, true}) {
    const auto sc = eval::systematic_scenarios(no_coupling);
    REQUIRE(sc.size() == 6);
    const auto rows = eval::run(sc, eval::methods(), 1);
    std::map<std::string, std::map<std::string, eval::Row>> t;
    for (const auto& r : rows) t[r.scenario][r.method] = r;
    REQUIRE(t.size() == 6);
    for (auto& [scenario_name, m] : t) {
      const std::string& scenario = scenario_name;  // CAPTURE's lambda cannot capture a structured binding (C++17)
      CAPTURE(scenario);
      CAPTURE(no_coupling);
      for (const char* name : {"truth (floor)", "best the data allow", "document (mse, lsq)", "joint robust (default)"}) {
        CAPTURE(name);
        const eval::Row& r = m.at(name);
        REQUIRE(r.ok);
        for (double v : {r.drift.rms, r.drift.max, r.nodrift.rms, r.nodrift.max, r.heading.rms, r.k_only.rms, r.b_error,
                         r.k_shape})
          CHECK(std::isfinite(v));
        CHECK(r.nodrift.rms > 0);
        CHECK(r.nodrift.rms < 20);
      }
      const eval::Row& def = m.at("joint robust (default)");
      CHECK(def.failures == 0);
      CHECK(def.runs == 1);
      for (double v : {def.tracked.rms, def.tracked_nodrift.rms, def.smoothed.rms, def.smoothed_nodrift.rms,
                       def.pred_fixed, def.obs_fixed})
        CHECK(std::isfinite(v));
      // The distortion is out of reach of every 2-D calibration: the truth
      // itself shows about its 1 deg RMS on the held-out turns.
      if (scenario.find("distortion") != std::string::npos && no_coupling) {
        CHECK(m.at("truth (floor)").nodrift.rms > 0.8);
        CHECK(m.at("truth (floor)").nodrift.rms < 1.3);
        CHECK(def.nodrift.rms >= 0.95 * m.at("truth (floor)").nodrift.rms);
      }
    }
    // The printed tables hold no non-finite number.
    const std::string text = eval::format_table(rows) + eval::format_model_choices(rows) +
                             eval::format_prediction_summary(rows);
    for (const char* bad : {" nan", "-nan", " inf", "-inf"}) CHECK(text.find(bad) == std::string::npos);
  }
}
