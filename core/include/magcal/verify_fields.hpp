// Every field of a verification (magcal/verify.hpp), described once: its
// dotted name (the C API's name; JSON and JS use the camelCase of its last
// part), kind, unit and how to read it. The JSON writer
// (verification_json), the C API's magcal_verification_field() and the
// bindings walk this table. A group's and a list's members follow it
// directly in the table ("overall", then "overall.count", ...).
//
// Thread safety: immutable static data; reading does not modify the verification.
#pragma once

#include <cstddef>
#include <string>

#include "magcal/verify.hpp"

namespace magcal {

enum class VerifyFieldKind : int {
  number = 0,  // a double; NaN (not computed) is written as null
  count = 1,   // a whole number >= 0
  flag = 2,    // true or false
  text = 3,    // a string, or null where empty and nullable
  group = 4,   // an object of the members below it; null when absent
  list = 5,    // a list of objects (its members below it are per entry); its value is the entry count
};

struct VerifyValue {
  bool is_null = false;
  double number = 0;     // number, count, flag (0/1), list (entries)
  const char* text = "";  // text: borrowed from the verification or static storage
};

struct VerifyField {
  const char* name;  // "overall.rms_deg", "azimuths.azimuth_deg", "lag.standard_error"
  VerifyFieldKind kind;
  const char* unit;     // "deg", "samples", "time units", "deg per time unit", ""
  const char* summary;  // one line for the documentation
  // entry: the index within the list for a list's members, else ignored.
  VerifyValue (*get)(const Verification& v, std::size_t entry);
};

// The fields in JSON order.
const VerifyField* verify_fields(std::size_t* count) noexcept;
// The field of that dotted name, or nullptr; *list (if given) the list it
// belongs to (nullptr for one outside the lists).
const VerifyField* find_verify_field(const char* name, const VerifyField** list = nullptr) noexcept;
// "rms_deg" -> "rmsDeg" (the last part of the dotted name).
std::string verify_field_key(const char* name);

// The verification as JSON: {"schema": "magcal.verification", "version": 1,
// "input", "reference", then the table's fields}, two-space indented,
// numbers as shortest round-trip decimals (as JavaScript prints them),
// NaN as null. The same bytes from both CLIs. Pure function; thread safe.
std::string verification_json(const Verification& v, const std::string& input, const std::string& reference);

// The text report of `magcal verify` (both CLIs). `input` as it is to be
// shown ("<stdin>" for standard input). Pure function; thread safe.
std::string verification_text(const Verification& v, const std::string& input, const std::string& reference);

}  // namespace magcal
