// NMEA-style line checksums: "*hh" at the end of a line, the XOR of every
// byte before the '*' (after a leading '$'). Checked where present; once a
// data line has carried one, every data line must (Checksum::automatic).
#include <cstdio>
#include <string>

#include "parse/stream_parser_impl.hpp"
#include "util/name_table.hpp"
#include "parse/stream_parser_text.hpp"

namespace magcal {
namespace {

// In the order of the Checksum values.
const char* const kChecksumNames[] = {"auto", "required", "ignored"};

int hex_value(char c) {
  if (detail::is_digit(c)) return c - '0';
  c = detail::lower_ascii(c);
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

}  // namespace

const char* checksum_name(Checksum c) noexcept { return detail::enum_name(kChecksumNames, c); }

bool parse_checksum(const char* name, Checksum* out) noexcept { return detail::parse_enum(kChecksumNames, name, out); }

// Verifies and removes a trailing "*hh". False (line rejected) on a wrong
// or, where required, a missing checksum.
bool StreamParser::Impl::strip_checksum(Line& ln, bool header_possible) {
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
                                      detail::excerpt(ln.s, ln.n) + "'");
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
    reject(Status::parse_error, b + detail::excerpt(ln.s, ln.n) + "'");
    return false;
  }
  checksum_seen_ = true;
  ln.s = body;
  ln.n = body_n;
  while (ln.n > 0 && detail::is_space(ln.s[ln.n - 1])) --ln.n;
  return true;
}

}  // namespace magcal
