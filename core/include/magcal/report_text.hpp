// The calibration report as text for a person at a terminal: the one
// implementation behind `magcal calibrate` in both CLIs (native and Node,
// whose outputs are compared byte for byte) and `report.text` in JS.
#pragma once

#include <string>

#include "magcal/calibration.hpp"

namespace magcal {

// The report from its input line on (the caller prints its own title, which
// names the file). Numbers are printed with the C library's printf in the
// "C" numeric locale the CLIs and wasm run in; a host that sets LC_NUMERIC
// to a comma-decimal locale gets commas. Pure function; thread safe.
std::string report_text(const CalibrationReport& r);
// The whole text `magcal calibrate` prints: the title naming `source` (the
// input file; "-" is standard input), then report_text(r).
std::string report_text(const CalibrationReport& r, const std::string& source);

}  // namespace magcal
