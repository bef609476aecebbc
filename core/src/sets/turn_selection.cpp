#include "magcal/turn_selection.hpp"

#include <algorithm>

#include "magcal/ellipse.hpp"
#include "magcal/moments.hpp"

namespace magcal {

std::optional<SampleRange> selected_range(const TurnSelection& s, std::size_t turns,
                                          const std::vector<std::size_t>& starts, std::size_t count) noexcept {
  if (s.all) return SampleRange{0, count};
  const std::size_t k = s.turn;
  if (k >= turns || k >= starts.size()) return std::nullopt;
  return SampleRange{starts[k], k + 1 < starts.size() ? starts[k + 1] : count};
}

SessionSetSelection select_session_samples(const PointSpan& points, const TurnSelection& s, FitMethod method) {
  SessionSetSelection out;
  out.coverage.largest_gap_deg = 360;
  if (points.count < session_min_fit_samples || method == FitMethod::geometric) return out;
  Moments m;
  for (std::size_t i = 0; i < points.count; i += session_fit_chunk) {
    const std::size_t n = std::min(session_fit_chunk, points.count - i);
    m.add(PointSpan{points.xy + 2 * i, n, nullptr});
  }
  const Result<EllipseFit> fit = fit_ellipse_moments(m, method);
  if (!fit.ok()) return out;
  // The ellipse from its parameters, as the capture passes the live fit on
  // to coverage and turn detection (its Q recomputed from them).
  const Ellipse& f = fit.value.ellipse;
  const Ellipse e = make_ellipse(f.centre, f.semi_major, f.semi_minor, f.angle_deg);
  out.fitted = true;
  out.coverage = measure_coverage(points, e);
  out.turn_starts = turn_starts(points, e);
  out.range = selected_range(s, out.coverage.turns, out.turn_starts, points.count);
  return out;
}

}  // namespace magcal
