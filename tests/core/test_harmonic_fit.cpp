// The one fit of the centres' harmonic model (core/src/calibrate/harmonic_fit.cpp):
// what it returns on exact centres, with three azimuths, with a covariance
// that could not be computed and on azimuths bunched on one side.
#include <doctest/doctest.h>

#include <Eigen/Dense>
#include <cmath>
#include <vector>

#include "calibrate/harmonic_fit.hpp"

using magcal::Mat2;
using magcal::Vec2;
using magcal::detail::fit_harmonic_centres;
using magcal::detail::HarmonicFit;

namespace {

const Vec2 kB(120, -40), kM(6, 2), kN(-3, 5);

std::vector<Vec2> centres_at(const std::vector<double>& az) {
  std::vector<Vec2> c;
  for (double a : az) {
    const double p = a * M_PI / 180;
    c.push_back(kB + kM * std::cos(p) + kN * std::sin(p));
  }
  return c;
}

// Ordinary least squares of c_i = b + m cos + n sin, by the normal equations.
Eigen::Matrix<double, 3, 2> unweighted(const std::vector<double>& az, const std::vector<Vec2>& c) {
  Eigen::MatrixXd A(az.size(), 3), Y(az.size(), 2);
  for (std::size_t i = 0; i < az.size(); ++i) {
    const double p = az[i] * M_PI / 180;
    A.row(i) << 1, std::cos(p), std::sin(p);
    Y.row(i) << c[i].x(), c[i].y();
  }
  return (A.transpose() * A).ldlt().solve(A.transpose() * Y);
}

}  // namespace

TEST_CASE("exact centres at eight azimuths: b, m, n, and a covariance from the same fit") {
  const std::vector<double> az{0, 45, 90, 135, 180, 225, 270, 315};
  std::vector<Mat2> cov(az.size(), Mat2::Identity() * 0.25);
  cov[3] = Mat2::Identity() * 4;  // a short arc: less weight
  const HarmonicFit h = fit_harmonic_centres(az, centres_at(az), cov, 0);
  REQUIRE(h.fitted);
  CHECK(h.spread);
  CHECK(h.weighted);
  CHECK((h.b - kB).norm() < 1e-9);
  CHECK((h.m - kM).norm() < 1e-9);
  CHECK((h.n - kN).norm() < 1e-9);
  CHECK(h.tau2 == 0);  // exact centres scatter by less than their noise
  CHECK(h.tau_dof == 5);
  // (A^T W A)^-1 for these weights: b's variance per axis is 1 / sum(w_i)
  // for even azimuths only approximately, so compare with the direct inverse.
  Eigen::Matrix<double, 6, 6> info = Eigen::Matrix<double, 6, 6>::Zero();
  for (std::size_t i = 0; i < az.size(); ++i) {
    const double p = az[i] * M_PI / 180;
    Eigen::Matrix<double, 2, 6> Ai;
    Ai << Mat2::Identity(), std::cos(p) * Mat2::Identity(), std::sin(p) * Mat2::Identity();
    info += Ai.transpose() * cov[i].inverse() * Ai;
  }
  const Eigen::Matrix<double, 6, 6> want = info.inverse();
  CHECK((h.cov - want).norm() < 1e-12 * want.norm());
}

TEST_CASE("three azimuths: exact whatever the weights; tau^2 is the drift between turns") {
  const std::vector<double> az{0, 120, 240};
  std::vector<Mat2> cov{Mat2::Identity() * 0.1, Mat2::Identity() * 9, Mat2::Identity() * 1};
  const HarmonicFit quiet = fit_harmonic_centres(az, centres_at(az), cov, 0);
  const HarmonicFit drifting = fit_harmonic_centres(az, centres_at(az), cov, 4);
  REQUIRE(quiet.fitted);
  REQUIRE(drifting.fitted);
  CHECK_FALSE(quiet.weighted);  // the weights move nothing
  CHECK((quiet.b - kB).norm() < 1e-9);
  CHECK((drifting.b - kB).norm() < 1e-9);
  CHECK(quiet.tau2 == 0);
  CHECK(drifting.tau2 == 4);
  CHECK(drifting.tau_dof == 0);
  // The drift widens the covariance: b's variance grows by 4 / 3 per axis
  // over (cov_i + 4 I) against cov_i alone.
  CHECK(drifting.cov(0, 0) > quiet.cov(0, 0) + 1);
}

TEST_CASE("a covariance that could not be computed (zero): equal weights, the unweighted b") {
  const std::vector<double> az{0, 45, 90, 135, 180, 225, 270, 315};
  std::vector<Vec2> c = centres_at(az);
  for (std::size_t i = 0; i < c.size(); ++i) c[i] += Vec2(i % 3 == 0 ? 0.8 : -0.3, i % 2 ? 0.5 : -0.6);  // off the model
  std::vector<Mat2> cov(az.size(), Mat2::Identity() * 0.04);
  cov[0] = Mat2::Zero();
  cov[5] = Mat2::Identity() * 25;
  const HarmonicFit h = fit_harmonic_centres(az, c, cov, 0);
  REQUIRE(h.fitted);
  CHECK_FALSE(h.weighted);
  const Eigen::Matrix<double, 3, 2> x = unweighted(az, c);
  CHECK(std::abs(h.b.x() - x(0, 0)) < 1e-9);
  CHECK(std::abs(h.b.y() - x(0, 1)) < 1e-9);
  // With every covariance known the weights move b off the unweighted one.
  cov[0] = Mat2::Identity() * 0.04;
  const HarmonicFit w = fit_harmonic_centres(az, c, cov, 0);
  REQUIRE(w.fitted);
  CHECK(w.weighted);
  CHECK(std::abs(w.b.x() - x(0, 0)) > 1e-6);
}

TEST_CASE("azimuths bunched on one side: fitted for the prediction, not spread enough to stand for b") {
  const std::vector<double> az{0, 10, 20, 30};
  const std::vector<Mat2> cov(az.size(), Mat2::Identity() * 0.01);
  const HarmonicFit h = fit_harmonic_centres(az, centres_at(az), cov, 0);
  CHECK(h.fitted);
  CHECK_FALSE(h.spread);
  CHECK(h.cov(0, 0) > 100 * 0.01 / 4);  // the extrapolation shows in b's variance
  const std::vector<double> same{10, 10, 10, 10};
  CHECK_FALSE(fit_harmonic_centres(same, centres_at(same), cov, 0).fitted);
  const std::vector<double> unknown{0, 90, NAN, 270};
  CHECK_FALSE(fit_harmonic_centres(unknown, centres_at({0, 90, 180, 270}), cov, 0).fitted);
}
