#include <doctest/doctest.h>

#include "helpers.hpp"
#include "magcal/tracker.hpp"

#include <algorithm>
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

Simulation drifting(double drift, std::uint64_t seed, double outliers = 0) {
  SimOptions o;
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
  CHECK(ungated > 3 * with_spikes);
  CHECK(with_spikes < 1.5 * clean);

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

TEST_CASE("tracker options out of range fall back to the defaults") {
  TrackerOptions o;
  o.method = static_cast<TrackerMethod>(7);
  o.drift_per_turn = -1;
  o.noise = NAN;
  o.gate_sigma = 0.5;
  Calibration c;
  RollTracker bad(c, o), good(c, TrackerOptions{});
  for (int i = 0; i < 720; ++i) {
    const double a = i * M_PI / 180;
    CHECK(bad.push(100 + 1000 * std::cos(a), 1000 * std::sin(a)) == good.push(100 + 1000 * std::cos(a), 1000 * std::sin(a)));
  }
  CHECK(bad.offset().x() == good.offset().x());
  CHECK(good.offset().x() == doctest::Approx(100).epsilon(0.01));
}
