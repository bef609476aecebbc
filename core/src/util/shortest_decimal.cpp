// The shortest round-trip decimal (util/shortest_decimal.hpp). std::to_chars
// for doubles would do this, but Emscripten 3.1.6's libc++ lacks it, so the
// digits come from snprintf, which rounds correctly, and fast_float reads
// them back.
#include "util/shortest_decimal.hpp"

#include <cstdio>
#include <cstdlib>
#include <fast_float/fast_float.h>
#include <limits>

namespace magcal::detail {

namespace {

// snprintf's "d.ddde+x" as digits and exponent.
ShortestDecimal parse_scientific(const char* s) {
  ShortestDecimal d;
  for (; *s && *s != 'e'; ++s)
    if (*s != '.' && d.count < static_cast<int>(sizeof d.digits)) d.digits[d.count++] = *s;
  if (*s == 'e') d.exponent = std::atoi(s + 1);
  return d;
}

// The digits with the last one moved by step (+1 or -1), carrying into the
// exponent ("9.9e+0" + 1 is "1.0e+1"); false when that leaves the digits'
// range (below "1.0...").
bool step_last_digit(ShortestDecimal& d, int step) {
  int i = d.count;
  const char wrap = step > 0 ? '9' : '0';
  while (i > 0 && d.digits[i - 1] == wrap) d.digits[--i] = step > 0 ? '0' : '9';
  if (i == 0) {
    if (step < 0) return false;
    for (int k = d.count - 1; k > 0; --k) d.digits[k] = d.digits[k - 1];
    d.digits[0] = '1';
    ++d.exponent;
  } else {
    d.digits[i - 1] = static_cast<char>(d.digits[i - 1] + step);
  }
  if (d.digits[0] == '0') {  // "1.00e+5" - 1 is "9.99e+4": the same count of digits
    if (d.count == 1) return false;
    for (int k = 0; k + 1 < d.count; ++k) d.digits[k] = d.digits[k + 1];
    d.digits[d.count - 1] = '9';
    --d.exponent;
  }
  return true;
}

// Whether the digits read back as v.
bool reads_back(const ShortestDecimal& d, double v) {
  char text[48];
  const int n = std::snprintf(text, sizeof text, "%.*se%d", d.count, d.digits, d.exponent - (d.count - 1));
  return n > 0 && n < static_cast<int>(sizeof text) && read_number(text, static_cast<std::size_t>(n)) == v;
}

}  // namespace

double read_number(const char* s, std::size_t n) {
  double v = std::numeric_limits<double>::quiet_NaN();
  const char* e = s + n;
  if (s != e && *s == '+') ++s;  // strtod and JS's Number() accept a '+' sign
  // Overflow reads as an infinity, underflow as 0 (what strtod gives).
  const auto r = fast_float::from_chars(s, e, v);
  if (r.ec != std::errc() || r.ptr != e) return std::numeric_limits<double>::quiet_NaN();
  return v;
}

// The first precision whose correctly rounded digits read back is the
// shortest; only where v's rounding interval is lopsided (v a power of two)
// can those digits miss while a neighbour on the other side of v reads
// back, so the neighbours are tried too.
ShortestDecimal shortest_decimal(double v) {
  char buf[40];
  for (int p = 0; p <= 16; ++p) {
    std::snprintf(buf, sizeof buf, "%.*e", p, v);
    ShortestDecimal d = parse_scientific(buf);
    if (reads_back(d, v)) return d;
    for (int step : {-1, 1}) {
      ShortestDecimal other = d;
      if (step_last_digit(other, step) && reads_back(other, v)) return other;
    }
  }
  std::snprintf(buf, sizeof buf, "%.16e", v);  // 17 digits always read back
  return parse_scientific(buf);
}

}  // namespace magcal::detail
