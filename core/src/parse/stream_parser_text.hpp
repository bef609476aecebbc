// The byte-level rules the stream parser's stages share: what counts as
// space or a letter, case-blind comparison of names, the delimiter a line
// suggests, and printable excerpts of untrusted bytes for messages. Pure
// functions; nothing here allocates except the excerpts.
#pragma once

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "magcal/limits.hpp"

namespace magcal::detail {

// The bound on |value| of a sample's x, y, time, azimuth and reference, in
// that order (the order read_sample reads them in; the one pass of
// stream_parser_plain.cpp applies the same).
inline constexpr double kValueLimit[5] = {limits::max_abs_sample, limits::max_abs_sample,
                                          std::numeric_limits<double>::max(), limits::max_abs_angle_deg,
                                          std::numeric_limits<double>::max()};
enum ValueRole { kValueX = 0, kValueY = 1, kValueTime = 2, kValueAzimuth = 3, kValueReference = 4 };
inline constexpr int kValueRoles = 5;

inline bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }
inline bool is_alpha(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }
inline bool is_digit(char c) { return c >= '0' && c <= '9'; }
inline char lower_ascii(char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c; }

// Whether `a` equals the n bytes at `b`, ignoring ASCII case (column names,
// keys).
bool equal_ignoring_case(const std::string& a, const char* b, std::size_t n);

// The delimiter a line suggests: tab, then semicolon, then comma, else spaces.
char detect_delimiter(const char* s, std::size_t n);
// Fields of a line split by `d` (runs of spaces count as one for ' ').
std::size_t count_fields(const char* s, std::size_t n, char d);

// A short, printable excerpt of a line (at most 60 bytes, others as \xHH):
// safe to show whatever bytes it holds.
std::string excerpt(const char* p, std::size_t n);
// The names joined by spaces, as an excerpt.
std::string excerpt_of_names(const std::vector<std::string>& names);

// Whether header names look like names (words, not arbitrary punctuation).
bool looks_like_names(const std::vector<std::string>& names);
// Whether a field can be the first azimuth label of a column: a letter or
// '_' first, printable, at most limits::max_label_length bytes, and not a
// spelling of a non-finite number.
bool label_like(const char* s, std::size_t n);

}  // namespace magcal::detail
