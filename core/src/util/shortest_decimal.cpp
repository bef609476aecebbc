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

// `sci` ("d.ddde+x") with its last significant digit moved by step (+1 or
// -1), carrying into the exponent ("9.9e+0" + 1 is "1.0e+1"); empty when
// that leaves the digits' range (below "1.0...").
std::string step_last_digit(const std::string& sci, int step) {
  const std::size_t e_at = sci.find('e');
  std::string digits;
  for (std::size_t i = 0; i < e_at; ++i)
    if (sci[i] != '.') digits += sci[i];
  int exp10 = std::atoi(sci.c_str() + e_at + 1);
  std::size_t i = digits.size();
  const char wrap = step > 0 ? '9' : '0';
  while (i > 0 && digits[i - 1] == wrap) digits[--i] = step > 0 ? '0' : '9';
  if (i == 0) {
    if (step < 0) return {};
    digits.insert(digits.begin(), '1');
    digits.pop_back();
    ++exp10;
  } else {
    digits[i - 1] = static_cast<char>(digits[i - 1] + step);
  }
  if (digits[0] == '0') {  // "1.00e+5" - 1 is "9.99e+4": the same count of digits
    if (digits.size() == 1) return {};
    digits.erase(digits.begin());
    digits += '9';
    --exp10;
  }
  std::string out(1, digits[0]);
  if (digits.size() > 1) out += '.' + digits.substr(1);
  char e[16];
  std::snprintf(e, sizeof e, "e%+d", exp10);
  return out + e;
}

// "d.ddde[+-]x", the fewest significant digits that read back as v. The
// first precision whose correctly rounded text reads back is the shortest;
// only where v's rounding interval is lopsided (v a power of two) can that
// text miss while its neighbour on the other side of v reads back, so the
// neighbours are tried too.
std::string shortest_scientific(double v) {
  char buf[40];
  for (int p = 0; p <= 16; ++p) {
    const int n = std::snprintf(buf, sizeof buf, "%.*e", p, v);
    std::string text(buf, static_cast<std::size_t>(n));
    if (read_number(text) == v) return text;
    for (int step : {-1, 1}) {
      std::string other = step_last_digit(text, step);
      if (!other.empty() && read_number(other) == v) return other;
    }
  }
  std::snprintf(buf, sizeof buf, "%.16e", v);  // 17 digits always read back
  return buf;
}

}  // namespace

double read_number(const std::string& s) {
  double v = std::numeric_limits<double>::quiet_NaN();
  const char* b = s.data();
  const char* e = b + s.size();
  if (b != e && *b == '+') ++b;  // strtod and JS's Number() accept a '+' sign
  // Overflow reads as an infinity, underflow as 0 (what strtod gives).
  const auto r = fast_float::from_chars(b, e, v);
  if (r.ec != std::errc() || r.ptr != e) return std::numeric_limits<double>::quiet_NaN();
  return v;
}

ShortestDecimal shortest_decimal(double v) {
  const std::string sci = shortest_scientific(v);
  const std::size_t e_at = sci.find('e');
  ShortestDecimal d;
  for (std::size_t i = 0; i < e_at; ++i)
    if (sci[i] != '.') d.digits += sci[i];
  while (d.digits.size() > 1 && d.digits.back() == '0') d.digits.pop_back();
  d.exponent = std::atoi(sci.c_str() + e_at + 1);
  return d;
}

}  // namespace magcal::detail
