// How many threads calibrate() may use for its per-azimuth work.
#pragma once

namespace magcal {

// The process-wide cap on the threads calibrate() runs its per-azimuth
// stages on (the calling thread included): 0 = the machine's cores (the
// default), 1 = the calling thread only. The result never depends on it:
// each azimuth's work is the same whatever thread does it, and sums over
// azimuths are taken in order afterwards. Builds without threads (wasm)
// always use one. Thread safe; takes effect at the next call.
void set_worker_threads(unsigned n) noexcept;
// The threads a calibration of large sets would use now (>= 1).
unsigned worker_threads() noexcept;

}  // namespace magcal
