// ISO 8601 time stamps, as loggers and R's exports write them.
#pragma once

#include <cstddef>
#include <cstdint>

namespace magcal::detail {

// Reads the whole of [s, s + n) as "YYYY-MM-DD[T| ]hh:mm[:ss[.fff...]]"
// with an optional zone "Z", "+hh", "+hh:mm" or "+hhmm" (or '-'), into
// whole seconds since 1970-01-01 UTC and the fraction of a second, apart so
// that differences of stamps keep their decimals (a stamp without a zone is
// taken as UTC: a log's stamps share one zone, and only their differences
// are used). Up to 15 fraction digits. Fields out of range (month 13, minute
// 60, February 30) are refused; a leap second (ss = 60) is accepted. False
// when the field is anything else.
bool parse_time_stamp(const char* s, std::size_t n, std::int64_t* whole, double* fraction) noexcept;

}  // namespace magcal::detail
