// Plain decimal numbers, read exactly and locale-independently.
#pragma once

#include <cstddef>

namespace magcal::detail {

// Reads the whole of [s, s + n) as a finite decimal number: an optional
// sign, digits with an optional '.', an optional exponent. No "inf", "nan",
// hex or surrounding spaces; the result is correctly rounded whatever the
// C locale. False when the field is anything else.
bool parse_decimal(const char* s, std::size_t n, double* out) noexcept;

// An integer of at most this many digits is its own double (below 2^53),
// the value parse_decimal returns for it: readers may convert it directly.
inline constexpr std::ptrdiff_t kExactIntegerDigits = 15;

}  // namespace magcal::detail
