// calibrate_many: a pool of threads that lives for the call, each taking
// the next capture and writing only that capture's slot, so the results
// are those of the plain loop whatever the thread count.
#include "magcal/calibrate_many.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <new>
#include <string>

#ifndef MAGCAL_NO_THREADS
#include <system_error>
#include <thread>
#endif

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
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t i; (i = next.fetch_add(1, std::memory_order_relaxed)) < n;) calibrate_one(captures[i], &results[i]);
  };
  unsigned threads = jobs != 0 ? jobs : std::max(1u, std::thread::hardware_concurrency());
  threads = static_cast<unsigned>(std::min<std::size_t>(threads, n));
  std::vector<std::thread> pool;
  try {
    for (unsigned t = 1; t < threads; ++t) pool.emplace_back(work);
  } catch (...) {
    // Fewer threads than asked (a thread limit, no memory): the ones
    // started and this one do the work.
  }
  work();
  for (std::thread& t : pool) t.join();
#endif
  return results;
}

}  // namespace magcal
