// The device protocol's number text (magcal/device_protocol.hpp): the
// portable shortest-round-trip formatting gives the bytes std::to_chars's
// shortest form gives (the formatting before the wasm build took the device
// code), on values chosen for their edges and on many random bit patterns.
#include <doctest/doctest.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>

#include "magcal/device_protocol.hpp"

namespace {

// The reference: to_chars's shortest scientific digits in ECMAScript's layout.
std::string reference_text(double v) {
  if (v == 0) return "0";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, std::fabs(v), std::chars_format::scientific);
  const std::string sci(buf, r.ptr);
  const std::size_t e_at = sci.find('e');
  std::string digits;
  for (std::size_t i = 0; i < e_at; ++i)
    if (sci[i] != '.') digits += sci[i];
  const int n = std::atoi(sci.c_str() + e_at + 1) + 1;
  const int k = static_cast<int>(digits.size());
  std::string out = v < 0 ? "-" : "";
  if (k <= n && n <= 21) return out + digits + std::string(static_cast<std::size_t>(n - k), '0');
  if (0 < n && n <= 21) return out + digits.substr(0, n) + "." + digits.substr(n);
  if (-6 < n && n <= 0) return out + "0." + std::string(static_cast<std::size_t>(-n), '0') + digits;
  const int e = n - 1;
  out += digits[0];
  if (k > 1) out += "." + digits.substr(1);
  return out + (e >= 0 ? "e+" : "e-") + std::to_string(e >= 0 ? e : -e);
}

double from_bits(std::uint64_t u) {
  double d;
  std::memcpy(&d, &u, sizeof d);
  return d;
}

}  // namespace

TEST_CASE("format_number: edge values give to_chars's bytes") {
  using L = std::numeric_limits<double>;
  const double values[] = {0.0, -0.0, 1, -1, 2, 10, 100, 1e21, 1e20, 123456789012345680000.0, 1e-6, 1e-7, 1.5e-7,
                           0.1, 0.2, 0.3, 1.0 / 3, 2.0 / 3, 5e-324, -5e-324, L::denorm_min(), L::min(),
                           L::min() * (1 - L::epsilon()), L::max(), -L::max(), L::epsilon(), 9007199254740992.0,
                           9007199254740993.0, 4.35, 0.000001, 1e23, 8.41e21, 5e-310, 2.2250738585072009e-308,
                           1.7976931348623157e308, 299792458, 0.5, 0.25, 1e300, 1e-300, 65536, 4294967296.0};
  for (double v : values) CHECK_MESSAGE(magcal::device::format_number(v) == reference_text(v), v);
  CHECK(magcal::device::format_number(-0.0) == "0");
  CHECK(magcal::device::format_number(5e-324) == "5e-324");
  CHECK(magcal::device::format_number(1e21) == "1e+21");
  CHECK(magcal::device::format_number(0.1) == "0.1");
}

TEST_CASE("format_number: every power of two and its neighbours give to_chars's bytes") {
  // A power of two has a lopsided rounding interval: the case where the
  // correctly rounded text at the shortest length may not read back.
  int checked = 0;
  for (int e = -1074; e <= 1023; ++e) {
    const double p = std::ldexp(1.0, e);
    for (double v : {p, std::nextafter(p, 0.0), std::nextafter(p, HUGE_VAL)}) {
      if (!std::isfinite(v) || v == 0) continue;
      REQUIRE_MESSAGE(magcal::device::format_number(v) == reference_text(v), v);
      REQUIRE(magcal::device::format_number(-v) == reference_text(-v));
      ++checked;
    }
  }
  CHECK(checked > 6000);
}

TEST_CASE("format_number: random doubles, integers and short decimals give to_chars's bytes") {
  std::mt19937_64 rng(20261225);
  std::uniform_int_distribution<std::uint64_t> bits;
  std::uniform_int_distribution<std::int64_t> ints(-(std::int64_t(1) << 53), std::int64_t(1) << 53);
  std::uniform_int_distribution<int> small(-99999, 99999), scale(-12, 12);
  int checked = 0;
  for (int i = 0; i < 300000; ++i) {
    const double a = from_bits(bits(rng));
    if (std::isfinite(a)) {
      REQUIRE_MESSAGE(magcal::device::format_number(a) == reference_text(a), a);
      ++checked;
    }
    const double b = static_cast<double>(ints(rng));
    REQUIRE(magcal::device::format_number(b) == reference_text(b));
    const double c = small(rng) * std::pow(10.0, scale(rng));  // sensor-like values: 1.2345, -0.00042
    REQUIRE(magcal::device::format_number(c) == reference_text(c));
    const double d = from_bits(bits(rng) & 0x000FFFFFFFFFFFFFull);  // subnormals
    if (d != 0) REQUIRE(magcal::device::format_number(d) == reference_text(d));
    checked += 3;
  }
  CHECK(checked > 1000000);
}
