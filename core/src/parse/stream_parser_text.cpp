// The bytes and fields of one line: the shared byte rules
// (stream_parser_text.hpp), the control-byte check and the split into
// fields.
#include "parse/stream_parser_text.hpp"

#include <cstdio>
#include <cstring>

#include "magcal/limits.hpp"
#include "parse/stream_parser_impl.hpp"

namespace magcal {
namespace detail {

bool equal_ignoring_case(const std::string& a, const char* b, std::size_t n) {
  if (a.size() != n) return false;
  for (std::size_t i = 0; i < n; ++i)
    if (lower_ascii(a[i]) != lower_ascii(b[i])) return false;
  return true;
}

char detect_delimiter(const char* s, std::size_t n) {
  if (std::memchr(s, '\t', n)) return '\t';
  if (std::memchr(s, ';', n)) return ';';
  if (std::memchr(s, ',', n)) return ',';
  return ' ';
}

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

std::string excerpt(const char* p, std::size_t n) {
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

std::string excerpt_of_names(const std::vector<std::string>& names) {
  std::string all;
  for (auto& s : names) all += (all.empty() ? "" : " ") + s;
  return excerpt(all.data(), all.size());
}

bool looks_like_names(const std::vector<std::string>& names) {
  for (const auto& nm : names) {
    if (nm.empty()) return false;
    const unsigned char c0 = static_cast<unsigned char>(nm[0]);
    if (!(is_alpha(nm[0]) || c0 == '_' || c0 >= 0x80)) return false;
    for (char ch : nm) {
      const unsigned char c = static_cast<unsigned char>(ch);
      const bool ok = is_alpha(ch) || is_digit(ch) || c >= 0x80 || std::strchr("_ .-()/[]", ch) != nullptr;
      if (!ok) return false;
    }
  }
  return true;
}

bool label_like(const char* s, std::size_t n) {
  if (n == 0 || n > limits::max_label_length) return false;
  const unsigned char c0 = static_cast<unsigned char>(s[0]);
  if (!(is_alpha(s[0]) || s[0] == '_' || c0 >= 0x80)) return false;
  // The spellings of a non-finite number are bad numbers, not labels.
  for (const char* w : {"nan", "inf", "infinity"})
    if (equal_ignoring_case(w, s, n)) return false;
  return true;
}

}  // namespace detail

// Control bytes never belong to a sample line: a NUL or a framing error
// inside a number would otherwise change the number silently.
bool StreamParser::Impl::check_bytes(const Line& ln) {
  // One branch-free pass over the line (it vectorises); the byte and its
  // position are looked for only in a line that has one.
  bool any = false;
  for (std::size_t k = 0; k < ln.n; ++k) {
    const unsigned char c = static_cast<unsigned char>(ln.s[k]);
    any |= ((c < 0x20) & (c != '\t')) | (c == 0x7f);
  }
  if (!any) return true;
  for (std::size_t k = 0; k < ln.n; ++k) {
    const unsigned char c = static_cast<unsigned char>(ln.s[k]);
    if ((c < 0x20 && c != '\t') || c == 0x7f) {
      char b[64];
      std::snprintf(b, sizeof b, "control byte 0x%02X at byte %zu: '", c, k + 1);
      reject(Status::parse_error, b + detail::excerpt(ln.s, ln.n) + "'");
      return false;
    }
  }
  return true;
}

// Field boundaries into field_start_/field_end_ (trimmed, quotes removed).
void StreamParser::Impl::split(const Line& ln, char delim) {
  using detail::is_space;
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

// A data line has as many fields as the line that fixed the layout; more
// is two lines run together by a lost newline, fewer a truncated line.
bool StreamParser::Impl::fields_match_layout(const Line& ln) {
  const std::size_t nf = field_start_.size();
  if (nf == layout_.fields) return true;
  const std::string where = layout_.names.empty() ? "the first data line" : "the header";
  reject(Status::parse_error,
         std::to_string(nf) + " fields where " + where + " (line " + std::to_string(layout_.line) + ") has " +
             std::to_string(layout_.fields) + (nf > layout_.fields ? " (two lines run together?)" : " (a truncated line?)") +
             ": '" + detail::excerpt(ln.s, ln.n) + "'");
  return false;
}

}  // namespace magcal
