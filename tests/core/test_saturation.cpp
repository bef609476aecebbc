// Clipped-sample detection (core/src/fit/saturation.cpp): a plateau at a rail is
// caught, a quantised curve's natural extreme is not.
#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "helpers.hpp"
#include "real_recordings.hpp"

using namespace magcal;
using test::inputs_of;

namespace {

// The longest run of one channel's extreme value, in samples.
std::size_t longest_extreme_run(const SimSet& set) {
  std::size_t best = 0;
  for (int axis = 0; axis < 2; ++axis) {
    double hi = -INFINITY;
    const std::size_t n = set.xy.size() / 2;
    for (std::size_t i = 0; i < n; ++i) hi = std::max(hi, set.xy[2 * i + axis]);
    std::size_t run = 0;
    for (std::size_t i = 0; i < n; ++i) {
      run = set.xy[2 * i + axis] == hi ? run + 1 : 0;
      best = std::max(best, run);
    }
  }
  return best;
}

}  // namespace

TEST_CASE("saturation: the simulator's clipped capture is still caught") {
  SimOptions o;
  o.saturation = 4200;
  auto sim = simulate(o);
  REQUIRE(sim.ok());
  auto r = calibrate(inputs_of(sim.value), CalibrationOptions());
  REQUIRE(r.ok());
  std::size_t clipped = 0, sets_clipped = 0;
  for (const auto& a : r.value.azimuths) clipped += a.saturated.size(), sets_clipped += !a.saturated.empty();
  // Count what the rail really clipped: samples at exactly +-4200.
  std::size_t at_rail = 0;
  for (const auto& set : sim.value.sets)
    for (double v : set.xy) at_rail += std::abs(v) == 4200;
  MESSAGE("clipped samples marked " << clipped << " in " << sets_clipped << " sets; coordinates at the rail "
                                     << at_rail);
  CHECK(at_rail > 100);
  CHECK(clipped > 0.8 * double(at_rail) / 2);  // a clipped sample has one or two coordinates at the rail
  CHECK(clipped <= at_rail);
  // And the calibration is the truth's: the shape error stays at the noise.
  CHECK(shape_error(r.value.K, sim.value.truth.S) < 0.01);
}

TEST_CASE("saturation: a quantised unclipped ellipse with repeats at its extremes loses no sample") {
  for (double q : {8.0, 20.0, 50.0}) {
    SimOptions o;
    o.noise = 0.5;
    o.quantisation = q;
    o.samples_per_turn = 3000;  // a slow roll: the curve dwells on its extreme value
    o.axial_coupling = Vec2::Zero();
    auto sim = simulate(o);
    REQUIRE(sim.ok());
    // The repeats are real: tens of samples in a row at a channel's maximum,
    // about 2 sqrt(2 q / r) / dphi of them.
    const std::size_t run = longest_extreme_run(sim.value.sets[0]);
    CHECK(run >= 30);  // 1% of the set in a row: the old count-and-run rule took these
    auto r = calibrate(inputs_of(sim.value), CalibrationOptions());
    REQUIRE(r.ok());
    std::size_t clipped = 0;
    for (const auto& a : r.value.azimuths) clipped += a.saturated.size();
    MESSAGE("quantisation " << q << ": longest run at an extreme " << run << ", samples marked clipped " << clipped);
    CHECK(clipped == 0);
  }
}

TEST_CASE("saturation: explicit ADC limits still mark every sample at or past them") {
  SimOptions o;
  auto sim = simulate(o);
  REQUIRE(sim.ok());
  CalibrationOptions c;
  c.saturation_low = -4000, c.saturation_high = 4000;
  auto r = calibrate(inputs_of(sim.value), c);
  REQUIRE(r.ok());
  std::size_t expect = 0, got = 0;
  for (const auto& set : sim.value.sets)
    for (std::size_t i = 0; i < set.xy.size() / 2; ++i)
      expect += std::abs(set.xy[2 * i]) >= 4000 || std::abs(set.xy[2 * i + 1]) >= 4000;
  for (const auto& a : r.value.azimuths) got += a.saturated.size();
  CHECK(got == expect);
}

TEST_CASE("saturation: no real, unclipped recording loses a sample") {
  // Integer counts (the HMC5883L's, written in gauss: 1/1090 steps; the
  // LSM9DS1's) at slow rolls repeat their extreme values several times in a
  // row where the curve turns; the old plateau rule took 13 of 139 samples
  // of one of them and cut its coverage from 326 to 311 degrees.
  for (const test::RealRecording& f : test::kRealRecordings) {
    std::string text;
    if (!test::read_recording(f, &text)) continue;
    const std::vector<ParsedSample> s = test::parse_text(text, f.parser_options());
    const std::vector<double> xy = test::xy_of(s);
    auto r = calibrate({{0, PointSpan{xy.data(), s.size()}}}, CalibrationOptions());
    REQUIRE_MESSAGE(r.ok(), r.error.message);
    const AzimuthReport& a = r.value.azimuths[0];
    MESSAGE(std::string(f.path) << ": " << s.size() << " samples, " << a.saturated.size() << " marked clipped, coverage "
                   << a.coverage.covered_deg << " deg");
    CHECK(a.saturated.empty());
  }
}
