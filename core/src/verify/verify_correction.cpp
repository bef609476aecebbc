// The deviation correction of verify (DeviationCorrection in
// magcal/verify.hpp): harmonics of the calibrated roll fitted to the errors
// left, their order chosen on held-out samples, so that a correction never
// follows the noise of the capture it was fitted on.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "util/turn_counter.hpp"
#include "verify/verify_stats.hpp"

namespace magcal::detail {
namespace {

// At most 2 * 8 + 1 unknowns: plain arrays and a hand-written Cholesky keep
// the code small (Eigen's dynamic-size decompositions cost the wasm module
// 16 KB gzip here).
constexpr int kMaxTerms = 2 * verify_max_correction_order + 1;
struct Vec {
  int n = 0;
  double v[kMaxTerms] = {};
  double dot(const Vec& o) const {
    double s = 0;
    for (int q = 0; q < n; ++q) s += v[q] * o.v[q];
    return s;
  }
};

Vec terms(double roll_deg, int order) {
  Vec f;
  f.n = 2 * order + 1;
  f.v[0] = 1;
  const double r = roll_deg * kRadPerDeg;
  for (int k = 1; k <= order; ++k) f.v[2 * k - 1] = std::sin(k * r), f.v[2 * k] = std::cos(k * r);
  return f;
}

// Least squares of r on the terms over the samples `use` says: the normal
// equations scaled to a unit diagonal, by Cholesky; false when a pivot falls
// below 1e-9 (the columns dependent to about 3e-5) or a column is empty.
template <class Use>
bool fit(const std::vector<double>& roll, const std::vector<double>& r, const std::vector<std::vector<std::size_t>>& sets,
         int order, Use use, Vec* coef) {
  const int p = 2 * order + 1;
  double a[kMaxTerms][kMaxTerms] = {}, b[kMaxTerms] = {};
  for (std::size_t k = 0; k < sets.size(); ++k)
    for (std::size_t j = 0; j < sets[k].size(); ++j) {
      if (!use(k, j)) continue;
      const std::size_t i = sets[k][j];
      const Vec f = terms(roll[i], order);
      for (int u = 0; u < p; ++u) {
        b[u] += f.v[u] * r[i];
        for (int w = 0; w <= u; ++w) a[u][w] += f.v[u] * f.v[w];
      }
    }
  double d[kMaxTerms];
  for (int u = 0; u < p; ++u) {
    if (!(a[u][u] > 0)) return false;
    d[u] = 1 / std::sqrt(a[u][u]);
  }
  for (int u = 0; u < p; ++u) {
    b[u] *= d[u];
    for (int w = 0; w <= u; ++w) a[u][w] *= d[u] * d[w];
  }
  for (int u = 0; u < p; ++u) {  // a = L L^T, L in the lower triangle
    for (int w = 0; w <= u; ++w) {
      double sum = a[u][w];
      for (int q = 0; q < w; ++q) sum -= a[u][q] * a[w][q];
      if (u == w) {
        if (!(sum > 1e-9)) return false;
        a[u][u] = std::sqrt(sum);
      } else {
        a[u][w] = sum / a[w][w];
      }
    }
  }
  double y[kMaxTerms];
  for (int u = 0; u < p; ++u) {
    double sum = b[u];
    for (int q = 0; q < u; ++q) sum -= a[u][q] * y[q];
    y[u] = sum / a[u][u];
  }
  coef->n = p;
  for (int u = p - 1; u >= 0; --u) {
    double sum = y[u];
    for (int q = u + 1; q < p; ++q) sum -= a[q][u] * coef->v[q];
    coef->v[u] = sum / a[u][u];
  }
  for (int u = 0; u < p; ++u) {
    coef->v[u] *= d[u];
    if (!std::isfinite(coef->v[u])) return false;
  }
  return true;
}

// The turn of each sample of one set, in sample order: 0 until the
// calibrated roll has swept a full turn from the first sample, then 1, and
// so on, by the coverage's rule (util/turn_counter.hpp), so that each
// held-out turn covers the circle once whichever way the hand turned.
std::vector<std::size_t> turn_of_samples(const std::vector<double>& roll, const std::vector<std::size_t>& set) {
  std::vector<std::size_t> turn(set.size(), 0);
  TurnCounter turns;
  std::size_t started = 0;  // turns begun so far
  for (std::size_t j = 0; j < set.size(); ++j) {
    if (turns.start(wrap_deg(roll[set[j]]) * (M_PI / 180))) ++started;
    turn[j] = started == 0 ? 0 : started - 1;
  }
  return turn;
}

}  // namespace

DeviationCorrection fit_correction(const std::vector<double>& roll, const std::vector<double>& e,
                                   const std::vector<double>& r, const std::vector<std::vector<std::size_t>>& sets,
                                   int bins) {
  DeviationCorrection c;
  std::size_t n = 0;
  for (const auto& s : sets) n += s.size();
  // Folds: each azimuth's samples, or with one azimuth each turn. A
  // correction claims that the deviation repeats; only a part the fit did
  // not see can show that, and blocks of one turn cannot (a gap of that
  // turn is interpolated from its neighbours, the next turn may differ).
  const bool by_set = sets.size() >= 2;
  const std::vector<std::size_t> turn = by_set ? std::vector<std::size_t>() : turn_of_samples(roll, sets[0]);
  const std::size_t folds = by_set ? sets.size() : (turn.empty() ? 0 : turn.back() + 1);
  auto fold_of = [&](std::size_t k, std::size_t j) { return by_set ? k : turn[j]; };
  // At least 10 samples per unknown of the highest order tried.
  int max_order = verify_max_correction_order;
  while (max_order >= 2 && static_cast<std::size_t>(2 * max_order + 1) * 10 > n) --max_order;
  if (max_order < 2) {
    c.reason = "too few samples for a correction of order 2 (" + std::to_string(n) + "; 50 needed)";
    return c;
  }
  if (folds < 2) {
    c.reason = "one azimuth and less than two turns: nothing held out can show that a deviation repeats (capture two "
               "turns or two azimuths)";
    return c;
  }
  // Order 0 (the constant alone: no correction of the roll, the zero being
  // outside the correction's reach) is tried first, and a harmonic order is
  // taken only where it predicts the held-out samples better: a deviation
  // that is not a function of the roll the same way on every held-out part
  // (a deviation that turns with the heading, a hand's wobble, the
  // reference's own drift, the noise) gets no correction.
  double best = std::numeric_limits<double>::infinity();
  for (int order = 0; order <= max_order; order = order == 0 ? 2 : order + 1) {
    double ss = 0;
    std::size_t m = 0;
    bool ok = true;
    for (std::size_t f = 0; f < folds && ok; ++f) {
      Vec coef;
      ok = fit(roll, r, sets, order, [&](std::size_t k, std::size_t j) { return fold_of(k, j) != f; }, &coef);
      for (std::size_t k = 0; k < sets.size() && ok; ++k)
        for (std::size_t j = 0; j < sets[k].size(); ++j) {
          if (fold_of(k, j) != f) continue;
          const std::size_t i = sets[k][j];
          const double d = r[i] - terms(roll[i], order).dot(coef);
          ss += d * d;
          ++m;
        }
    }
    const double rms = ok && m > 0 ? std::sqrt(ss / static_cast<double>(m)) : std::numeric_limits<double>::quiet_NaN();
    c.held_out_order.push_back(order);
    c.held_out_rms_deg.push_back(rms);
    if (rms < best) best = rms, c.order = order;
  }
  Vec coef;
  if (c.order == 0 && std::isfinite(best)) {
    c.reason = "no harmonic order predicts held-out samples better than none (the deviation is not a function of "
               "the roll on this capture): no correction";
    return c;
  }
  if (c.order == 0 || !fit(roll, r, sets, c.order, [](std::size_t, std::size_t) { return true; }, &coef)) {
    c.order = 0;
    c.reason = "the calibrated rolls do not span enough of a turn for a correction of order 2";
    return c;
  }
  c.fitted = true;
  c.constant_deg = coef.v[0];
  for (int k = 1; k <= c.order; ++k) c.sin_deg.push_back(coef.v[2 * k - 1]), c.cos_deg.push_back(coef.v[2 * k]);
  const double width = 360.0 / bins;
  ErrorAccumulator all;
  std::vector<ErrorAccumulator> card(static_cast<std::size_t>(bins));
  for (const auto& s : sets)
    for (std::size_t i : s) {
      const double f = terms(roll[i], c.order).dot(coef);
      const double t = roll[i] - 360 * std::floor(roll[i] / 360);
      all.add(wrap_deg(e[i] - f), r[i] - f);
      card[std::min<std::size_t>(card.size() - 1, static_cast<std::size_t>(t / width))].add(wrap_deg(e[i] - f), r[i] - f);
    }
  c.overall = all.result();
  for (std::size_t b = 0; b < card.size(); ++b) c.card.push_back({b * width, (b + 1) * width, card[b].result()});
  return c;
}

}  // namespace magcal::detail
