#pragma once
// Counting complete turns along a sequence of phases: one rule for the
// coverage's turns (turn_starts) and verify's held-out turns, so that a
// capture has the same number of turns wherever it is counted.
#include <cmath>
#include <cstddef>

namespace magcal {

// Feed phases in sample order (radians in [-pi, pi], as atan2 gives them: each
// step is taken the short way round). start() is true at the first finite
// phase and wherever the phase has swept a full turn, either way, since the
// last start. Non-finite phases are skipped and change nothing.
class TurnCounter {
 public:
  bool start(double phase_rad) {
    if (!std::isfinite(phase_rad)) return false;
    if (first_) {
      first_ = false;
      prev_ = phase_rad;
      return true;
    }
    double d = phase_rad - prev_;
    if (d > M_PI) d -= 2 * M_PI;
    if (d < -M_PI) d += 2 * M_PI;
    prev_ = phase_rad;
    swept_ += d;
    if (std::abs(swept_) < 2 * M_PI) return false;
    swept_ -= std::copysign(2 * M_PI, swept_);
    return true;
  }

 private:
  bool first_ = true;
  double prev_ = 0, swept_ = 0;
};

}  // namespace magcal
