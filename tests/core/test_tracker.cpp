#include <doctest/doctest.h>

#include "helpers.hpp"
#include "magcal/tracker.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

using namespace magcal;

TEST_CASE("the run-time tracker removes per-turn drift that a fixed calibration keeps") {
  SimOptions o;
  o.drift_per_turn = 80;
  o.turns_per_azimuth = 4;
  o.axial_coupling = Vec2::Zero();
  const auto sim = simulate(o).value;
  Calibration c;
  c.K = sim.truth.K, c.b = sim.truth.b;
  double fixed = 0, tracked = 0;
  std::size_t n = 0;
  for (const auto& set : sim.sets) {
    RollTracker t(c);
    std::vector<double> roll(set.xy.size() / 2);
    apply_calibration(c, PointSpan{set.xy.data(), roll.size()}, nullptr, roll.data());
    for (std::size_t i = 0; i < roll.size(); ++i) {
      const double r = t.push(set.xy[2 * i], set.xy[2 * i + 1]);
      if (i < set.turns[1].first) continue;  // the first turn is the warm-up
      fixed += std::pow(angle_diff_deg(roll[i], set.true_roll_deg[i]), 2);
      tracked += std::pow(angle_diff_deg(r, set.true_roll_deg[i]), 2);
      ++n;
    }
    CHECK(t.refits() >= 3);
  }
  fixed = std::sqrt(fixed / n), tracked = std::sqrt(tracked / n);
  MESSAGE("roll RMS with drift 80/turn: fixed " << fixed << " deg, tracked " << tracked << " deg");
  CHECK(tracked < 0.5 * fixed);
}

TEST_CASE("the tracker ignores non-finite samples and keeps bounded memory") {
  Calibration c;
  TrackerOptions o;
  o.max_window = 16;
  RollTracker t(c, o);
  CHECK(std::isnan(t.push(NAN, 1)));
  for (int i = 0; i < 1000; ++i) t.push(std::cos(i * 0.1), std::sin(i * 0.1));
  CHECK(t.offset().norm() < 1e-6);
}

namespace {

// Roll errors (deg) of a tracker over the turns after the first.
std::vector<double> tracked_errors(const Simulation& sim, const Calibration& c, const TrackerOptions& o) {
  std::vector<double> e;
  for (const auto& set : sim.sets) {
    RollTracker t(c, o);
    for (std::size_t i = 0; i < set.xy.size() / 2; ++i) {
      const double r = t.push(set.xy[2 * i], set.xy[2 * i + 1]);
      if (i >= set.turns[1].first) e.push_back(angle_diff_deg(r, set.true_roll_deg[i]));
    }
  }
  return e;
}

double tracked_rms(const Simulation& sim, const Calibration& c, const TrackerOptions& o) {
  double ss = 0;
  const auto e = tracked_errors(sim, c, o);
  for (double x : e) ss += x * x;
  return std::sqrt(ss / double(e.size()));
}

// Median |error|: a spike sample's own roll is wrong whatever the tracker does.
double tracked_median(const Simulation& sim, const Calibration& c, const TrackerOptions& o) {
  auto e = tracked_errors(sim, c, o);
  for (double& x : e) x = std::abs(x);
  std::nth_element(e.begin(), e.begin() + e.size() / 2, e.end());
  return e[e.size() / 2];
}

Simulation drifting(double drift, std::uint64_t seed, double outliers = 0, double noise = 4) {
  SimOptions o;
  o.noise = noise;
  o.drift_per_turn = drift;
  o.turns_per_azimuth = 4;
  o.axial_coupling = Vec2::Zero();
  o.outlier_fraction = outliers;
  o.seed = seed;
  return simulate(o).value;
}

}  // namespace

TEST_CASE("the Kalman tracker beats the window tracker on drifting turns and stays close to its no-drift figure") {
  double kalman = 0, window = 0, still = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const auto sim = drifting(20, seed), calm = drifting(0, seed);
    Calibration c;
    c.K = sim.truth.K, c.b = sim.truth.b;
    TrackerOptions w;
    w.method = TrackerMethod::window;
    kalman += tracked_rms(sim, c, {}) / 3;
    window += tracked_rms(sim, c, w) / 3;
    still += tracked_rms(calm, c, {}) / 3;
  }
  MESSAGE("drift 20/turn, noise 4: kalman " << kalman << " deg, window " << window << " deg; kalman without drift "
                                             << still << " deg");
  CHECK(kalman < 0.75 * window);
  CHECK(kalman <= 1.25 * still);
}

TEST_CASE("the Kalman tracker ignores spikes and follows a real jump of the centre") {
  const auto sim = drifting(0, 5, 0.03);
  Calibration c;
  c.K = sim.truth.K, c.b = sim.truth.b;
  const double with_spikes = tracked_median(sim, c, {});
  TrackerOptions loose;
  loose.gate_sigma = 1e6;  // every spike updates the centre
  const double ungated = tracked_median(sim, c, loose);
  const double clean = tracked_median(drifting(0, 5), c, {});
  MESSAGE("3% spikes, median |roll error|: gated " << with_spikes << " deg, ungated " << ungated
                                                   << " deg, no spikes " << clean << " deg");
  CHECK(with_spikes < 1.5 * clean);
  // Ungated, the spikes drag the centre and inflate the filter's residuals
  // past 2% of the radius: the tracker sees that its model does not hold
  // and keeps the fixed calibration's roll (here the true one) instead of
  // following them.
  {
    RollTracker gated(c), open(c, loose);
    for (const auto& set : sim.sets)
      for (std::size_t i = 0; i < set.xy.size() / 2; ++i) gated.push(set.xy[2 * i], set.xy[2 * i + 1]);
    double fixed_gap = 0;
    std::size_t k = 0;
    for (const auto& set : sim.sets)
      for (std::size_t i = 0; i < set.xy.size() / 2; ++i, ++k) {
        const double got = open.push(set.xy[2 * i], set.xy[2 * i + 1]);
        const Vec2 h = c.K * (Vec2(set.xy[2 * i], set.xy[2 * i + 1]) - c.b);
        if (k > set.xy.size() / 2) fixed_gap = std::max(fixed_gap, std::abs(got - std::atan2(h.y(), h.x()) * 180 / M_PI));
      }
    MESSAGE("ungated: largest gap to the fixed roll after the first set " << fixed_gap << " deg");
    CHECK(ungated < 1.5 * clean);
    CHECK(fixed_gap < 0.01);
  }

  // A 200-count jump of the offset (a magnetised part): the gate first
  // rejects it, then reopens and the centre follows within a turn or two.
  RollTracker t(c);
  const double R = 2000;
  for (int i = 0; i < 3 * 360; ++i) {
    const double a = i * M_PI / 180;
    const Vec2 h(R * std::cos(a), R * std::sin(a));
    const Vec2 raw = c.K.inverse() * h + c.b;
    t.push(raw.x(), raw.y());
  }
  CHECK(t.offset().norm() < 1.0);
  const Vec2 jump(200, -120);
  double last = 0;
  for (int i = 0; i < 3 * 360; ++i) {
    const double a = i * M_PI / 180;
    const Vec2 h = Vec2(R * std::cos(a), R * std::sin(a)) + jump;
    const Vec2 raw = c.K.inverse() * h + c.b;
    last = t.push(raw.x(), raw.y());
    (void)last;
  }
  CHECK((t.offset() - jump).norm() < 2.0);
}

TEST_CASE("tracker options out of range: validate() refuses them, an unchecked tracker runs on the defaults") {
  TrackerOptions o;
  o.method = static_cast<TrackerMethod>(7);
  o.drift_per_turn = -1;
  o.noise = NAN;
  o.gate_sigma = 0.5;
  CHECK(validate(o).status == Status::invalid_argument);
  CHECK(validate(o).message.find("option method") == 0);
  Calibration c;
  RollTracker bad(c, o), good(c, TrackerOptions{});
  for (int i = 0; i < 720; ++i) {
    const double a = i * M_PI / 180;
    CHECK(bad.push(100 + 1000 * std::cos(a), 1000 * std::sin(a)) == good.push(100 + 1000 * std::cos(a), 1000 * std::sin(a)));
  }
  CHECK(bad.offset().x() == good.offset().x());
  CHECK(good.offset().x() == doctest::Approx(100).epsilon(0.01));
}

namespace {

// Smoothed rolls of every sample of every set, popped after each push
// (as a stream consumer would) and flushed at the end of each set.
std::vector<std::vector<double>> smoothed_rolls(const Simulation& sim, const Calibration& c, TrackerOptions o,
                                                std::size_t pop_every = 1) {
  std::vector<std::vector<double>> out;
  for (const auto& set : sim.sets) {
    RollTracker t(c, o);
    const std::size_t n = set.xy.size() / 2;
    std::vector<double> roll(n + 1, -999);
    std::size_t got = 0;
    for (std::size_t i = 0; i < n; ++i) {
      t.push(set.xy[2 * i], set.xy[2 * i + 1]);
      if ((i + 1) % pop_every == 0) got += t.pop_smoothed(roll.data() + got, n + 1 - got);
    }
    t.finish_smoothing();
    got += t.pop_smoothed(roll.data() + got, n + 1 - got);
    CHECK(got == n);
    CHECK(t.smoothed_available() == 0);
    roll.resize(n);
    out.push_back(roll);
  }
  return out;
}

double rms_after_first_turn(const Simulation& sim, const std::vector<std::vector<double>>& roll) {
  double ss = 0;
  std::size_t n = 0;
  for (std::size_t s = 0; s < sim.sets.size(); ++s)
    for (std::size_t i = sim.sets[s].turns[1].first; i < roll[s].size(); ++i)
      ss += std::pow(angle_diff_deg(roll[s][i], sim.sets[s].true_roll_deg[i]), 2), ++n;
  return std::sqrt(ss / double(n));
}

}  // namespace

TEST_CASE("the smoother refines every sample's roll once, in order, and beats the causal filter on drift") {
  const auto sim = drifting(20, 1, 0, 1), calm = drifting(0, 1, 0, 1);
  Calibration c;
  c.K = sim.truth.K, c.b = sim.truth.b;
  TrackerOptions o;
  o.smooth_lag_deg = 180;
  const double causal = tracked_rms(sim, c, {});
  const double smooth = rms_after_first_turn(sim, smoothed_rolls(sim, c, o));
  const double smooth_calm = rms_after_first_turn(calm, smoothed_rolls(calm, c, o));
  // The floor: the true K and b on drift-free turns.
  double floor = 0;
  {
    std::size_t n = 0;
    for (const auto& set : calm.sets) {
      std::vector<double> roll(set.xy.size() / 2);
      apply_calibration(c, PointSpan{set.xy.data(), roll.size()}, nullptr, roll.data());
      for (std::size_t i = set.turns[1].first; i < roll.size(); ++i)
        floor += std::pow(angle_diff_deg(roll[i], set.true_roll_deg[i]), 2), ++n;
    }
    floor = std::sqrt(floor / double(n));
  }
  MESSAGE("drift 20/turn, noise 1: causal " << causal << " deg, smoothed (lag 180) " << smooth
                                            << " deg; smoothed without drift " << smooth_calm << " deg; fixed true "
                                            << "calibration without drift " << floor << " deg");
  CHECK(smooth < 0.7 * causal);
  CHECK(smooth <= 1.25 * floor);
  CHECK(smooth_calm <= 1.1 * floor);

  // Popping rarely or every sample gives the same rolls; the causal rolls
  // that push() returns do not change with smoothing on.
  const auto every = smoothed_rolls(sim, c, o, 1), rarely = smoothed_rolls(sim, c, o, 1000);
  CHECK(every == rarely);
  RollTracker plain(c), smoothing(c, o);
  for (std::size_t i = 0; i < sim.sets[0].xy.size() / 2; ++i) {
    const double x = sim.sets[0].xy[2 * i], y = sim.sets[0].xy[2 * i + 1];
    REQUIRE(plain.push(x, y) == smoothing.push(x, y));
  }
}

TEST_CASE("the smoother keeps non-finite samples in place, survives a stalled roll and a reset") {
  Calibration c;
  TrackerOptions o;
  o.smooth_lag_deg = 180;
  o.smooth_max_samples = 64;  // the smallest history
  RollTracker t(c, o);
  std::vector<double> got;
  auto drain = [&] {
    double buf[16];
    while (std::size_t k = t.pop_smoothed(buf, 16)) got.insert(got.end(), buf, buf + k);
  };
  std::size_t pushed = 0;
  for (int i = 0; i < 720; ++i, ++pushed) {
    const double a = i * M_PI / 180;
    t.push(i == 100 ? NAN : 50 + 1000 * std::cos(a), 1000 * std::sin(a));
    drain();
  }
  // The roll stalls: 500 samples at one angle, more than the history holds.
  for (int i = 0; i < 500; ++i, ++pushed) t.push(1050, 0.5);
  drain();
  t.reset();  // what was pushed before still gets its roll
  drain();
  CHECK(got.size() == pushed);
  for (int i = 0; i < 10; ++i, ++pushed) t.push(1000, i);
  t.finish_smoothing();
  drain();
  REQUIRE(got.size() == pushed);
  CHECK(std::isnan(got[100]));
  for (std::size_t i = 0; i < got.size(); ++i)
    if (i != 100) REQUIRE(std::isfinite(got[i]));
  // Away from the start the smoothed centre is the true one (50, 0).
  for (int i = 360; i < 540; ++i) CHECK(std::abs(angle_diff_deg(got[i], std::fmod(i + 180.0, 360.0) - 180.0)) < 0.01);
  CHECK(t.pop_smoothed(nullptr, 0) == 0);
}

TEST_CASE("smoothing options out of range fall back to off / the bounds") {
  Calibration c;
  TrackerOptions o;
  o.smooth_lag_deg = -5;
  RollTracker off(c, o);
  off.push(1, 0);
  off.finish_smoothing();
  CHECK(off.smoothed_available() == 0);  // off: no smoothed rolls at all
  o.smooth_lag_deg = 90;
  o.method = TrackerMethod::window;  // the window method has no filter history
  RollTracker w(c, o);
  w.push(1, 0);
  w.finish_smoothing();
  CHECK(w.smoothed_available() == 0);
}

TEST_CASE("a lag longer than the history holds: the older half is smoothed, still better than causal") {
  SimOptions so;
  so.azimuths_deg = {30};
  so.turns_per_azimuth = 4;
  so.samples_per_turn = 4000;  // lag 360 needs about 6000 samples; the default history holds 4096
  so.drift_per_turn = 20;
  so.noise = 1;
  so.axial_coupling = Vec2::Zero();
  const auto sim = simulate(so).value;
  Calibration c;
  c.K = sim.truth.K, c.b = sim.truth.b;
  TrackerOptions o;
  o.smooth_lag_deg = 360;
  const double causal = tracked_rms(sim, c, {});
  const double smooth = rms_after_first_turn(sim, smoothed_rolls(sim, c, o, 500));
  MESSAGE("4000 samples/turn, lag 360, history 4096: causal " << causal << " deg, smoothed " << smooth << " deg");
  CHECK(smooth < 0.8 * causal);
}

TEST_CASE("residuals that are not white (a shape the circle lacks) keep the fixed calibration, and state() says why") {
  // A circle of radius 1000 whose radius swings by 1.5% three times a turn
  // (a tilting hand brings the vertical field in and out), plus white noise
  // of 0.2%, over four turns: the filter's model (a drifting centre, white
  // noise) does not hold, and its innovations say so.
  Calibration c;
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 2.0);
  RollTracker t(c);
  std::size_t held = 0, after_a_turn = 0;
  double fixed_err = 0, tracked_err = 0;
  const int n = 4 * 720;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / 720.0;
    const double r = 1000 * (1 + 0.015 * std::sin(3 * a + 0.4));
    const double x = r * std::cos(a) + noise(rng), y = r * std::sin(a) + noise(rng);
    const double roll = t.push(x, y);
    if (i < 720) continue;
    ++after_a_turn;
    if (t.state() == TrackerState::residuals_correlated) ++held;
    const double truth = std::remainder(a * 180 / M_PI, 360.0);
    fixed_err += std::pow(angle_diff_deg(std::atan2(y, x) * 180 / M_PI, truth), 2);
    tracked_err += std::pow(angle_diff_deg(roll, truth), 2);
  }
  MESSAGE("held for " << held << " of " << after_a_turn << " samples after the first turn");
  CHECK(held > 0.95 * after_a_turn);
  CHECK(tracked_err <= fixed_err * 1.0001);
  CHECK(std::string(tracker_state_name(t.state())) == "residuals_correlated");
  t.reset();
  CHECK(t.state() == TrackerState::not_observable);
}
