#include <doctest/doctest.h>

#include "helpers.hpp"
#include "magcal/tracker.hpp"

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
