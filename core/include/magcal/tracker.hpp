// Run-time re-centring for a carrier that keeps rolling: applies K and
// re-estimates the centre turn by turn with a circle fit in calibrated space,
// so slow offset drift that no fixed calibration removes is removed in
// operation. Memory is bounded by max_window samples.
#pragma once

#include <cstddef>
#include <vector>

#include "magcal/apply.hpp"
#include "magcal/geometry.hpp"

namespace magcal {

struct TrackerOptions {
  std::size_t max_window = 4096;  // samples kept for the circle fit; >= 16
  double refit_sweep_deg = 360;   // refit after the roll has swept this much; (0, 3600]
  double min_arc_deg = 270;       // a window covering less is not used
  double smoothing = 1.0;         // new offset = old + smoothing * (fit - old); (0, 1]
};

class RollTracker {
 public:
  RollTracker(const Calibration& c, TrackerOptions o = {});
  // Pushes one raw sample; returns the roll in degrees with the current centre.
  double push(double x, double y);
  // Current offset estimate in calibrated space (subtracted after K).
  Vec2 offset() const { return offset_; }
  std::size_t refits() const { return refits_; }
  void reset();

 private:
  void refit();
  Calibration cal_;
  TrackerOptions opt_;
  std::vector<double> ring_;  // calibrated samples, interleaved, capacity 2*max_window
  std::size_t head_ = 0, size_ = 0, since_ = 0;
  Vec2 offset_{0, 0};
  double swept_ = 0, last_angle_ = 0;
  bool have_last_ = false;
  std::size_t refits_ = 0;
};

}  // namespace magcal
