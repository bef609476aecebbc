// calibrate_many: the threads of util/parallel's pool for the length of the
// call, each taking the next capture and writing only that capture's slot,
// so the results are those of the plain loop whatever the thread count.
#include "magcal/calibrate_many.hpp"

#include <algorithm>
#include <exception>
#include <new>
#include <string>

#ifndef MAGCAL_NO_THREADS
#include <thread>
#endif

#include "util/parallel.hpp"

namespace magcal {
#ifndef MAGCAL_NO_THREADS
namespace {

// One capture, its exceptions its own status (nothing unwinds into the pool).
void calibrate_one(const Capture& c, Result<CalibrationReport>* out) noexcept {
  try {
    *out = c.input ? calibrate(c.sets, c.options, *c.input) : calibrate(c.sets, c.options);
  } catch (const std::bad_alloc&) {
    out->error.status = Status::out_of_memory;
    try {
      out->error.message = "out of memory";
    } catch (...) {  // no memory for the text: the status still says what
    }
  } catch (const std::exception& e) {
    out->error.status = Status::internal;
    try {
      out->error.message = std::string("internal error: ") + e.what();
    } catch (...) {
    }
  } catch (...) {
    out->error.status = Status::internal;
    try {
      out->error.message = "internal error: unknown exception";
    } catch (...) {
    }
  }
}

}  // namespace
#endif

std::vector<Result<CalibrationReport>> calibrate_many(const std::vector<Capture>& captures, unsigned jobs) {
  const std::size_t n = captures.size();
  std::vector<Result<CalibrationReport>> results(n);
#ifdef MAGCAL_NO_THREADS
  // In order on this thread; an exception leaves the call, as calibrate()'s.
  (void)jobs;
  for (std::size_t i = 0; i < n; ++i)
    results[i] = captures[i].input ? calibrate(captures[i].sets, captures[i].options, *captures[i].input)
                                   : calibrate(captures[i].sets, captures[i].options);
#else
  const unsigned threads = jobs != 0 ? jobs : std::max(1u, std::thread::hardware_concurrency());
  detail::for_each_index_on(n, threads, [&](std::size_t i) { calibrate_one(captures[i], &results[i]); });
#endif
  return results;
}

}  // namespace magcal
