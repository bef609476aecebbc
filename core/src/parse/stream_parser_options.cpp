// The parser's options: the one delimiter rule and the range of every
// option, which the C API, the wasm binding and the CLIs report as they are.
#include <cmath>
#include <string>

#include "parse/stream_parser_impl.hpp"

namespace magcal {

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
  if (c < 0 || c > static_cast<int>(Checksum::ignored))
    return bad("parser option checksum: unknown value " + std::to_string(c));
  for (const ColumnRef* r : {&o.x, &o.y, &o.azimuth, &o.time, &o.reference})
    if (r->index < -1) return bad("parser option column index " + std::to_string(r->index) + ": must be >= 0");
  const int f = static_cast<int>(o.format);
  if (f < 0 || f > static_cast<int>(LineFormat::keyvalue))
    return bad("parser option format: unknown value " + std::to_string(f));
  if (o.last_line != 0 && o.first_line > o.last_line)
    return bad("parser option rows " + std::to_string(o.first_line) + ":" + std::to_string(o.last_line) +
               ": the first line is after the last");
  if (std::isnan(o.time_min) || std::isnan(o.time_max) || !(o.time_min <= o.time_max))
    return bad("parser option time: the range is empty or not a number (time_min must be <= time_max)");
  return {};
}

}  // namespace magcal
