// magcal/number_text.hpp: the shortest digits (util/shortest_decimal.hpp)
// in std::to_chars's layout, written into character buffers (the main wasm
// module carries it for the option table's messages).
#include "magcal/number_text.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "util/shortest_decimal.hpp"

namespace magcal {

std::string number_text(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (v == 0) return std::signbit(v) ? "-0" : "0";
  const detail::ShortestDecimal d = detail::shortest_decimal(std::fabs(v));
  const char* sign = v < 0 ? "-" : "";
  const int k = d.count, e = d.exponent;  // v = d.ddd x 10^e
  char sci[48];
  std::snprintf(sci, sizeof sci, "%s%c%s%.*se%c%02d", sign, d.digits[0], k > 1 ? "." : "", k - 1, d.digits + 1,
                e < 0 ? '-' : '+', std::abs(e));
  char fixed[420];
  if (e < 0) {
    // "0." and -e - 1 zeros before the digits (e >= -324: within the buffer).
    const int at = std::snprintf(fixed, sizeof fixed, "%s0.", sign);
    std::memset(fixed + at, '0', static_cast<std::size_t>(-e - 1));
    std::snprintf(fixed + at - e - 1, sizeof fixed - static_cast<std::size_t>(at - e - 1), "%.*s", k, d.digits);
  } else if (e + 1 >= k)
    std::snprintf(fixed, sizeof fixed, "%.0f", v);  // exact for a whole number
  else
    std::snprintf(fixed, sizeof fixed, "%s%.*s.%.*s", sign, e + 1, d.digits, k - e - 1, d.digits + e + 1);
  return std::strlen(sci) < std::strlen(fixed) ? sci : fixed;
}

}  // namespace magcal
