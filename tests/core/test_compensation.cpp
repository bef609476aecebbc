#include <doctest/doctest.h>

#include <cmath>

#include "helpers.hpp"
#include "magcal/compensation.hpp"

using namespace magcal;

TEST_CASE("K maps the ellipse onto a circle of radius R, in both forms") {
  const Ellipse e = make_ellipse(Vec2(5, 7), 3, 2, 40);
  const auto xy = test::ellipse_points(e, 36);
  for (KForm f : {KForm::symmetric, KForm::document}) {
    const Mat2 K = compensation_matrix(e.Q, 2.5, f);
    for (int i = 0; i < 36; ++i) {
      const Vec2 h = K * (Vec2(xy[2 * i], xy[2 * i + 1]) - e.centre);
      CHECK(h.norm() == doctest::Approx(2.5).epsilon(1e-12));
    }
  }
}

TEST_CASE("symmetric K is symmetric; document K is a proper rotation of it") {
  const Ellipse e = make_ellipse(Vec2(0, 0), 3, 2, 70);
  const Mat2 Ks = compensation_matrix(e.Q, 1, KForm::symmetric);
  const Mat2 Kd = compensation_matrix(e.Q, 1, KForm::document);
  CHECK(std::abs(Ks(0, 1) - Ks(1, 0)) < 1e-14);
  const Mat2 R = Kd * Ks.inverse();
  CHECK(R.determinant() == doctest::Approx(1).epsilon(1e-12));
  CHECK((R.transpose() * R - Mat2::Identity()).norm() < 1e-12);
  // Canonical: the rotation is within 45 degrees of the identity.
  CHECK(std::abs(std::atan2(R(1, 0), R(0, 0))) <= M_PI / 4 + 1e-12);
}

TEST_CASE("canonical eigenvectors: a proper rotation within 45 degrees, stable across the y-axis case") {
  for (double ang : {89.9, 90.1, -89.9, 0.0, 44.0, -44.0, 135.0}) {
    CAPTURE(ang);
    const Ellipse e = make_ellipse(Vec2(0, 0), 3, 2, ang);
    Mat2 U;
    Vec2 lam;
    canonical_eigen(e.Q, &U, &lam);
    CHECK(U.determinant() == doctest::Approx(1));
    CHECK(std::abs(std::atan2(U(1, 0), U(0, 0))) <= M_PI / 4 + 1e-12);
    CHECK((U * lam.asDiagonal() * U.transpose() - e.Q).norm() < 1e-12);
  }
  // Major axis at 89.9 and 90.1 degrees: the same document K up to noise.
  const Mat2 a = compensation_matrix(make_ellipse(Vec2(0, 0), 3, 2, 89.9).Q, 1, KForm::document);
  const Mat2 b = compensation_matrix(make_ellipse(Vec2(0, 0), 3, 2, 90.1).Q, 1, KForm::document);
  CHECK((a - b).norm() < 0.01);
}

TEST_CASE("shape error is zero for the true K up to scale and rotation") {
  Mat2 S;
  S << 1.1, 0.05, -0.02, 0.8;
  const Mat2 K = 3.0 * Eigen::Rotation2Dd(0.3).toRotationMatrix() * S.inverse();
  CHECK(shape_error(K, S) < 1e-12);
  CHECK(shape_error(Mat2::Identity(), S) > 0.1);
}
