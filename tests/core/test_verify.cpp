// verify(): the statistics against errors computed another way, the lag of
// a simulated reference that lags by a known amount, the cases where the
// lag cannot be told, bad input, and the JSON/text/field table.
#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "magcal/apply.hpp"
#include "magcal/calibration.hpp"
#include "magcal/simulator.hpp"
#include "magcal/verify.hpp"
#include "magcal/verify_fields.hpp"

using namespace magcal;

namespace {

struct Rig {
  std::vector<double> xy, az, ref, t, true_roll;
  Calibration cal;
  VerifySamples samples() const {
    VerifySamples s;
    s.xy = xy.data();
    s.azimuth_deg = az.data();
    s.reference = ref.data();
    s.time = t.data();
    s.count = az.size();
    return s;
  }
};

// A simulated rig whose reference reads the true roll of t - lag (the true
// roll unwrapped and interpolated between samples, extrapolated before the
// first), with the true calibration (the calibrated roll is the true roll
// plus the sensor's noise).
// `drifting_rate`: the sample times are re-spaced so that the roll rate
// also varies by 30% with a period of 1.37 turns, as a motor's speed wanders
// independently of the roll (the simulator's own rate variation repeats
// every turn, which at one heading a lag cannot be told from).
Rig rig_of(const SimOptions& o, double lag_s, bool drifting_rate = false) {
  Simulation sim = simulate(o).value;
  if (drifting_rate)
    for (SimSet& s : sim.sets) {
      const double period = 1.37 * o.samples_per_turn, dt = 1 / o.sample_rate_hz;
      for (std::size_t i = 1; i < s.t_s.size(); ++i)
        s.t_s[i] = s.t_s[i - 1] + dt * (1 + 0.3 * std::sin(2 * M_PI * double(i) / period));
    }
  Rig r;
  r.cal.K = sim.truth.K;
  r.cal.b = sim.truth.b;
  r.cal.has_azimuth_offset = true;
  r.cal.m = sim.truth.m;
  r.cal.n = sim.truth.n;
  for (const SimSet& s : sim.sets) {
    const std::size_t n = s.t_s.size();
    std::vector<double> u(n);
    for (std::size_t i = 0; i < n; ++i) u[i] = i == 0 ? s.true_roll_deg[0] : u[i - 1] + wrap_deg(s.true_roll_deg[i] - u[i - 1]);
    for (std::size_t i = 0; i < n; ++i) {
      const double tq = s.t_s[i] - lag_s;
      std::size_t j = 1;
      while (j + 1 < n && s.t_s[j] < tq) ++j;
      const double f = (tq - s.t_s[j - 1]) / (s.t_s[j] - s.t_s[j - 1]);
      r.ref.push_back(u[j - 1] + f * (u[j] - u[j - 1]));
      r.xy.push_back(s.xy[2 * i]);
      r.xy.push_back(s.xy[2 * i + 1]);
      r.az.push_back(s.azimuth_deg);
      r.t.push_back(s.t_s[i]);
      r.true_roll.push_back(s.true_roll_deg[i]);
    }
  }
  return r;
}

Rig rig(double lag_s, double rate_variation, std::uint64_t seed = 41) {
  SimOptions o;
  o.seed = seed;
  o.roll_rate_variation = rate_variation;
  return rig_of(o, lag_s);
}

// The samples [first, first + count) of a rig.
VerifySamples part(const Rig& r, std::size_t first, std::size_t count) {
  VerifySamples s = r.samples();
  s.xy += 2 * first, s.azimuth_deg += first, s.reference += first, s.time += first;
  s.count = count;
  return s;
}

}  // namespace

TEST_CASE("verify: the statistics are those of the calibrated roll against the reference") {
  Rig r = rig(0, 0.3);
  const Verification v = verify(r.cal, r.samples()).value;
  REQUIRE(v.samples == 8 * 360);
  CHECK(v.skipped == 0);
  // The errors computed here from apply_calibration.
  double s = 0, c = 0;
  std::vector<double> e(r.az.size());
  for (std::size_t i = 0; i < e.size(); ++i) {
    double roll;
    PointSpan p{r.xy.data() + 2 * i, 1};
    double xy[2];
    REQUIRE(apply_calibration(r.cal, p, xy, &roll, r.az[i]).status == Status::ok);
    e[i] = wrap_deg(roll - r.ref[i]);
    CHECK(v.error_deg[i] == doctest::Approx(e[i]).epsilon(1e-12));
    s += std::sin(e[i] * M_PI / 180), c += std::cos(e[i] * M_PI / 180);
  }
  const double mean = std::atan2(s, c) * 180 / M_PI;
  double ss = 0, mx = 0;
  for (double x : e) ss += (x - mean) * (x - mean), mx = std::max(mx, std::abs(x - mean));
  CHECK(v.overall.mean_deg == doctest::Approx(mean).epsilon(1e-9));
  CHECK(v.overall.rms_deg == doctest::Approx(std::sqrt(ss / e.size())).epsilon(1e-9));
  CHECK(v.overall.max_deg == doctest::Approx(mx).epsilon(1e-9));
  CHECK(v.overall.rms_deg > 0.03);
  CHECK(v.overall.rms_deg < 0.3);
  REQUIRE(v.azimuths.size() == 8);
  CHECK(v.azimuths[1].azimuth_deg == 45);
  std::size_t in_card = 0;
  for (const CardBin& b : v.card) in_card += b.stats.count;
  CHECK(in_card == v.samples);
  REQUIRE(v.has_coefficients);
  for (int k = 1; k < 5; ++k) CHECK(std::abs(v.coefficients[k]) < 0.03);
  // A reference without lag: the lag found is within its error of 0.
  REQUIRE(v.lag.determined);
  CHECK(std::abs(v.lag.lag) < 4 * v.lag.standard_error + 1e-5);
}

TEST_CASE("verify: a reference lagging by 20 ms is found within 10%, and removing it leaves the noise") {
  for (const double lag : {0.02, -0.005, 0.08}) {
    CAPTURE(lag);
    Rig r = rig(lag, 0.3);
    for (VerifyZero z : {VerifyZero::overall, VerifyZero::azimuth, VerifyZero::none}) {
      const std::string zero = verify_zero_name(z);
      CAPTURE(zero);
      VerifyOptions o;
      o.zero = z;
      const Verification v = verify(r.cal, r.samples(), o).value;
      REQUIRE(v.lag.determined);
      MESSAGE("lag ", lag, ": found ", v.lag.lag, " +- ", v.lag.standard_error, ", rms ", v.overall.rms_deg, " -> ",
              v.lag.removed.rms_deg);
      CHECK(std::abs(v.lag.lag - lag) < 0.1 * std::abs(lag));
      CHECK(std::abs(v.lag.lag - lag) < 5 * v.lag.standard_error);
      CHECK(v.lag.standard_error > 0);
      CHECK(v.lag.standard_error < 0.05 * std::abs(lag));
      CHECK(v.lag.rate_rms == doctest::Approx(100).epsilon(0.05));  // 360 samples a turn at 100 Hz
      CHECK(v.lag.removed.rms_deg < 0.2);
      CHECK(v.lag.removed.rms_deg < v.overall.rms_deg);
      CHECK(v.lag.removed.count > v.samples * 9 / 10);
    }
  }
}

TEST_CASE("verify: where the lag cannot be told, it says why") {
  Rig r = rig(0.02, 0.3);
  VerifySamples s = r.samples();
  s.time = nullptr;
  Verification v = verify(r.cal, s).value;
  CHECK_FALSE(v.lag.determined);
  CHECK(v.lag.reason == "no time column");
  CHECK(std::isnan(v.lag.lag));
  // Constant-rate turns: the lag is a constant error, as an offset.
  Rig flat = rig(0.02, 0);
  v = verify(flat.cal, flat.samples()).value;
  CHECK_FALSE(v.lag.determined);
  CHECK(v.lag.reason.find("does not vary") != std::string::npos);
  // ... but with no zero removed the offset is the lag's.
  VerifyOptions none;
  none.zero = VerifyZero::none;
  v = verify(flat.cal, flat.samples(), none).value;
  CHECK(v.lag.determined);
  // Time stamps that go back.
  std::swap(r.t[10], r.t[11]);
  v = verify(r.cal, r.samples()).value;
  CHECK_FALSE(v.lag.determined);
  CHECK(v.lag.reason.find("do not increase") != std::string::npos);
  CHECK(v.lag.reason.find("sample 11") != std::string::npos);
}

TEST_CASE("verify: non-finite references are counted and skipped, bad options and samples named") {
  Rig r = rig(0, 0.3);
  r.ref[5] = NAN;
  r.ref[7] = INFINITY;
  r.xy[2 * 9] = NAN;
  r.t[20] = NAN;
  Verification v = verify(r.cal, r.samples()).value;
  CHECK(v.skipped == 3);
  CHECK(v.reference_not_finite == 2);
  CHECK(v.samples == 8 * 360 - 3);
  CHECK(std::isnan(v.error_deg[5]));
  CHECK(v.lag.time_skipped == 1);
  const std::string text = verification_text(v, "rig.csv", "encoder");
  CHECK(text.find("3 skipped (not finite; the reference in 2)") != std::string::npos);
  const std::string json = verification_json(v, "rig.csv", "encoder");
  CHECK(json.find("nan") == std::string::npos);
  CHECK(json.find("\"referenceNotFinite\": 2,") != std::string::npos);

  VerifyOptions o;
  o.bins = 0;
  Result<Verification> bad = verify(r.cal, r.samples(), o);
  CHECK(bad.error.status == Status::invalid_argument);
  CHECK(bad.error.message.find("option bins") != std::string::npos);
  o = {};
  o.reference_scale = 0;
  CHECK(verify(r.cal, r.samples(), o).error.message.find("reference_scale") != std::string::npos);
  std::vector<double> nan_ref(r.ref.size(), NAN);
  VerifySamples s = r.samples();
  s.reference = nan_ref.data();
  bad = verify(r.cal, s);
  CHECK(bad.error.status == Status::too_few_samples);
  s = r.samples();
  s.reference = nullptr;
  CHECK(verify(r.cal, s).error.status == Status::invalid_argument);
  Calibration k = r.cal;
  k.K(0, 0) = NAN;
  bad = verify(k, r.samples());
  CHECK(bad.error.status == Status::non_finite);
  CHECK(bad.error.message.find("calibration: K[0][0]") != std::string::npos);
  r.az[3] = 1e300;
  bad = verify(r.cal, r.samples());
  CHECK(bad.error.status == Status::invalid_argument);
  CHECK(bad.error.message.find("sample 3") != std::string::npos);
  // One sample: no deviation coefficients, no lag.
  s = r.samples();
  s.count = 1;
  v = verify(r.cal, s).value;
  CHECK_FALSE(v.has_coefficients);
  CHECK_FALSE(v.lag.determined);
  CHECK(verification_json(v, "-", "enc").find("\"coefficients\": null") != std::string::npos);
}

TEST_CASE("verify: the field table reads what the struct holds, the JSON follows it") {
  Rig r = rig(0.02, 0.3);
  const Verification v = verify(r.cal, r.samples()).value;
  const VerifyField* list = nullptr;
  const VerifyField* f = find_verify_field("overall.rms_deg", &list);
  REQUIRE(f);
  CHECK(list == nullptr);
  CHECK(f->get(v, 0).number == v.overall.rms_deg);
  f = find_verify_field("card.count", &list);
  REQUIRE(list);
  CHECK(std::string(list->name) == "card");
  CHECK(list->get(v, 0).number == 12);
  CHECK(f->get(v, 3).number == v.card[3].stats.count);
  CHECK(find_verify_field("lag.lag")->get(v, 0).number == v.lag.lag);
  CHECK(find_verify_field("nothing") == nullptr);
  CHECK(verify_field_key("lag.removed.raw_rms_deg") == "rawRmsDeg");
  const std::string json = verification_json(v, "rig.csv", "encoder");
  CHECK(json.rfind("{\n  \"schema\": \"magcal.verification\",\n  \"version\": 1,\n  \"input\": \"rig.csv\",", 0) == 0);
  CHECK(json.find("\n  \"overall\": {\n    \"count\": 2880,\n    \"meanDeg\": ") != std::string::npos);
  CHECK(json.find("\n  \"lag\": {\n    \"determined\": true,\n    \"reason\": null,\n    \"lag\": 0.0") != std::string::npos);
  CHECK(json.find("\"fromDeg\": 30,\n      \"toDeg\": 60,") != std::string::npos);
  const std::string text = verification_text(v, "rig.csv", "encoder");
  CHECK(text.find("reference lag: 0.02") != std::string::npos);
}

TEST_CASE("verify: the deviation correction finds the order of a deviation on held-out samples and removes it") {
  Rig r = rig(0, 0.3);
  // The reference reads the true roll minus a deviation of order 3.
  const double a1 = 0.4, b2 = -0.3, a3 = 0.25;
  auto dev = [&](double deg) {
    const double x = deg * M_PI / 180;
    return a1 * std::sin(x) + b2 * std::cos(2 * x) + a3 * std::sin(3 * x);
  };
  for (std::size_t i = 0; i < r.ref.size(); ++i) r.ref[i] = r.true_roll[i] - dev(r.true_roll[i]);
  VerifyOptions o;
  o.fit_correction = true;
  const Verification v = verify(r.cal, r.samples(), o).value;
  const DeviationCorrection& c = v.correction;
  REQUIRE(c.fitted);
  MESSAGE("order ", c.order, ", rms ", v.overall.rms_deg, " -> ", c.overall.rms_deg);
  CHECK(c.order >= 3);
  REQUIRE(c.held_out_order.size() >= 3);
  CHECK(c.held_out_order[0] == 0);  // no correction, tried first
  CHECK(c.held_out_order[1] == 2);
  CHECK(c.held_out_rms_deg[1] < 0.9 * c.held_out_rms_deg[0]);
  CHECK(c.held_out_rms_deg[2] < 0.5 * c.held_out_rms_deg[1]);  // order 3 predicts held-out azimuths far better than 2
  CHECK(c.sin_deg[0] == doctest::Approx(a1).epsilon(0.05));
  CHECK(c.cos_deg[1] == doctest::Approx(b2).epsilon(0.05));
  CHECK(c.sin_deg[2] == doctest::Approx(a3).epsilon(0.05));
  CHECK(c.overall.rms_deg < 0.12);  // the noise of the calibrated roll is what is left
  CHECK(v.overall.rms_deg > 0.3);
  REQUIRE(c.card.size() == 12);
  for (const CardBin& b : c.card) CHECK(std::abs(b.stats.mean_deg - v.overall.mean_deg) < 0.05);
  const std::string text = verification_text(v, "rig.csv", "encoder");
  CHECK(text.find("deviation card after the correction") != std::string::npos);
  const std::string json = verification_json(v, "rig.csv", "encoder");
  CHECK(json.find("\"correction\": {\n    \"fitted\": true,") != std::string::npos);
  const VerifyField* list = nullptr;
  REQUIRE(find_verify_field("correction.card.count", &list));
  CHECK(std::string(list->name) == "correction.card");
  // Not asked: null; too few samples: says so.
  CHECK(verification_json(verify(r.cal, r.samples()).value, "-", "e").find("\"correction\": null") != std::string::npos);
  VerifySamples s = r.samples();
  s.count = 30;
  const Verification few = verify(r.cal, s, o).value;
  CHECK_FALSE(few.correction.fitted);
  CHECK(few.correction.reason.find("too few samples") != std::string::npos);
}

TEST_CASE("verify: without a deviation that is a function of the roll, order 0 wins on held-out samples: no "
          "correction, with the reason") {
  // The true calibration, a reference that reads the true roll: what is left
  // is the sensor's noise, which no harmonic predicts on held-out azimuths.
  Rig r = rig(0, 0.3);
  VerifyOptions o;
  o.fit_correction = true;
  const Verification v = verify(r.cal, r.samples(), o).value;
  const DeviationCorrection& c = v.correction;
  MESSAGE("held out: order ", c.held_out_order[0], " ", c.held_out_rms_deg[0], ", order ", c.held_out_order[1], " ",
          c.held_out_rms_deg[1]);
  CHECK_FALSE(c.fitted);
  CHECK(c.order == 0);
  CHECK(c.held_out_order.front() == 0);
  for (std::size_t k = 1; k < c.held_out_rms_deg.size(); ++k) CHECK(c.held_out_rms_deg[k] >= c.held_out_rms_deg[0]);
  CHECK(c.reason.find("no harmonic order predicts held-out samples better than none") != std::string::npos);
  CHECK(c.sin_deg.empty());
  // corrected_calibration refuses to store a correction that was not fitted.
  CHECK_FALSE(corrected_calibration(r.cal, v).ok());
  const std::string json = verification_json(v, "rig.csv", "encoder");
  CHECK(json.find("\"correction\": {\n    \"fitted\": false,") != std::string::npos);
}

TEST_CASE("verify: at one heading, a distorted field and a lagging encoder: the stored correction brings held-out turns "
          "to the floor") {
  // A spin rig: 8 turns at one heading, the field bent by 2 deg RMS with the
  // roll, the encoder reading 30 ms late, the motor's speed wandering.
  SimOptions o;
  o.seed = 12;
  o.azimuths_deg = {30};
  o.turns_per_azimuth = 8;
  o.distortion_deg = 2;
  const double lag = 0.03;
  const Rig r = rig_of(o, lag, true);
  const std::size_t half = 4 * 360;
  // The calibration from the first four turns' samples, as a rig makes it.
  AzimuthInput in;
  in.azimuth_deg = 30;
  in.points = PointSpan{r.xy.data(), half};
  const Result<CalibrationReport> rep = calibrate({in}, CalibrationOptions{});
  REQUIRE(rep.ok());
  const Calibration cal = calibration_of(rep.value);

  VerifyOptions fit;
  fit.fit_correction = true;
  const Verification v = verify(cal, part(r, 0, half), fit).value;
  INFO(v.lag.reason);
  REQUIRE(v.lag.determined);
  CHECK(v.lag.lag == doctest::Approx(lag).epsilon(0.1));
  REQUIRE(v.correction.fitted);
  CHECK(v.correction.lag_removed);
  // At one heading the held-out parts are the turns (four here); one turn
  // alone holds nothing out and gets no correction.
  CHECK(v.correction.held_out_order.size() >= 2);
  const Verification one_turn = verify(cal, part(r, 0, 360), fit).value;
  CHECK_FALSE(one_turn.correction.fitted);
  CHECK(one_turn.correction.held_out_order.empty());
  CHECK(one_turn.correction.reason.find("nothing held out can show that a deviation repeats") != std::string::npos);
  const Result<Calibration> corrected = corrected_calibration(cal, v);
  REQUIRE(corrected.ok());

  // Held out: the last four turns, with and without the correction.
  const Verification before = verify(cal, part(r, half, half)).value;
  const Verification after = verify(corrected.value, part(r, half, half)).value;
  REQUIRE(before.lag.determined);
  REQUIRE(after.lag.determined);
  // The floor: the true calibration on the same roll without the distortion
  // (the sensor's noise alone), zeroed the same way.
  SimOptions plain = o;
  plain.distortion_deg = 0;
  const Rig f = rig_of(plain, 0);
  double s = 0, c = 0;
  std::vector<double> e;
  for (std::size_t i = half; i < 2 * half; ++i) {
    double roll, xy[2];
    REQUIRE(apply_calibration(f.cal, PointSpan{f.xy.data() + 2 * i, 1}, xy, &roll, 30).status == Status::ok);
    e.push_back(wrap_deg(roll - f.true_roll[i]));
    s += std::sin(e.back() * M_PI / 180), c += std::cos(e.back() * M_PI / 180);
  }
  const double mean = std::atan2(s, c) * 180 / M_PI;
  double ss = 0;
  for (double x : e) ss += wrap_deg(x - mean) * wrap_deg(x - mean);
  const double floor = std::sqrt(ss / static_cast<double>(e.size()));
  MESSAGE("lag ", v.lag.lag, ", order ", v.correction.order, "; held out ", before.lag.removed.rms_deg, " -> ",
          after.lag.removed.rms_deg, " deg, floor ", floor);
  CHECK(before.lag.removed.rms_deg > 3 * floor);
  CHECK(after.lag.removed.rms_deg < 1.1 * floor);
  // And a second correction on top of the first is refused, naming why.
  const Result<Verification> again = verify(corrected.value, part(r, 0, half), fit);
  REQUIRE_FALSE(again.ok());
  CHECK(again.error.message.find("already has a roll correction") != std::string::npos);
}

TEST_CASE("a roll correction: applied to every roll, its limits checked by validate()") {
  Calibration c;
  c.correction.order = 2;
  c.correction.constant_deg = 0.5;
  c.correction.sin_deg[0] = 1, c.correction.cos_deg[1] = -0.5;
  REQUIRE(validate(c).status == Status::ok);
  const double xy[] = {1, 0, 0, 1, -1, 0, 0, -1};
  double roll[4];
  REQUIRE(apply_calibration(c, PointSpan{xy, 4}, nullptr, roll).status == Status::ok);
  for (int i = 0; i < 4; ++i) {
    const double r = 90.0 * i <= 180 ? 90.0 * i : 90.0 * i - 360;
    const double x = r * M_PI / 180;
    CHECK(roll[i] == doctest::Approx(wrap_deg(r - (0.5 + std::sin(x) - 0.5 * std::cos(2 * x)))).epsilon(1e-12));
  }
  Calibration bad = c;
  bad.correction.order = 9;
  CHECK(validate(bad).message.find("correction.order = 9") != std::string::npos);
  bad = c;
  bad.correction.sin_deg[0] = NAN;
  CHECK(validate(bad).status == Status::non_finite);
  bad = c;
  bad.correction.sin_deg[1] = 20;  // slope 2 * 20 deg/rad = 0.7 deg/deg: the corrected roll would fold back
  CHECK(validate(bad).message.find("would not turn once per turn") != std::string::npos);
  bad = c;
  bad.correction.order = 0;
  CHECK(validate(bad).message.find("correction.order is 0") != std::string::npos);
}
