// The line formats sensor firmware prints (MotionCal "Raw:" lines,
// key-value pairs): their names, how a line is recognised, and how the
// stream parser splits such a line into its value fields.
#include "parse/line_format.hpp"
#include "parse/stream_parser_impl.hpp"

#include <cstring>
#include <string>

#include "util/name_table.hpp"
#include "parse/stream_parser_text.hpp"

namespace magcal {
namespace {

// In the order of the LineFormat values.
const char* const kLineFormatNames[] = {"auto", "csv", "raw", "keyvalue"};

}  // namespace

const char* line_format_name(LineFormat f) noexcept { return detail::enum_name(kLineFormatNames, f); }

bool parse_line_format(const char* name, LineFormat* out) noexcept {
  return detail::parse_enum(kLineFormatNames, name, out);
}

namespace detail {

const char* const kRawFieldNames[9] = {"ax", "ay", "az", "gx", "gy", "gz", "mx", "my", "mz"};

namespace {

bool is_sep(char c) { return c == ',' || c == ';' || c == ' ' || c == '\t'; }
bool starts_number(char c) { return is_digit(c) || c == '-' || c == '+' || c == '.'; }

}  // namespace

// MotionCal's lines are a word, a colon and comma-separated numbers, with
// no second ':' or '=' (which would make them key-value pairs).
DeviceLine motioncal_line(const char* s, std::size_t n, std::size_t* body) {
  std::size_t i = 0;
  if (n == 0 || !is_alpha(s[0])) return DeviceLine::none;
  while (i < n && (is_alpha(s[i]) || is_digit(s[i]))) ++i;
  if (i >= n || s[i] != ':') return DeviceLine::none;
  const std::size_t word = i++;
  while (i < n && s[i] == ' ') ++i;
  if (i >= n || !starts_number(s[i])) return DeviceLine::none;
  if (std::memchr(s + i, ':', n - i) || std::memchr(s + i, '=', n - i)) return DeviceLine::none;
  if (word == 3 && std::memcmp(s, "Raw", 3) == 0) {
    if (body) *body = word + 1;
    return DeviceLine::raw_sample;
  }
  return DeviceLine::other;
}

bool split_key_values(const char* s, std::size_t n, std::vector<Span>& keys, std::vector<Span>& values) {
  keys.clear();
  values.clear();
  std::size_t i = 0;
  while (i < n && is_sep(s[i])) ++i;
  while (i < n) {
    const std::size_t k0 = i;
    if (!(is_alpha(s[i]) || s[i] == '_')) return false;
    while (i < n && (is_alpha(s[i]) || is_digit(s[i]) || s[i] == '_' || s[i] == '.')) ++i;
    const std::size_t k1 = i;
    while (i < n && s[i] == ' ') ++i;
    if (i >= n || (s[i] != ':' && s[i] != '=')) return false;
    ++i;
    while (i < n && (s[i] == ' ' || s[i] == '\t')) ++i;
    const std::size_t v0 = i;
    while (i < n && !is_sep(s[i])) ++i;
    if (i == v0) return false;
    keys.push_back({k0, k1});
    values.push_back({v0, i});
    while (i < n && is_sep(s[i])) ++i;
  }
  return !keys.empty();
}

LineFormat detect_line_format(const char* s, std::size_t n) {
  if (motioncal_line(s, n, nullptr) != DeviceLine::none) return LineFormat::raw;
  std::vector<Span> k, v;
  if (split_key_values(s, n, k, v) && k.size() >= 2) return LineFormat::keyvalue;
  return LineFormat::csv;
}

}  // namespace detail

// The value fields of a raw or key-value line into field_start_/field_end_
// (ln becomes the part the offsets refer to). With `keys`, the keys are
// collected (the first line); without, they must be the layout's. False when
// the line is rejected or is a device line without a sample (skipped).
bool StreamParser::Impl::split_named(Line& ln, LineFormat f, std::vector<std::string>* keys) {
  using detail::excerpt;
  if (f == LineFormat::raw) {
    std::size_t body = 0;
    const detail::DeviceLine k = detail::motioncal_line(ln.s, ln.n, &body);
    if (k == detail::DeviceLine::other) {
      count_device_line();
      return false;
    }
    if (k == detail::DeviceLine::none) {
      reject(Status::parse_error, "not a MotionCal 'Raw:' line (Raw: and nine comma-separated numbers): '" +
                                      excerpt(ln.s, ln.n) + "'");
      return false;
    }
    ln.s += body, ln.n -= body;
    split(ln, ',');
    if (keys) keys->assign(detail::kRawFieldNames, detail::kRawFieldNames + detail::kRawFields);
    if (field_start_.size() != detail::kRawFields) {
      reject(Status::parse_error, std::to_string(field_start_.size()) + " fields in a 'Raw:' line, which has " +
                                      std::to_string(detail::kRawFields) + ": 'Raw:" + excerpt(ln.s, ln.n) + "'");
      return false;
    }
    return true;
  }
  std::vector<detail::Span> k, v;
  if (!detail::split_key_values(ln.s, ln.n, k, v)) {
    reject(Status::parse_error, "not key-value pairs ('key: value' or 'key=value'): '" + excerpt(ln.s, ln.n) + "'");
    return false;
  }
  if (keys) {
    for (const detail::Span& sp : k) keys->emplace_back(ln.s + sp.a, sp.b - sp.a);
  } else {
    bool same = k.size() == layout_.names.size();
    for (std::size_t i = 0; same && i < k.size(); ++i)
      same = detail::equal_ignoring_case(layout_.names[i], ln.s + k[i].a, k[i].b - k[i].a);
    if (!same) {
      reject(Status::parse_error, "other keys than line " + std::to_string(layout_.line) + " (" +
                                      detail::excerpt_of_names(layout_.names) + "): '" + excerpt(ln.s, ln.n) + "'");
      return false;
    }
  }
  field_start_.clear(), field_end_.clear();
  for (const detail::Span& sp : v) field_start_.push_back(sp.a), field_end_.push_back(sp.b);
  return true;
}

bool StreamParser::Impl::split_format(Line& ln) { return split_named(ln, layout_.format, nullptr); }

}  // namespace magcal
