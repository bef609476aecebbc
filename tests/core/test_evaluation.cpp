// The reduced evaluation suite, with the acceptance criteria of the
// accuracy issue asserted (the full table: `magcal evaluate`).
#include <doctest/doctest.h>

#include <map>

#include "evaluation.hpp"

using namespace magcal;

TEST_CASE("reduced evaluation: the default method is within 10% of the best the data allow") {
  const auto rows = eval::run(eval::scenarios(true), eval::methods(), 2);
  std::map<std::string, std::map<std::string, eval::Row>> t;
  for (const auto& r : rows) t[r.scenario][r.method] = r;
  for (auto& [scenario, m] : t) {
    CAPTURE(scenario);
    const auto& best = m.at("best the data allow");
    const auto& def = m.at("joint robust (default)");
    const auto& doc = m.at("document (mse, lsq)");
    REQUIRE(def.ok);
    CHECK(def.failures == 0);
    CHECK(def.nodrift.rms <= 1.10 * best.nodrift.rms);
    // The tracker brings held-out turns with new drift back to the no-drift figure.
    CHECK(def.tracked.rms <= 1.25 * def.nodrift.rms);
    if (scenario == "outliers 3%") CHECK(def.nodrift.rms < 0.8 * doc.nodrift.rms);
    if (scenario == "partial turns 120-270") CHECK(def.b_error < doc.b_error);
    if (scenario == "major axis near y")
      CHECK(def.nodrift.rms < 0.1 * m.at("document as printed (raw eigenvectors)").nodrift.rms);
  }
}
