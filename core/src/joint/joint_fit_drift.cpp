// The joint fit with each set's centre drifting linearly over the set (see
// joint_fit_terms.hpp). Parameters: p, q, then per set (z.x, z.y, e, v.x,
// v.y), z the centre at the set's middle and v its motion from the first
// sample to the last; dense, since it is used for at most
// kOffsetModelMaxSets sets.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "util/dense_least_squares.hpp"
#include "joint/joint_fit_terms.hpp"
#include "magcal/coverage.hpp"
#include "util/parallel.hpp"

namespace magcal::detail {

namespace {

using MatX = Eigen::MatrixXd;
using VecX = Eigen::VectorXd;
constexpr int kPerSet = 5;
// The longest Gauss-Newton step from a start taken as near (frame units).
constexpr double kNearDriftStep = 0.5;
// Mean square over robust variance: about 1 for Gaussian noise, 0.6 for
// uniform (quantisation), hundreds with a spike left in.
constexpr double kHeavyTail = 2;
// The largest motion of a set's centre over the set, a fraction of its
// radius, that the drift model may take. Hard iron that warms or a slowly
// magnetised part moves the centre by a few percent of the radius in a
// turn (the evaluation's strong drift: 3.4%); a fitted "drift" of half
// the radius or more is a hand's tilt or a bent field, which the model
// would turn into a wrong shape (a hand-held turn fitted 46% and 102%).
constexpr double kMaxDriftOfRadius = 0.10;

struct DriftTerms {
  double cost = 0;
  double h[7][7] = {};
  double g[7] = {};
};

Eigen::Index base_of(std::size_t i) { return 2 + kPerSet * Eigen::Index(i); }

// Set i's cost and (with `system`) its 7x7 Gauss-Newton terms over
// (p, q, z.x, z.y, e, v.x, v.y).
void drift_set_terms(const JointSet& set, std::size_t i, const JointFrames& fr, const VecX& x, bool system,
                     DriftTerms& out) {
  const double p = x(0), q = x(1);
  const Mat2 Q = shape_of(p, q);
  const double dr_dp = -(1 + q * q) / (p * p), dr_dq = 2 * q / p;
  const Eigen::Index b = base_of(i);
  const double zx = x(b), zy = x(b + 1), e = x(b + 2), vx = x(b + 3), vy = x(b + 4);
  // Accumulated in locals, written out once: through `out` the compiler
  // keeps every term in memory (docs/performance.md).
  double cost = 0, h[7][7] = {}, gl[7] = {};
  auto sample = [&](double w0x, double w0y, double tau) __attribute__((always_inline)) {
    double grad[7];
    const double r = sampson_terms(Q, dr_dp, dr_dq, w0x - zx - tau * vx, w0y - zy - tau * vy, e, grad);
    if (!std::isfinite(r)) return;
    cost += r * r;
    if (!system) return;
    grad[5] = tau * grad[2], grad[6] = tau * grad[3];
    for (int a = 0; a < 7; ++a) {
      gl[a] += grad[a] * r;
      for (int c = a; c < 7; ++c) h[a][c] += grad[a] * grad[c];
    }
  };
  for_each_frame_sample<true>(set, i, fr, sample);
  out.cost = cost;
  if (!system) return;
  for (int a = 0; a < 7; ++a) {
    out.g[a] = gl[a];
    for (int c = a; c < 7; ++c) out.h[a][c] = h[a][c];
  }
}

// The cost and, with `A`, the dense Gauss-Newton system (the sets' terms
// summed in set order: the same bits on any number of threads).
double drift_system(const std::vector<JointSet>& sets, const JointFrames& fr, const VecX& x, MatX* A, VecX* g) {
  const std::size_t n = sets.size();
  std::vector<DriftTerms> terms(n);
  for_each_index(n, frame_samples(sets, fr), [&](std::size_t i) { drift_set_terms(sets[i], i, fr, x, A != nullptr, terms[i]); });
  double cost = 0;
  for (const DriftTerms& t : terms) cost += t.cost;
  if (!A) return cost;
  A->setZero(x.size(), x.size());
  g->setZero(x.size());
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Index b = base_of(i);
    const Eigen::Index idx[7] = {0, 1, b, b + 1, b + 2, b + 3, b + 4};
    for (int a = 0; a < 7; ++a) {
      (*g)(idx[a]) += terms[i].g[a];
      for (int c = a; c < 7; ++c) {
        (*A)(idx[a], idx[c]) += terms[i].h[a][c];
        if (a != c) (*A)(idx[c], idx[a]) += terms[i].h[a][c];
      }
    }
  }
  return cost;
}

VecX params_of(const JointParams& t, const std::vector<Vec2>& drift) {
  VecX x(base_of(t.z.size()));
  x(0) = t.p, x(1) = t.q;
  for (std::size_t i = 0; i < t.z.size(); ++i) {
    const Eigen::Index b = base_of(i);
    x(b) = t.z[i].x(), x(b + 1) = t.z[i].y(), x(b + 2) = t.e[i], x(b + 3) = drift[i].x(), x(b + 4) = drift[i].y();
  }
  return x;
}

void unpack(const VecX& x, JointParams& t, std::vector<Vec2>& drift) {
  t.p = x(0), t.q = x(1);
  for (std::size_t i = 0; i < t.z.size(); ++i) {
    const Eigen::Index b = base_of(i);
    t.z[i] = Vec2(x(b), x(b + 1)), t.e[i] = x(b + 2), drift[i] = Vec2(x(b + 3), x(b + 4));
  }
}

bool valid(const VecX& x, std::size_t n) {
  if (!x.allFinite() || !(x(0) > 0)) return false;
  for (std::size_t i = 0; i < n; ++i)
    if (!(x(base_of(i) + 2) > 0)) return false;
  return true;
}

// Every set holds (all but) a complete turn around the free fit's ellipse.
// On a partial arc a linear drift of the centre along the arc is all but
// the same curve as a change of shape, so the drift model would trade one
// for the other (with coloured noise its test is also too lenient there).
// Seen from the set's mid-turn centre, a drifting turn's ends move by up to
// the drift's angle (a turn of the evaluation's strong drift, 60 counts per
// axis on a radius of 2500, showed as little as 327 degrees), so a turn
// counts from 300 degrees covered; the partial arcs of the evaluation and
// of real half-turn recordings are 270 degrees and less.
constexpr double kFullTurnDeg = 300;

bool full_turns(const std::vector<JointSet>& sets, const JointFrames& fr, const JointParams& t) {
  const Mat2 Q = shape_of(t.p, t.q);
  for (std::size_t i = 0; i < sets.size(); ++i) {
    Ellipse e;
    e.centre = fr.c0[i] + fr.s * t.z[i];
    e.Q = Q / (fr.s * fr.s * t.e[i]);
    if (!(measure_coverage(sets[i].points, e).covered_deg >= kFullTurnDeg)) return false;
  }
  return true;
}

// A system whose parameters where `frozen` is set do not move: their rows
// and columns of A are the identity's, their gradient 0.
DenseSystem freeze(const DenseSystem& system, std::vector<bool> frozen) {
  return [system, frozen](const VecX& x, MatX* A, VecX* g) {
    const double cost = system(x, A, g);
    if (A)
      for (Eigen::Index k = 0; k < x.size(); ++k)
        if (frozen[std::size_t(k)]) A->row(k).setZero(), A->col(k).setZero(), (*A)(k, k) = 1, (*g)(k) = 0;
    return cost;
  };
}

// The sets `keep` of `sets`, with their frames and the parameters of `t`.
struct Subset {
  std::vector<JointSet> sets;
  JointFrames fr;
  JointParams t;
};

Subset subset(const std::vector<JointSet>& sets, const JointFrames& fr, const JointParams& t,
              const std::vector<std::size_t>& keep) {
  Subset s;
  s.fr.s = fr.s;
  s.t.p = t.p, s.t.q = t.q;
  for (std::size_t i : keep) {
    s.sets.push_back(sets[i]);
    s.fr.c0.push_back(fr.c0[i]);
    if (!fr.w0.empty()) s.fr.w0.push_back(fr.w0[i]), s.fr.t0.push_back(fr.t0[i]);
    s.t.z.push_back(t.z[i]), s.t.e.push_back(t.e[i]);
  }
  return s;
}

// The joint fit of `s` from its parameters: with `drift`, each centre
// drifting; without, the free fit (every drift held at 0). Its shape.
bool fit_shape(const Subset& s, int max_iterations, bool drift, double* p, double* q) {
  const std::size_t n = s.sets.size();
  VecX x = params_of(s.t, std::vector<Vec2>(n, Vec2::Zero()));
  std::vector<bool> frozen(std::size_t(x.size()), false);
  if (!drift)
    for (std::size_t i = 0; i < n; ++i) frozen[std::size_t(base_of(i) + 3)] = frozen[std::size_t(base_of(i) + 4)] = true;
  const DenseSystem system = freeze([&](const VecX& at, MatX* A, VecX* g) { return drift_system(s.sets, s.fr, at, A, g); },
                                    frozen);
  const double cost = levenberg_marquardt_dense(system, [n](const VecX& at) { return valid(at, n); }, x,
                                                std::max(1, max_iterations));
  if (!std::isfinite(cost) || !valid(x, n)) return false;
  *p = x(0), *q = x(1);
  return true;
}

// Set j's cost with the shape (p, q) held and its own centre, radius and
// drift fitted: how well a shape fitted without it describes it. Both
// shapes are scored with the same freedom, so the drift given to the set
// favours neither.
double held_out_cost(const Subset& one, int max_iterations, double p, double q) {
  VecX x = params_of(one.t, {Vec2::Zero()});
  x(0) = p, x(1) = q;
  std::vector<bool> frozen(std::size_t(x.size()), false);
  frozen[0] = frozen[1] = true;
  const DenseSystem system = freeze([&](const VecX& at, MatX* A, VecX* g) { return drift_system(one.sets, one.fr, at, A, g); },
                                    frozen);
  return levenberg_marquardt_dense(system, [](const VecX& at) { return valid(at, 1); }, x, std::max(1, max_iterations));
}

// Whether the drift model's shape describes sets it was not fitted to
// better than the free fit's (docs/method.md, section 4): k-fold over the
// sets (k = min(n, kHeldOutFolds), fold f holds out the sets i = f mod k),
// each fold's two shapes scored on its held-out sets. A likelihood ratio
// built for white noise takes correlated, systematic residuals (a tilting
// hand) for a drift; data the fit did not see do not. False with one set:
// nothing is left to hold out.
constexpr std::size_t kHeldOutFolds = 8;
bool drift_wins_held_out(const std::vector<JointSet>& sets, const JointFrames& fr, int max_iterations,
                         const JointParams& t, double* free_cost, double* drift_cost) {
  const std::size_t n = sets.size(), k = std::min(n, kHeldOutFolds);
  *free_cost = *drift_cost = 0;
  if (n < 2) return false;
  for (std::size_t f = 0; f < k; ++f) {
    std::vector<std::size_t> train, test;
    for (std::size_t i = 0; i < n; ++i) (i % k == f ? test : train).push_back(i);
    const Subset s = subset(sets, fr, t, train);
    double pf, qf, pd, qd;
    if (!fit_shape(s, max_iterations, false, &pf, &qf) || !fit_shape(s, max_iterations, true, &pd, &qd)) return false;
    for (std::size_t j : test) {
      const Subset one = subset(sets, fr, t, {j});
      const double a = held_out_cost(one, max_iterations, pf, qf), b = held_out_cost(one, max_iterations, pd, qd);
      if (!std::isfinite(a) || !std::isfinite(b)) return false;
      *free_cost += a, *drift_cost += b;
    }
  }
  return *drift_cost < *free_cost;
}

}  // namespace

bool fit_with_centre_drift(const std::vector<JointSet>& sets, const JointFrames& fr, int max_iterations, bool near,
                           JointParams& t, std::vector<Vec2>& drift) {
  if (sets.empty() || sets.size() > kOffsetModelMaxSets || drift.size() != sets.size()) return false;
  VecX x = params_of(t, drift);
  const std::size_t n = sets.size();
  if (!valid(x, n)) return false;
  const DenseSystem system = [&](const VecX& at, MatX* A, VecX* g) { return drift_system(sets, fr, at, A, g); };
  const DenseValid inside = [n](const VecX& at) { return valid(at, n); };
  if (near) {
    // From the free fit (v = 0) the first step is the drift itself, up to a
    // good part of the radius (frame units): the cost check guards it.
    if (!gauss_newton_dense(system, inside, x, kNearDriftStep)) return false;
  } else {
    const double cost = levenberg_marquardt_dense(system, inside, x, std::max(1, max_iterations));
    if (!std::isfinite(cost) || !valid(x, n)) return false;
  }
  unpack(x, t, drift);
  return true;
}

bool refit_with_centre_drift(const std::vector<JointSet>& sets, const JointFrames& fr, int max_iterations,
                             JointParams& t, std::vector<Vec2>& drift, CentreModelTest* test) {
  *test = CentreModelTest();
  const std::size_t n = sets.size();
  if (n == 0 || n > kOffsetModelMaxSets) return false;
  if (!full_turns(sets, fr, t)) return false;
  const double used = double(frame_samples_used(sets, fr));
  if (!(used > double(kPerSet * n + 2))) return false;
  const double free_cost = accumulate(sets, fr, t, nullptr);
  JointParams on = t;
  std::vector<Vec2> v(n, Vec2::Zero());
  // From the free minimum (v = 0) the drift model's minimum is usually a
  // few Gauss-Newton steps away; LM where it is not.
  if (!fit_with_centre_drift(sets, fr, max_iterations, true, on, v) &&
      !fit_with_centre_drift(sets, fr, max_iterations, false, on, v))
    return false;
  const double cost = accumulate_with_drift(sets, fr, on, v);
  // The noise variance under the drift model (under the free fit a large
  // drift would inflate it). Spikes the outlier rounds left in make the
  // residuals heavy-tailed (their mean square far above the robust
  // variance), and any added freedom then buys a large drop in cost by
  // bending towards them: no test there.
  const double white = robust_noise_variance(sets, fr, on, kPerSet * n + 2, &v);
  if (!(white > 0) || cost / (used - double(kPerSet * n + 2)) > kHeavyTail * white) return false;
  test->tried = true;
  test->dof = int(2 * n);
  test->limit = chi2_95(test->dof);
  // Correlated residuals carry fewer independent samples than they count:
  // the variance of a sum of m of them is m sigma^2 (1 + rho) / (1 - rho)
  // for an AR(1) series, so the ratio is taken over that variance.
  test->correlation = residual_correlation(sets, fr, on, &v);
  const double noise = white * (1 + test->correlation) / (1 - test->correlation);
  // The drift model holds the free fit (v = 0): its cost can only be lower,
  // and the difference over the noise variance is chi-square with 2 n
  // degrees of freedom where the centres do not drift.
  test->ratio = std::max(0.0, free_cost - cost) / noise;
  test->largest_limit = kMaxDriftOfRadius;
  for (std::size_t i = 0; i < n; ++i)
    test->largest = std::max(test->largest, v[i].norm() / std::sqrt(on.e[i]));
  test->accepted = test->ratio > test->limit && test->largest <= test->largest_limit &&
                   drift_wins_held_out(sets, fr, max_iterations, t, &test->held_out_free, &test->held_out_drift);
  if (test->accepted) t = on, drift = v;
  return test->accepted;
}

double accumulate_with_drift(const std::vector<JointSet>& sets, const JointFrames& fr, const JointParams& t,
                             const std::vector<Vec2>& drift) {
  return drift_system(sets, fr, params_of(t, drift), nullptr, nullptr);
}

}  // namespace magcal::detail
