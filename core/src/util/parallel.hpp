// Per-azimuth work spread over worker_threads() threads. Not installed.
#pragma once

#include <cstddef>
#include <functional>

namespace magcal::detail {

// fn(i) for every i in [0, n), on up to worker_threads() threads when
// `samples` (the work, in samples touched) pays for starting them, else
// in order on the calling thread. fn(i) must write only what belongs to i;
// then the results are those of the plain loop, whatever the thread count.
// An exception from fn is rethrown here after every thread has stopped.
void for_each_index(std::size_t n, std::size_t samples, const std::function<void(std::size_t)>& fn);

// fn(i) for every i in [0, n) on up to `threads` threads (this one among
// them), whatever the work: for_each_index's pool, for a caller that sets
// the count itself (calibrate_many's jobs). The same guarantees.
void for_each_index_on(std::size_t n, std::size_t threads, const std::function<void(std::size_t)>& fn);

}  // namespace magcal::detail
