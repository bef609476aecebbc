// The common data lines in one pass: delimited numbers with nothing to
// trim, unquote or strip (no space, quote, '*', '#' or control byte; a CR
// only before the newline), as many fields as the layout's, each wanted
// value a finite decimal number within its limit. Consecutive such lines
// are read here, a block at a time, with the parser's state checked once;
// the first line that is anything else (or any value that is not clean)
// goes through the stages of stream_parser.cpp, which accept or reject it
// with their messages. On a line taken here the stages would read the same
// fields and values (tests/core/test_parser.cpp compares the two on
// mutated lines).
#include <cmath>
#include <cstdint>
#include <limits>

#include "decimal.hpp"
#include "magcal/limits.hpp"
#include "magcal/stream_parser.hpp"

namespace magcal {
namespace {

// Byte classes: part of a field, the delimiter, the end of the line, a CR
// (the line's end when a newline follows), a byte only the stages judge.
constexpr std::uint8_t kField = 0, kDelimiter = 1, kNewline = 2, kReturn = 3, kSpecial = 4;

// An integer of at most 15 digits with an optional '-': the double
// parse_decimal gives it (exact below 2^53), without its grammar pass.
bool plain_integer(const char* p, const char* end, double* v) {
  const bool negative = p < end && *p == '-';
  p += negative;
  if (p == end || end - p > 15) return false;
  std::uint64_t w = 0;
  for (; p < end; ++p) {
    const unsigned d = static_cast<unsigned char>(*p) - static_cast<unsigned>('0');
    if (d > 9) return false;
    w = w * 10 + d;
  }
  const double x = static_cast<double>(w);
  *v = negative ? -x : x;
  return true;
}

}  // namespace

// Where the one pass may stand for the stages: a known delimited layout
// (not whitespace-separated, whose fields need trimming), its header
// confirmed, no checksum asked for or seen (a checksummed line must be
// verified), an azimuth column, if any, known to hold numbers, and no row
// or time selection.
bool StreamParser::plain_lines_possible() const {
  return layout_.known && layout_.format == LineFormat::csv && layout_.delim != ' ' && !header_unconfirmed_ &&
         opt_.checksum != Checksum::required && !checksum_seen_ && (layout_.az < 0 || az_kind_ == AzKind::numbers) &&
         opt_.first_line <= 1 && opt_.last_line == 0 && !opt_.selects_time();
}

// Reads the plain lines from p on; returns the start of the first line it
// did not take (a line of another kind, one cut by the block's end, or
// `end`). The lines taken are counted and their samples kept.
const char* StreamParser::read_plain_lines(const char* p, const char* end, std::vector<ParsedSample>& out) {
  if (plain_class_delim_ != layout_.delim) {
    for (int c = 0; c < 256; ++c)
      plain_class_[c] = (c < 0x20 || c == ' ' || c == 0x7f || c == '"' || c == '*' || c == '#') ? kSpecial : kField;
    plain_class_['\n'] = kNewline;
    plain_class_['\r'] = kReturn;
    plain_class_[static_cast<unsigned char>(layout_.delim)] = kDelimiter;
    plain_class_delim_ = layout_.delim;
  }
  const std::uint8_t* cls = plain_class_;
  // The wanted columns and their limits, in the order read_sample reads them.
  const int col[4] = {layout_.x, layout_.y, layout_.t, layout_.az};
  const double limit[4] = {limits::max_abs_sample, limits::max_abs_sample, std::numeric_limits<double>::max(),
                           limits::max_abs_angle_deg};
  const std::size_t max_len = opt_.max_line_length;
  while (p < end && counts_.samples < opt_.max_samples) {
    ParsedSample smp;
    smp.t = NAN, smp.azimuth_deg = NAN;
    double* const dst[4] = {&smp.x, &smp.y, &smp.t, &smp.azimuth_deg};
    const char* q = p;
    std::size_t field = 0, fields_to_last_value = 0;
    bool line_end = false;
    for (;; ++field) {
      const char* a = q;
      unsigned k = kField;
      while (q < end && (k = cls[static_cast<unsigned char>(*q)]) == kField) ++q;
      if (q == end) return p;  // cut by the block's end: the stages buffer it
      if (k == kSpecial) return p;
      if (k == kReturn && !(q + 1 < end && q[1] == '\n')) return p;
      if (q > a) fields_to_last_value = field + 1;
      for (int c = 0; c < 4; ++c) {
        if (col[c] != static_cast<int>(field)) continue;
        double v;
        if (!plain_integer(a, q, &v) && !detail::parse_decimal(a, static_cast<std::size_t>(q - a), &v)) return p;
        if (!(v <= limit[c] && v >= -limit[c])) return p;
        *dst[c] = v;
      }
      line_end = k != kDelimiter;
      if (line_end) break;
      ++q;  // past the delimiter
    }
    // A trailing delimiter adds no field (split() drops trailing empty fields).
    const std::size_t fields = fields_to_last_value > 0 ? fields_to_last_value : 1;
    const std::size_t length = static_cast<std::size_t>(q - p) + (*q == '\r');  // as feed() counts it
    if (fields != layout_.fields || length > max_len) return p;
    ++counts_.lines;
    ++counts_.samples;
    smp.line = counts_.lines;
    out.push_back(smp);
    p = q + (*q == '\r' ? 2 : 1);  // past the newline
  }
  return p;
}

}  // namespace magcal
