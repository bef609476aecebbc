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

#include "parse/decimal.hpp"
#include "parse/stream_parser_impl.hpp"
#include "parse/stream_parser_text.hpp"

namespace magcal {
namespace {

// Byte classes: part of a field, the delimiter, the end of the line, a CR
// (the line's end when a newline follows), a byte only the stages judge.
constexpr std::uint8_t kField = 0, kDelimiter = 1, kNewline = 2, kReturn = 3, kSpecial = 4;
// A field's role when two of x, y, time, azimuth and reference share its
// column (the options may choose one column twice): its line is left to the stages.
constexpr std::int8_t kShared = detail::kValueRoles;

}  // namespace

// Where the one pass may stand for the stages: a known delimited layout
// (not whitespace-separated, whose fields need trimming), its header
// confirmed, no checksum asked for or seen (a checksummed line must be
// verified), an azimuth and a time column, if any, known to hold numbers
// (a line of time stamps is the stages'), and no row
// or time selection.
bool StreamParser::Impl::plain_lines_possible() const {
  return layout_.known && layout_.format == LineFormat::csv && layout_.delim != ' ' && !header_unconfirmed_ &&
         opt_.checksum != Checksum::required && !checksum_seen_ && (layout_.az < 0 || az_kind_ == AzKind::numbers) &&
         (layout_.t < 0 || time_kind_ == TimeKind::numbers) &&
         opt_.first_line <= 1 && opt_.last_line == 0 && !opt_.selects_time();
}

// Reads the plain lines from p on; returns the start of the first line it
// did not take (a line of another kind, one cut by the block's end, or
// `end`). The lines taken are counted and their samples kept.
const char* StreamParser::Impl::read_plain_lines(const char* p, const char* end, std::vector<ParsedSample>& out) {
  if (plain_layout_line_ != layout_.line || plain_class_delim_ != layout_.delim) learn_plain_layout();
  const std::uint8_t* cls = plain_class_;
  const std::int8_t* role = plain_role_.data();
  const std::size_t nfields = plain_role_.size();
  const double* limit = detail::kValueLimit;
  const std::size_t max_len = opt_.max_line_length;
  // The stages trim a line's ends first: leading tabs are no fields there.
  // (Trailing ones are the trailing empty fields dropped below.)
  const bool tab_delimited = layout_.delim == '\t';
  while (p < end && counts_.samples < opt_.max_samples) {
    if (tab_delimited && *p == '\t') return p;
    double value[detail::kValueRoles] = {0, 0, NAN, NAN, NAN};  // by ValueRole: time, azimuth, reference NaN when absent
    const char* q = p;
    std::size_t field = 0, fields_to_last_value = 0;
    for (;; ++field) {
      const char* a = q;
      // A short integer (detail::kExactIntegerDigits) with an optional '-'
      // is read while the field is scanned, as parse_decimal reads it. (No
      // delimiter is a digit or a sign: valid_delimiter.)
      const bool negative = q < end && *q == '-';
      q += negative;
      const char* digits = q;
      std::uint64_t whole = 0;
      bool integer = true;
      unsigned k = kField;
      while (q < end && (k = cls[static_cast<unsigned char>(*q)]) == kField) {
        const unsigned d = static_cast<unsigned char>(*q) - static_cast<unsigned>('0');
        integer &= d <= 9;
        whole = whole * 10 + d;
        ++q;
      }
      if (q == end || k == kSpecial) return p;  // cut by the block's end, or for the stages
      if (k == kReturn && !(q + 1 < end && q[1] == '\n')) return p;
      if (q > a) fields_to_last_value = field + 1;
      const int r = field < nfields ? role[field] : -1;
      if (r >= 0) {
        if (r == kShared) return p;
        double v;
        if (integer && q > digits && q - digits <= detail::kExactIntegerDigits) {
          v = static_cast<double>(whole);
          if (negative) v = -v;
        } else if (!detail::parse_decimal(a, static_cast<std::size_t>(q - a), &v)) {
          return p;
        }
        if (!(v <= limit[r] && v >= -limit[r])) return p;
        value[r] = v;
      }
      if (k != kDelimiter) break;
      ++q;  // past the delimiter
    }
    // A trailing delimiter adds no field (split() drops trailing empty fields).
    const std::size_t fields = fields_to_last_value > 0 ? fields_to_last_value : 1;
    const std::size_t length = static_cast<std::size_t>(q - p) + (*q == '\r');  // as feed() counts it
    if (fields != layout_.fields || length > max_len) return p;
    ++counts_.lines;
    ++counts_.samples;
    ParsedSample& smp = out.emplace_back();
    smp.x = value[0], smp.y = value[1], smp.t = value[2], smp.azimuth_deg = value[3];
    smp.reference = value[detail::kValueReference];
    smp.line = counts_.lines;
    p = q + (*q == '\r' ? 2 : 1);  // past the newline
  }
  return p;
}

// The byte classes of the layout's delimiter and each field's role: its
// detail::ValueRole (x, y, time, azimuth, reference), -1 for a field not read,
// kShared for a column chosen for two of them.
void StreamParser::Impl::learn_plain_layout() {
  for (int c = 0; c < 256; ++c)
    plain_class_[c] = (c < 0x20 || c == ' ' || c == 0x7f || c == '"' || c == '*' || c == '#') ? kSpecial : kField;
  plain_class_[static_cast<unsigned char>('\n')] = kNewline;
  plain_class_[static_cast<unsigned char>('\r')] = kReturn;
  plain_class_[static_cast<unsigned char>(layout_.delim)] = kDelimiter;
  plain_class_delim_ = layout_.delim;
  plain_layout_line_ = layout_.line;
  plain_role_.assign(layout_.fields, -1);
  int col[detail::kValueRoles];
  col[detail::kValueX] = layout_.x, col[detail::kValueY] = layout_.y;
  col[detail::kValueTime] = layout_.t, col[detail::kValueAzimuth] = layout_.az;
  col[detail::kValueReference] = layout_.ref;
  for (int r = 0; r < detail::kValueRoles; ++r)
    if (col[r] >= 0 && static_cast<std::size_t>(col[r]) < plain_role_.size())
      plain_role_[col[r]] = plain_role_[col[r]] < 0 ? static_cast<std::int8_t>(r) : kShared;
}

}  // namespace magcal
