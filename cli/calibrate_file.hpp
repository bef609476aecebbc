// One capture file to one calibration: the work of `magcal calibrate`,
// shared with `magcal batch` so that both write the same document for the
// same file and options.
#pragma once

#include <string>

#include "args.hpp"
#include "input.hpp"
#include "magcal/calibration.hpp"

namespace cli {

// What the calibrate options of a command line ask for.
struct CalibrateSettings {
  magcal::CalibrationOptions options;
  magcal::ParserOptions parser;
  bool by_turns = false;  // --sets turns
};

// Reads the calibrate options (method, fit, columns, --sets, ...) of `a`;
// false with *err naming the option and its problem.
bool calibrate_settings_from(const Args& a, CalibrateSettings* s, std::string* err);

struct FileCalibration {
  magcal::CalibrationReport report;
  InputStats stats;
  std::string json;  // the calibration document (docs/calibration-json.md)
};

// Reads `path` ("-" = stdin) in chunks, groups its samples and calibrates.
// False with *err saying what and where ("PATH:LINE: ... (STATUS)",
// "PATH: ... (NOT_ELLIPSE)"). Prints nothing unless hooks.report_rejected_as
// is set; thread safe then (the core's calibrate() is).
bool calibrate_file(const std::string& path, const CalibrateSettings& s, const ReadHooks& hooks, FileCalibration* out,
                    std::string* err);

}  // namespace cli
