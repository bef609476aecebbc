// The reduced evaluation suite, with the acceptance criteria of the
// accuracy issue asserted (the full table: `magcal evaluate`, and
// `magcal evaluate --no-coupling`).
#include <doctest/doctest.h>

#include <map>

#include "evaluation.hpp"

using namespace magcal;

namespace {

using Table = std::map<std::string, std::map<std::string, eval::Row>>;

Table reduced(bool no_coupling) {
  const auto rows = eval::run(eval::scenarios(true, no_coupling), eval::methods(), 2);
  Table t;
  for (const auto& r : rows) t[r.scenario][r.method] = r;
  return t;
}

}  // namespace

TEST_CASE("reduced evaluation: the default method is within 10% of the best the data allow") {
  for (auto& [scenario_name, m] : reduced(false)) {
    const std::string& scenario = scenario_name;  // CAPTURE's lambda cannot capture a structured binding (C++17)
    CAPTURE(scenario);
    const auto& best = m.at("best the data allow");
    const auto& def = m.at("joint robust (default)");
    const auto& doc = m.at("document (mse, lsq)");
    REQUIRE(def.ok);
    CHECK(def.failures == 0);
    const bool hard = scenario == "partial turns, noise 30, no coupling";
    CHECK(def.nodrift.rms <= 1.10 * best.nodrift.rms);
    // The tracker brings held-out turns with new drift back to the no-drift
    // figure, and to within 25% of its own no-drift figure.
    // Without the coupling (`clean`, and the scenarios so named) the fixed
    // calibration's no-drift figure is near the noise floor, and the causal
    // filter cannot reach it: the centre's component across the field is
    // known only from a quarter turn back. The smoother (lag 180 degrees)
    // reaches it there too.
    if (scenario != "clean" && scenario.find("no coupling") == std::string::npos) {
      CHECK(def.tracked.rms <= 1.25 * def.nodrift.rms);
      CHECK(def.tracked.rms <= 1.25 * def.tracked_nodrift.rms);
    }
    CHECK(def.smoothed.rms <= 1.25 * def.nodrift.rms);
    CHECK(def.smoothed.rms <= 1.25 * def.smoothed_nodrift.rms);
    CHECK(def.smoothed.rms < def.tracked.rms);
    if (scenario == "outliers 3%") CHECK(def.nodrift.rms < 0.8 * doc.nodrift.rms);
    if (scenario == "partial turns 120-270") CHECK(def.b_error < doc.b_error);
    if (hard) CHECK(def.nodrift.rms < 0.5 * doc.nodrift.rms);
    // Partial turns at the noise of the real HMC5883L recordings: clearly below.
    if (scenario == "partial turns, HMC5883L noise (11), no coupling") CHECK(def.nodrift.rms < 0.8 * doc.nodrift.rms);
    if (scenario == "major axis near y")
      CHECK(def.nodrift.rms < 0.1 * m.at("document as printed (raw eigenvectors)").nodrift.rms);
  }
}

TEST_CASE("reduced evaluation without the axial coupling: the calibration itself against the document's") {
  for (auto& [scenario_name, m] : reduced(true)) {
    const std::string& scenario = scenario_name;  // CAPTURE's lambda cannot capture a structured binding (C++17)
    CAPTURE(scenario);
    const auto& best = m.at("best the data allow");
    const auto& def = m.at("joint robust (default)");
    const auto& doc = m.at("document (mse, lsq)");
    REQUIRE(def.ok);
    const bool hard = scenario == "partial turns, noise 30, no coupling";
    CHECK(def.nodrift.rms <= 1.10 * best.nodrift.rms);
    if (scenario == "outliers 3%" || scenario == "ADC saturation" || hard) CHECK(def.nodrift.rms < 0.5 * doc.nodrift.rms);
    if (scenario == "partial turns 120-270") CHECK(def.nodrift.rms < doc.nodrift.rms);
    if (scenario == "partial turns, HMC5883L noise (11), no coupling") CHECK(def.nodrift.rms < 0.8 * doc.nodrift.rms);
    CHECK(def.smoothed.rms <= 1.25 * def.nodrift.rms);
  }
}
