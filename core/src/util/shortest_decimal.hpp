// The shortest decimal that reads back as a double: the digits under every
// number the library writes as text (magcal/number_text.hpp, the device
// protocol's fields). Not installed.
#pragma once

#include <cstddef>

namespace magcal::detail {

// v = d.ddd x 10^exponent with digits[0..count) = "dddd": the fewest
// significant digits that read back as v, and of those the closest to v,
// as std::to_chars and ECMAScript's Number::toString choose them. Plain
// characters, not std::string: the main wasm module carries this.
// For finite v > 0 only.
struct ShortestDecimal {
  char digits[20] = {};
  int count = 0;
  int exponent = 0;
};
ShortestDecimal shortest_decimal(double v);

// The text [s, s + n) as a double (strtod's grammar, nothing left over, a
// '+' sign accepted); NaN when it is not one. fast_float is
// locale-independent, unlike strtod, and builds in wasm, unlike
// std::from_chars for doubles.
double read_number(const char* s, std::size_t n);

}  // namespace magcal::detail
