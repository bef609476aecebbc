#include <doctest/doctest.h>

#include "helpers.hpp"
#include "magcal/compensation.hpp"

using namespace magcal;
using test::inputs_of;
using test::roll_rms;

namespace {
SimOptions no_drift() {
  SimOptions o;
  o.seed = 3;
  o.drift_per_turn = 0;
  return o;
}
}  // namespace

TEST_CASE("8 azimuths without drift: b within a few counts, held-out roll within 10% of the truth's") {
  const SimOptions o = no_drift();
  const auto sim = simulate(o).value;
  const auto held = simulate(test::held_out_options(o)).value;
  for (auto opt : {CalibrationOptions(), document_options()}) {
    CAPTURE(method_name(opt.method));
    auto r = calibrate(inputs_of(sim), opt);
    REQUIRE_MESSAGE(r.ok(), r.error.message);
    CHECK((r.value.b - sim.truth.b).norm() < 3.0);
    CHECK(shape_error(r.value.K, sim.truth.S) < 0.01);
    Calibration truth;
    truth.K = sim.truth.K, truth.b = sim.truth.b;
    const double floor = roll_rms(truth, held), got = roll_rms(calibration_of(r.value), held);
    MESSAGE("held-out roll RMS: truth " << floor << " deg, calibrated " << got << " deg");
    CHECK(got <= 1.10 * floor);
  }
}

TEST_CASE("MSE translation equals the traditional method for a fit that moves with the data") {
  const auto sim = simulate(no_drift()).value;
  for (FitMethod f : {FitMethod::lsq, FitMethod::direct, FitMethod::taubin, FitMethod::geometric}) {
    CAPTURE(fit_method_name(f));
    CalibrationOptions a = document_options(), b = document_options();
    a.fit = b.fit = f;
    b.method = Method::traditional;
    auto ra = calibrate(inputs_of(sim), a), rb = calibrate(inputs_of(sim), b);
    REQUIRE(ra.ok());
    REQUIRE(rb.ok());
    CHECK((ra.value.K - rb.value.K).norm() < 1e-9 * ra.value.K.norm());
    CHECK((ra.value.b - rb.value.b).norm() < 1e-6);
    // Only the document's figure changes: the translated centres coincide.
    CHECK(ra.value.centre_spread_translated < 1e-6);
    CHECK(ra.value.centre_spread_raw > 50);
  }
  // The literal fit at the origin is not translation-equivariant: there the steps do change K.
  CalibrationOptions a = document_options(), b = document_options();
  a.fit = b.fit = FitMethod::lsq_origin;
  b.method = Method::traditional;
  auto ra = calibrate(inputs_of(sim), a), rb = calibrate(inputs_of(sim), b);
  REQUIRE(ra.ok());
  REQUIRE(rb.ok());
  CHECK((ra.value.K - rb.value.K).norm() > 1e-9 * ra.value.K.norm());
}

TEST_CASE("report: translations d_i = c_i - c*, per-azimuth coverage, fields in input order") {
  const auto sim = simulate(no_drift()).value;
  auto r = calibrate(inputs_of(sim), document_options());
  REQUIRE(r.ok());
  Vec2 sum = Vec2::Zero();
  for (std::size_t i = 0; i < r.value.azimuths.size(); ++i) {
    const auto& a = r.value.azimuths[i];
    CHECK(a.azimuth_deg == sim.sets[i].azimuth_deg);
    CHECK(a.samples == 360);
    CHECK((a.translation - (a.raw_centre - r.value.optimal_centre)).norm() < 1e-9);
    CHECK(a.coverage.covered_deg > 355);
    CHECK(a.coverage.turns == 1);  // 360 samples sweep 359 degrees: within the 10 degree tolerance
    CHECK(a.rms_geometric < 10);
    sum += a.translation;
  }
  CHECK(sum.norm() < 1e-6);
}

TEST_CASE("eigenvector pitfalls: 8 azimuths, major axis near y and near-circular sensor") {
  SimOptions y = no_drift();
  y.scale_x = 0.8, y.scale_y = 1.0, y.soft_iron_angle_deg = 0.5, y.non_orthogonality_deg = 0.3;
  SimOptions c = no_drift();
  c.scale_y = 0.995, c.non_orthogonality_deg = 0.2;
  for (const SimOptions& o : {y, c}) {
    const auto sim = simulate(o).value;
    const auto held = simulate(test::held_out_options(o)).value;
    Calibration truth;
    truth.K = sim.truth.K, truth.b = sim.truth.b;
    const double floor = roll_rms(truth, held, true);
    for (KForm f : {KForm::symmetric, KForm::document}) {
      CalibrationOptions opt;
      opt.k_form = f;
      auto r = calibrate(inputs_of(sim), opt);
      REQUIRE(r.ok());
      CHECK(std::abs(r.value.K.determinant()) > 0.5);  // the average did not collapse
      CHECK(shape_error(r.value.K, sim.truth.S) < 0.01);
      CHECK(roll_rms(calibration_of(r.value), held, true) < floor + 0.05);
    }
  }
  // The document as printed (solver's eigenvectors, det -1 allowed) reflects
  // the roll angle when the major axis is near y: the pitfall is real.
  const auto sim = simulate(y).value;
  const auto held = simulate(test::held_out_options(y)).value;
  CalibrationOptions raw = document_options();
  raw.k_form = KForm::document_raw;
  auto r = calibrate(inputs_of(sim), raw);
  if (r.ok()) {
    MESSAGE("document as printed, major axis near y: roll RMS " << roll_rms(calibration_of(r.value), held, true));
    CHECK(roll_rms(calibration_of(r.value), held, true) > 5);
  }
}

TEST_CASE("joint fit beats averaging the K_i on partial noisy turns") {
  double joint = 0, avg = 0;
  for (int seed = 1; seed <= 12; ++seed) {
    SimOptions o = no_drift();
    o.seed = seed;
    o.noise = 30;
    o.coverage_deg = 100;
    o.samples_per_turn = 60;
    o.azimuths_deg = {0, 90, 180, 270};
    const auto sim = simulate(o).value;
    CalibrationOptions j, a;
    a.method = Method::traditional;
    j.min_coverage_deg = a.min_coverage_deg = 0;  // single-set fits of these arcs are too poor to measure them
    auto rj = calibrate(inputs_of(sim), j), ra = calibrate(inputs_of(sim), a);
    REQUIRE_MESSAGE(rj.ok(), rj.error.message);
    REQUIRE_MESSAGE(ra.ok(), ra.error.message);
    joint += shape_error(rj.value.K, sim.truth.S);
    avg += shape_error(ra.value.K, sim.truth.S);
  }
  MESSAGE("K shape error over 12 seeds: joint " << joint / 12 << ", averaged per-azimuth " << avg / 12);
  CHECK(joint < 0.7 * avg);
}

TEST_CASE("outliers and clipped samples are rejected and reported per azimuth") {
  SimOptions o = no_drift();
  o.outlier_fraction = 0.03;
  o.saturation = 4200;
  const auto sim = simulate(o).value;
  auto r = calibrate(inputs_of(sim), CalibrationOptions());
  REQUIRE(r.ok());
  std::size_t outliers = 0, saturated = 0;
  for (const auto& a : r.value.azimuths) {
    outliers += a.outliers.size(), saturated += a.saturated.size();
    CHECK(a.used + a.outliers.size() + a.saturated.size() == a.samples);
  }
  CHECK(outliers > 40);
  CHECK(saturated > 0);
  CHECK((r.value.b - sim.truth.b).norm() < 5);
  auto d = calibrate(inputs_of(sim), document_options());
  REQUIRE(d.ok());
  CHECK((d.value.b - sim.truth.b).norm() > (r.value.b - sim.truth.b).norm());
}

TEST_CASE("uncertainty, quality grade and the azimuth-dependent offset") {
  SimOptions o = no_drift();
  o.coverage_deg = 150;
  const auto sim = simulate(o).value;
  auto r = calibrate(inputs_of(sim), CalibrationOptions());
  REQUIRE(r.ok());
  CHECK(r.value.b_stderr.norm() > 0);
  CHECK(r.value.predicted_roll_rms_deg > 0);
  CHECK(r.value.quality.grade >= 'C');
  REQUIRE_FALSE(r.value.quality.reasons.empty());
  // The reasons say what the short arcs cost in degrees.
  bool coverage = false;
  for (const auto& why : r.value.quality.reasons) coverage |= why.find("coverage 150 deg") != std::string::npos;
  CHECK(coverage);
  REQUIRE(r.value.azimuth_offset.valid);
  CHECK((r.value.azimuth_offset.m - sim.truth.m).norm() < 5);
  CHECK(r.value.azimuth_offset.n.norm() < 5);
}

TEST_CASE("several turns per azimuth: turns counted, turn-to-turn centre spread reported") {
  SimOptions o = no_drift();
  o.turns_per_azimuth = 3;
  o.drift_per_turn = 30;
  const auto sim = simulate(o).value;
  auto r = calibrate(inputs_of(sim), CalibrationOptions());
  REQUIRE(r.ok());
  for (const auto& a : r.value.azimuths) {
    CHECK(a.coverage.turns >= 2);
    CHECK(a.turn_centre_spread > 1);
  }
}

TEST_CASE("radius choices: unit, reference and the ellipse's own mean radius") {
  const auto sim = simulate(no_drift()).value;
  CalibrationOptions u, ref, mean;
  u.radius = RadiusMode::unit;
  ref.radius = RadiusMode::reference;
  ref.reference_radius = 50;
  auto ru = calibrate(inputs_of(sim), u), rr = calibrate(inputs_of(sim), ref), rm = calibrate(inputs_of(sim), mean);
  REQUIRE(ru.ok());
  REQUIRE(rr.ok());
  REQUIRE(rm.ok());
  CHECK(ru.value.output_radius == doctest::Approx(1).epsilon(0.02));
  CHECK(rr.value.output_radius == doctest::Approx(50).epsilon(0.02));
  CHECK(rm.value.output_radius == doctest::Approx(rm.value.azimuths[0].radius).epsilon(0.2));
}

TEST_CASE("the offset model weighs each centre by its covariance: shorter noisy arcs count less") {
  // The arcs of the evaluation's partial-turn scenarios, one set per azimuth.
  const double arcs[8] = {120, 270, 180, 150, 240, 200, 130, 260};
  auto capture = [&](std::uint64_t seed, double noise, double drift) {
    Simulation all;
    for (int i = 0; i < 8; ++i) {
      SimOptions o = no_drift();
      o.seed = seed * 1000 + i;
      o.noise = noise;
      o.drift_per_turn = drift;
      o.turns_per_azimuth = drift > 0 ? 3 : 1;
      o.axial_coupling = Vec2::Zero();
      o.azimuths_deg = {45.0 * i};
      if (drift == 0) o.coverage_deg = arcs[i];
      auto r = simulate(o).value;
      all.truth = r.truth;
      all.sets.push_back(std::move(r.sets[0]));
    }
    return all;
  };
  for (const auto& [noise_value, drift_value] : {std::pair<double, double>{30, 0}, {4, 20}}) {
    // Named copies: doctest's CAPTURE is a lambda, and C++17 lambdas cannot
    // capture structured bindings (g++ allows it, clang does not).
    const double noise = noise_value, drift = drift_value;
    CAPTURE(noise);
    CAPTURE(drift);
    double weighted = 0, plain = 0;
    CalibrationOptions mean_b;
    mean_b.bias = BiasModel::mean;
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
      const Simulation sim = capture(seed, noise, drift);
      auto r = calibrate(inputs_of(sim), CalibrationOptions());
      // The mean of the free fit's centres: what the unweighted model gives
      // for even azimuths.
      auto rm = calibrate(inputs_of(sim), mean_b);
      REQUIRE_MESSAGE(r.ok(), r.error.message);
      REQUIRE_MESSAGE(rm.ok(), rm.error.message);
      CHECK(r.value.azimuth_offset.weighted);
      weighted += (r.value.b - sim.truth.b).norm() / 10;
      plain += (rm.value.b - sim.truth.b).norm() / 10;
    }
    MESSAGE("|b - b_true| over 10 seeds: weighted " << weighted << ", unweighted mean of the centres " << plain);
    // Noisy partial arcs: clearly better. Drifting full turns (the centres
    // scatter by more than their noise): the weights even out, no worse.
    if (drift == 0) CHECK(weighted < 0.85 * plain);
    else CHECK(weighted < 1.05 * plain);
  }
}
