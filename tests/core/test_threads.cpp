// calibrate() runs its per-azimuth stages on worker threads natively: the
// report must be the same, bit for bit, on any number of them.
#include <doctest/doctest.h>

#include <cstring>
#include <string>
#include <vector>

#include "helpers.hpp"
#include "magcal/calibrate_many.hpp"
#include "magcal/report_fields.hpp"
#include "magcal/threads.hpp"

using namespace magcal;
using test::inputs_of;

namespace {

// Every leaf of the report, in JSON order, as its bytes.
struct Dump : ReportVisitor {
  std::string bytes;
  void leaf(const char* name, const ReportField&, const FieldValue& v) override {
    bytes += name;
    bytes.append(reinterpret_cast<const char*>(v.v), sizeof v.v);
    bytes += v.is_null ? "null" : v.text;
    if (v.indices) bytes.append(reinterpret_cast<const char*>(v.indices->data()), v.indices->size() * 4);
    if (v.texts)
      for (const auto& t : *v.texts) bytes += t;
  }
  void absent_group(const char* name) override { bytes += std::string("absent ") + name; }
  void begin_group(const char* name) override { bytes += std::string("{") + (name ? name : ""); }
  void end_group() override { bytes += "}"; }
  void begin_sets(const char* name) override { bytes += std::string("[") + name; }
  void end_sets() override { bytes += "]"; }
};

std::string report_bytes(const std::vector<AzimuthInput>& in, const CalibrationOptions& o, unsigned threads) {
  set_worker_threads(threads);
  auto r = calibrate(in, o);
  set_worker_threads(0);
  REQUIRE_MESSAGE(r.ok(), r.error.message);
  Dump d;
  visit_report(r.value, d);
  return d.bytes;
}

}  // namespace

TEST_CASE("the report is the same on 1, 2 and 3 worker threads") {
  SimOptions so;
  so.seed = 21;
  so.samples_per_turn = 6000;  // 48,000 samples: above the size where threads start
  so.outlier_fraction = 0.01;
  const auto sim = simulate(so).value;
  const auto in = inputs_of(sim);
  CHECK(worker_threads() >= 1);
  for (auto opt : {CalibrationOptions(), document_options()}) {
    CAPTURE(method_name(opt.method));
    const std::string one = report_bytes(in, opt, 1);
    CHECK(one.size() > 1000);
    CHECK(report_bytes(in, opt, 2) == one);
    CHECK(report_bytes(in, opt, 3) == one);
  }
}

TEST_CASE("the first failing set is reported, whatever the threads") {
  SimOptions so;
  so.seed = 22;
  so.samples_per_turn = 6000;
  auto sim = simulate(so).value;
  // Sets 3 and 5 collapse to a line: the error names set 3 on any thread count.
  for (std::size_t s : {3u, 5u})
    for (std::size_t k = 0; k < sim.sets[s].xy.size(); k += 2) sim.sets[s].xy[k + 1] = sim.sets[s].xy[k];
  for (unsigned t : {1u, 2u}) {
    set_worker_threads(t);
    auto r = calibrate(inputs_of(sim), CalibrationOptions());
    set_worker_threads(0);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error.message.find("set 3") != std::string::npos);
  }
}

// calibrate_many (the C ABI's magcal_calibrate_many, JS calibrateMany):
// capture i's result is calibrate()'s of it, in input order, on any number
// of jobs; a bad capture is its own error and stops no other.
TEST_CASE("calibrate_many: each result is calibrate()'s, in input order, the same on any jobs") {
  std::vector<Simulation> sims;
  for (std::uint64_t seed = 1; seed <= 9; ++seed) {
    SimOptions so;
    so.seed = seed;
    so.samples_per_turn = 120;
    sims.push_back(simulate(so).value);
  }
  std::vector<Capture> captures;
  for (const Simulation& s : sims) {
    Capture c;
    c.sets = inputs_of(s);
    captures.push_back(std::move(c));
  }
  captures[3].sets.resize(1);              // one azimuth: the default bias model needs more
  captures[5].sets.clear();                // no set at all
  captures[7].options.min_coverage_deg = 500;  // options out of range
  captures[8].options = document_options();
  LineCounts lc;
  lc.lines = lc.samples = 2000;
  captures[6].input = lc;
  const auto one = calibrate_many(captures, 1);
  REQUIRE(one.size() == captures.size());
  for (std::size_t i = 0; i < captures.size(); ++i) {
    CAPTURE(i);
    const auto r = captures[i].input ? calibrate(captures[i].sets, captures[i].options, *captures[i].input)
                                     : calibrate(captures[i].sets, captures[i].options);
    CHECK(one[i].error.status == r.error.status);
    CHECK(one[i].error.message == r.error.message);
    if (r.ok()) {
      Dump a, b;
      visit_report(r.value, a);
      visit_report(one[i].value, b);
      CHECK(a.bytes == b.bytes);
    }
  }
  CHECK(!one[5].ok());
  CHECK(!one[7].ok());
  CHECK(one[0].ok());
  CHECK(one[8].ok());
  for (unsigned jobs : {2u, 3u, 0u, 64u}) {
    CAPTURE(jobs);
    const auto many = calibrate_many(captures, jobs);
    REQUIRE(many.size() == one.size());
    for (std::size_t i = 0; i < one.size(); ++i) {
      CHECK(many[i].error.status == one[i].error.status);
      CHECK(many[i].error.message == one[i].error.message);
      Dump a, b;
      visit_report(one[i].value, a);
      visit_report(many[i].value, b);
      CHECK(a.bytes == b.bytes);
    }
  }
  CHECK(calibrate_many({}, 2).empty());
}
