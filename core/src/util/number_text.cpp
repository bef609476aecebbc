// magcal/number_text.hpp: the shortest digits (util/shortest_decimal.hpp)
// in std::to_chars's layout.
#include "magcal/number_text.hpp"

#include <cmath>
#include <cstdio>

#include "util/shortest_decimal.hpp"

namespace magcal {

std::string number_text(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (v == 0) return std::signbit(v) ? "-0" : "0";
  const detail::ShortestDecimal d = detail::shortest_decimal(std::fabs(v));
  const std::string sign = v < 0 ? "-" : "";
  const std::string& digits = d.digits;
  const int k = static_cast<int>(digits.size());
  const int e = d.exponent;  // v = d.ddd x 10^e
  const std::string exp_digits = std::to_string(e < 0 ? -e : e);
  const std::string sci = sign + digits[0] + (k > 1 ? "." + digits.substr(1) : std::string()) + (e < 0 ? "e-" : "e+") +
                          (exp_digits.size() < 2 ? "0" : "") + exp_digits;
  std::string fixed;
  if (e < 0) {
    fixed = sign + "0." + std::string(static_cast<std::size_t>(-e - 1), '0') + digits;
  } else if (e + 1 >= k) {
    char buf[400];
    std::snprintf(buf, sizeof buf, "%.0f", v);  // exact for a whole number
    fixed = buf;
  } else {
    fixed = sign + digits.substr(0, static_cast<std::size_t>(e + 1)) + "." + digits.substr(static_cast<std::size_t>(e + 1));
  }
  return sci.size() < fixed.size() ? sci : fixed;
}

}  // namespace magcal
