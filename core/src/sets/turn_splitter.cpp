// A log without azimuth labels into sets, one per complete roll turn.
//
// The turns of one rotation plane share the ellipse's shape, but not its
// centre: the field along the roll axis couples in, so each heading's turn
// is centred elsewhere (the azimuth offset, about a tenth of the radius
// between headings). The splitter therefore places the turn boundaries
// where the centre moves: in the frame where the all-sample ellipse is a
// circle, each turn is a circle of its own centre, and the boundaries are
// the partition of the log into runs of one turn each (and samples left
// out) whose circle fits leave the least residual (dynamic programming over
// the prefix sums of the samples' moments). Then every turn's own ellipse
// is checked against the others': another rotation plane differs in shape,
// or its centre jumps.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include <Eigen/Dense>

#include "magcal/compensation.hpp"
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
  double residual = 0;  // RMS distance from its own ellipse over its radius
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : (v[m - 1] + v[m]) / 2;
}

std::string rows(unsigned long long a, unsigned long long b) { return std::to_string(a) + ".." + std::to_string(b); }

constexpr double kVarianceFloor = 1e-12;  // (a millionth of the whitened radius)^2

// Prefix sums of the whitened samples' moments, so that Kasa's circle fit
// (|u|^2 + D u_x + E u_y + F = 0 in least squares) of any run of samples,
// and its residual, cost the same whatever the run's length. Kept at every
// `grid`-th sample (and the last), where runs start and end: a dense log
// holds a few sums per degree of phase, not ten doubles per sample.
class RunFits {
 public:
  RunFits(const std::vector<Vec2>& u, std::size_t grid) : grid_(grid), n_(u.size()) {
    std::array<double, 10> sum;
    sum.fill(0);
    s_.push_back(sum);
    for (std::size_t i = 0; i < u.size(); ++i) {
      const double x = u[i].x(), y = u[i].y(), z = x * x + y * y;
      const std::array<double, 10> m = {1, x, y, x * x, x * y, y * y, z, z * x, z * y, z * z};
      for (int k = 0; k < 10; ++k) sum[k] += m[k];
      if ((i + 1) % grid_ == 0 || i + 1 == u.size()) s_.push_back(sum);
    }
  }
  std::size_t grid() const { return grid_; }
  bool on_grid(std::size_t i) const { return i == n_ || i % grid_ == 0; }
  // The algebraic residual sum of squares of samples [a, b), both on the
  // grid; infinity when no circle fits them.
  double rss(std::size_t a, std::size_t b) const {
    std::array<double, 10> d;
    const std::array<double, 10>&sb = s_[at(b)], &sa = s_[at(a)];
    for (int k = 0; k < 10; ++k) d[k] = sb[k] - sa[k];
    if (d[0] < 5) return kInf;
    Eigen::Matrix3d M;
    M << d[3], d[4], d[1], d[4], d[5], d[2], d[1], d[2], d[0];
    const Eigen::Vector3d g(d[7], d[8], d[6]);
    const Eigen::LDLT<Eigen::Matrix3d> l(M);
    if (l.info() != Eigen::Success || !(l.rcond() > 1e-12)) return kInf;
    const Eigen::Vector3d p = -l.solve(g);
    const double r = d[9] + p.dot(g);  // at the optimum: sum z^2 + p . g
    return std::isfinite(r) ? std::max(r, 0.0) : kInf;
  }
  static constexpr double kInf = std::numeric_limits<double>::infinity();

 private:
  std::size_t at(std::size_t i) const { return i == n_ ? s_.size() - 1 : i / grid_; }
  std::size_t grid_, n_;
  std::vector<std::array<double, 10>> s_;
};

// The grid of run boundaries: about a degree of phase (every sample on
// captures of up to 360 per turn), so a dense log costs what a sparse one
// does and its turns are placed to a degree.
std::size_t grid_of(double step) {
  return std::max<std::size_t>(1, static_cast<std::size_t>((M_PI / 180) / std::max(step, 1e-12)));
}

// One run of the partition: a turn, or samples left out.
struct Piece {
  std::size_t first, end;  // samples [first, end)
  bool turn;
};

// The partition of samples [0, n) into turns (runs sweeping one turn of
// the unwrapped phase `phi`, within the tolerances below) and samples left
// out, that minimises the turns' circle residuals over the noise variance
// plus kLeftOut per sample left out: a sample is left out only where no
// turn's circle explains it (between turns, after the last).
std::vector<Piece> partition(const RunFits& fits, const std::vector<double>& phi, double noise_var, double step) {
  const std::size_t n = phi.size();
  constexpr double kLeftOut = 9;  // a 3-sigma residual
  // A turn sweeps one turn, short by at most what Coverage::turns allows
  // (turn_closure_deg), or runs a little past.
  const double deg = M_PI / 180;
  const double lo = 2 * M_PI - turn_closure_deg(step / deg) * deg, hi = 2 * M_PI + 15 * deg;
  // The phase's running extremes in its direction, monotonic: where a run
  // from sample a first sweeps lo, and last stays within hi.
  const double dir = phi.back() >= phi.front() ? 1 : -1;
  std::vector<double> reach(n);
  for (std::size_t i = 0; i < n; ++i) reach[i] = std::max(i ? reach[i - 1] : -RunFits::kInf, dir * phi[i]);
  std::vector<double> best(n + 1, RunFits::kInf);
  std::vector<std::size_t> from(n + 1, 0);
  std::vector<char> was_turn(n + 1, 0);
  best[0] = 0;
  const std::size_t grid = fits.grid();
  auto on_grid = [&](std::size_t b) { return fits.on_grid(b); };
  constexpr std::size_t kCandidates = 64;  // ends tried per start (more are strided)
  for (std::size_t a = 0; a < n; a += grid) {
    if (!(best[a] < RunFits::kInf)) continue;
    const std::size_t next = std::min(n, a + grid);
    if (best[a] + kLeftOut * static_cast<double>(next - a) < best[next])
      best[next] = best[a] + kLeftOut * static_cast<double>(next - a), from[next] = a, was_turn[next] = 0;
    const double base = dir * phi[a];
    // Ends b (exclusive): the run's last sample b - 1 has swept [lo, hi].
    const auto b0 = std::lower_bound(reach.begin() + static_cast<std::ptrdiff_t>(a), reach.end(), base + lo);
    const auto b1 = std::upper_bound(b0, reach.end(), base + hi);
    if (b0 == reach.end()) continue;
    std::size_t first_end = static_cast<std::size_t>(b0 - reach.begin()) + 1;
    const std::size_t last_end = static_cast<std::size_t>(b1 - reach.begin());
    while (first_end <= last_end && !on_grid(first_end)) ++first_end;
    if (last_end < first_end) continue;
    const std::size_t span = (last_end - first_end) / grid + 1;
    const std::size_t stride = grid * std::max<std::size_t>(1, span / kCandidates);
    for (std::size_t b = first_end; b <= last_end; b = b + stride > n && b < n ? n : b + stride) {
      if (!on_grid(b)) continue;
      // The run's own sweep, not only its reach: a phase that swings back
      // and forth (a tumble) reaches a turn without going round once.
      const double swept = dir * (phi[b - 1] - phi[a]);
      if (swept < lo || swept > hi) continue;
      // Where two headings' circles cross, their samples fit either: the
      // tie goes to turns of one whole turn (one step short of 360 deg), at
      // the cost of a sample's residual per step (or degree, on dense logs)
      // away from it, squared.
      const double off = (swept - (2 * M_PI - step)) / std::max(step, deg);
      const double c = best[a] + fits.rss(a, b) / noise_var + off * off;
      if (c < best[b]) best[b] = c, from[b] = a, was_turn[b] = 1;
    }
  }
  std::vector<Piece> pieces;
  for (std::size_t b = n; b > 0;) {
    const std::size_t a = from[b];
    if (!pieces.empty() && !was_turn[b] && !pieces.back().turn) pieces.back().first = a;
    else pieces.push_back({a, b, was_turn[b] != 0});
    b = a;
  }
  std::reverse(pieces.begin(), pieces.end());
  return pieces;
}

// A first variance of the circle fits' residuals, from runs of one turn of
// the phase taken in order: the median over them of the residual per
// degree of freedom. A run that straddles two headings' turns inflates it,
// which only makes leaving samples out dearer in the first partition; the
// variance is measured again on the turns it finds. Floored at a millionth
// of the radius, squared, so noiseless data still divide.
double first_variance(const RunFits& fits, const std::vector<double>& phi) {
  std::vector<double> v;
  for (std::size_t a = 0, b = 1; b <= phi.size(); ++b) {
    if (b < phi.size() && (!fits.on_grid(b) || std::abs(phi[b] - phi[a]) < 2 * M_PI)) continue;
    if (b - a >= 6) {
      const double r = fits.rss(a, b);
      if (r < RunFits::kInf) v.push_back(r / static_cast<double>(b - a - 3));
    }
    a = b;
  }
  return std::max(v.empty() ? 0.0 : median(v), kVarianceFloor);
}

// The turns of samples [from, to) of `xy` and the samples left out, as
// pieces in order (empty when no turn is complete); *swept gets the phase's
// sweep around their ellipse (NaN when they go round no centre). A piece
// that goes round its own ellipse one and a half times or more is several turns the
// all-sample ellipse did not tell apart (another plane's, whose loops do
// not enclose its centre): it is split again in its own frame.
std::vector<Piece> find_pieces(const std::vector<double>& xy, std::size_t from, std::size_t to, int depth, double* swept) {
  const std::size_t n = to - from;
  const PointSpan all{xy.data() + 2 * from, n, nullptr};
  *swept = NAN;
  // One ellipse for the frame and the phase: the turns of one plane share
  // its shape, and their centres differ from its centre by the azimuth offset.
  Ellipse e;
  auto fit = fit_ellipse(all, FitMethod::direct);
  if (fit.ok()) {
    e = fit.value.ellipse;
  } else {
    auto c = circle_fit(all);
    if (!c.ok()) return {};
    e = c.value;
  }
  const Mat2 W = compensation_matrix(e.Q, 1.0, KForm::symmetric);
  std::vector<Vec2> u(n);
  std::vector<double> phi(n), steps;
  for (std::size_t i = 0; i < n; ++i) {
    u[i] = W * (all.at(i) - e.centre);
    const double a = std::atan2(u[i].y(), u[i].x());
    if (i == 0) {
      phi[i] = a;
      continue;
    }
    const double d = std::remainder(a - std::remainder(phi[i - 1], 2 * M_PI), 2 * M_PI);
    phi[i] = phi[i - 1] + d;
    steps.push_back(std::abs(d));
  }
  if (!std::all_of(phi.begin(), phi.end(), [](double v) { return std::isfinite(v); })) return {};
  *swept = phi.back() - phi.front();
  const double step = median(steps);
  if (std::abs(*swept) < 2 * M_PI - turn_closure_deg(step * 180 / M_PI) * M_PI / 180) return {};
  const RunFits fits(u, grid_of(step));
  u = {};
  std::vector<Piece> pieces = partition(fits, phi, first_variance(fits, phi), step);
  // Again with the variance of the turns found: their residuals are the
  // noise and how far the turns depart from the all-sample shape.
  std::vector<double> turn_var;
  for (const Piece& p : pieces)
    if (p.turn && p.end - p.first > 3) turn_var.push_back(fits.rss(p.first, p.end) / static_cast<double>(p.end - p.first - 3));
  if (!turn_var.empty()) pieces = partition(fits, phi, std::max(median(turn_var), kVarianceFloor), step);
  std::vector<Piece> out;
  bool any_turn = false;
  for (Piece p : pieces) {
    p.first += from, p.end += from;
    if (p.turn && depth < 3) {
      const PointSpan q{xy.data() + 2 * p.first, p.end - p.first, nullptr};
      auto own = fit_ellipse(q, FitMethod::direct);
      if (own.ok() && std::abs(measure_coverage(q, own.value.ellipse).swept_deg) >= 720 - 180) {
        double sub_swept;
        const std::vector<Piece> sub = find_pieces(xy, p.first, p.end, depth + 1, &sub_swept);
        if (!sub.empty()) {
          out.insert(out.end(), sub.begin(), sub.end());
          any_turn = true;
          continue;
        }
      }
    }
    any_turn = any_turn || p.turn;
    out.push_back(p);
  }
  if (!any_turn) return {};
  return out;
}

Result<SampleSets> split(const std::vector<ParsedSample>& samples, std::size_t max_sets, bool suggest);

// Whether the samples of lines [first, last] split cleanly on their own:
// a --rows suggestion is made only when taking it works.
bool splits_alone(const std::vector<ParsedSample>& samples, std::uint64_t first, std::uint64_t last, std::size_t max_sets) {
  std::vector<ParsedSample> part;
  for (const ParsedSample& s : samples)
    if (s.line >= first && s.line <= last) part.push_back(s);
  return split(part, max_sets, false).ok();
}

Result<SampleSets> split(const std::vector<ParsedSample>& samples, std::size_t max_sets, bool suggest) {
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
  double swept;
  const std::vector<Piece> pieces = find_pieces(xy, 0, n, 0, &swept);
  if (!std::isfinite(swept))
    return R::failure(Status::degenerate, all_rows + ": no roll turns to find: the samples do not go round a centre");
  if (pieces.empty()) {
    char b[200];
    std::snprintf(b, sizeof b, ": no complete roll turn (the phase around their ellipse sweeps %.0f deg%s)",
                  std::abs(swept) * 180 / M_PI, std::abs(swept) >= 2 * M_PI * (350.0 / 360) ? ", but no stretch of it one turn" : "");
    return R::failure(Status::insufficient_coverage, all_rows + b);
  }
  std::size_t turns = 0, longest = 0;
  for (const Piece& p : pieces)
    if (p.turn) ++turns, longest = std::max(longest, p.end - p.first);
  if (turns > max_sets)
    return R::failure(Status::limit_exceeded, all_rows + ": " + std::to_string(turns) + " turns, more than the cap of " +
                                                  std::to_string(max_sets) + " sets");

  // Each turn's own ellipse. The turns of one plane follow each other with
  // the same shape, the centre moving a little from heading to heading (the
  // azimuth offset); another plane's turn breaks that run with its shape or
  // a jump of its centre. The largest run of agreeing turns is the plane;
  // within it each turn is also held to the run's median shape and centre
  // (a plane that changes slowly), and a turn whose samples lie far from its
  // own ellipse belongs to no plane.
  std::vector<TurnShape> shape(pieces.size());
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    if (!pieces[k].turn) continue;
    const PointSpan p{xy.data() + 2 * pieces[k].first, pieces[k].end - pieces[k].first, nullptr};
    auto f = fit_ellipse(p, FitMethod::direct);
    if (!f.ok()) continue;
    const Ellipse& t = f.value.ellipse;
    const double det = t.Q.determinant();
    if (!(det > 0) || !std::isfinite(det)) continue;
    shape[k] = {true, t.Q / std::sqrt(det), t.centre, t.mean_radius(), f.value.rms_geometric / t.mean_radius()};
  }
  // A stretch left out that is longer than any turn never closed a turn
  // around this ellipse: another plane, or no rotation at all.
  std::vector<char> bad(pieces.size(), 0);
  for (std::size_t k = 0; k < pieces.size(); ++k)
    bad[k] = pieces[k].turn ? !shape[k].ok || !(shape[k].residual <= limits::turn_residual_tolerance)
                            : pieces[k].end - pieces[k].first > longest;
  std::vector<std::size_t> run_of(pieces.size(), 0);  // 0: in no run
  std::vector<std::size_t> run_turns{0};
  const TurnShape* prev = nullptr;
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    if (bad[k]) prev = nullptr;
    if (bad[k] || !pieces[k].turn) continue;
    const TurnShape& t = shape[k];
    const double r = std::max(t.radius, prev ? prev->radius : 0.0);
    // Two turns may each lie the tolerance off the plane's shape.
    if (!prev || (t.Qn - prev->Qn).norm() > 2 * limits::turn_shape_tolerance ||
        (t.centre - prev->centre).norm() > limits::turn_centre_step_tolerance * r)
      run_turns.push_back(0);
    run_of[k] = run_turns.size() - 1;
    ++run_turns.back();
    prev = &t;
  }
  const std::size_t plane = static_cast<std::size_t>(std::max_element(run_turns.begin(), run_turns.end()) - run_turns.begin());
  std::vector<double> q00, q01, q11, cx, cy, rad;
  for (std::size_t k = 0; k < pieces.size(); ++k)
    if (plane > 0 && run_of[k] == plane) {
      const TurnShape& t = shape[k];
      q00.push_back(t.Qn(0, 0)), q01.push_back(t.Qn(0, 1)), q11.push_back(t.Qn(1, 1));
      cx.push_back(t.centre.x()), cy.push_back(t.centre.y()), rad.push_back(t.radius);
    }
  if (!q00.empty()) {
    Mat2 Qm;
    Qm << median(q00), median(q01), median(q01), median(q11);
    const Vec2 cm(median(cx), median(cy));
    const double rm = median(rad);
    for (std::size_t k = 0; k < pieces.size(); ++k)
      if (pieces[k].turn && !bad[k])
        bad[k] = run_of[k] != plane || (shape[k].Qn - Qm).norm() > limits::turn_shape_tolerance ||
                 (shape[k].centre - cm).norm() > limits::turn_centre_tolerance * rm;
  }

  if (std::find(bad.begin(), bad.end(), 1) != bad.end()) {
    std::string broken;
    std::vector<std::size_t> turn_no(pieces.size(), 0);
    for (std::size_t k = 0, t = 0; k < pieces.size(); ++k)
      if (pieces[k].turn) turn_no[k] = ++t;
    std::size_t best0 = 0, best1 = 0, best_turns = 0;  // the longest run of agreeing turns: pieces [best0, best1)
    for (std::size_t k = 0; k < pieces.size();) {
      std::size_t j = k;
      while (j < pieces.size() && bad[j] == bad[k]) ++j;
      if (bad[k]) {
        if (broken.size() < 400) {
          const std::size_t t0 = turn_no[k], t1 = turn_no[j - 1];
          std::string what;
          if (t0 && t1) what = t0 == t1 ? " (turn " + std::to_string(t0) + ")"
                                        : " (turns " + std::to_string(t0) + "-" + std::to_string(t1) + ")";
          else if (j == pieces.size()) what = " (after the last turn)";
          else what = " (between turns)";
          broken += (broken.empty() ? "" : ", ") + std::string("rows ") +
                    rows(line_of(pieces[k].first), line_of(pieces[j - 1].end - 1)) + what;
        }
      } else {
        std::size_t first = k, last = j;  // the run without the samples left out at its ends
        while (first < last && !pieces[first].turn) ++first;
        while (last > first && !pieces[last - 1].turn) --last;
        std::size_t count = 0;
        for (std::size_t i = first; i < last; ++i) count += pieces[i].turn;
        if (count > best_turns) best0 = first, best1 = last, best_turns = count;
      }
      k = j;
    }
    std::string msg = all_rows + " do not lie on one ellipse (several rotation planes?): the fit breaks down at " + broken;
    const bool works = suggest && best_turns >= 2 &&
                       splits_alone(samples, line_of(pieces[best0].first), line_of(pieces[best1 - 1].end - 1), max_sets);
    if (works) {
      msg += "; the longest stretch of turns that agree is turns " + std::to_string(turn_no[best0]) + "-" +
             std::to_string(turn_no[best1 - 1]) + ": select it with --rows " + std::to_string(line_of(pieces[best0].first)) +
             ":" + std::to_string(line_of(pieces[best1 - 1].end - 1));
    } else {
      msg += best_turns >= 2 ? "; no stretch of turns splits cleanly on its own: select one rotation with --rows FIRST:LAST"
                             : "; no two turns agree: select one rotation with --rows FIRST:LAST";
    }
    return R::failure(Status::not_ellipse, msg);
  }

  SampleSets s;
  std::size_t t = 0;
  for (const Piece& p : pieces) {
    if (!p.turn) continue;
    s.azimuth_deg.push_back(NAN);
    s.label.push_back("turn " + std::to_string(++t));
    s.xy.emplace_back(xy.begin() + 2 * static_cast<std::ptrdiff_t>(p.first), xy.begin() + 2 * static_cast<std::ptrdiff_t>(p.end));
    s.line.emplace_back();
    for (std::size_t i = p.first; i < p.end; ++i) s.line.back().push_back(samples[i].line);
    s.first_line.push_back(samples[p.first].line);
    s.last_line.push_back(samples[p.end - 1].line);
  }
  return R::success(std::move(s));
}

}  // namespace

Result<SampleSets> split_turns(const std::vector<ParsedSample>& samples, std::size_t max_sets) {
  return split(samples, max_sets, true);
}

}  // namespace magcal
