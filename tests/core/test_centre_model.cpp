// The joint fit's test of the azimuth-offset model for its centres: taken
// where the centres follow c(psi) = b + m cos psi + n sin psi, refused where
// drift scatters them or spikes are left in, and worth its keep where it is
// taken (a better shape on noisy partial arcs).
#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

#include "evaluation.hpp"
#include "helpers.hpp"

using namespace magcal;

namespace {

SimOptions eight_turns(std::uint64_t seed) {
  SimOptions o;
  o.seed = seed;
  o.azimuths_deg = {0, 45, 90, 135, 180, 225, 270, 315};
  o.axial_coupling = Vec2::Zero();
  o.noise = 8;
  return o;
}

CentreModelTest test_of(const SimOptions& o, const CalibrationOptions& c = CalibrationOptions()) {
  auto sim = simulate(o);
  REQUIRE(sim.ok());
  auto r = calibrate(test::inputs_of(sim.value), c);
  REQUIRE_MESSAGE(r.ok(), r.error.message);
  return r.value.centre_model;
}

}  // namespace

TEST_CASE("centre model: taken at about its 95% level where the centres follow it") {
  int accepted = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const CentreModelTest t = test_of(eight_turns(seed));
    REQUIRE(t.tried);
    CHECK(t.dof == 10);
    CHECK(t.limit == doctest::Approx(18.31).epsilon(0.01));  // chi-square(10), 95%
    accepted += t.accepted;
  }
  // Binomial(20, 0.95): 16 or more in 99.7% of such suites.
  CHECK(accepted >= 16);
}

TEST_CASE("centre model: the axial coupling follows it, drift between turns does not") {
  SimOptions coupled = eight_turns(3);
  coupled.axial_coupling = Vec2(0.08, -0.05);
  CHECK(test_of(coupled).accepted);
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    SimOptions o = eight_turns(seed);
    o.drift_per_turn = 20;
    const CentreModelTest t = test_of(o);
    CAPTURE(seed);
    CHECK(t.tried);
    CHECK_FALSE(t.accepted);
    CHECK(t.ratio > 10 * t.limit);
  }
}

TEST_CASE("centre model: spikes left in the samples do not make the test lenient") {
  // No outlier rejection: the spikes stay in the fit. The noise variance is
  // the residuals' robust one, so the model's misfit shows.
  CalibrationOptions keep;
  keep.reject_outliers = false;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    SimOptions o = eight_turns(seed);
    o.outlier_fraction = 0.01;
    CAPTURE(seed);
    CHECK_FALSE(test_of(o, keep).accepted);
  }
}

TEST_CASE("centre model: not tried without the azimuths, with bias=mean or with fewer than 5 sets") {
  SimOptions o = eight_turns(1);
  CalibrationOptions mean;
  mean.bias = BiasModel::mean;
  CHECK_FALSE(test_of(o, mean).tried);
  CalibrationOptions document = document_options();
  CHECK_FALSE(test_of(o, document).tried);  // not the joint fit
  o.azimuths_deg = {0, 90, 180, 270};
  CHECK_FALSE(test_of(o).tried);
  auto sim = simulate(eight_turns(2)).value;
  auto in = test::inputs_of(sim);
  for (auto& a : in) a.azimuth_deg = std::numeric_limits<double>::quiet_NaN();
  auto r = calibrate(in, CalibrationOptions());
  REQUIRE(r.ok());
  CHECK_FALSE(r.value.centre_model.tried);
}

TEST_CASE("centre model: on noisy partial arcs the shape is better than the free fit's") {
  // The free fit is what bias=mean keeps (the centres' model unused).
  eval::MethodSpec free{"free", CalibrationOptions(), 0}, model{"model", CalibrationOptions(), 0};
  free.options.bias = BiasModel::mean;
  const auto sweep = eval::partial_noise_sweep();
  const eval::Scenario& noisy = sweep.back();
  REQUIRE(noisy.name.find("noise 30") != std::string::npos);
  const auto rows = eval::run({noisy}, {free, model}, 10);
  REQUIRE(rows.size() == 2);
  MESSAGE("K shape error, 10 seeds: free " << rows[0].k_shape << ", on the model " << rows[1].k_shape
                                          << "; held-out roll RMS " << rows[0].nodrift.rms << " / "
                                          << rows[1].nodrift.rms << " deg");
  CHECK(rows[1].k_shape < 0.8 * rows[0].k_shape);
  CHECK(rows[1].nodrift.rms < 0.97 * rows[0].nodrift.rms);
}

// The centre-drift model (each set's centre moving linearly over the set),
// tried where the offset model is not taken.
namespace {

CalibrationReport report_of(const SimOptions& o, const CalibrationOptions& c = CalibrationOptions()) {
  auto sim = simulate(o);
  REQUIRE(sim.ok());
  auto r = calibrate(test::inputs_of(sim.value), c);
  REQUIRE_MESSAGE(r.ok(), r.error.message);
  return r.value;
}

}  // namespace

TEST_CASE("centre drift: taken where the centres drift within the turns, the drift measured") {
  int accepted = 0;
  double sq = 0, expected = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    SimOptions o = eight_turns(seed);
    o.drift_per_turn = 20;
    auto sim = simulate(o);
    REQUIRE(sim.ok());
    auto r = calibrate(test::inputs_of(sim.value), CalibrationOptions());
    REQUIRE(r.ok());
    const CalibrationReport& rep = r.value;
    CAPTURE(seed);
    CHECK_FALSE(rep.centre_model.accepted);
    REQUIRE(rep.centre_drift.tried);
    CHECK(rep.centre_drift.dof == 16);  // 2 per set
    CHECK(rep.centre_drift.limit == doctest::Approx(26.30).epsilon(0.01));
    if (!rep.centre_drift.accepted) continue;
    ++accepted;
    // Each turn's centre moves by S d, d the random walk's step over the
    // turn (N(0, 20^2) per axis): E|S d|^2 = 400 |S|_F^2.
    for (const auto& a : rep.azimuths) sq += a.centre_drift.squaredNorm(), expected += 400 * sim.value.truth.S.squaredNorm();
  }
  MESSAGE("reported centre motion RMS / expected: " << std::sqrt(sq / expected));
  CHECK(std::sqrt(sq / expected) == doctest::Approx(1.0).epsilon(0.25));
  CHECK(accepted >= 9);
}

TEST_CASE("centre drift: on steady centres refused at about its 95% level, the free fit kept") {
  int accepted = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    SimOptions o = eight_turns(seed);
    o.axial_coupling = Vec2(0.06, -0.04);
    o.azimuths_deg = {0, 20, 40, 60, 80, 100, 120};  // bunched: the offset model may or may not hold
    o.drift_per_turn = 0;
    const CalibrationReport rep = report_of(o);
    if (!rep.centre_drift.tried) continue;
    accepted += rep.centre_drift.accepted;
    if (!rep.centre_drift.accepted)
      for (const auto& a : rep.azimuths) CHECK(a.centre_drift == Vec2::Zero());
  }
  // Binomial(20, 0.05): 3 or fewer in 98% of such suites.
  CHECK(accepted <= 3);
}

TEST_CASE("centre drift: not tried on partial arcs or with spikes left in") {
  SimOptions partial = eight_turns(4);
  partial.drift_per_turn = 20;
  partial.coverage_deg = 270;
  CHECK_FALSE(report_of(partial).centre_drift.tried);
  CalibrationOptions keep;
  keep.reject_outliers = false;
  SimOptions spiky = eight_turns(4);
  spiky.drift_per_turn = 20;
  spiky.outlier_fraction = 0.01;
  CHECK_FALSE(report_of(spiky, keep).centre_drift.tried);
}

TEST_CASE("centre drift: on drifting turns the shape is close to the bound") {
  // Rows of the evaluation: the default against the Cramer-Rao bound of the
  // joint model with drift (eval/cramer_rao.hpp), 10 seeds.
  std::vector<eval::MethodSpec> best_and_default;
  for (const auto& m : eval::methods())
    if (m.name == "best the data allow" || m.name == "joint robust (default)") best_and_default.push_back(m);
  REQUIRE(best_and_default.size() == 2);
  REQUIRE(best_and_default[0].name == "best the data allow");
  std::vector<eval::Scenario> drifting;
  for (const auto& s : eval::scenarios(false, /*no_coupling=*/true))
    if (s.sim.drift_per_turn > 0) drifting.push_back(s);
  REQUIRE(drifting.size() >= 3);
  for (const auto& s : drifting) {
    const auto rows = eval::run({s}, best_and_default, 10);
    REQUIRE(rows.size() == 2);
    CAPTURE(s.name);
    MESSAGE(s.name << ": default/best held-out roll RMS " << rows[1].nodrift.rms / rows[0].nodrift.rms);
    CHECK(rows[1].nodrift.rms < 1.05 * rows[0].nodrift.rms);
  }
}

TEST_CASE("centre tests on short sets: the noise counts the parameters fitted") {
  // 32 sets of 20 samples: the residuals of a fit with 3 or 5 parameters a
  // set are 15-25% smaller than the noise; taken as the noise, the drift
  // test took a drift that was not there in most seeds and the offset test
  // refused a model that held.
  SimOptions o = eight_turns(1);
  o.azimuths_deg.clear();
  for (int k = 0; k < 32; ++k) o.azimuths_deg.push_back(11.25 * k);
  o.samples_per_turn = 20;
  CalibrationOptions mean;
  mean.bias = BiasModel::mean;  // no offset model: the drift test on every seed
  int drift_taken = 0, drift_tried = 0, model_taken = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    o.seed = seed;
    const CalibrationReport free = report_of(o, mean);
    drift_tried += free.centre_drift.tried;
    drift_taken += free.centre_drift.accepted;
    model_taken += report_of(o).centre_model.accepted;
  }
  MESSAGE("drift taken " << drift_taken << " of " << drift_tried << "; offset model taken " << model_taken << " of 20");
  CHECK(drift_tried >= 15);
  CHECK(drift_taken <= 3);
  CHECK(model_taken >= 16);
}

TEST_CASE("centre tests on noiseless data: no drift taken at rounding level") {
  SimOptions o = eight_turns(2);
  o.noise = 0;
  o.quantisation = 0;
  CalibrationOptions mean;
  mean.bias = BiasModel::mean;
  const CalibrationReport r = report_of(o, mean);
  CHECK_FALSE(r.centre_drift.accepted);
  for (const auto& a : r.azimuths) CHECK(a.centre_drift == Vec2::Zero());
}
