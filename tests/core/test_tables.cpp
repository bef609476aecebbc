// The option and report tables (magcal/option_table.hpp,
// magcal/report_fields.hpp): the one description every layer derives from.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <set>
#include <string>

#include "helpers.hpp"
#include "magcal/limits.hpp"
#include "magcal/option_table.hpp"
#include "magcal/report_fields.hpp"
#include "magcal/report_text.hpp"
#include "magcal/simulator.hpp"

using namespace magcal;

TEST_CASE("option ids are unique, in their family's range, and found by id and by name") {
  std::set<int> ids;
  for (OptionFamily f : {OptionFamily::calibration, OptionFamily::tracker}) {
    std::size_t n = 0;
    const OptionSpec* s = option_specs(f, &n);
    REQUIRE(n > 0);
    std::set<std::string> names;
    for (std::size_t i = 0; i < n; ++i) {
      CHECK(ids.insert(s[i].id).second);
      CHECK(names.insert(s[i].name).second);
      CHECK(s[i].family == f);
      CHECK(s[i].id / 100 == (f == OptionFamily::calibration ? 1 : 2));
      CHECK(find_option(s[i].id) == &s[i]);
      CHECK(find_option(f, s[i].name) == &s[i]);
      CHECK(find_option(f, camel_case(s[i].name).c_str()) == &s[i]);
      CHECK((s[i].kind == OptionKind::choice) == (s[i].choice_name != nullptr));
      CHECK(s[i].lowest <= s[i].highest);
    }
  }
  CHECK(find_option(999) == nullptr);
  CHECK(find_option(OptionFamily::calibration, "noise") == nullptr);
  CHECK(camel_case("K_stderr") == "KStderr");
  CHECK(camel_case("min_coverage_deg") == "minCoverageDeg");
}

TEST_CASE("every default value is inside its option's range") {
  const CalibrationOptions c;
  const CalibrationOptions d = document_options();
  const TrackerOptions t;
  std::size_t n = 0;
  const OptionSpec* s = option_specs(OptionFamily::calibration, &n);
  for (std::size_t i = 0; i < n; ++i) {
    CHECK(check_option(s[i], get_option(c, s[i])).status == Status::ok);
    CHECK(check_option(s[i], get_option(d, s[i])).status == Status::ok);
  }
  s = option_specs(OptionFamily::tracker, &n);
  for (std::size_t i = 0; i < n; ++i) CHECK(check_option(s[i], get_option(t, s[i])).status == Status::ok);
  CHECK(validate(c).status == Status::ok);
  CHECK(validate(t).status == Status::ok);
}

TEST_CASE("validate() is the table's rule: each bound refused with the option's name") {
  CalibrationOptions o;
  o.min_coverage_deg = 361;
  Error e = validate(o);
  CHECK(e.status == Status::invalid_argument);
  CHECK(e.message == "option min_coverage_deg: must be [0, 360], got 361");
  o = CalibrationOptions{};
  o.outlier_sigma = 0;
  CHECK(validate(o).message == "option outlier_sigma: must be > 0, got 0");
  o = CalibrationOptions{};
  o.method = static_cast<Method>(7);
  CHECK(validate(o).message == "option method: unknown value 7 (mse, traditional, joint)");
  o = CalibrationOptions{};
  o.k_form = KForm::document_raw;  // hidden, for the core's own tests: accepted
  CHECK(validate(o).status == Status::ok);
  o = CalibrationOptions{};
  o.reference_radius = 0;  // only checked with radius = reference
  CHECK(validate(o).status == Status::ok);
  o.radius = RadiusMode::reference;
  CHECK(validate(o).message.find("reference_radius") != std::string::npos);

  TrackerOptions t;
  t.max_window = 8;
  CHECK(validate(t).message.find("option max_window: must be [16, ") == 0);
  t = TrackerOptions{};
  t.method = TrackerMethod::window;
  t.smooth_lag_deg = 90;
  CHECK(validate(t).message.find("needs method kalman") != std::string::npos);
  t = TrackerOptions{};
  t.min_arc_deg = 300;
  CHECK(validate(t).message.find("min_arc_deg") != std::string::npos);

  const OptionSpec* iters = find_option(OptionFamily::calibration, "max_iterations");
  REQUIRE(iters);
  o = CalibrationOptions{};
  CHECK(set_option(o, *iters, 2.5).message.find("whole number") != std::string::npos);
  CHECK(o.max_iterations == CalibrationOptions{}.max_iterations);
  CHECK(set_option(o, *iters, 7).status == Status::ok);
  CHECK(o.max_iterations == 7);
  const OptionSpec* noise = find_option(OptionFamily::tracker, "noise");
  CHECK(set_option(o, *noise, 1).status == Status::invalid_argument);
}

namespace {

// Collects the dotted names a visit produces, to compare with the tables.
struct Names final : ReportVisitor {
  std::vector<std::string> seen;
  std::string prefix;
  int azimuth_entries = 0;
  bool in_sets = false;
  void leaf(const char* name, const ReportField&, const FieldValue&) override {
    if (!in_sets) seen.push_back(prefix + name);
  }
  void absent_group(const char* name) override { seen.push_back(std::string(name) + "=null"); }
  void begin_group(const char* name) override {
    if (name) prefix = std::string(name) + ".";
    else ++azimuth_entries;
  }
  void end_group() override { prefix.clear(); }
  void begin_sets(const char*) override { in_sets = true; }
  void end_sets() override { in_sets = false; }
};

}  // namespace

TEST_CASE("the report table walks every field once, groups null when absent, one entry per set") {
  const Simulation sim = simulate(SimOptions{}).value;
  Result<CalibrationReport> r = calibrate(magcal::test::inputs_of(sim), CalibrationOptions{});
  REQUIRE(r.ok());
  Names v;
  visit_report(r.value, v);
  CHECK(v.azimuth_entries == static_cast<int>(sim.sets.size()));
  std::size_t n = 0;
  const ReportField* f = report_fields(&n);
  // A null group is one entry, not its fields: without parsed text the
  // input group; the centre-drift test, not tried where the centres follow
  // the offset model (this capture).
  auto null_group = [&](const std::string& field) {
    const std::size_t dot = field.find('.');
    return dot != std::string::npos &&
           std::find(v.seen.begin(), v.seen.end(), field.substr(0, dot) + "=null") != v.seen.end();
  };
  CHECK(std::find(v.seen.begin(), v.seen.end(), "input=null") != v.seen.end());
  CHECK(std::find(v.seen.begin(), v.seen.end(), "centre_drift=null") != v.seen.end());
  CHECK(r.value.centre_model.accepted);
  std::size_t entries = 0;
  std::set<std::string> names;
  for (std::size_t i = 0; i < n; ++i) {
    CHECK(names.insert(f[i].name).second);
    const bool leaf = f[i].kind != FieldKind::group && f[i].kind != FieldKind::sets;
    if (leaf && !null_group(f[i].name)) ++entries;
    if (f[i].kind == FieldKind::group && std::find(v.seen.begin(), v.seen.end(), std::string(f[i].name) + "=null") != v.seen.end())
      ++entries;
  }
  CHECK(v.seen.size() == entries);
  CHECK(std::string(f[n - 1].name) == "azimuths");
  bool per_azimuth = false;
  CHECK(find_report_field("coverage_deg", &per_azimuth) != nullptr);
  CHECK(per_azimuth);
  CHECK(find_report_field("roll_error_budget.K_deg", &per_azimuth) != nullptr);
  CHECK_FALSE(per_azimuth);
  const FieldValue grade = find_report_field("quality.grade", nullptr)->get(r.value, nullptr);
  CHECK(std::string(grade.text) == std::string(1, r.value.quality.grade));
  const FieldValue roll = find_report_field("predicted_roll_rms_deg", nullptr)->get(r.value, nullptr);
  CHECK(roll.v[0] == r.value.predicted_roll_rms_deg);
}

TEST_CASE("the grade's documentation names the grades the grader gives: A to E") {
  bool per_azimuth = false;
  const ReportField* g = find_report_field("quality.grade", &per_azimuth);
  REQUIRE(g != nullptr);
  const char worst = static_cast<char>('A' + std::size(limits::grade_band_deg));
  CHECK(worst == 'E');
  CHECK(std::string(g->summary).find(std::string("A (best) to ") + worst) != std::string::npos);
  CHECK(std::string(g->summary).find('F') == std::string::npos);
  // A calibration far past the last band gets the worst grade, no other.
  SimOptions o;
  o.noise = 400;
  o.azimuths_deg = {0, 180};
  const auto sim = simulate(o).value;
  const auto r = calibrate(test::inputs_of(sim), CalibrationOptions{});
  REQUIRE(r.ok());
  CHECK(r.value.predicted_roll_rms_deg > limits::grade_band_deg[std::size(limits::grade_band_deg) - 1]);
  CHECK(r.value.quality.grade == worst);
  CHECK(std::string(g->get(r.value, nullptr).text) == std::string(1, worst));
}

TEST_CASE("under the joint method the per-set fit only starts it: the same K, reported as the starting fit") {
  const auto sim = simulate(SimOptions{}).value;
  Mat2 first = Mat2::Zero();
  for (FitMethod f : {FitMethod::geometric, FitMethod::lsq, FitMethod::direct, FitMethod::taubin, FitMethod::lsq_origin}) {
    CalibrationOptions o;
    o.fit = f;
    const auto r = calibrate(test::inputs_of(sim), o);
    REQUIRE(r.ok());
    if (f == FitMethod::geometric) first = r.value.K;
    CHECK((r.value.K - first).norm() < 1e-8);
    CHECK(report_text(r.value).find(std::string("method joint, starting fit ") + fit_method_name(f) + ",") !=
          std::string::npos);
  }
  CalibrationOptions m;
  m.method = Method::mse;
  m.fit = FitMethod::lsq;
  const auto r = calibrate(test::inputs_of(sim), m);
  REQUIRE(r.ok());
  CHECK(report_text(r.value).find("method mse, fit lsq,") != std::string::npos);
}
