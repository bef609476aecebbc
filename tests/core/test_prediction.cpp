// The predicted roll error, the grade that follows it, the bias model chosen
// by expected error and K's frame rotation (core/src/calibrate/prediction.cpp,
// core/src/calibrate/diagnostics.cpp).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

#include "evaluation.hpp"
#include "helpers.hpp"
#include "magcal/limits.hpp"

using namespace magcal;
using magcal::test::inputs_of;

namespace {

// Held-out turns taken like `o`: its noise, drift and turns, at 8 azimuths
// 22.5 degrees off the usual ones, full turns; the roll error RMS of `cal`
// there after one fixed reference offset (every turn scored).
double held_like(const SimOptions& o, const Calibration& cal, std::uint64_t seed) {
  SimOptions h = o;
  h.azimuths_deg.clear();
  for (int k = 0; k < 8; ++k) h.azimuths_deg.push_back(22.5 + 45 * k);
  h.seed = seed;
  return eval::held_out_error(cal, simulate(h).value, eval::Mode::fixed).rms;
}

}  // namespace

TEST_CASE("prediction: the bundled capture's report predicts what held-out turns show") {
  // examples/data/capture.csv is `magcal simulate --seed 42 --drift 3`
  // (the ctest capi.cli.simulate_capture checks the file is exactly that).
  SimOptions o;
  o.seed = 42;
  o.drift_per_turn = 3;
  const auto sim = simulate(o).value;
  auto r = calibrate(inputs_of(sim), CalibrationOptions());
  REQUIRE(r.ok());
  const double pred = r.value.predicted_roll_rms_deg;
  // (1) New turns at 8 other azimuths taken the same way, 5 draws.
  std::vector<double> obs;
  for (std::uint64_t s = 1; s <= 5; ++s) obs.push_back(held_like(o, calibration_of(r.value), 1000 + s));
  std::sort(obs.begin(), obs.end());
  // (2) Leave one azimuth out: calibrate on 7, score the 8th's own turn.
  double ss = 0;
  for (std::size_t k = 0; k < sim.sets.size(); ++k) {
    Simulation rest = sim, one;
    rest.sets.erase(rest.sets.begin() + static_cast<std::ptrdiff_t>(k));
    one.sets = {sim.sets[k]};
    auto rk = calibrate(inputs_of(rest), CalibrationOptions());
    REQUIRE(rk.ok());
    const double e = eval::held_out_error(calibration_of(rk.value), one, eval::Mode::fixed).rms;
    ss += e * e;
  }
  const double loao = std::sqrt(ss / double(sim.sets.size()));
  MESSAGE("bundled capture: predicted " << pred << " +- " << r.value.predicted_roll_sigma_deg
                                        << " deg; held-out turns at new azimuths (median of 5) " << obs[2]
                                        << " deg; leave-one-azimuth-out " << loao << " deg; heading known "
                                        << r.value.predicted_heading_rms_deg << ", tracker "
                                        << r.value.predicted_tracker_rms_deg);
  CHECK(obs[2] / pred > 1 / 1.5);
  CHECK(obs[2] / pred < 1.5);
  // A left-out azimuth's own turn is scored after removing its own mean
  // error, which takes part of the centre offset with it: a lower bound.
  CHECK(loao / pred < 1.5);
  CHECK(r.value.predicted_heading_rms_deg < 0.5 * pred);
  CHECK(r.value.predicted_tracker_rms_deg < 0.5 * pred);
  // The budget adds up, and the coupling dominates it.
  const CalibrationReport& p = r.value;
  CHECK(std::hypot(std::hypot(p.roll_error_noise_deg, p.roll_error_k_deg),
                   std::hypot(p.roll_error_b_deg, p.roll_error_scatter_deg)) == doctest::Approx(pred).epsilon(1e-9));
  CHECK(p.roll_error_scatter_deg > 0.8 * pred);
}

TEST_CASE("prediction: one set has a K uncertainty from its fit, growing as the arc shortens") {
  double prev_k = 0, prev_pred = 0;
  for (double arc : {360.0, 240.0, 150.0}) {
    SimOptions o;
    o.azimuths_deg = {0};
    o.coverage_deg = arc;
    o.noise = 20;
    o.axial_coupling = Vec2::Zero();
    auto r = calibrate(inputs_of(simulate(o).value), CalibrationOptions());
    REQUIRE(r.ok());
    const double k = r.value.K_stderr.norm();
    MESSAGE("arc " << arc << ": |K_stderr| " << k << ", K's share of the roll error " << r.value.roll_error_k_deg
                   << " deg, predicted " << r.value.predicted_roll_rms_deg << " deg");
    CHECK(std::isfinite(k));
    CHECK(k > 0);
    CHECK(k > prev_k);
    // (The total is mostly the noise of 20 counts, which the arc does not change.)
    CHECK(r.value.roll_error_k_deg > prev_pred);
    prev_k = k, prev_pred = r.value.roll_error_k_deg;
  }
}

TEST_CASE("grade: follows the predicted error, reasons say what they cost") {
  SimOptions clean;
  clean.noise = 1;
  clean.axial_coupling = Vec2::Zero();
  auto a = calibrate(inputs_of(simulate(clean).value), CalibrationOptions());
  REQUIRE(a.ok());
  CHECK(a.value.predicted_roll_rms_deg < limits::grade_band_deg[0]);
  CHECK(a.value.quality.grade == 'A');
  // The coupling floor (about 1.5 deg on new azimuths without a heading): D,
  // with the scatter's cost and the way out named.
  SimOptions typ;
  auto d = calibrate(inputs_of(simulate(typ).value), CalibrationOptions());
  REQUIRE(d.ok());
  CHECK(d.value.quality.grade == 'D');
  bool costed = false;
  for (const auto& why : d.value.quality.reasons)
    costed |= why.find("centres spread") != std::string::npos && why.find(": +1.") != std::string::npos;
  CHECK(costed);
  // A partial arc costs something and says so in degrees.
  SimOptions part = clean;
  part.coverage_deg = 150;
  part.noise = 30;
  auto p = calibrate(inputs_of(simulate(part).value), CalibrationOptions());
  REQUIRE(p.ok());
  bool cov = false;
  for (const auto& why : p.value.quality.reasons) cov |= why.find("coverage 150 deg") != std::string::npos && why.find("+0.") != std::string::npos;
  CHECK(cov);
  // Three million rejected lines against 2,880 good ones: never A.
  LineCounts lc;
  lc.samples = 2880, lc.rejected = 3000000, lc.lines = lc.samples + lc.rejected;
  auto rej = calibrate(inputs_of(simulate(clean).value), CalibrationOptions(), lc);
  REQUIRE(rej.ok());
  CHECK(rej.value.quality.grade == 'E');
}

TEST_CASE("frame rotation: zero for the symmetric K, the ellipse's tilt for the document's, with a reason") {
  SimOptions o;  // soft-iron axes at 25 degrees
  const auto sim = simulate(o).value;
  auto s = calibrate(inputs_of(sim), CalibrationOptions());
  auto d = calibrate(inputs_of(sim), document_options());
  REQUIRE(s.ok());
  REQUIRE(d.ok());
  CHECK(std::abs(s.value.frame_rotation_deg) < 1e-9);
  MESSAGE("document K rotates the frame by " << d.value.frame_rotation_deg << " deg; ellipse angle "
                                             << d.value.azimuths[0].ellipse.angle_deg);
  CHECK(std::abs(d.value.frame_rotation_deg) > 5);
  bool said = false;
  for (const auto& why : d.value.quality.reasons) said |= why.find("rotates the output frame") != std::string::npos;
  CHECK(said);
}

TEST_CASE("bias model by expected error: automatic is never worse than the mean by more than 2%") {
  std::vector<eval::Scenario> sc;
  for (const auto& s : eval::scenarios(false))
    if (s.name == "bunched azimuths, drift" || s.name == "uneven azimuths" || s.name == "typical") sc.push_back(s);
  REQUIRE(sc.size() == 3);
  std::vector<eval::MethodSpec> ms;
  for (const auto& m : eval::methods())
    if (m.name == "joint robust, bias mean" || m.name == "joint robust (default)") ms.push_back(m);
  REQUIRE(ms.size() == 2);
  const auto rows = eval::run(sc, ms, 3);
  for (std::size_t i = 0; i + 1 < rows.size(); i += 2) {
    CAPTURE(rows[i].scenario);
    MESSAGE(rows[i].scenario << ": mean " << rows[i].drift.rms << " / " << rows[i].nodrift.rms << ", automatic "
                             << rows[i + 1].drift.rms << " / " << rows[i + 1].nodrift.rms);
    CHECK(rows[i + 1].drift.rms <= 1.02 * rows[i].drift.rms);
    CHECK(rows[i + 1].nodrift.rms <= 1.02 * rows[i].nodrift.rms);
  }
}
