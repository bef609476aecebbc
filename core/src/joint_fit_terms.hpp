// The joint fit's parameters, frames and cost (joint_fit.cpp), shared with
// its refit on the azimuth-offset model (joint_fit_offset.cpp). Not installed.
#pragma once

#include <vector>

#include "internal.hpp"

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
  // than the division: on an 800,000-sample capture its first-touch page
  // faults alone took about 45 ms on the 2-core test machine.
  std::vector<std::vector<double>> w0;
};

// The samples a pass over `fr` goes through, and of those the ones it uses
// (the sets' masks).
std::size_t frame_samples(const std::vector<JointSet>& sets, const JointFrames& fr);
std::size_t frame_samples_used(const std::vector<JointSet>& sets, const JointFrames& fr);

// Sum of squared Sampson residuals (frame units); with `H` also the
// Gauss-Newton system of the free model (a centre per set).
double accumulate(const std::vector<JointSet>& sets, const JointFrames& fr, const JointParams& t, JointSystem* H);

// The noise variance (frame units squared) from the median of the squared
// Sampson residuals: spikes the robust rounds left in do not inflate it.
double robust_noise_variance(const std::vector<JointSet>& sets, const JointFrames& fr, const JointParams& t);

// The minimum of the joint cost with every centre on the model, from `t`
// (its centres first put on the model by least squares); `*cost` (may be
// null) its cost. False, `t` unchanged, where the model cannot be fitted.
bool fit_on_offset_model(const std::vector<JointSet>& sets, const JointFrames& fr, int max_iterations, JointParams& t,
                         double* cost);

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

}  // namespace magcal::detail
