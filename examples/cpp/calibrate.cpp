// The C++ core directly: simulate, calibrate, apply, compare with the truth.
#include <cmath>
#include <cstdio>

#include "magcal/apply.hpp"
#include "magcal/calibration.hpp"
#include "magcal/compensation.hpp"
#include "magcal/simulator.hpp"

int main() {
  magcal::SimOptions so;
  so.seed = 42;
  so.drift_per_turn = 3;
  const magcal::Result<magcal::Simulation> sim = magcal::simulate(so);
  if (!sim.ok()) {
    std::fprintf(stderr, "simulate: %s\n", sim.error.message.c_str());
    return 1;
  }

  std::vector<magcal::AzimuthInput> sets;
  for (const magcal::SimSet& s : sim.value.sets) {
    magcal::AzimuthInput in;
    in.azimuth_deg = s.azimuth_deg;
    in.points.xy = s.xy.data();
    in.points.count = s.xy.size() / 2;
    sets.push_back(in);
  }
  const magcal::Result<magcal::CalibrationReport> r = magcal::calibrate(sets, magcal::CalibrationOptions{});
  if (!r.ok()) {
    std::fprintf(stderr, "calibrate: %s: %s\n", magcal::status_name(r.error.status), r.error.message.c_str());
    return 1;
  }
  const magcal::Mat2& K = r.value.K;
  std::printf("K = [%10.6f %10.6f]\n    [%10.6f %10.6f]\n", K(0, 0), K(0, 1), K(1, 0), K(1, 1));
  std::printf("b = [%10.3f %10.3f]   (true [%g %g])\n", r.value.b(0), r.value.b(1), sim.value.truth.b(0),
              sim.value.truth.b(1));
  std::printf("shape error of K against the truth: %.2e\n", magcal::shape_error(K, sim.value.truth.S));

  // Roll error after removing the constant rotation K is free to have.
  const magcal::Calibration cal = magcal::calibration_of(r.value);
  double sum_sq = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < sets.size(); ++i) {
    const magcal::SimSet& s = sim.value.sets[i];
    std::vector<double> roll(sets[i].points.count);
    magcal::apply_calibration(cal, sets[i].points, nullptr, roll.data(), s.azimuth_deg);
    double sn = 0, cs = 0;
    for (std::size_t k = 0; k < roll.size(); ++k) {
      const double d = magcal::angle_diff_deg(roll[k], s.true_roll_deg[k]) * M_PI / 180;
      sn += std::sin(d);
      cs += std::cos(d);
    }
    const double offset = std::atan2(sn, cs) * 180 / M_PI;
    for (std::size_t k = 0; k < roll.size(); ++k) {
      const double d = magcal::angle_diff_deg(magcal::angle_diff_deg(roll[k], s.true_roll_deg[k]), offset);
      sum_sq += d * d;
    }
    n += roll.size();
  }
  std::printf("roll error: %.3f deg RMS over %zu samples, quality %c\n", std::sqrt(sum_sq / double(n)), n,
              r.value.quality.grade);
  return 0;
}
