// Which samples of one azimuth of a capture session a calibration uses: all
// of them, or one complete turn. The rule of the "magcal.session" document
// (docs/usage.md, "Capture sessions"), shared by the CLIs that read a session file
// and by the capture session of the JS package, which applies it live.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "magcal/coverage.hpp"
#include "magcal/ellipse_fit.hpp"
#include "magcal/geometry.hpp"

namespace magcal {

// What a set contributes: every sample, or the complete turn of 0-based
// index `turn`.
struct TurnSelection {
  bool all = true;
  std::size_t turn = 0;
};

// Sample indices [first, end) of a set.
struct SampleRange {
  std::size_t first = 0;
  std::size_t end = 0;
};

// The rule: [0, count) for `all`; for turn k, from starts[k] to the next
// start (the last turn ends at count), or nullopt when the set has no turn k
// yet (k >= turns or k >= starts.size()). `turns` and `starts` are
// measure_coverage's and turn_starts' of the set's samples. Pure.
std::optional<SampleRange> selected_range(const TurnSelection& s, std::size_t turns,
                                          const std::vector<std::size_t>& starts, std::size_t count) noexcept;

// Fewest samples the live fit of a set is tried on (a conic has 5 unknowns).
inline constexpr std::size_t session_min_fit_samples = 6;
// The live fit's moments are summed this many samples at a time (a batch's
// sums are rounded once, so the chunk is part of the result): the JS
// capture session rebuilds a restored set in the same chunks.
inline constexpr std::size_t session_fit_chunk = 100'000;

// One set of a session measured as the capture measures it: the ellipse of
// `method` (a moments fit: lsq, direct, taubin or lsq_origin) fitted to
// all its samples, coverage and turn starts around it, and the selected
// range. Without a fit (too few samples, or the fit failed) nothing is
// covered and there is no turn.
struct SessionSetSelection {
  bool fitted = false;
  Coverage coverage;                     // covered_deg 0, largest_gap_deg 360 when not fitted
  std::vector<std::size_t> turn_starts;  // empty when not fitted
  std::optional<SampleRange> range;      // selected_range(), nullopt when not fitted

  // True when the set gives a calibration samples: a complete turn exists
  // and the selection is a non-empty range of them.
  bool usable() const noexcept { return coverage.turns >= 1 && range && range->end > range->first; }
};

// Measures one set (points in the input's units; excluded samples are not
// expected: every sample of a session counts). Thread safe; allocates the
// turn starts. `method` geometric (no moments fit) is never fitted.
SessionSetSelection select_session_samples(const PointSpan& points, const TurnSelection& s, FitMethod method);

}  // namespace magcal
