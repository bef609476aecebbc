// Many captures, one calibration each: the function behind the C ABI's
// magcal_calibrate_many (and so Python's magcal.calibrate_many) and the JS
// package's calibrateMany (one wasm binding). In memory only: the core
// reads no files and knows no unit ids; the callers keep those.
//
// Thread safety: calibrate_many may run on any number of threads at once;
// the captures' samples are only read, during the call.
#pragma once

#include <optional>
#include <vector>

#include "magcal/calibration.hpp"
#include "magcal/line_counts.hpp"
#include "magcal/status.hpp"

namespace magcal {

// One unit's capture: its sets (as calibrate() takes them), its options and,
// for a capture parsed from text, the parser's counts (the report carries
// them and the grade counts the rejected share).
struct Capture {
  std::vector<AzimuthInput> sets;
  CalibrationOptions options;
  std::optional<LineCounts> input;
};

// Calibrates every capture, each exactly as calibrate() would, on a bounded
// pool of up to `jobs` threads that lives for the call (0: the machine's
// cores; 1: the calling thread; builds without threads, wasm, always use
// the calling thread). Capture i's outcome is result i, whatever `jobs` and
// whichever thread took it: a failed capture is its own error and never
// stops the others (natively an exception inside one, out of memory
// included, becomes that capture's out_of_memory or internal status; in a
// build without threads it leaves the call, as calibrate()'s would).
std::vector<Result<CalibrationReport>> calibrate_many(const std::vector<Capture>& captures, unsigned jobs);

}  // namespace magcal
