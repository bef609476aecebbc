// Recognising the line formats sensor firmware prints, for the stream
// parser: MotionCal / SensorLab "Raw:" lines and key-value lines. Pure
// functions over one line's bytes (no allocation beyond the output spans).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "magcal/stream_parser.hpp"

namespace magcal::detail {

// The nine fields of a MotionCal "Raw:" line, in order (accelerometer,
// gyroscope, magnetometer); the names the column rules resolve against.
extern const char* const kRawFieldNames[9];
inline constexpr std::size_t kRawFields = 9;

enum class DeviceLine {
  none,        // not a MotionCal line
  raw_sample,  // "Raw:" + numbers: a sample
  other,       // another "Word:" + numbers line ("Uni:", "Cal1:", ...): no raw sample
};
// Classifies a trimmed line; for raw_sample, *body is the offset of the
// first byte after "Raw:".
DeviceLine motioncal_line(const char* s, std::size_t n, std::size_t* body);

struct Span {
  std::size_t a, b;  // [a, b) in the line
};
// Splits "key: value" / "key=value" pairs separated by ',', ';', tabs or
// spaces. Keys are [A-Za-z_][A-Za-z0-9_.]*; values are non-empty runs up to
// the next separator. False when any part of the line is not such a pair.
bool split_key_values(const char* s, std::size_t n, std::vector<Span>& keys, std::vector<Span>& values);

// The format a first data line suggests (never LineFormat::automatic):
// raw for a MotionCal line, keyvalue for two or more key-value pairs, csv
// otherwise.
LineFormat detect_line_format(const char* s, std::size_t n);

}  // namespace magcal::detail
