// The long-capture fits' subsampling: a set's clock and every k-th used sample. Not installed.
#pragma once

#include <cstddef>
#include <vector>

#include "magcal/calibration.hpp"

namespace magcal::detail {

// A sample's place in its set, -1/2 (first) to 1/2 (last): the clock of a
// centre that drifts linearly over the set.
inline double set_time(std::size_t i, std::size_t count) { return (double(i) + 0.5) / double(count) - 0.5; }

// Every k-th used sample of `p` (k chosen so that at most about `most`
// remain), interleaved: the coarse stage of the long-capture fits, which
// converge on it and then finish on all samples. `time` (may be null):
// each kept sample's set_time.
inline std::vector<double> strided_used(const PointSpan& p, std::size_t used, std::size_t most,
                                        std::vector<double>* time = nullptr) {
  const std::size_t stride = (used + most - 1) / most;
  std::vector<double> sub;
  sub.reserve(2 * (used / stride + 1));
  if (time) time->clear();
  for (std::size_t i = 0, u = 0; i < p.count; ++i)
    if (p.used(i) && u++ % stride == 0) {
      sub.push_back(p.xy[2 * i]), sub.push_back(p.xy[2 * i + 1]);
      if (time) time->push_back(set_time(i, p.count));
    }
  return sub;
}

}  // namespace magcal::detail
