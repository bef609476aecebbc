// What verify.cpp and verify_lag.cpp share: the error statistics of a
// group, the circular mean, a small least-squares solve, the lag's input.
// Not installed.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "magcal/verify.hpp"

namespace magcal::detail {

inline constexpr double kRadPerDeg = 3.14159265358979323846 / 180;

// Circular mean of angles from their sums of sines and cosines, degrees; NaN for none.
double circular_mean_deg(double s, double c);

// One group's errors: e raw, r after the zero.
struct ErrorAccumulator {
  std::size_t count = 0;
  double s = 0, c = 0, sum2 = 0, max = 0, raw2 = 0, raw_max = 0;
  void add(double e, double r);
  ErrorStats result() const;
};

// Both least-squares problems of verify have five unknowns (the deviation's
// A..E; the lag's four harmonics and the rate). Fixed-size matrices keep
// Eigen's general matrix product out of the wasm modules.
using Mat5 = Eigen::Matrix<double, 5, 5>;
using Vec5 = Eigen::Matrix<double, 5, 1>;
// x = ata^-1 aty (and the inverse where asked) for a symmetric positive
// system; false when it is singular or nearly so.
bool solve_normal_equations(const Mat5& ata, const Vec5& aty, Vec5* x, Mat5* inverse);

struct LagInput {
  const VerifySamples& samples;
  const std::vector<double>& roll_deg;  // per sample, NaN where skipped
  const std::vector<double>& ref_deg;   // the reference angle after scale and offset, NaN where skipped
  const std::vector<std::vector<std::size_t>>& sets;  // the scored samples of each set, in input order
  VerifyZero zero;
};
// The errors with the reference re-read at t + lag, per sample (NaN where
// t + lag leaves the set's time span): raw `e` and after the zero `r`.
struct LagRemoved {
  std::vector<double> e, r;
};
// `removed` (may be null) is filled when the lag is determined.
LagEstimate estimate_lag(const LagInput& in, LagRemoved* removed = nullptr);

// The deviation correction (verify_correction.cpp) of the errors after the
// zero `r` (per sample, NaN where skipped) and raw `e`, in `bins` bins.
DeviationCorrection fit_correction(const std::vector<double>& roll_deg, const std::vector<double>& e,
                                   const std::vector<double>& r, const std::vector<std::vector<std::size_t>>& sets,
                                   int bins);

}  // namespace magcal::detail
