#include "parse/decimal.hpp"

#include <cmath>
#include <cstdint>
#include <fast_float/fast_float.h>

namespace magcal::detail {

bool parse_decimal(const char* s, std::size_t n, double* out) noexcept {
  const char* p = s;
  const char* end = s + n;
  // fast_float takes no leading '+', and takes "inf"/"nan", which a sample
  // never is: the grammar is checked here, the conversion is fast_float's.
  if (p < end && *p == '+') {
    ++p;
    if (p < end && *p == '-') return false;
  }
  const bool negative = p < end && *p == '-';
  const char* q = negative ? p + 1 : p;
  const char* digits = q;
  // Integer part, accumulated exactly: counts from a sensor are integers,
  // and a short one (kExactIntegerDigits) needs no second pass.
  std::uint64_t whole = 0;
  while (q < end && *q >= '0' && *q <= '9') whole = whole * 10 + static_cast<unsigned>(*q - '0'), ++q;
  bool digit = q != digits;
  if (digit && q == end && q - digits <= kExactIntegerDigits) {
    const double w = static_cast<double>(whole);
    *out = negative ? -w : w;
    return true;
  }
  if (q < end && *q == '.') {
    ++q;
    while (q < end && *q >= '0' && *q <= '9') ++q, digit = true;
  }
  if (!digit) return false;
  if (q < end && (*q == 'e' || *q == 'E')) {
    ++q;
    if (q < end && (*q == '+' || *q == '-')) ++q;
    bool exp_digit = false;
    while (q < end && *q >= '0' && *q <= '9') ++q, exp_digit = true;
    if (!exp_digit) return false;
  }
  if (q != end) return false;
  double v = 0;
  const auto r = fast_float::from_chars(p, end, v);
  if (r.ec != std::errc() || r.ptr != end || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

}  // namespace magcal::detail
