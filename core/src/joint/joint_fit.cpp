// Joint multi-azimuth fit: one ellipse shape (the sensor's K) shared by every
// azimuth, each azimuth with its own centre and radius. Sharing the shape
// pools every sample's information about K, which is what helps when each
// turn alone is partial, noisy or short.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "fit/subsample.hpp"
#include "joint/joint_fit.hpp"
#include "util/set_label.hpp"
#include "joint/joint_fit_terms.hpp"
#include "magcal/moments.hpp"
#include "util/parallel.hpp"

namespace magcal::detail {
namespace {

using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;
using Mat23 = Eigen::Matrix<double, 2, 3>;
using Mat32 = Eigen::Matrix<double, 3, 2>;
using VecX = Eigen::VectorXd;

// One set's share of the cost and of the Gauss-Newton system.
struct SetTerms {
  double cost = 0;
  double h[5][5] = {};  // upper triangle: (p, q, zx, zy, e) of this set
  double g[5] = {};
};

// Sum of squared Sampson residuals of set i; with `system` its terms too.
void accumulate_set(const JointSet& set, std::size_t i, const JointFrames& fr, const JointParams& t, bool system,
                    SetTerms& out) {
  const Mat2 Q = shape_of(t.p, t.q);
  const double dr_dp = -(1 + t.q * t.q) / (t.p * t.p), dr_dq = 2 * t.q / t.p;
  const double Q00 = Q(0, 0), Q01 = Q(0, 1), Q10 = Q(1, 0), Q11 = Q(1, 1);
  const double zx = t.z[i].x(), zy = t.z[i].y(), ei = t.e[i];
  // The 5x5 block of this set, upper triangle in locals: a rank-1 update
  // per sample through Eigen's general product is several times slower.
  // Scalar code with one division per sample: the same operations in the
  // same order natively and in wasm.
  double cost = 0;
  double h[5][5] = {}, gl[5] = {}, grad[5];
  // Inlined into both loops below (clang left it a call per sample in wasm).
  auto sample = [&](double w0x, double w0y, double) __attribute__((always_inline)) {
    const double wx = w0x - zx, wy = w0y - zy;
    const double gx = Q00 * wx + Q01 * wy, gy = Q10 * wx + Q11 * wy;  // Q w
    const double f = (wx * gx + wy * gy) - ei;
    const double n = std::sqrt(gx * gx + gy * gy);
    if (!(n > 0)) return;
    const double rn = 1 / n, inv = 0.5 * rn;
    const double r = f * inv;
    cost += r * r;
    if (!system) return;
    const double fin = r * rn;  // f / (2 n^2)
    // d(Q w)/dp = (0, dr_dp wy), d(Q w)/dq = (wy, wx + dr_dq wy); -Q^T Q w for the centre.
    const double gpy = dr_dp * wy, gqqy = wx + dr_dq * wy;
    const double gzx = -(Q00 * gx + Q10 * gy), gzy = -(Q01 * gx + Q11 * gy);
    const double df[5] = {wx * wx + wy * gpy, wx * wy + wy * gqqy, -2 * gx, -2 * gy, -1};
    const double dn[5] = {(gx * wx + gy * gpy) * rn, (gx * wy + gy * gqqy) * rn, gzx * rn, gzy * rn, 0};
    for (int j = 0; j < 5; ++j) grad[j] = df[j] * inv - dn[j] * fin;
    for (int a = 0; a < 5; ++a) {
      gl[a] += grad[a] * r;
      for (int b = a; b < 5; ++b) h[a][b] += grad[a] * grad[b];
    }
  };
  for_each_frame_sample<false>(set, i, fr, sample);
  out.cost = cost;
  if (!system) return;
  for (int a = 0; a < 5; ++a) {
    out.g[a] = gl[a];
    for (int b = 0; b < 5; ++b) out.h[a][b] = h[a][b];
  }
}

}  // namespace

std::size_t frame_samples(const std::vector<JointSet>& sets, const JointFrames& fr) {
  std::size_t samples = 0;
  for (std::size_t i = 0; i < sets.size(); ++i) samples += fr.w0.empty() ? sets[i].points.count : fr.w0[i].size() / 2;
  return samples;
}

std::size_t frame_samples_used(const std::vector<JointSet>& sets, const JointFrames& fr) {
  std::size_t used = 0;
  for (std::size_t i = 0; i < sets.size(); ++i) {
    if (!fr.w0.empty()) {
      used += fr.w0[i].size() / 2;
      continue;
    }
    const PointSpan& p = sets[i].points;
    for (std::size_t k = 0; k < p.count; ++k) used += p.used(k);
  }
  return used;
}

double robust_noise_variance(const std::vector<JointSet>& sets, const JointFrames& fr, const JointParams& t,
                             std::size_t parameters, const std::vector<Vec2>* drift) {
  const Mat2 Q = shape_of(t.p, t.q);
  std::vector<double> r2;
  r2.reserve(frame_samples_used(sets, fr));
  for (std::size_t i = 0; i < sets.size(); ++i) {
    const Vec2 z = t.z[i], v = drift ? (*drift)[i] : Vec2::Zero();
    auto sample = [&](double w0x, double w0y, double tau) {
      const Vec2 w(w0x - z.x() - tau * v.x(), w0y - z.y() - tau * v.y()), g = Q * w;
      const double n = g.norm();
      if (n > 0) r2.push_back(std::pow((w.dot(g) - t.e[i]) * 0.5 / n, 2));
    };
    if (drift)
      for_each_frame_sample<true>(sets[i], i, fr, sample);
    else
      for_each_frame_sample<false>(sets[i], i, fr, sample);
  }
  if (!(r2.size() > parameters)) return 0;
  const double m = double(r2.size());
  auto mid = r2.begin() + std::ptrdiff_t(r2.size() / 2);
  std::nth_element(r2.begin(), mid, r2.end());
  // The median of chi-square with one degree of freedom; the residuals of
  // a fit are smaller than the noise by the parameters it fitted, about
  // m / (m - parameters) in variance (without it a test on 20 samples a
  // set took a drift that was not there 8 times in 10). The floor is
  // rounding in a frame whose radius is about 1: noiseless data test
  // against it, not against 0.
  return std::max(*mid / 0.45493642311957 * m / (m - double(parameters)), kNoiseFloor);
}

double residual_correlation(const std::vector<JointSet>& sets, const JointFrames& fr, const JointParams& t,
                            const std::vector<Vec2>* drift) {
  const Mat2 Q = shape_of(t.p, t.q);
  double lagged = 0, square = 0;
  for (std::size_t i = 0; i < sets.size(); ++i) {
    const Vec2 z = t.z[i], v = drift ? (*drift)[i] : Vec2::Zero();
    double previous = std::numeric_limits<double>::quiet_NaN();
    auto sample = [&](double w0x, double w0y, double tau) {
      const Vec2 w(w0x - z.x() - tau * v.x(), w0y - z.y() - tau * v.y()), g = Q * w;
      const double n = g.norm();
      if (!(n > 0)) return;
      const double r = (w.dot(g) - t.e[i]) * 0.5 / n;
      if (std::isfinite(previous)) lagged += r * previous;
      square += r * r, previous = r;
    };
    if (drift)
      for_each_frame_sample<true>(sets[i], i, fr, sample);
    else
      for_each_frame_sample<false>(sets[i], i, fr, sample);
  }
  if (!(square > 0)) return 0;
  return std::clamp(lagged / square, 0.0, kMaxResidualCorrelation);
}

// Sum of squared Sampson residuals; with `H` also the Gauss-Newton system.
// The sets are accumulated on the worker threads (each its own terms),
// then summed in set order: the same bits on any number of threads.
double accumulate(const std::vector<JointSet>& sets, const JointFrames& fr, const JointParams& t, JointSystem* H) {
  const std::size_t n = sets.size();
  std::vector<SetTerms> terms(n);
  for_each_index(n, frame_samples(sets, fr), [&](std::size_t i) { accumulate_set(sets[i], i, fr, t, H != nullptr, terms[i]); });
  double cost = 0;
  for (const SetTerms& st : terms) cost += st.cost;
  if (!H) return cost;
  H->shared.setZero(), H->shared_grad.setZero();
  H->coupling.resize(n), H->block.resize(n), H->grad.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& h = terms[i].h;
    const double* gl = terms[i].g;
    // Into the blocks (the shared ones summed over sets in order, as the
    // dense matrix had them).
    for (int a = 0; a < 2; ++a) {
      H->shared_grad(a) += gl[a];
      for (int b = 0; b < 2; ++b) H->shared(a, b) += a <= b ? h[a][b] : h[b][a];
      for (int b = 0; b < 3; ++b) H->coupling[i](a, b) = h[a][2 + b];
    }
    for (int a = 0; a < 3; ++a) {
      H->grad[i](a) = gl[2 + a];
      for (int b = 0; b < 3; ++b) H->block[i](a, b) = a <= b ? h[2 + a][2 + b] : h[2 + b][2 + a];
    }
  }
  return cost;
}

namespace {

// Linear pass: the direct fit's reduced scatter summed over sets.
Result<JointParams> linear_pass(const std::vector<JointSet>& sets, const std::vector<Moments>& mom, const JointFrames& fr) {
  Mat3 M = Mat3::Zero();
  std::vector<Mat3> T(sets.size());
  for (std::size_t i = 0; i < sets.size(); ++i) {
    const Moments& m = mom[i];
    const Scatter6 S = m.scatter(fr.c0[i], fr.s) * static_cast<double>(m.count());
    const Mat3 S1 = S.block<3, 3>(0, 0), S2 = S.block<3, 3>(0, 3), S3 = S.block<3, 3>(3, 3);
    Eigen::LDLT<Mat3> l3(S3);
    if (l3.info() != Eigen::Success || !(l3.rcond() > 1e-15))
      return Result<JointParams>::failure(Status::singular, set_label(i, 0) + ": the joint fit's linear part is singular");
    T[i] = -l3.solve(S2.transpose());
    M += S1 + S2 * T[i];
  }
  Mat3 Mc;
  Mc.row(0) = M.row(2) / 2;
  Mc.row(1) = -M.row(1);
  Mc.row(2) = M.row(0) / 2;
  Eigen::EigenSolver<Mat3> es(Mc);
  int best = -1;
  double best_err = 0;
  Vec3 a;
  for (int k = 0; k < 3 && es.info() == Eigen::Success; ++k) {
    const Vec3 v = es.eigenvectors().col(k).real();
    const double cond = 4 * v(0) * v(2) - v(1) * v(1);
    if (!(cond > 0)) continue;
    const double err = v.dot(M * v) / cond;
    if (best < 0 || err < best_err) best = k, best_err = err, a = v;
  }
  if (best < 0) return Result<JointParams>::failure(Status::not_ellipse, "the joint linear fit found no ellipse");
  if (a(0) < 0) a = -a;
  Mat2 Qa;
  Qa << a(0), a(1) / 2, a(1) / 2, a(2);
  const double dq = std::sqrt(Qa.determinant());
  JointParams t;
  const Mat2 Qs = Qa / dq;
  t.p = Qs(0, 0), t.q = Qs(0, 1);
  for (std::size_t i = 0; i < sets.size(); ++i) {
    const Vec3 l = T[i] * a;
    const Vec2 z = -0.5 * Qa.ldlt().solve(Vec2(l(0), l(1)));
    const double k = (z.dot(Qa * z) - l(2)) / dq;
    if (!(k > 0) || !std::isfinite(k))
      return Result<JointParams>::failure(Status::not_ellipse, set_label(i, 0) + ": no ellipse with the shared shape");
    t.z.push_back(z);
    t.e.push_back(k);
  }
  return Result<JointParams>::success(t);
}

}  // namespace

void solve_joint_system(const JointSystem& s, double lambda, VecX& step, std::vector<Mat32>* work) {
  const std::size_t n = s.block.size();
  std::vector<Mat32> local;
  std::vector<Mat32>& Y = work ? *work : local;
  Y.resize(n);
  step.resize(2 + 3 * static_cast<Eigen::Index>(n));
  // Damping as the dense solve had it: each diagonal entry grows by
  // lambda * max(entry, 1e-12).
  auto damped = [lambda](auto A) {
    if (lambda != 0) A.diagonal() += lambda * A.diagonal().cwiseMax(1e-12);
    return A;
  };
  // [S C; C^T D_i] [x; y_i] = -[g; g_i]: y_i = -D_i^-1 (g_i + C_i^T x), and
  // (S - sum C_i D_i^-1 C_i^T) x = -g + sum C_i D_i^-1 g_i. D_i^-1 g_i goes
  // where y_i will be.
  Mat2 schur = damped(s.shared);
  Vec2 rhs = -s.shared_grad;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::LDLT<Mat3> l(damped(s.block[i]));
    Y[i] = l.solve(s.coupling[i].transpose());
    const Vec3 yi = l.solve(s.grad[i]);
    schur -= s.coupling[i] * Y[i];
    rhs += s.coupling[i] * yi;
    step.segment<3>(2 + 3 * static_cast<Eigen::Index>(i)) = yi;
  }
  const Vec2 x = Eigen::LDLT<Mat2>(schur).solve(rhs);
  step.head<2>() = x;
  for (std::size_t i = 0; i < n; ++i) {
    auto yi = step.segment<3>(2 + 3 * static_cast<Eigen::Index>(i));
    yi = -(yi + Y[i] * x);
  }
}

namespace {

// t + step, if the shape and every squared radius stay positive.
bool stepped(const JointParams& t, const VecX& step, JointParams* out) {
  *out = t;
  out->p += step(0), out->q += step(1);
  if (!(out->p > 0)) return false;
  for (std::size_t i = 0; i < t.z.size(); ++i) {
    out->z[i] += step.segment<2>(2 + 3 * i);
    out->e[i] += step(4 + 3 * i);
    if (!(out->e[i] > 0)) return false;
  }
  return true;
}

// Levenberg-Marquardt from `t`, then (when `polish`) plain Gauss-Newton
// steps. Returns the LM iterations taken.
int levenberg_marquardt(const std::vector<JointSet>& sets, const JointFrames& fr, JointParams& t, int max_iterations,
                        bool polish) {
  JointSystem H, Hn;
  VecX step;
  std::vector<Mat32> work;
  double cost = accumulate(sets, fr, t, &H);
  double lambda = 1e-3;
  int it = 0;
  for (; it < max_iterations; ++it) {
    bool improved = false, done = false;
    for (int tries = 0; tries < 12 && !improved; ++tries) {
      solve_joint_system(H, lambda, step, &work);
      if (!step.allFinite()) { lambda *= 8; continue; }
      JointParams tn;
      if (!stepped(t, step, &tn)) { lambda *= 8; continue; }
      // The trial's cost and its Gauss-Newton system in one pass: accepted
      // steps (the common case) then cost one pass, not two.
      const double cn = accumulate(sets, fr, tn, &Hn);
      if (cn <= cost) {
        // Stop on the step, not on the cost: near the minimum the cost is
        // flat (a 1e-15 change in it allows 3e-8 in the parameters), and
        // native and wasm must land on the same digits.
        done = step.norm() < 1e-10;
        t = tn;
        cost = cn;
        std::swap(H, Hn);
        lambda = std::max(lambda / 4, 1e-12);
        improved = true;
      } else {
        lambda *= 8;
      }
    }
    if (!improved || done) break;
  }
  // Polish with plain Gauss-Newton steps: near the minimum the cost is flat
  // to rounding, so cost comparisons cannot place the parameters closer than
  // about sqrt(eps); the gradient can. Quadratic convergence makes this a few
  // passes, and native and wasm land on the same digits.
  for (int k = 0; k < 6 && polish; ++k) {
    solve_joint_system(H, 0, step, &work);
    if (!step.allFinite() || step.norm() > 1e-6) break;
    JointParams tn;
    if (!stepped(t, step, &tn)) break;
    t = tn;
    cost = accumulate(sets, fr, t, &H);
    if (step.norm() < 1e-15) break;  // polish steps are not counted: their number is rounding's
  }
  (void)cost;
  return it;
}

// Undamped Gauss-Newton from a start close to the minimum, to convergence.
// False (t unchanged) when a step is large or raises the cost.
bool gauss_newton(const std::vector<JointSet>& sets, const JointFrames& fr, JointParams& t) {
  JointSystem H, Hn;
  VecX step;
  std::vector<Mat32> work;
  JointParams cur = t;
  double cost = accumulate(sets, fr, cur, &H);
  for (int k = 0; k < 10; ++k) {
    solve_joint_system(H, 0, step, &work);
    if (!step.allFinite() || step.norm() > 1e-2) return false;
    JointParams tn;
    if (!stepped(cur, step, &tn)) return false;
    // Convergence is linear with a rate of about 1e-3 (the Sampson
    // residuals are small, not zero; the step sizes: docs/performance.md):
    // after a step below 1e-9 what is left is about 1e-12 relative, so that
    // step is taken without another pass over the data.
    if (step.norm() < 1e-9) {
      cur = tn;
      break;
    }
    const double cn = accumulate(sets, fr, tn, &Hn);
    if (cn > cost * (1 + 1e-9)) return false;
    cur = tn, cost = cn;
    std::swap(H, Hn);
  }
  t = cur;
  return true;
}

// The centre models' tests on the free fit t: the offset model, then the
// drift where the offset model is not taken; t (and drift) become the
// model's fit where one is.
void test_centre_models(const std::vector<JointSet>& sets, const JointFrames& fr, const JointModels& models,
                        JointParams& t, std::vector<Vec2>& drift, CentreModelTest& test, CentreModelTest& drift_test) {
  test = CentreModelTest();
  drift_test = CentreModelTest();
  std::fill(drift.begin(), drift.end(), Vec2::Zero());
  if (!(models.offset_model && refit_on_offset_model(sets, fr, models.max_iterations, t, &test)) && models.centre_drift)
    refit_with_centre_drift(sets, fr, models.max_iterations, t, drift, &drift_test);
}

Result<JointResult> finish(const std::vector<JointSet>& sets, const JointFrames& fr, const JointParams& t, int it,
                           const CentreModelTest& test, const CentreModelTest& drift_test,
                           const std::vector<Vec2>& drift) {
  JointResult r;
  r.centre_model = test;
  r.centre_drift = drift_test;
  if (drift_test.accepted)
    for (const Vec2& v : drift) r.drifts.push_back(fr.s * v);
  r.shape = shape_of(t.p, t.q);
  r.iterations = it;
  for (std::size_t i = 0; i < sets.size(); ++i) {
    r.centres.push_back(fr.c0[i] + fr.s * t.z[i]);
    r.radii.push_back(fr.s * std::sqrt(t.e[i]));
  }
  return Result<JointResult>::success(r);
}

}  // namespace

Result<JointResult> joint_fit(const std::vector<JointSet>& sets, const JointModels& models) {
  const int max_iterations = models.max_iterations;
  if (sets.empty()) return Result<JointResult>::failure(Status::too_few_samples, "no sets");
  JointFrames fr;
  std::vector<Moments> mom(sets.size());
  double rs = 0;
  std::size_t largest = 0;
  for (std::size_t i = 0; i < sets.size(); ++i) {
    fr.c0.push_back(sets[i].start_centre);
    mom[i].add(sets[i].points);
    rs += mom[i].rms_radius();
    largest = std::max(largest, mom[i].count());
  }
  fr.s = rs / static_cast<double>(sets.size());
  if (!(fr.s > 0)) return Result<JointResult>::failure(Status::degenerate, "the sets have no spread");
  auto lin = linear_pass(sets, mom, fr);
  if (!lin.ok()) return Result<JointResult>::failure(lin.error);
  JointParams t = lin.value;
  // Long captures: converge on every k-th sample first (at most kCoarse per
  // set), then finish on all of them: the full-data passes start next to the
  // minimum and take a few steps.
  constexpr std::size_t kCoarse = 4096;
  int it = 0;
  CentreModelTest test, drift_test;
  std::vector<Vec2> drift(sets.size(), Vec2::Zero());
  if (largest > 2 * kCoarse) {
    JointFrames coarse = fr;
    coarse.w0.resize(sets.size());
    coarse.t0.resize(sets.size());
    for (std::size_t i = 0; i < sets.size(); ++i) {
      std::vector<double>& c = coarse.w0[i];
      c = strided_used(sets[i].points, mom[i].count(), kCoarse, &coarse.t0[i]);
      for (std::size_t k = 0; k < c.size(); k += 2) {
        const Vec2 q = (Vec2(c[k], c[k + 1]) - fr.c0[i]) / fr.s;
        c[k] = q.x(), c[k + 1] = q.y();
      }
    }
    it += levenberg_marquardt(sets, coarse, t, max_iterations, false);
    // The centre models are tested on the coarse samples; where one holds,
    // the full-data passes refine its fit instead of the free one. Where
    // that fit does not carry over to all samples, the free fit goes on and
    // both tests are made again on all samples.
    bool retest = false;
    if (models.offset_model && refit_on_offset_model(sets, coarse, max_iterations, t, &test)) {
      if (fit_on_offset_model(sets, fr, max_iterations, true, t, nullptr))
        return finish(sets, fr, t, it, test, drift_test, drift);
      retest = true;
    } else if (models.centre_drift && refit_with_centre_drift(sets, coarse, max_iterations, t, drift, &drift_test)) {
      if (fit_with_centre_drift(sets, fr, max_iterations, true, t, drift))
        return finish(sets, fr, t, it, test, drift_test, drift);
      retest = true;
    }
    // From the coarse minimum, Gauss-Newton on all samples converges in a
    // few passes; a step that raises the cost sends it back to LM.
    if (gauss_newton(sets, fr, t)) {
      if (retest) test_centre_models(sets, fr, models, t, drift, test, drift_test);
      return finish(sets, fr, t, it, test, drift_test, drift);
    }
  }
  it += levenberg_marquardt(sets, fr, t, std::max(1, max_iterations - it), true);
  test_centre_models(sets, fr, models, t, drift, test, drift_test);
  return finish(sets, fr, t, it, test, drift_test, drift);
}

}  // namespace magcal::detail
