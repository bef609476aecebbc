// magcal_calibrate_many: many captures, one calibration each, on a pool of
// threads that lives for the call. Each capture is calibrated exactly as
// magcal_calibrate_with would on the thread that takes it; results go to
// the capture's own slot, so nothing depends on which thread did the work.
#include <algorithm>
#include <atomic>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "boundary.hpp"
#include "magcal.h"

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

    std::atomic<std::size_t> next{0};
    auto work = [&] {
      for (std::size_t i; (i = next.fetch_add(1)) < n;) {
        magcal_report* r = nullptr;
        // The capture's own failure, its message from this thread's last error.
        const magcal_status s = guard("magcal_calibrate_with", [&] {
          return calibrate_sets("magcal_calibrate_with", xy[i], &n_points[i], set_counts[i], azimuths_deg[i],
                                n_sets[i], opt, &r);
        });
        batch->status[i] = s;
        batch->report[i] = r;
        if (s != MAGCAL_OK) {
          try {
            batch->message[i] = magcal_last_error();
          } catch (...) {  // no memory for the text: the status still says what
          }
        }
      }
    };
    unsigned threads = jobs != 0 ? jobs : std::max(1u, std::thread::hardware_concurrency());
    threads = static_cast<unsigned>(std::min<std::size_t>(threads, n));
    std::vector<std::thread> pool;
    try {
      for (unsigned t = 1; t < threads; ++t) pool.emplace_back(work);
    } catch (...) {
      // Fewer threads than asked (a thread limit): the ones started and this one do the work.
    }
    work();
    for (std::thread& t : pool) t.join();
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
