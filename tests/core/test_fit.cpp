#include <doctest/doctest.h>

#include <algorithm>

#include "helpers.hpp"
#include "magcal/ellipse_fit.hpp"
#include "magcal/moments.hpp"

using namespace magcal;
using magcal::test::ellipse_points;

namespace {
const FitMethod kAll[] = {FitMethod::lsq, FitMethod::direct, FitMethod::taubin, FitMethod::geometric,
                          FitMethod::lsq_origin};
}

TEST_CASE("every estimator recovers an exact ellipse far from the origin") {
  const Ellipse truth = make_ellipse(Vec2(1520, -3211), 2600, 1900, 33);
  const auto xy = ellipse_points(truth, 200);
  for (FitMethod m : kAll) {
    CAPTURE(fit_method_name(m));
    auto f = fit_ellipse(PointSpan{xy.data(), 200}, m);
    REQUIRE(f.ok());
    CHECK(f.value.ellipse.centre.x() == doctest::Approx(1520).epsilon(1e-9));
    CHECK(f.value.ellipse.centre.y() == doctest::Approx(-3211).epsilon(1e-9));
    CHECK(f.value.ellipse.semi_major == doctest::Approx(2600).epsilon(1e-9));
    CHECK(f.value.ellipse.semi_minor == doctest::Approx(1900).epsilon(1e-9));
    CHECK(f.value.ellipse.angle_deg == doctest::Approx(33).epsilon(1e-7));
    CHECK(f.value.rms_geometric < 1e-6);
  }
}

TEST_CASE("the conic is returned in the document's form A x^2 + B xy + C y^2 + D x + E y = 1") {
  const Ellipse truth = make_ellipse(Vec2(300, 200), 100, 50, 0);
  const auto xy = ellipse_points(truth, 50);
  auto f = fit_ellipse(PointSpan{xy.data(), 50}, FitMethod::lsq);
  REQUIRE(f.ok());
  const Conic& c = f.value.conic;
  CHECK(c.F == doctest::Approx(-1));
  for (int i = 0; i < 50; ++i) {
    const double x = xy[2 * i], y = xy[2 * i + 1];
    CHECK(c.A * x * x + c.B * x * y + c.C * y * y + c.D * x + c.E * y == doctest::Approx(1).epsilon(1e-9));
  }
  // Eq. 21 of the document gives the same centre.
  const double den = 4 * c.A * c.C - c.B * c.B;
  CHECK((c.B * c.E - 2 * c.C * c.D) / den == doctest::Approx(300).epsilon(1e-9));
  CHECK((c.B * c.D - 2 * c.A * c.E) / den == doctest::Approx(200).epsilon(1e-9));
}

TEST_CASE("noisy partial arc: centre errors of the geometric and least-squares fits") {
  SimOptions o;
  o.azimuths_deg = {90};
  o.axial_coupling = Vec2::Zero();
  o.noise = 80;
  o.coverage_deg = 120;
  o.samples_per_turn = 200;
  std::vector<double> err_lsq, err_geo;
  for (int seed = 1; seed <= 41; ++seed) {
    o.seed = seed;
    auto s = simulate(o).value;
    const PointSpan p{s.sets[0].xy.data(), s.sets[0].xy.size() / 2};
    auto a = fit_ellipse(p, FitMethod::lsq), g = fit_ellipse(p, FitMethod::geometric);
    REQUIRE(a.ok());
    REQUIRE(g.ok());
    err_lsq.push_back((a.value.ellipse.centre - s.sets[0].turns[0].true_centre).norm());
    err_geo.push_back((g.value.ellipse.centre - s.sets[0].turns[0].true_centre).norm());
  }
  // Medians: on short noisy arcs every estimator has a heavy tail of wild fits.
  std::nth_element(err_lsq.begin(), err_lsq.begin() + 20, err_lsq.end());
  std::nth_element(err_geo.begin(), err_geo.begin() + 20, err_geo.end());
  MESSAGE("median centre error on a 120 degree arc, noise 80: lsq " << err_lsq[20] << ", geometric " << err_geo[20]);
  // Measured, not hoped for: on a short noisy arc the per-set maximum-
  // likelihood fit is no better than the document's least squares
  // (docs/evaluation.md, "Estimators"); what helps there is the joint fit
  // (test_calibration).
  CHECK(err_geo[20] < 1.5 * err_lsq[20]);
  CHECK(err_lsq[20] < 600);
}

TEST_CASE("moments: translation is exact and O(1)") {
  const Ellipse truth = make_ellipse(Vec2(10, 20), 5, 3, 10);
  const auto xy = ellipse_points(truth, 40);
  Moments m;
  m.add(PointSpan{xy.data(), 40});
  const Moments t = m.translated(Vec2(-110, 1000));
  auto f = fit_ellipse_moments(t, FitMethod::direct);
  REQUIRE(f.ok());
  CHECK(f.value.ellipse.centre.x() == doctest::Approx(-100).epsilon(1e-9));
  CHECK(f.value.ellipse.centre.y() == doctest::Approx(1020).epsilon(1e-9));
  CHECK(t.count() == 40);
}

TEST_CASE("streaming moments give the same fit as a batch fit") {
  const Ellipse truth = make_ellipse(Vec2(-4000, 2500), 1200, 900, -20);
  const auto xy = ellipse_points(truth, 300);
  Moments m;
  for (int i = 0; i < 300; ++i) m.add(xy[2 * i], xy[2 * i + 1]);
  auto a = fit_ellipse_moments(m, FitMethod::taubin);
  auto b = fit_ellipse(PointSpan{xy.data(), 300}, FitMethod::taubin);
  REQUIRE(a.ok());
  REQUIRE(b.ok());
  CHECK((a.value.ellipse.centre - b.value.ellipse.centre).norm() < 1e-9);
}

TEST_CASE("the fit works when the origin lies on the ellipse (hard iron equal to the field)") {
  const Ellipse truth = make_ellipse(Vec2(1000, 0), 1000, 800, 0);  // passes through (0, 0)
  const auto xy = ellipse_points(truth, 100);
  for (FitMethod m : {FitMethod::lsq, FitMethod::direct, FitMethod::taubin, FitMethod::geometric}) {
    CAPTURE(fit_method_name(m));
    auto f = fit_ellipse(PointSpan{xy.data(), 100}, m);
    REQUIRE(f.ok());
    CHECK(f.value.ellipse.centre.x() == doctest::Approx(1000).epsilon(1e-9));
  }
  // The document's literal fit cannot represent a conic through the origin.
  auto lit = fit_ellipse(PointSpan{xy.data(), 100}, FitMethod::lsq_origin);
  CHECK_FALSE(lit.ok());
}

TEST_CASE("fit method names round-trip") {
  for (FitMethod m : kAll) {
    FitMethod back;
    REQUIRE(parse_fit_method(fit_method_name(m), &back));
    CHECK(back == m);
  }
  FitMethod x;
  CHECK_FALSE(parse_fit_method("bogus", &x));
  CHECK_FALSE(parse_fit_method(nullptr, &x));
}
