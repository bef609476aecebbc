#include <doctest/doctest.h>

#include "helpers.hpp"
#include "magcal/ellipse_fit.hpp"

using namespace magcal;

TEST_CASE("the simulator is reproducible and seeded") {
  SimOptions o;
  o.drift_per_turn = 10;
  auto a = simulate(o).value, b = simulate(o).value;
  o.seed = 2;
  auto c = simulate(o).value;
  CHECK(a.sets[3].xy == b.sets[3].xy);
  CHECK(a.sets[3].xy != c.sets[3].xy);
  Rng r(7);
  CHECK(r.next() == Rng(7).next());
}

TEST_CASE("the simulated ellipse is the truth: centre b + m cos psi, shape S") {
  SimOptions o;
  o.noise = 0;
  o.quantisation = 0;
  auto s = simulate(o).value;
  for (const auto& set : s.sets) {
    auto f = fit_ellipse(PointSpan{set.xy.data(), set.xy.size() / 2}, FitMethod::direct);
    REQUIRE(f.ok());
    const double psi = set.azimuth_deg * M_PI / 180;
    CHECK((f.value.ellipse.centre - (s.truth.b + s.truth.m * std::cos(psi))).norm() < 1e-6);
    CHECK((f.value.ellipse.centre - set.turns[0].true_centre).norm() < 1e-6);
    // K (h_m - c) has the radius of the in-plane field.
    const Vec2 h = s.truth.K * (Vec2(set.xy[0], set.xy[1]) - f.value.ellipse.centre);
    CHECK(h.norm() == doctest::Approx(set.true_radius).epsilon(1e-9));
  }
}

TEST_CASE("simulator options are validated") {
  SimOptions o;
  o.azimuths_deg.clear();
  CHECK(simulate(o).error.status == Status::invalid_argument);
  o = SimOptions();
  o.noise = -1;
  CHECK(simulate(o).error.status == Status::invalid_argument);
  o = SimOptions();
  o.coverage_deg = 0;
  CHECK(simulate(o).error.status == Status::invalid_argument);
  o = SimOptions();
  o.samples_per_turn = 2;
  CHECK(simulate(o).error.message.find("samples_per_turn") != std::string::npos);
}
