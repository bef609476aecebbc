// The human-readable calibration report printed by `magcal calibrate`.
#pragma once

#include <cstdio>
#include <string>

#include "input.hpp"
#include "magcal/calibration.hpp"

namespace cli {

void print_report(std::FILE* out, const std::string& source, const InputStats& input,
                  const magcal::CalibrationReport& r);

}  // namespace cli
