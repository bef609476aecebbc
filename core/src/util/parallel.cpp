// Threads are started per call and joined before it returns: no pool
// outlives a calibration, so nothing is left running in a program that
// forks (Python's multiprocessing) or unloads the library.
#include "util/parallel.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <vector>

#include "magcal/threads.hpp"

#ifndef MAGCAL_NO_THREADS
#include <thread>
#endif

namespace magcal {
namespace {

std::atomic<unsigned> g_cap{0};

// Below this many samples a thread's start costs more than it saves
// (docs/performance.md, "Threads").
constexpr std::size_t kMinSamplesForThreads = 20000;

}  // namespace

void set_worker_threads(unsigned n) noexcept { g_cap.store(n, std::memory_order_relaxed); }

unsigned worker_threads() noexcept {
#ifdef MAGCAL_NO_THREADS
  return 1;
#else
  const unsigned cap = g_cap.load(std::memory_order_relaxed);
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  return cap == 0 ? cores : std::min(cap, cores);
#endif
}

namespace detail {

void for_each_index(std::size_t n, std::size_t samples, const std::function<void(std::size_t)>& fn) {
  for_each_index_on(n, samples < kMinSamplesForThreads ? 1 : worker_threads(), fn);
}

void for_each_index_on(std::size_t n, std::size_t threads, const std::function<void(std::size_t)>& fn) {
  threads = std::min(threads, n);
  if (threads <= 1) {
    for (std::size_t i = 0; i < n; ++i) fn(i);
    return;
  }
#ifndef MAGCAL_NO_THREADS
  std::atomic<std::size_t> next{0};
  std::vector<std::exception_ptr> failed(threads);
  auto work = [&](std::size_t t) {
    try {
      for (std::size_t i; (i = next.fetch_add(1, std::memory_order_relaxed)) < n;) fn(i);
    } catch (...) {
      failed[t] = std::current_exception();
      next.store(n, std::memory_order_relaxed);  // the others stop at their next index
    }
  };
  std::vector<std::thread> helpers;
  // A thread that cannot be started (a process at its limit, no memory for
  // it) leaves its share to the others.
  try {
    helpers.reserve(threads - 1);
    for (std::size_t t = 1; t < threads; ++t) helpers.emplace_back(work, t);
  } catch (...) {
  }
  work(0);
  for (auto& h : helpers) h.join();
  for (auto& e : failed)
    if (e) std::rethrow_exception(e);
#endif
}

}  // namespace detail
}  // namespace magcal
