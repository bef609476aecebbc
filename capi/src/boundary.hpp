// What every C entry point shares: the thread-local error message, the
// catch-all guard, and the definitions of the opaque handles.
#pragma once

#include <cstddef>
#include <new>
#include <string>
#include <vector>

#include "magcal.h"
#include "magcal/apply.hpp"
#include "magcal/calibration.hpp"
#include "magcal/simulator.hpp"
#include "magcal/status.hpp"
#include "magcal/stream_parser.hpp"
#include "magcal/tracker.hpp"

struct magcal_report {
  magcal::CalibrationReport report;
};

struct magcal_calibration {
  magcal::Calibration cal;
};

struct magcal_tracker {
  magcal::RollTracker tracker;
};

// Options by parameter (the ABI that grows): one family per handle.
struct magcal_options {
  bool tracker = false;  // MAGCAL_OPTIONS_TRACKER: `track` is used, else `cal`
  magcal::CalibrationOptions cal;
  magcal::TrackerOptions track;
};

struct magcal_simulation {
  magcal::Simulation sim;
  // Concatenated copy in magcal_calibrate's layout, so a caller can pass it
  // straight through without gathering the sets itself.
  std::vector<double> xy;
  std::vector<std::size_t> counts;
  std::vector<double> azimuths;
  // Simulates `options` into a new handle (*out), or fails naming `fn`.
  static magcal_status create(const char* fn, const magcal::SimOptions& options, magcal_simulation** out);
};

struct magcal_parser {
  explicit magcal_parser(magcal::ParserOptions o) : parser(std::move(o)) {}
  magcal::StreamParser parser;
  std::vector<magcal::ParsedSample> queue;
  std::size_t head = 0;  // first sample not yet taken
  bool fed = false;      // parameters can change only before the first feed
};

namespace magcal_capi {

void set_last_error(std::string message);
void clear_last_error();

// Records `message` prefixed with the function name and returns `s`.
magcal_status fail(const char* fn, magcal_status s, const std::string& message);
// Same, without allocating at the call site (safe outside guard()).
magcal_status fail(const char* fn, magcal_status s, const char* message) noexcept;
magcal_status fail(const char* fn, const magcal::Error& e);

inline magcal_status to_c(magcal::Status s) { return static_cast<magcal_status>(static_cast<int>(s)); }

// A 2x2 matrix into the C API's row-major double[4].
inline void put4(const magcal::Mat2& m, double* out) {
  out[0] = m(0, 0);
  out[1] = m(0, 1);
  out[2] = m(1, 0);
  out[3] = m(1, 1);
}

// Runs `body` (returning magcal_status), turning any exception into a
// status: nothing may unwind into C callers.
template <class F>
magcal_status guard(const char* fn, F&& body) noexcept {
  try {
    magcal_status s = body();
    if (s == MAGCAL_OK) clear_last_error();
    return s;
  } catch (const std::bad_alloc&) {
    return fail(fn, MAGCAL_OUT_OF_MEMORY, "out of memory");
  } catch (const std::exception& e) {
    return fail(fn, MAGCAL_INTERNAL, std::string("internal error: ") + e.what());
  } catch (...) {
    return fail(fn, MAGCAL_INTERNAL, "internal error: unknown exception");
  }
}

// The sets of one capture in the C layout, checked (n_sets 0, NULL arrays,
// counts that overflow or do not add up to *n_points; n_points NULL: not
// checked) and gathered into `sets` (views of xy).
magcal::Error gather_sets(const double* xy, const std::size_t* n_points, const std::size_t* set_counts,
                          const double* azimuths_deg, std::size_t n_sets, std::vector<magcal::AzimuthInput>* sets);
// The calibration behind magcal_calibrate, _checked and _with: the sets
// checked and gathered, options already valid. n_points NULL: not checked.
magcal_status calibrate_sets(const char* fn, const double* xy, const std::size_t* n_points,
                             const std::size_t* set_counts, const double* azimuths_deg, std::size_t n_sets,
                             const magcal::CalibrationOptions& options, magcal_report** out);
// The tracker behind magcal_tracker_create and _with; options checked here.
magcal_status create_tracker(const char* fn, const magcal_calibration* c, const magcal::TrackerOptions& options,
                             magcal_tracker** out);

// snprintf-style copy of `text` into buf (see magcal_report_json).
magcal_status write_text(const char* fn, const std::string& text, char* buf, std::size_t cap,
                         std::size_t* needed);

// Conversions between the C options struct and the core's (the C one is
// validated first: enums out of range give invalid_argument).
magcal::Error options_from_c(const magcal_calibration_options& in, magcal::CalibrationOptions* out);
magcal_calibration_options options_to_c(const magcal::CalibrationOptions& in);

}  // namespace magcal_capi

#define MAGCAL_REQUIRE(fn, cond, what) \
  do {                                 \
    if (!(cond)) return ::magcal_capi::fail(fn, MAGCAL_INVALID_ARGUMENT, what); \
  } while (0)
