// Where the values are: the first header or data line fixes the delimiter,
// the field count, the line format and the columns. A rejected candidate
// fixes nothing (the next line starts over); a header a device banner only
// pretended to be is taken back by the line after it.
#include <string>
#include <utility>

#include "parse/decimal.hpp"
#include "parse/stream_parser_impl.hpp"
#include "parse/stream_parser_text.hpp"

namespace magcal {

// A header-less data line: every field a number, except that the azimuth
// column (the first of 3 columns, or the chosen index) may hold a text
// label. Reads the fields split().
bool StreamParser::Impl::is_data_line(const Line& ln) const {
  const std::size_t fields = field_start_.size();
  const int label_col =
      opt_.azimuth.index >= 0 ? opt_.azimuth.index : (fields == 3 && !opt_.azimuth.set() ? 0 : -1);
  for (std::size_t k = 0; k < fields; ++k) {
    const char* f = ln.s + field_start_[k];
    const std::size_t len = field_end_[k] - field_start_[k];
    double tmp;
    if (detail::parse_decimal(f, len, &tmp)) continue;
    if (static_cast<int>(k) != label_col || fields < 2 || len == 0 || !detail::label_like(f, len)) return false;
  }
  return true;
}

// A line that is not data names the columns, when its fields look like
// names; binary bytes before the data get their own message.
bool StreamParser::Impl::read_header(const Line& ln, Layout& l) {
  for (std::size_t k = 0; k < l.fields; ++k) l.names.emplace_back(ln.s + field_start_[k], field_end_[k] - field_start_[k]);
  if (!detail::looks_like_names(l.names)) {
    bool binary = false;
    for (std::size_t k = 0; k < ln.n && !binary; ++k) binary = static_cast<unsigned char>(ln.s[k]) >= 0x80;
    reject(Status::parse_error, std::string(binary ? "binary data before the first line" : "neither a header nor numbers") +
                                    ": '" + detail::excerpt(ln.s, ln.n) + "'");
    return false;
  }
  return resolve_header(l);
}

// The layout of delimited columns, from a header or the first data line
// (split with the delimiter chosen or detected here, as read_sample expects).
StreamParser::Impl::Learnt StreamParser::Impl::learn_layout(const Line& ln) {
  Layout l;
  l.delim = opt_.delimiter != 0 ? opt_.delimiter : detail::detect_delimiter(ln.s, ln.n);
  split(ln, l.delim);
  l.fields = field_start_.size();
  l.line = counts_.lines;
  const bool numeric = is_data_line(ln);
  if (!(numeric ? resolve_positional(l) : read_header(ln, l))) return Learnt::rejected;
  if (!columns_fit(l, ln, numeric ? "the first data line" : "the header", "columns")) return Learnt::rejected;
  l.known = true;
  layout_ = std::move(l);
  if (numeric) return Learnt::data;
  ++counts_.header;
  header_unconfirmed_ = opt_.delimiter == 0;
  header_excerpt_ = detail::excerpt(ln.s, ln.n);
  return Learnt::header;
}

// The first raw or key-value data line fixes the layout: the field names
// (MotionCal's nine, or the keys) resolve by the same rules as a header.
StreamParser::Impl::Learnt StreamParser::Impl::learn_named(Line& ln, LineFormat f) {
  Layout l;
  l.format = f;
  l.delim = f == LineFormat::raw ? ',' : '=';
  l.line = counts_.lines;
  const std::uint64_t skipped = counts_.skipped;
  if (!split_named(ln, f, &l.names)) return counts_.skipped != skipped ? Learnt::skipped : Learnt::rejected;
  l.fields = l.names.size();
  if (!detail::looks_like_names(l.names) || !resolve_header(l)) return Learnt::rejected;
  if (!columns_fit(l, ln, "the line", "fields")) return Learnt::rejected;
  l.known = true;
  layout_ = std::move(l);
  return Learnt::data;
}

// A device's banner ("boot ok", "magcal v1 ready") can pass for a header
// and fix the wrong delimiter. When the first line after it cannot be read
// with the header's delimiter but suggests another one, the "header" was a
// stray line: it is rejected under its own line number and the layout is
// learnt again from this line.
bool StreamParser::Impl::unconfirmed_header_was_stray(const Line& ln) {
  header_unconfirmed_ = false;
  const char alt = detail::detect_delimiter(ln.s, ln.n);
  if (detail::count_fields(ln.s, ln.n, layout_.delim) == layout_.fields || alt == layout_.delim ||
      detail::count_fields(ln.s, ln.n, alt) < 2)
    return false;
  --counts_.header;
  reject_at(layout_.line, Status::parse_error, "a stray line before the data, not a header: '" + header_excerpt_ + "'");
  layout_ = Layout{};
  return true;
}

}  // namespace magcal
