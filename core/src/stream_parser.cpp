#include "magcal/stream_parser.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

#include "decimal.hpp"
#include "line_format.hpp"

namespace magcal {
namespace {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

// The delimiter a line suggests: tab, then semicolon, then comma, else spaces.
char detect_delimiter(const char* s, std::size_t n) {
  if (std::memchr(s, '\t', n)) return '\t';
  if (std::memchr(s, ';', n)) return ';';
  if (std::memchr(s, ',', n)) return ',';
  return ' ';
}

// Fields of a line split by `d` (runs of spaces count as one for ' ').
std::size_t count_fields(const char* s, std::size_t n, char d) {
  std::size_t k = 0;
  if (d != ' ') {
    for (std::size_t i = 0; i < n; ++i) k += s[i] == d;
    return k + 1;
  }
  for (std::size_t i = 0; i < n;) {
    while (i < n && is_space(s[i])) ++i;
    if (i < n) ++k;
    while (i < n && !is_space(s[i])) ++i;
  }
  return k;
}

char lower_ascii(char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c; }

bool equal_ignoring_case(const std::string& a, const char* b) {
  const std::size_t n = std::strlen(b);
  if (a.size() != n) return false;
  for (std::size_t i = 0; i < n; ++i)
    if (lower_ascii(a[i]) != lower_ascii(b[i])) return false;
  return true;
}

}  // namespace

// A short, printable excerpt of a line: safe to show whatever bytes it holds.
std::string detail::excerpt(const char* p, std::size_t n) {
  std::string out;
  const std::size_t lim = n < 60 ? n : 60;
  for (std::size_t i = 0; i < lim; ++i) {
    const unsigned char c = static_cast<unsigned char>(p[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      char b[8];
      std::snprintf(b, sizeof b, "\\x%02X", c);
      out += b;
    }
  }
  if (n > lim) out += "...";
  return out;
}

namespace {
using detail::excerpt;

int find_name(const std::vector<std::string>& names, std::initializer_list<const char*> wanted) {
  for (const char* w : wanted)
    for (std::size_t i = 0; i < names.size(); ++i)
      if (equal_ignoring_case(names[i], w)) return static_cast<int>(i);
  return -1;
}

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  c = lower_ascii(c);
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

std::string excerpt_of_names(const std::vector<std::string>& names) {
  std::string all;
  for (auto& s : names) all += (all.empty() ? "" : " ") + s;
  return excerpt(all.data(), all.size());
}

}  // namespace

// A header names its columns: words, not arbitrary punctuation.
bool detail::looks_like_names(const std::vector<std::string>& names) {
  for (const auto& nm : names) {
    if (nm.empty()) return false;
    const unsigned char c0 = static_cast<unsigned char>(nm[0]);
    if (!((c0 >= 'a' && c0 <= 'z') || (c0 >= 'A' && c0 <= 'Z') || c0 == '_' || c0 >= 0x80)) return false;
    for (char ch : nm) {
      const unsigned char c = static_cast<unsigned char>(ch);
      const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c >= 0x80 ||
                      std::strchr("_ .-()/[]", ch) != nullptr;
      if (!ok) return false;
    }
  }
  return true;
}

namespace {
using detail::looks_like_names;

const char* const kXNames[] = {"x", "mag_x", "mx", "magx", "hx", "mag.x", "bx"};
const char* const kYNames[] = {"y", "mag_y", "my", "magy", "hy", "mag.y", "by"};

}  // namespace

const char* checksum_name(Checksum c) noexcept {
  switch (c) {
    case Checksum::automatic: return "auto";
    case Checksum::required: return "required";
    case Checksum::ignored: return "ignored";
  }
  return "unknown";
}

bool parse_checksum(const char* name, Checksum* out) noexcept {
  if (!name || !out) return false;
  for (Checksum c : {Checksum::automatic, Checksum::required, Checksum::ignored})
    if (std::strcmp(name, checksum_name(c)) == 0) return *out = c, true;
  return false;
}

bool valid_delimiter(char d) noexcept {
  const unsigned char c = static_cast<unsigned char>(d);
  if (c == 0) return true;
  if (c == '\n' || c == '\r' || c == '#' || c == '"' || c == '.' || c == '-' || c == '+' || c == '*') return false;
  if ((c >= '0' && c <= '9') || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z')) return false;
  return c >= 0x20 ? c < 0x7f : c == '\t';
}

Error validate(const ParserOptions& o) {
  auto bad = [](std::string m) { return Error{Status::invalid_argument, std::move(m)}; };
  if (o.max_line_length < limits::min_line_length || o.max_line_length > limits::max_line_length)
    return bad("parser option max_line_length = " + std::to_string(o.max_line_length) + ": must be in [" +
               std::to_string(limits::min_line_length) + ", " + std::to_string(limits::max_line_length) + "]");
  if (o.max_samples == 0) return bad("parser option max_samples: must be > 0");
  if (!valid_delimiter(o.delimiter))
    return bad("parser option delimiter (byte " + std::to_string(static_cast<unsigned char>(o.delimiter)) +
               "): cannot separate numbers (a line break, a byte of a number or a letter, '#', '\"' or '*')");
  const int c = static_cast<int>(o.checksum);
  if (c < 0 || c > 2) return bad("parser option checksum: unknown value " + std::to_string(c));
  for (const ColumnRef* r : {&o.x, &o.y, &o.azimuth, &o.time})
    if (r->index < -1) return bad("parser option column index " + std::to_string(r->index) + ": must be >= 0");
  const int f = static_cast<int>(o.format);
  if (f < 0 || f > 3) return bad("parser option format: unknown value " + std::to_string(f));
  if (o.last_line != 0 && o.first_line > o.last_line)
    return bad("parser option rows " + std::to_string(o.first_line) + ":" + std::to_string(o.last_line) +
               ": the first line is after the last");
  if (std::isnan(o.time_min) || std::isnan(o.time_max) || !(o.time_min <= o.time_max))
    return bad("parser option time: the range is empty or not a number (time_min must be <= time_max)");
  return {};
}

StreamParser::StreamParser(ParserOptions options) : opt_(std::move(options)) {
  option_error_ = validate(opt_);
  buf_.reserve(256);
}

void StreamParser::reset() {
  ParserOptions o = opt_;
  *this = StreamParser(o);
}

void StreamParser::reject_at(std::uint64_t line, Status why, std::string message) {
  ++counts_.rejected;
  if (rejected_.size() < opt_.max_rejects_kept) rejected_.push_back({line, why, std::move(message)});
}

void StreamParser::reject(Status why, std::string message) { reject_at(counts_.lines, why, std::move(message)); }

Error StreamParser::feed(const char* data, std::size_t n, std::vector<ParsedSample>& out) {
  if (option_error_.status != Status::ok) return option_error_;
  if (n > 0 && data == nullptr) return {Status::invalid_argument, "null data pointer with a non-zero length"};
  Error err;
  const char* p = data;
  const char* end = data + n;
  while (p < end) {
    const char* nl = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
    const char* seg_end = nl ? nl : end;
    const std::size_t len = static_cast<std::size_t>(seg_end - p);
    if (!overflow_) {
      if (len > opt_.max_line_length - buf_.size()) {
        overflow_ = true;  // keep nothing more of this line: memory stays bounded
      } else {
        buf_.append(p, len);
      }
    }
    p = seg_end;
    if (nl) {
      ++p;
      end_line(out, err);
      if (err.status != Status::ok) return err;
    }
  }
  return err;
}

Error StreamParser::finish(std::vector<ParsedSample>& out) {
  if (option_error_.status != Status::ok) return option_error_;
  Error err;
  if (!buf_.empty() || overflow_) end_line(out, err);
  return err;
}

void StreamParser::end_line(std::vector<ParsedSample>& out, Error& err) {
  ++counts_.lines;
  if (overflow_) {
    reject(Status::line_too_long, "line longer than " + std::to_string(opt_.max_line_length) + " bytes");
    overflow_ = false;
  } else {
    char* s = buf_.data();
    std::size_t n = buf_.size();
    if (counts_.lines == 1 && n >= 3 && std::memcmp(s, "\xEF\xBB\xBF", 3) == 0) s += 3, n -= 3;
    while (n > 0 && is_space(s[n - 1])) --n;
    while (n > 0 && is_space(*s)) ++s, --n;
    classify(Line{s, n}, out, err);
  }
  buf_.clear();
}

// Control bytes never belong to a sample line: a NUL or a framing error
// inside a number would otherwise change the number silently.
bool StreamParser::check_bytes(const Line& ln) {
  for (std::size_t k = 0; k < ln.n; ++k) {
    const unsigned char c = static_cast<unsigned char>(ln.s[k]);
    if ((c < 0x20 && c != '\t') || c == 0x7f) {
      char b[64];
      std::snprintf(b, sizeof b, "control byte 0x%02X at byte %zu: '", c, k + 1);
      reject(Status::parse_error, b + excerpt(ln.s, ln.n) + "'");
      return false;
    }
  }
  return true;
}

// Verifies and removes a trailing "*hh". False (line rejected) on a wrong
// or, where required, a missing checksum.
bool StreamParser::strip_checksum(Line& ln, bool header_possible) {
  if (opt_.checksum == Checksum::ignored) return true;
  const bool has = ln.n >= 3 && ln.s[ln.n - 3] == '*' && hex_value(ln.s[ln.n - 2]) >= 0 && hex_value(ln.s[ln.n - 1]) >= 0;
  if (!has) {
    // Checksums are a property of data lines; a header (it starts with a
    // letter) may come without one.
    const unsigned char c0 = static_cast<unsigned char>(ln.s[0]);
    const bool header_like = header_possible && (((c0 | 0x20) >= 'a' && (c0 | 0x20) <= 'z') || c0 == '_' || c0 >= 0x80);
    if ((opt_.checksum == Checksum::required || checksum_seen_) && !header_like) {
      reject(Status::parse_error, std::string("no checksum '*hh' at the end of the line") +
                                      (checksum_seen_ ? " (earlier lines carry one)" : "") + ": '" +
                                      excerpt(ln.s, ln.n) + "'");
      return false;
    }
    return true;
  }
  const char* body = ln.s;
  std::size_t body_n = ln.n - 3;
  if (body_n > 0 && *body == '$') ++body, --body_n;
  unsigned x = 0;
  for (std::size_t k = 0; k < body_n; ++k) x ^= static_cast<unsigned char>(body[k]);
  const unsigned said = static_cast<unsigned>(hex_value(ln.s[ln.n - 2]) * 16 + hex_value(ln.s[ln.n - 1]));
  if (x != said) {
    char b[96];
    std::snprintf(b, sizeof b, "checksum mismatch (the line says %02X, its bytes give %02X): '", said, x);
    reject(Status::parse_error, b + excerpt(ln.s, ln.n) + "'");
    return false;
  }
  checksum_seen_ = true;
  ln.s = const_cast<char*>(body);
  ln.n = body_n;
  while (ln.n > 0 && is_space(ln.s[ln.n - 1])) --ln.n;
  return true;
}

// Field boundaries into field_start_/field_end_ (trimmed, quotes removed).
void StreamParser::split(const Line& ln, char delim) {
  field_start_.clear();
  field_end_.clear();
  const char* s = ln.s;
  const std::size_t n = ln.n;
  const bool ws = delim == ' ';
  std::size_t i = 0;
  while (i <= n) {
    if (ws) {
      while (i < n && is_space(s[i])) ++i;
      if (i >= n) break;
    }
    std::size_t a = i;
    while (i < n && (ws ? !is_space(s[i]) : s[i] != delim)) ++i;
    std::size_t b = i;
    while (a < b && is_space(s[a])) ++a;
    while (b > a && is_space(s[b - 1])) --b;
    if (b > a + 1 && s[a] == '"' && s[b - 1] == '"') ++a, --b;
    field_start_.push_back(a);
    field_end_.push_back(b);
    ++i;  // past the delimiter
    if (ws && i > n) break;
  }
  // A trailing delimiter (some firmware ends every line with one) adds no field.
  while (!field_start_.empty() && field_start_.back() == field_end_.back() && field_start_.size() > 1)
    field_start_.pop_back(), field_end_.pop_back();
}

// Columns from a header's names (or explicit indexes); x and y must be found.
bool StreamParser::resolve_header(Layout& l) {
  auto named = [&](const ColumnRef& ref, int* col, const char* what) -> bool {
    if (!ref.name.empty()) {
      *col = find_name(l.names, {ref.name.c_str()});
      if (*col < 0) {
        std::string all;
        for (auto& s : l.names) all += (all.empty() ? "" : ", ") + s;
        reject(Status::parse_error, std::string("no column named '") + ref.name + "' (" + what + "); columns: " + all);
        return false;
      }
    } else if (ref.index >= 0) {
      *col = ref.index;
    }
    return true;
  };
  if (!named(opt_.x, &l.x, "x") || !named(opt_.y, &l.y, "y") || !named(opt_.azimuth, &l.az, "azimuth") ||
      !named(opt_.time, &l.t, "time"))
    return false;
  auto defaults = [&](const ColumnRef& ref, int* col, const char* const* names, std::size_t k) {
    if (ref.set()) return;
    for (std::size_t j = 0; j < k && *col < 0; ++j) *col = find_name(l.names, {names[j]});
  };
  defaults(opt_.x, &l.x, kXNames, std::size(kXNames));
  defaults(opt_.y, &l.y, kYNames, std::size(kYNames));
  static const char* const az[] = {"azimuth_deg", "azimuth", "az", "heading_deg", "heading"};
  static const char* const tm[] = {"t_s", "t", "time", "timestamp", "time_s"};
  defaults(opt_.azimuth, &l.az, az, std::size(az));
  defaults(opt_.time, &l.t, tm, std::size(tm));
  if (l.x < 0 || l.y < 0) {
    reject(Status::parse_error, "neither numbers nor a header with x and y columns (a device banner?): '" +
                                    excerpt_of_names(l.names) + "'; if it is the header, choose the columns by name");
    return false;
  }
  return true;
}

// Columns of a header-less line: 2 fields are x,y; 3 are azimuth,x,y;
// anything else must be chosen (a 4-column log may start with a sequence
// number and a time, neither of which is an azimuth).
bool StreamParser::resolve_positional(Layout& l) {
  for (const ColumnRef* r : {&opt_.x, &opt_.y, &opt_.azimuth, &opt_.time})
    if (!r->name.empty()) {
      reject(Status::parse_error, "column '" + r->name + "' chosen by name, but the input has no header line");
      return false;
    }
  l.x = opt_.x.index, l.y = opt_.y.index, l.az = opt_.azimuth.index, l.t = opt_.time.index;
  if (l.x < 0 && l.y < 0) {
    if (l.fields == 2 && l.az < 0) {
      l.x = 0, l.y = 1;
    } else if (l.fields == 3 && l.az < 0 && !opt_.azimuth.set()) {
      l.az = 0, l.x = 1, l.y = 2;
    } else if (l.az >= 0 && l.fields == 3) {
      const int rest[3][2] = {{1, 2}, {0, 2}, {0, 1}};
      if (l.az <= 2) l.x = rest[l.az][0], l.y = rest[l.az][1];
    }
  }
  if (l.x < 0 || l.y < 0) {
    reject(Status::parse_error, std::to_string(l.fields) +
                                    " columns and no header: cannot tell which hold x and y; choose them by index");
    return false;
  }
  return true;
}

// The first header or data line fixes the delimiter, the field count and
// the columns. A rejected candidate fixes nothing: the next line starts over.
StreamParser::Learnt StreamParser::learn_layout(const Line& ln) {
  Layout l;
  l.delim = opt_.delimiter != 0 ? opt_.delimiter : detect_delimiter(ln.s, ln.n);
  split(ln, l.delim);
  l.fields = field_start_.size();
  l.line = counts_.lines;
  bool numeric = true;
  double tmp;
  // A header-less line may carry a text label where the azimuth column is
  // (the first of 3 columns, or the chosen index): it is still a data line.
  const int label_col = opt_.azimuth.index >= 0 ? opt_.azimuth.index : (l.fields == 3 && !opt_.azimuth.set() ? 0 : -1);
  for (std::size_t k = 0; k < l.fields && numeric; ++k)
    numeric = detail::parse_decimal(ln.s + field_start_[k], field_end_[k] - field_start_[k], &tmp) ||
              (static_cast<int>(k) == label_col && l.fields >= 2 && field_end_[k] > field_start_[k] &&
               detail::label_like(ln.s + field_start_[k], field_end_[k] - field_start_[k]) && [&] {
                 for (std::size_t j = 0; j < l.fields; ++j)
                   if (j != k && !detail::parse_decimal(ln.s + field_start_[j], field_end_[j] - field_start_[j], &tmp))
                     return false;
                 return true;
               }());
  if (numeric) {
    if (!resolve_positional(l)) return Learnt::rejected;
  } else {
    for (std::size_t k = 0; k < l.fields; ++k)
      l.names.emplace_back(ln.s + field_start_[k], field_end_[k] - field_start_[k]);
    if (!looks_like_names(l.names)) {
      bool binary = false;
      for (std::size_t k = 0; k < ln.n && !binary; ++k) binary = static_cast<unsigned char>(ln.s[k]) >= 0x80;
      reject(Status::parse_error, std::string(binary ? "binary data before the first line" : "neither a header nor numbers") +
                                      ": '" + excerpt(ln.s, ln.n) + "'");
      return Learnt::rejected;
    }
    if (!resolve_header(l)) return Learnt::rejected;
  }
  for (int c : {l.x, l.y, l.az, l.t})
    if (c >= 0 && static_cast<std::size_t>(c) >= l.fields) {
      reject(Status::parse_error, "column index " + std::to_string(c) + " chosen, but the " +
                                      (numeric ? "first data line" : "header") + " has " +
                                      std::to_string(l.fields) + " columns: '" + excerpt(ln.s, ln.n) + "'");
      return Learnt::rejected;
    }
  l.known = true;
  layout_ = std::move(l);
  if (numeric) return Learnt::data;
  ++counts_.header;
  header_unconfirmed_ = opt_.delimiter == 0;
  header_excerpt_ = excerpt(ln.s, ln.n);
  return Learnt::header;
}

// A device's banner ("boot ok", "magcal v1 ready") can pass for a header
// and fix the wrong delimiter. When the first line after it cannot be read
// with the header's delimiter but suggests another one, the "header" was a
// stray line: it is rejected under its own line number and the layout is
// learnt again from this line.
bool StreamParser::unconfirmed_header_was_stray(const Line& ln) {
  header_unconfirmed_ = false;
  const char alt = detect_delimiter(ln.s, ln.n);
  if (count_fields(ln.s, ln.n, layout_.delim) == layout_.fields || alt == layout_.delim ||
      count_fields(ln.s, ln.n, alt) < 2)
    return false;
  --counts_.header;
  reject_at(layout_.line, Status::parse_error, "a stray line before the data, not a header: '" + header_excerpt_ + "'");
  layout_ = Layout{};
  return true;
}

bool StreamParser::outside_rows() const {
  return counts_.lines < opt_.first_line || (opt_.last_line != 0 && counts_.lines > opt_.last_line);
}

void StreamParser::classify(Line ln, std::vector<ParsedSample>& out, Error& err) {
  if (ln.n == 0 || *ln.s == '#') {
    ++counts_.skipped;
    return;
  }
  if (layout_.known && outside_rows()) {
    ++counts_.skipped, ++unselected_;
    return;
  }
  if (!check_bytes(ln)) return;
  if (!layout_.known) {
    Line body = ln;
    if (!strip_checksum(body, true)) return;
    const LineFormat f = opt_.format != LineFormat::automatic ? opt_.format : detail::detect_line_format(body.s, body.n);
    if (f != LineFormat::csv) {
      if (learn_named(body, f) == Learnt::data) read_sample(body, out, err);
      return;
    }
    if (learn_layout(body) == Learnt::data) read_sample(body, out, err);
    return;
  }
  if (!strip_checksum(ln, false)) return;
  if (layout_.format != LineFormat::csv) {
    if (split_format(ln)) read_sample(ln, out, err);
    return;
  }
  if (header_unconfirmed_ && unconfirmed_header_was_stray(ln)) {
    if (learn_layout(ln) == Learnt::data) read_sample(ln, out, err);
    return;
  }
  read_sample(ln, out, err);
}

void StreamParser::read_sample(const Line& ln, std::vector<ParsedSample>& out, Error& err) {
  if (layout_.format == LineFormat::csv) split(ln, layout_.delim);  // the other formats split in split_format
  const std::size_t nf = field_start_.size();
  if (nf != layout_.fields) {
    const std::string where = layout_.names.empty() ? "the first data line" : "the header";
    reject(Status::parse_error,
           std::to_string(nf) + " fields where " + where + " (line " + std::to_string(layout_.line) + ") has " +
               std::to_string(layout_.fields) +
               (nf > layout_.fields ? " (two lines run together?)" : " (a truncated line?)") + ": '" +
               excerpt(ln.s, ln.n) + "'");
    return;
  }
  header_unconfirmed_ = false;
  auto read = [&](int col, const char* what, double limit, double* v) -> bool {
    if (col < 0) return true;
    const char* f = ln.s + field_start_[col];
    const std::size_t len = field_end_[col] - field_start_[col];
    const std::string name = static_cast<std::size_t>(col) < layout_.names.size() ? " '" + layout_.names[col] + "'" : "";
    if (!detail::parse_decimal(f, len, v)) {
      const std::string since = col == layout_.az ? " (the azimuth column holds numbers since line " +
                                                        std::to_string(az_kind_line_) + ")"
                                                  : "";
      reject(Status::parse_error, "column " + std::to_string(col) + name + " (" + what + "): '" + excerpt(f, len) +
                                      "' is not a finite decimal number" + since);
      return false;
    }
    if (!(std::abs(*v) <= limit)) {
      char b[64];
      std::snprintf(b, sizeof b, "%g", limit);
      reject(Status::parse_error, "column " + std::to_string(col) + name + " (" + what + "): " + excerpt(f, len) +
                                      " is beyond the limit +-" + b);
      return false;
    }
    return true;
  };
  ParsedSample smp;
  smp.line = counts_.lines;
  smp.azimuth_deg = NAN;
  smp.t = NAN;
  if (!read(layout_.x, "x", limits::max_abs_sample, &smp.x) || !read(layout_.y, "y", limits::max_abs_sample, &smp.y) ||
      !read(layout_.t, "time", std::numeric_limits<double>::max(), &smp.t))
    return;
  if (layout_.az >= 0) {
    const char* f = ln.s + field_start_[layout_.az];
    const std::size_t len = field_end_[layout_.az] - field_start_[layout_.az];
    if (az_kind_ == AzKind::numbers || (az_kind_ == AzKind::unknown && detail::parse_decimal(f, len, &smp.azimuth_deg))) {
      if (!read(layout_.az, "azimuth", limits::max_abs_angle_deg, &smp.azimuth_deg)) return;
      if (az_kind_ == AzKind::unknown) az_kind_ = AzKind::numbers, az_kind_line_ = counts_.lines;
    } else if (!read_azimuth(f, len, smp, err)) {
      return;
    }
  }
  if (opt_.selects_time() && layout_.t < 0) {
    err = {Status::invalid_argument, "line " + std::to_string(counts_.lines) +
                                         ": a time selection needs a time column (choose it by name or index)"};
    return;
  }
  if (outside_rows() || (opt_.selects_time() && !(smp.t >= opt_.time_min && smp.t <= opt_.time_max))) {
    ++counts_.skipped, ++unselected_;
    return;
  }
  if (counts_.samples >= opt_.max_samples) {
    reject(Status::limit_exceeded, "the parser's max_samples cap");
    err = {Status::limit_exceeded, "line " + std::to_string(counts_.lines) + ": more than " +
                                       std::to_string(opt_.max_samples) + " samples (the parser's max_samples cap)"};
    return;
  }
  ++counts_.samples;
  out.push_back(smp);
}

}  // namespace magcal
