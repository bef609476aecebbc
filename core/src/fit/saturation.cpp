// Clipped samples: a plateau at a rail, told apart from a curve's natural
// extreme (docs/method.md, section 5).
//
// Both look alike at first sight: one value repeated many times at a
// channel's minimum or maximum. A quantised, lightly noisy curve repeats its
// extreme value for as long as it stays within one step of it: around an
// extreme x = x0 - (r/2) phi^2, that is |phi| < sqrt(2 q / r), so the run
// holds about 2 sqrt(2 q / r) / dphi samples (q the step, r the ellipse's
// extent on that axis, dphi the phase step per sample); a slow roll at a
// coarse ADC gives runs of five to ten. What a clipped run has and a natural
// extreme has not is a curve that would go beyond it: fitted to the samples
// off the plateau, the ellipse reaches past the plateau value by far more
// than the noise and one step. That is the test.
#include <algorithm>
#include <cmath>

#include "fit/robust.hpp"
#include "magcal/ellipse_fit.hpp"
#include "magcal/limits.hpp"

namespace magcal::detail {

namespace {

struct Plateau {
  int axis = 0;
  bool high = false;
  double value = 0;
  std::size_t count = 0, longest_run = 0;
};

// The smallest positive difference between distinct values of a channel:
// the ADC step when the samples are quantised (any scale: counts or gauss).
double quantum(const PointSpan& p, int axis) {
  std::vector<double> v;
  v.reserve(p.count);
  for (std::size_t i = 0; i < p.count; ++i) v.push_back(p.xy[2 * i + axis]);
  std::sort(v.begin(), v.end());
  double q = INFINITY;
  for (std::size_t i = 1; i < v.size(); ++i)
    if (v[i] > v[i - 1]) q = std::min(q, v[i] - v[i - 1]);
  return std::isfinite(q) ? q : 0;
}

}  // namespace

std::size_t mark_saturated(const PointSpan& p, double low, double high, std::vector<std::uint8_t>& mask) {
  std::size_t marked = 0;
  if (low < high) {
    for (std::size_t i = 0; i < p.count; ++i) {
      const double x = p.xy[2 * i], y = p.xy[2 * i + 1];
      if (x <= low || x >= high || y <= low || y >= high) marked += mask[i] == 0, mask[i] = 1;
    }
    return marked;
  }
  // Samples excluded by the caller take no part (neither as plateau nor as curve).
  for (std::size_t i = 0; i < p.count; ++i)
    if (!p.used(i)) mask[i] = 1;
  // Candidates: a channel's extreme value held by many samples, with a run
  // of consecutive ones. Noise alone rarely repeats an extreme in a row.
  const std::size_t min_total = std::max<std::size_t>(limits::saturation_min_samples, p.count / 100);
  std::vector<Plateau> cand;
  for (int axis = 0; axis < 2; ++axis) {
    double lo = INFINITY, hi = -INFINITY;
    for (std::size_t i = 0; i < p.count; ++i) {
      if (mask[i]) continue;
      lo = std::min(lo, p.xy[2 * i + axis]), hi = std::max(hi, p.xy[2 * i + axis]);
    }
    if (!(lo <= hi)) continue;  // no sample left
    if (lo == hi) {
      // A channel that never moves carries no turn: one long plateau.
      Plateau c;
      c.axis = axis, c.value = lo;
      for (std::size_t i = 0; i < p.count; ++i) c.count += !mask[i];
      c.longest_run = c.count;
      if (c.count >= min_total) cand.push_back(c);
      continue;
    }
    for (bool is_high : {false, true}) {
      Plateau c;
      c.axis = axis, c.high = is_high, c.value = is_high ? hi : lo;
      std::size_t run = 0;
      for (std::size_t i = 0; i < p.count; ++i) {
        const bool at = !mask[i] && p.xy[2 * i + axis] == c.value;
        c.count += at;
        run = at ? run + 1 : 0;
        c.longest_run = std::max(c.longest_run, run);
      }
      if (c.count >= min_total && c.longest_run >= limits::saturation_min_run) cand.push_back(c);
    }
  }
  if (cand.empty()) return 0;
  // The curve the other samples describe: fitted with every candidate
  // plateau left out (a clipped arc would pull it towards the rail).
  std::vector<std::uint8_t> off = mask;
  for (std::size_t i = 0; i < p.count; ++i)
    for (const Plateau& c : cand)
      if (!off[i] && p.xy[2 * i + c.axis] == c.value) off[i] = 1;
  // Robustly: outliers would widen the residual and hide a short plateau.
  const PointSpan rest{p.xy, p.count, off.data()};
  const Result<EllipseFit> f = robust_fit(rest, off, FitMethod::taubin, 5.0, 1, nullptr);
  std::vector<const Plateau*> clipped;
  if (f.ok()) {
    const Ellipse& e = f.value.ellipse;
    const Mat2 Qi = e.Q.inverse();
    const double sigma = f.value.rms_geometric;
    for (const Plateau& c : cand) {
      // Extent of the ellipse along the axis: sqrt((Q^-1)_aa) from its centre.
      const double ext = std::sqrt(std::max(Qi(c.axis, c.axis), 0.0));
      const double reach = c.high ? e.centre(c.axis) + ext - c.value : c.value - (e.centre(c.axis) - ext);
      const double margin = limits::saturation_margin_sigma * sigma + quantum(p, c.axis);
      if (std::isfinite(reach) && reach > margin) clipped.push_back(&c);
    }
  } else {
    // No curve to compare with (too little left off the plateaus): a
    // plateau holding as many samples as the rest of the set cannot be the
    // extreme of a smooth turn.
    for (const Plateau& c : cand)
      if (c.count * 10 >= p.count) clipped.push_back(&c);
  }
  for (const Plateau* c : clipped)
    for (std::size_t i = 0; i < p.count; ++i)
      if (!mask[i] && p.xy[2 * i + c->axis] == c->value) mask[i] = 1, ++marked;
  return marked;
}

}  // namespace magcal::detail
