// magcal::number_text (magcal/number_text.hpp), the one shortest-number
// text of the CLI's summaries, history and option messages: byte for byte
// what std::to_chars(first, last, v) writes, on values chosen for their
// edges, every power of two and its neighbours, and random bit patterns.
#include <doctest/doctest.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>

#include "magcal/number_text.hpp"

namespace {

std::string reference_text(double v) {
  char buf[400];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

double from_bits(std::uint64_t u) {
  double d;
  std::memcpy(&d, &u, sizeof d);
  return d;
}

}  // namespace

TEST_CASE("number_text: edge values give to_chars's bytes") {
  const double cases[] = {0.0, -0.0, 1.0, -1.0, 0.1, 0.0001, 0.001, 1e-7, 1e21, 1.5e21, 360.0, 123456.0, 1e5,
                          1e16, 1e17, 123456789012345683968.0, 5e-324, std::numeric_limits<double>::min(),
                          std::numeric_limits<double>::max(), std::ldexp(1.0, -44), 0.30000000000000004, 2.5e-5};
  for (double v : cases) {
    CHECK_MESSAGE(magcal::number_text(v) == reference_text(v), v);
    CHECK(magcal::number_text(-v) == reference_text(-v));
  }
  CHECK(magcal::number_text(std::nan("")) == "nan");
  CHECK(magcal::number_text(HUGE_VAL) == "inf");
  CHECK(magcal::number_text(-HUGE_VAL) == "-inf");
}

TEST_CASE("number_text: every power of two and its neighbours give to_chars's bytes") {
  int checked = 0;
  for (int e = -1074; e <= 1023; ++e) {
    const double p = std::ldexp(1.0, e);
    for (double v : {p, std::nextafter(p, 0.0), std::nextafter(p, HUGE_VAL)}) {
      if (!std::isfinite(v) || v == 0) continue;
      REQUIRE_MESSAGE(magcal::number_text(v) == reference_text(v), v);
      ++checked;
    }
  }
  CHECK(checked > 6000);
}

TEST_CASE("number_text: random doubles and sensor-like decimals give to_chars's bytes") {
  std::mt19937_64 rng(20261225);
  std::uniform_int_distribution<std::uint64_t> bits;
  std::uniform_int_distribution<int> small(-99999, 99999), scale(-12, 12);
  int checked = 0;
  for (int i = 0; i < 20000; ++i) {
    const double a = from_bits(bits(rng));
    if (std::isfinite(a)) REQUIRE_MESSAGE(magcal::number_text(a) == reference_text(a), a);
    const double c = small(rng) * std::pow(10.0, scale(rng));
    REQUIRE_MESSAGE(magcal::number_text(c) == reference_text(c), c);
    checked += 2;
  }
  CHECK(checked == 40000);
}
