// magcal_calibrate_many: a thin shell over the core's calibrate_many (its
// pool of threads, results in input order whatever the thread count). Here
// only the C layout is checked and gathered per capture, and each outcome
// is turned into a status, a message and a report handle.
#include <memory>
#include <string>
#include <vector>

#include "boundary.hpp"
#include "magcal.h"
#include "magcal/calibrate_many.hpp"

struct magcal_batch {
  std::vector<magcal_status> status;
  std::vector<std::string> message;
  std::vector<magcal_report*> report;  // owned; NULL when failed or taken
  ~magcal_batch() {
    for (magcal_report* r : report) magcal_report_free(r);
  }
};

using namespace magcal_capi;

extern "C" {

magcal_status magcal_calibrate_many(size_t n, const double* const* xy, const size_t* n_points,
                                    const size_t* const* set_counts, const double* const* azimuths_deg,
                                    const size_t* n_sets, const magcal_options* options, unsigned jobs,
                                    magcal_batch** out) {
  static const char* fn = "magcal_calibrate_many";
  return guard(fn, [&]() -> magcal_status {
    MAGCAL_REQUIRE(fn, out != nullptr, "out is NULL");
    *out = nullptr;
    if (n > 0) {
      MAGCAL_REQUIRE(fn, xy != nullptr, "xy is NULL");
      MAGCAL_REQUIRE(fn, n_points != nullptr, "n_points is NULL");
      MAGCAL_REQUIRE(fn, set_counts != nullptr, "set_counts is NULL");
      MAGCAL_REQUIRE(fn, azimuths_deg != nullptr, "azimuths_deg is NULL");
      MAGCAL_REQUIRE(fn, n_sets != nullptr, "n_sets is NULL");
    }
    if (options != nullptr && options->tracker)
      return fail(fn, MAGCAL_INVALID_ARGUMENT, "options are tracker options; calibration options needed");
    const magcal::CalibrationOptions opt = options ? options->cal : magcal::CalibrationOptions{};
    auto batch = std::make_unique<magcal_batch>();
    batch->status.assign(n, MAGCAL_INTERNAL);
    batch->message.assign(n, std::string());
    batch->report.assign(n, nullptr);
    // Each capture's message names the function that calibrates one
    // (magcal_calibrate_with), as its last error there would.
    static const std::string prefix = "magcal_calibrate_with: ";
    // The captures whose layout holds go to the core; `index` maps them back.
    std::vector<magcal::Capture> captures;
    std::vector<std::size_t> index;
    captures.reserve(n);
    index.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
      magcal::Capture c;
      magcal::Error e = gather_sets(xy[i], &n_points[i], set_counts[i], azimuths_deg[i], n_sets[i], &c.sets);
      if (e.status != magcal::Status::ok) {
        batch->status[i] = to_c(e.status);
        batch->message[i] = prefix + e.message;
        continue;
      }
      c.options = opt;
      captures.push_back(std::move(c));
      index.push_back(i);
    }
    std::vector<magcal::Result<magcal::CalibrationReport>> results = magcal::calibrate_many(captures, jobs);
    for (std::size_t k = 0; k < results.size(); ++k) {
      const std::size_t i = index[k];
      magcal::Result<magcal::CalibrationReport>& r = results[k];
      batch->status[i] = to_c(r.error.status);
      if (!r.ok()) {
        batch->message[i] = prefix + r.error.message;
        continue;
      }
      auto handle = std::make_unique<magcal_report>();
      handle->report = std::move(r.value);
      batch->report[i] = handle.release();
    }
    *out = batch.release();
    return MAGCAL_OK;
  });
}

magcal_status magcal_batch_result(const magcal_batch* b, size_t i, magcal_status* status, const char** message) {
  static const char* fn = "magcal_batch_result";
  return guard(fn, [&]() -> magcal_status {
    MAGCAL_REQUIRE(fn, b != nullptr, "batch is NULL");
    if (i >= b->status.size())
      return fail(fn, MAGCAL_INVALID_ARGUMENT,
                  "capture " + std::to_string(i) + " is out of range (the batch has " +
                      std::to_string(b->status.size()) + ")");
    if (status) *status = b->status[i];
    if (message) *message = b->message[i].c_str();
    return MAGCAL_OK;
  });
}

magcal_status magcal_batch_take_report(magcal_batch* b, size_t i, magcal_report** out) {
  static const char* fn = "magcal_batch_take_report";
  return guard(fn, [&]() -> magcal_status {
    MAGCAL_REQUIRE(fn, out != nullptr, "out is NULL");
    *out = nullptr;
    MAGCAL_REQUIRE(fn, b != nullptr, "batch is NULL");
    if (i >= b->report.size())
      return fail(fn, MAGCAL_INVALID_ARGUMENT,
                  "capture " + std::to_string(i) + " is out of range (the batch has " +
                      std::to_string(b->report.size()) + ")");
    if (!b->report[i])
      return fail(fn, MAGCAL_INVALID_ARGUMENT,
                  "capture " + std::to_string(i) +
                      (b->status[i] != MAGCAL_OK ? " failed: no report" : ": its report was taken already"));
    *out = b->report[i];
    b->report[i] = nullptr;
    return MAGCAL_OK;
  });
}

void magcal_batch_free(magcal_batch* b) { delete b; }

}  // extern "C"
