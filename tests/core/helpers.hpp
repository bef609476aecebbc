// Shared fixtures for the core tests.
#pragma once

#include <cmath>
#include <vector>

#include "magcal/apply.hpp"
#include "magcal/calibration.hpp"
#include "magcal/ellipse.hpp"
#include "magcal/simulator.hpp"

namespace magcal::test {

// Samples on an exact ellipse, at evenly spaced phases from `from` over `arc` degrees.
inline std::vector<double> ellipse_points(const Ellipse& e, int n, double from_deg = 0, double arc_deg = 360) {
  std::vector<double> xy;
  const double t = e.angle_deg * M_PI / 180;
  for (int i = 0; i < n; ++i) {
    const double ph = (from_deg + arc_deg * i / n) * M_PI / 180;
    const double u = e.semi_major * std::cos(ph), v = e.semi_minor * std::sin(ph);
    xy.push_back(e.centre.x() + u * std::cos(t) - v * std::sin(t));
    xy.push_back(e.centre.y() + u * std::sin(t) + v * std::cos(t));
  }
  return xy;
}

inline std::vector<AzimuthInput> inputs_of(const Simulation& s) {
  std::vector<AzimuthInput> in;
  for (const auto& set : s.sets) in.push_back({set.azimuth_deg, PointSpan{set.xy.data(), set.xy.size() / 2}});
  return in;
}

// RMS roll error (degrees) of a calibration over every sample of a
// simulation, after removing one fixed reference offset.
inline double roll_rms(const Calibration& c, const Simulation& s, bool per_turn_centre = false) {
  std::vector<double> err;
  for (const auto& set : s.sets) {
    std::vector<double> roll(set.xy.size() / 2);
    for (const auto& t : set.turns) {
      Calibration cc = c;
      if (per_turn_centre) cc.b = t.true_centre;
      apply_calibration(cc, PointSpan{set.xy.data() + 2 * t.first, t.count}, nullptr, roll.data() + t.first);
    }
    for (std::size_t i = 0; i < roll.size(); ++i) err.push_back(angle_diff_deg(roll[i], set.true_roll_deg[i]));
  }
  double sx = 0, sy = 0;
  for (double e : err) sx += std::cos(e * M_PI / 180), sy += std::sin(e * M_PI / 180);
  const double off = std::atan2(sy, sx) * 180 / M_PI;
  double ss = 0;
  for (double e : err) ss += std::pow(angle_diff_deg(e, off), 2);
  return std::sqrt(ss / err.size());
}

inline SimOptions held_out_options(SimOptions o) {
  o.azimuths_deg = {22.5, 67.5, 112.5, 157.5, 202.5, 247.5, 292.5, 337.5};
  o.seed += 1000;
  o.outlier_fraction = 0;
  o.saturation = 0;
  o.coverage_deg = 360;
  return o;
}

}  // namespace magcal::test
