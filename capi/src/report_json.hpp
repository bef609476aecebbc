// The calibration JSON document (docs/calibration-json.md), shared by the C
// API and the native CLI so that both write and read the same bytes.
#pragma once

#include <cstddef>
#include <string>

#include "magcal/apply.hpp"
#include "magcal/calibration.hpp"
#include "magcal/status.hpp"

namespace magcal_capi {

// The highest version read and written. A calibration without a roll
// correction is still written as version 1, byte for byte what older
// readers know; version 2 adds the "correction" object.
constexpr int kSchemaVersion = 2;
constexpr std::size_t kMaxJsonBytes = 16u << 20;
constexpr int kMaxJsonDepth = 64;

// Full document with "options" and "report". May throw std::bad_alloc.
std::string report_to_json(const magcal::CalibrationReport& r);
// K, b and the azimuth offset only.
std::string calibration_to_json(const magcal::Calibration& c);
// Validates and reads a document. Never throws; safe on untrusted input.
magcal::Result<magcal::Calibration> calibration_from_json(const char* text, std::size_t len);

}  // namespace magcal_capi
