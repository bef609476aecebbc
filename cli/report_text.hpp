// The human-readable calibration report printed by `magcal calibrate`: a
// title naming the input, then the core's report text (magcal/report_text.hpp),
// which the Node CLI prints too.
#pragma once

#include <cstdio>
#include <string>

#include "magcal/calibration.hpp"

namespace cli {

void print_report(std::FILE* out, const std::string& source, const magcal::CalibrationReport& r);

}  // namespace cli
