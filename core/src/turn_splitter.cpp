// A log without azimuth labels into sets, one per complete roll turn.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "magcal/coverage.hpp"
#include "magcal/ellipse_fit.hpp"
#include "magcal/stream_parser.hpp"

namespace magcal {
namespace {

struct TurnShape {
  bool ok = false;
  Mat2 Qn = Mat2::Identity();  // shape: Q scaled to determinant 1
  Vec2 centre{0, 0};
  double radius = 0;
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : (v[m - 1] + v[m]) / 2;
}

std::string rows(unsigned long long a, unsigned long long b) { return std::to_string(a) + ".." + std::to_string(b); }

}  // namespace

Result<SampleSets> split_turns(const std::vector<ParsedSample>& samples, std::size_t max_sets) {
  using R = Result<SampleSets>;
  const std::size_t n = samples.size();
  if (n < 5) return R::failure(Status::too_few_samples, std::to_string(n) + " samples: no roll turn can be found in fewer than 5");
  std::vector<double> xy(2 * n);
  for (std::size_t i = 0; i < n; ++i) xy[2 * i] = samples[i].x, xy[2 * i + 1] = samples[i].y;
  const PointSpan all{xy.data(), n, nullptr};
  Error fe = check_finite(all);
  if (fe.status != Status::ok) return R::failure(std::move(fe));
  auto line_of = [&](std::size_t i) { return static_cast<unsigned long long>(samples[i].line); };
  const std::string all_rows = "rows " + rows(line_of(0), line_of(n - 1));

  // One ellipse for the phase: the turns of one plane share its shape, and
  // their centres differ from its centre by the azimuth offset only.
  Ellipse e;
  auto fit = fit_ellipse(all, FitMethod::direct);
  if (fit.ok()) {
    e = fit.value.ellipse;
  } else {
    auto c = circle_fit(all);
    if (!c.ok()) return R::failure(c.error.status, all_rows + ": no roll turns to find: " + c.error.message);
    e = c.value;
  }
  const std::vector<std::size_t> starts = turn_starts(all, e);
  if (starts.size() < 2) {
    char b[200];
    std::snprintf(b, sizeof b, ": no complete roll turn (the phase around their ellipse sweeps %.0f deg)",
                  std::abs(measure_coverage(all, e).swept_deg));
    return R::failure(Status::insufficient_coverage, all_rows + b);
  }
  const std::size_t turns = starts.size() - 1;
  if (turns > max_sets)
    return R::failure(Status::limit_exceeded, all_rows + ": " + std::to_string(turns) + " turns, more than the cap of " +
                                                  std::to_string(max_sets) + " sets");

  // Each turn's own ellipse against the median turn's.
  std::vector<TurnShape> shape(turns);
  std::vector<double> q00, q01, q11, cx, cy, rad;
  std::size_t longest = 0;
  for (std::size_t k = 0; k < turns; ++k) {
    const PointSpan p{xy.data() + 2 * starts[k], starts[k + 1] - starts[k], nullptr};
    longest = std::max(longest, p.count);
    auto f = fit_ellipse(p, FitMethod::direct);
    if (!f.ok()) continue;
    const Ellipse& t = f.value.ellipse;
    const double det = t.Q.determinant();
    if (!(det > 0) || !std::isfinite(det)) continue;
    shape[k] = {true, t.Q / std::sqrt(det), t.centre, t.mean_radius()};
    q00.push_back(shape[k].Qn(0, 0)), q01.push_back(shape[k].Qn(0, 1)), q11.push_back(shape[k].Qn(1, 1));
    cx.push_back(t.centre.x()), cy.push_back(t.centre.y()), rad.push_back(shape[k].radius);
  }
  std::vector<char> bad(turns + 1, 1);  // the last entry: the samples after the last complete turn
  if (!q00.empty()) {
    Mat2 Qm;
    Qm << median(q00), median(q01), median(q01), median(q11);
    const Vec2 cm(median(cx), median(cy));
    const double rm = median(rad);
    for (std::size_t k = 0; k < turns; ++k)
      bad[k] = !shape[k].ok || (shape[k].Qn - Qm).norm() > limits::turn_shape_tolerance ||
               (shape[k].centre - cm).norm() > limits::turn_centre_tolerance * rm;
  }
  // A tail longer than any turn is a stretch that never closed a turn
  // around this ellipse: another plane, or no rotation at all.
  bad[turns] = n - starts[turns] > longest;

  auto turn_rows = [&](std::size_t k0, std::size_t k1) {  // turns k0..k1-1 (k1 == turns + 1: with the tail)
    const std::size_t last = k1 > turns ? n - 1 : starts[k1] - 1;
    return rows(line_of(starts[k0]), line_of(last));
  };
  if (std::find(bad.begin(), bad.end(), 1) != bad.end()) {
    std::string broken;
    std::size_t best0 = 0, best1 = 0;
    for (std::size_t k = 0; k <= turns;) {
      std::size_t j = k;
      while (j <= turns && bad[j] == bad[k]) ++j;
      if (bad[k]) {
        if (broken.size() < 400) {
          broken += (broken.empty() ? "" : ", ") + std::string("rows ") + turn_rows(k, j);
          if (k < turns) broken += j > turns ? " (turn " + std::to_string(k + 1) + " on)" :
                                   " (turn" + (j - k > 1 ? "s " + std::to_string(k + 1) + "-" + std::to_string(j) :
                                                           " " + std::to_string(k + 1)) + ")";
          else broken += " (after the last turn)";
        }
      } else if (std::min(j, turns) > k && std::min(j, turns) - k > best1 - best0) {
        best0 = k, best1 = std::min(j, turns);
      }
      k = j;
    }
    std::string msg = all_rows + " do not lie on one ellipse (several rotation planes?): the fit breaks down at " + broken;
    if (best1 > best0) {
      const std::size_t last = starts[best1] - 1;
      msg += "; the longest stretch of turns that agree is turns " + std::to_string(best0 + 1) + "-" +
             std::to_string(best1) + ": select it with --rows " + std::to_string(line_of(starts[best0])) + ":" +
             std::to_string(line_of(last));
    } else {
      msg += "; no two turns agree: select one rotation with --rows FIRST:LAST";
    }
    return R::failure(Status::not_ellipse, msg);
  }

  SampleSets s;
  for (std::size_t k = 0; k < turns; ++k) {
    s.azimuth_deg.push_back(NAN);
    s.label.push_back("turn " + std::to_string(k + 1));
    s.xy.emplace_back(xy.begin() + 2 * starts[k], xy.begin() + 2 * starts[k + 1]);
    s.line.emplace_back();
    for (std::size_t i = starts[k]; i < starts[k + 1]; ++i) s.line.back().push_back(samples[i].line);
    s.first_line.push_back(samples[starts[k]].line);
    s.last_line.push_back(samples[starts[k + 1] - 1].line);
  }
  return R::success(std::move(s));
}

}  // namespace magcal
