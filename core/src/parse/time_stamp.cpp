#include "parse/time_stamp.hpp"

#include <cstdint>

namespace magcal::detail {
namespace {

bool digits(const char* s, const char* end, int count, int* out) {
  if (end - s < count) return false;
  int v = 0;
  for (int i = 0; i < count; ++i) {
    if (s[i] < '0' || s[i] > '9') return false;
    v = v * 10 + (s[i] - '0');
  }
  *out = v;
  return true;
}

// Days from 1970-01-01 to y-m-d in the proleptic Gregorian calendar
// (H. Hinnant's days_from_civil).
std::int64_t days_from_civil(std::int64_t y, int m, int d) {
  y -= m <= 2;
  const std::int64_t era = (y >= 0 ? y : y - 399) / 400;
  const std::int64_t yoe = y - era * 400;
  const std::int64_t doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const std::int64_t doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + doe - 719468;
}

int days_in_month(int y, int m) {
  static const int k[12] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  const bool leap = (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
  return m == 2 && leap ? 29 : k[m - 1];
}

}  // namespace

bool parse_time_stamp(const char* s, std::size_t n, std::int64_t* whole_seconds, double* fraction_out) noexcept {
  const char* p = s;
  const char* end = s + n;
  int year, month, day, hour, minute, second = 0;
  if (!digits(p, end, 4, &year) || end - p < 5 || p[4] != '-') return false;
  p += 5;
  if (!digits(p, end, 2, &month) || end - p < 3 || p[2] != '-') return false;
  p += 3;
  if (!digits(p, end, 2, &day)) return false;
  p += 2;
  if (p == end || (*p != 'T' && *p != ' ')) return false;  // a date alone is no time of a sample
  ++p;
  if (!digits(p, end, 2, &hour) || end - p < 3 || p[2] != ':') return false;
  p += 3;
  if (!digits(p, end, 2, &minute)) return false;
  p += 2;
  double fraction = 0;
  if (p < end && *p == ':') {
    ++p;
    if (!digits(p, end, 2, &second)) return false;
    p += 2;
    if (p < end && (*p == '.' || *p == ',')) {
      ++p;
      // digits / 10^k: both exact below 10^15, so the fraction is correctly rounded.
      const char* f = p;
      std::int64_t digits_value = 0;
      double scale = 1;
      for (; p < end && *p >= '0' && *p <= '9' && p - f < 15; ++p, scale *= 10) digits_value = digits_value * 10 + (*p - '0');
      if (p == f || (p < end && *p >= '0' && *p <= '9')) return false;
      fraction = static_cast<double>(digits_value) / scale;
    }
  }
  if (month < 1 || month > 12 || day < 1 || day > days_in_month(year, month) || hour > 23 || minute > 59 ||
      second > 60)
    return false;
  int zone_minutes = 0;
  if (p < end && *p == 'Z') {
    ++p;
  } else if (p < end && (*p == '+' || *p == '-')) {
    const int sign = *p == '-' ? -1 : 1;
    ++p;
    int zh, zm = 0;
    if (!digits(p, end, 2, &zh)) return false;
    p += 2;
    if (p < end && *p == ':') ++p;
    if (p < end) {
      if (!digits(p, end, 2, &zm)) return false;
      p += 2;
    }
    if (zh > 23 || zm > 59) return false;
    zone_minutes = sign * (zh * 60 + zm);
  }
  if (p != end) return false;
  const std::int64_t whole = days_from_civil(year, month, day) * 86400 + hour * 3600 + minute * 60 + second -
                             static_cast<std::int64_t>(zone_minutes) * 60;
  *whole_seconds = whole;
  *fraction_out = fraction;
  return true;
}

}  // namespace magcal::detail
