// The real recordings by other people that the core tests read
// (MAGCAL_REAL_DATA_DIR, the CMake cache variable: read in place, never copied;
// a test skips a file that is absent, with a message saying so), and which
// columns hold the two magnetometer axes of each one's rotation plane.
#pragma once

#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include "magcal/stream_parser.hpp"

namespace magcal::test {

struct RealRecording {
  const char* path;  // below MAGCAL_REAL_DATA_DIR
  // The plane's axes by column name, or (names null) by 0-based index.
  const char* x;
  const char* y;
  int xi, yi;

  ParserOptions parser_options() const {
    ParserOptions o;
    if (x) o.x.name = x, o.y.name = y;
    else o.x.index = xi, o.y.index = yi;
    return o;
  }
};

// The HMC5883L (written in gauss: 1/1090 steps) rolled about each of its
// axes, and the LSM9DS1 log of the sebkm project: integer counts at slow
// rolls, unclipped.
inline const RealRecording kRealRecordings[] = {
    {"sebkm_sensor_fusion/mag_bug_fixed.csv", nullptr, nullptr, 2, 3},
    {"sunsided_sensor_fusion/set-2_rotate-ccw-around-z-pointing-up__hmc5883l_compass.csv", "mag_x", "mag_y", -1, -1},
    {"sunsided_sensor_fusion/set-2_rotate-ccw-around-x-pointing-forward__hmc5883l_compass.csv", "mag_y", "mag_z", -1, -1},
    {"sunsided_sensor_fusion/set-2_rotate-ccw-around-y-pointing-left__hmc5883l_compass.csv", "mag_x", "mag_z", -1, -1},
};

inline std::string real_data_path(const std::string& relative) {
  return std::string(MAGCAL_REAL_DATA_DIR) + "/" + relative;
}

// The whole file; false when it cannot be read (absent).
inline bool read_file(const std::string& path, std::string* out) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return false;
  std::stringstream ss;
  ss << f.rdbuf();
  *out = ss.str();
  return true;
}

// The recording's text; false, with a message that it is skipped, when
// the file is absent.
inline bool read_recording(const RealRecording& r, std::string* text) {
  const std::string path = real_data_path(r.path);
  if (read_file(path, text)) return true;
  MESSAGE("skipped: " << path << " is absent (real data live outside the project)");
  return false;
}

// Every sample of a text, fed in one piece; *rejected gets the count of
// rejected lines.
inline std::vector<ParsedSample> parse_text(const std::string& text, const ParserOptions& o,
                                            std::uint64_t* rejected = nullptr) {
  StreamParser p(o);
  std::vector<ParsedSample> s;
  p.feed(text.data(), text.size(), s);
  p.finish(s);
  if (rejected) *rejected = p.rejected_count();
  return s;
}

// The samples' x and y, interleaved.
inline std::vector<double> xy_of(const std::vector<ParsedSample>& s) {
  std::vector<double> xy;
  xy.reserve(2 * s.size());
  for (const ParsedSample& p : s) xy.push_back(p.x), xy.push_back(p.y);
  return xy;
}

}  // namespace magcal::test
