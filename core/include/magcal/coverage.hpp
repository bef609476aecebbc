// How much of a turn a set covers, and how many turns it holds.
#pragma once

#include <cstddef>
#include <vector>

#include "magcal/ellipse.hpp"
#include "magcal/geometry.hpp"
#include "magcal/status.hpp"

namespace magcal {

struct Coverage {
  double covered_deg = 0;      // 360 minus the largest gap
  double largest_gap_deg = 0;  // widest arc with no sample (0.5 degree resolution)
  double gap_start_deg = 0;    // where that gap starts, phase around the ellipse, degrees [0,360)
  double swept_deg = 0;        // net angle swept in sample order (signed; |.|/360 = turns)
  std::size_t turns = 0;       // complete turns in sample order (a turn may fall short: turn_closure_deg)
};

// How far short of 360 degrees a turn may fall and still count as complete:
// a hand-held or braked carrier rarely stops where it started (10 deg), and
// a turn of evenly spaced samples ends one step before its first sample
// comes round again (1.5 steps, for uneven rates). `step_deg`: the mean
// phase step between samples. measure_coverage and split_turns both use it.
double turn_closure_deg(double step_deg) noexcept;

// Phase of every used sample around the ellipse (the angle in the whitened
// frame), computed on (p + shift). Thread safe, no allocation beyond the
// fixed bin table.
Coverage measure_coverage(const PointSpan& points, const Ellipse& e, const Vec2& shift = Vec2::Zero());

// Kasa's algebraic circle fit, as an ellipse: a shape-free estimate that
// exists for any arc that is not a line, used to measure coverage when no
// ellipse can be fitted. Fails with degenerate for equal or collinear samples.
Result<Ellipse> circle_fit(const PointSpan& points);

// Sample indices where each complete turn starts, in sample order (the first
// is 0); the last turn ends at count. Unwraps the phase around `e`.
std::vector<std::size_t> turn_starts(const PointSpan& points, const Ellipse& e);

}  // namespace magcal
