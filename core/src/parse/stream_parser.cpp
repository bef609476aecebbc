// The stream parser's pipeline: bytes into lines (feed, finish, end_line),
// then each line through its stages (handle_line). The stages live beside
// this file: stream_parser_plain.cpp (the common line in one pass),
// _text.cpp (bytes and fields), _checksum.cpp, _layout.cpp (the first
// lines fix delimiter, header and format),
// _columns.cpp (which field is x, y, azimuth, time), line_format.cpp (raw
// and key-value lines), _sample.cpp (one sample's values and the
// selection), _accounting.cpp (what became of each line), _options.cpp.
#include "parse/stream_parser_impl.hpp"

#include <cstring>
#include <string>
#include <utility>

#include "parse/line_format.hpp"
#include "parse/stream_parser_text.hpp"

namespace magcal {

StreamParser::Impl::Impl(ParserOptions options) : opt_(std::move(options)) {
  option_error_ = validate(opt_);
  buf_.reserve(256);
}

void StreamParser::Impl::reset() {
  ParserOptions o = opt_;
  *this = Impl(o);
}

Error StreamParser::Impl::feed(const char* data, std::size_t n, std::vector<ParsedSample>& out) {
  if (option_error_.status != Status::ok) return option_error_;
  if (n > 0 && data == nullptr) return {Status::invalid_argument, "null data pointer with a non-zero length"};
  Error err;
  const char* p = data;
  const char* end = data + n;
  while (p < end) {
    // Most lines of a capture are plain delimited numbers: they are read a
    // block at a time (stream_parser_plain.cpp) up to the first line that
    // is anything else, which goes through the stages here.
    if (buf_.empty() && !overflow_ && plain_lines_possible()) {
      p = read_plain_lines(p, end, out);
      if (p == end) break;
    }
    const char* nl = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
    const char* seg_end = nl ? nl : end;
    const std::size_t len = static_cast<std::size_t>(seg_end - p);
    if (nl && buf_.empty() && !overflow_ && len <= opt_.max_line_length) {
      // The whole line lies in this block: it is read where it is, without
      // a copy (the common case; only lines cut by a block end are copied).
      end_line(p, len, out, err);
    } else {
      if (!overflow_) {
        if (len > opt_.max_line_length - buf_.size()) {
          overflow_ = true;  // keep nothing more of this line: memory stays bounded
        } else {
          buf_.append(p, len);
        }
      }
      if (nl) end_buffered_line(out, err);
    }
    p = nl ? nl + 1 : end;
    if (err.status != Status::ok) return err;
  }
  return err;
}

Error StreamParser::Impl::finish(std::vector<ParsedSample>& out) {
  if (option_error_.status != Status::ok) return option_error_;
  Error err;
  if (!buf_.empty() || overflow_) end_buffered_line(out, err);
  return err;
}

void StreamParser::Impl::end_buffered_line(std::vector<ParsedSample>& out, Error& err) {
  end_line(buf_.data(), buf_.size(), out, err);
  buf_.clear();
}

// A complete line is counted; then it is too long, or handled without its
// BOM (first line only) and surrounding space.
void StreamParser::Impl::end_line(const char* s, std::size_t n, std::vector<ParsedSample>& out, Error& err) {
  ++counts_.lines;
  if (overflow_) {
    reject(Status::line_too_long, "line longer than " + std::to_string(opt_.max_line_length) + " bytes");
    overflow_ = false;
    return;
  }
  if (counts_.lines == 1 && n >= 3 && std::memcmp(s, "\xEF\xBB\xBF", 3) == 0) s += 3, n -= 3;
  while (n > 0 && detail::is_space(s[n - 1])) --n;
  while (n > 0 && detail::is_space(*s)) ++s, --n;
  handle_line(Line{s, n}, out, err);
}

// A line's stages: lines without data are skipped (blank, comment, outside
// the rows); control bytes reject it; until the layout is known it may fix
// it; then its checksum, its fields, its values. Each stage that ends the
// line accounts for it.
void StreamParser::Impl::handle_line(Line ln, std::vector<ParsedSample>& out, Error& err) {
  if (skip_blank_or_comment(ln) || skip_outside_rows() || !check_bytes(ln)) return;
  if (!layout_.known) {
    if (learn_from(ln)) read_sample(ln, out, err);
    if (column_error_.status != Status::ok) err = column_error_;
    return;
  }
  if (!strip_checksum(ln, false)) return;
  if (layout_.format == LineFormat::csv && header_unconfirmed_ && unconfirmed_header_was_stray(ln)) {
    if (learn_layout(ln) == Learnt::data) read_sample(ln, out, err);
    return;
  }
  if (split_fields(ln)) read_sample(ln, out, err);
}

// A line before the layout is known: a header (which may lack a checksum)
// or the first data line, in the format the option names or the line
// suggests. True when it is a data line, split and ready to read.
bool StreamParser::Impl::learn_from(Line& ln) {
  if (!strip_checksum(ln, true)) return false;
  const LineFormat f = opt_.format != LineFormat::automatic ? opt_.format : detail::detect_line_format(ln.s, ln.n);
  return (f == LineFormat::csv ? learn_layout(ln) : learn_named(ln, f)) == Learnt::data;
}

// The fields of a data line by the layout's format, as many as the layout's.
bool StreamParser::Impl::split_fields(Line& ln) {
  if (layout_.format == LineFormat::csv) {
    split(ln, layout_.delim);
  } else if (!split_format(ln)) {
    return false;
  }
  return fields_match_layout(ln);
}

}  // namespace magcal
