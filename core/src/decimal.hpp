// Plain decimal numbers, read exactly and locale-independently.
#pragma once

#include <cstddef>

namespace magcal::detail {

// Reads the whole of [s, s + n) as a finite decimal number: an optional
// sign, digits with an optional '.', an optional exponent. No "inf", "nan",
// hex or surrounding spaces; the result is correctly rounded whatever the
// C locale. False when the field is anything else.
bool parse_decimal(const char* s, std::size_t n, double* out) noexcept;

}  // namespace magcal::detail
