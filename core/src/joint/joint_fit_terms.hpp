// The joint fit's parameters, frames and cost (joint_fit.cpp), shared with
// its refits on the azimuth-offset model (joint_fit_offset.cpp) and with the
// centres drifting (joint_fit_drift.cpp). Not installed.
#pragma once

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <vector>

#include "fit/subsample.hpp"
#include "joint/joint_fit.hpp"

namespace magcal::detail {

// Shape with det 1 from two parameters: [[p, q], [q, (1 + q^2) / p]].
inline Mat2 shape_of(double p, double q) {
  Mat2 Q;
  Q << p, q, q, (1 + q * q) / p;
  return Q;
}

struct JointParams {
  double p = 1, q = 0;
  std::vector<Vec2> z;       // centres in each set's frame
  std::vector<double> e;     // squared radii
};

// Set i's frame: (x - c0[i]) / s, one scale for every set.
struct JointFrames {
  std::vector<Vec2> c0;
  double s = 1;
  // Coarse passes: every k-th used sample of each set in its frame,
  // (p - c0) / s, interleaved. Empty: the passes read the sets' samples and
  // divide on the fly (the same values). A full-size copy would cost more
  // than the division (its first-touch page faults alone; docs/performance.md).
  std::vector<std::vector<double>> w0;
  std::vector<std::vector<double>> t0;  // with w0: each coarse sample's set_time
};

// One sample's Sampson residual at w = x - centre (frame units) and its
// gradient with respect to (p, q, centre.x, centre.y, e); NaN where the
// conic's gradient vanishes. The maths of accumulate_set's inner loop, which
// keeps its own copy in locals for speed.
inline double sampson_terms(const Mat2& Q, double dr_dp, double dr_dq, double wx, double wy, double e,
                            double grad[5]) {
  const double gx = Q(0, 0) * wx + Q(0, 1) * wy, gy = Q(1, 0) * wx + Q(1, 1) * wy;
  const double f = (wx * gx + wy * gy) - e;
  const double n = std::sqrt(gx * gx + gy * gy);
  if (!(n > 0)) return std::numeric_limits<double>::quiet_NaN();
  const double rn = 1 / n, inv = 0.5 * rn, r = f * inv, fin = r * rn;
  const double gpy = dr_dp * wy, gqqy = wx + dr_dq * wy;
  const double gzx = -(Q(0, 0) * gx + Q(1, 0) * gy), gzy = -(Q(0, 1) * gx + Q(1, 1) * gy);
  const double df[5] = {wx * wx + wy * gpy, wx * wy + wy * gqqy, -2 * gx, -2 * gy, -1};
  const double dn[5] = {(gx * wx + gy * gpy) * rn, (gx * wy + gy * gqqy) * rn, gzx * rn, gzy * rn, 0};
  for (int j = 0; j < 5; ++j) grad[j] = df[j] * inv - dn[j] * fin;
  return r;
}

// Calls f(wx, wy, tau) for each sample a pass over set i goes through, in
// the set's frame: the coarse samples where `fr` holds them, else every
// used sample, (p - c0) / s divided on the fly. tau is the sample's
// set_time with WithTime, 0 without (no division on the free fit's
// passes). Inlined with `f` into each pass: a call per sample costs more
// than the sample's own arithmetic.
template <bool WithTime, class F>
inline __attribute__((always_inline)) void for_each_frame_sample(const JointSet& set, std::size_t i,
                                                                const JointFrames& fr, F&& f) {
  if (!fr.w0.empty()) {
    const double* w0 = fr.w0[i].data();
    const std::size_t m = fr.w0[i].size() / 2;
    for (std::size_t k = 0; k < m; ++k) f(w0[2 * k], w0[2 * k + 1], WithTime ? fr.t0[i][k] : 0.0);
    return;
  }
  const PointSpan& pts = set.points;
  const double cx = fr.c0[i].x(), cy = fr.c0[i].y(), sc = fr.s;
  for (std::size_t k = 0; k < pts.count; ++k)
    if (pts.used(k)) f((pts.xy[2 * k] - cx) / sc, (pts.xy[2 * k + 1] - cy) / sc, WithTime ? set_time(k, pts.count) : 0.0);
}

// The samples a pass over `fr` goes through, and of those the ones it uses
// (the sets' masks).
std::size_t frame_samples(const std::vector<JointSet>& sets, const JointFrames& fr);
std::size_t frame_samples_used(const std::vector<JointSet>& sets, const JointFrames& fr);

// Sum of squared Sampson residuals (frame units); with `H` also the
// Gauss-Newton system of the free model (a centre per set).
double accumulate(const std::vector<JointSet>& sets, const JointFrames& fr, const JointParams& t, JointSystem* H);

// The 95% point of chi-square with k degrees of freedom (Wilson-Hilferty,
// within 1% of the exact point for k >= 2).
inline double chi2_95(int k) {
  const double a = 2.0 / (9.0 * k);
  const double c = 1 - a + 1.6448536269514722 * std::sqrt(a);
  return k * c * c * c;
}

// The noise variance (frame units squared) from the median of the squared
// Sampson residuals of a fit with `parameters` parameters: spikes the
// robust rounds left in do not inflate it. With `drift`, about set i's
// centre z_i + set_time drift_i. 0 where there are no more residuals than
// parameters; at least kNoiseFloor otherwise.
constexpr double kNoiseFloor = 1e-24;
double robust_noise_variance(const std::vector<JointSet>& sets, const JointFrames& fr, const JointParams& t,
                             std::size_t parameters, const std::vector<Vec2>* drift = nullptr);

// The lag-1 autocorrelation of the signed Sampson residuals in each set's
// sample order (with `drift`, about the drifting centre), pooled over the
// sets, in [0, kMaxResidualCorrelation]: 0 for white noise; near 1 where
// the residuals are systematic (a tilting hand-held turn, a field bent
// with the heading, coloured sensor noise). A likelihood-ratio test over
// m such residuals has about m (1 - rho) / (1 + rho) independent ones.
constexpr double kMaxResidualCorrelation = 0.99;
double residual_correlation(const std::vector<JointSet>& sets, const JointFrames& fr, const JointParams& t,
                            const std::vector<Vec2>* drift = nullptr);

// The minimum of the joint cost with every centre on the model, from `t`
// (its centres first put on the model by least squares); `*cost` (may be
// null) its cost. `near`: `t` is the model's minimum on a subsample, so
// undamped Gauss-Newton passes finish it (as the free fit's). False, `t`
// unchanged, where the model cannot be fitted.
bool fit_on_offset_model(const std::vector<JointSet>& sets, const JointFrames& fr, int max_iterations, bool near,
                         JointParams& t, double* cost);

// Where the sets' azimuths are known and the free fit's centres follow
// c(psi) = b + m cos psi + n sin psi within their noise, the fit with every
// centre on that model: 6 parameters for the centres instead of 2 per set,
// which pins the shared shape better on short or noisy arcs. `t` (the free
// fit's minimum on `fr`) is replaced by the model's minimum when the
// likelihood ratio of the two fits is below the 95% point of its chi-square
// (2 n - 6 degrees of freedom); `*test` says what was found either way.
// Needs 5 to kOffsetModelMaxSets sets.
constexpr std::size_t kOffsetModelMaxSets = 64;
bool refit_on_offset_model(const std::vector<JointSet>& sets, const JointFrames& fr, int max_iterations,
                           JointParams& t, CentreModelTest* test);

// Where the free fit's residuals show each set's centre moving during the
// set (drift inside a turn, which a constant centre takes for shape), the
// fit with set i's centre z_i + set_time v_i: 2 more parameters per set.
// `t` (the free fit's minimum on `fr`) and `drift` (frame units, the motion
// from the first sample to the last) are replaced by the drift model's
// minimum when the likelihood ratio exceeds the 95% point of chi-square
// with 2 n degrees of freedom; `*test` says what was found either way.
// Needs 1 to kOffsetModelMaxSets sets, each a complete turn.
bool refit_with_centre_drift(const std::vector<JointSet>& sets, const JointFrames& fr, int max_iterations,
                             JointParams& t, std::vector<Vec2>& drift, CentreModelTest* test);
// The drift model's minimum on `fr` from (`t`, `drift`), `near` as for
// fit_on_offset_model; false, both unchanged, where it cannot be fitted.
bool fit_with_centre_drift(const std::vector<JointSet>& sets, const JointFrames& fr, int max_iterations, bool near,
                           JointParams& t, std::vector<Vec2>& drift);

// The joint cost with set i's centre z_i + set_time v_i.
double accumulate_with_drift(const std::vector<JointSet>& sets, const JointFrames& fr, const JointParams& t,
                             const std::vector<Vec2>& drift);

}  // namespace magcal::detail
