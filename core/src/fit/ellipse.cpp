#include "magcal/ellipse.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <string>

namespace magcal {

double Ellipse::mean_radius() const { return std::sqrt(semi_major * semi_minor); }

Result<Ellipse> ellipse_from_conic(const Conic& c) {
  const double disc = c.B * c.B - 4 * c.A * c.C;
  const double scale = std::abs(c.A) + std::abs(c.B) + std::abs(c.C);
  if (!(scale > 0) || !std::isfinite(disc))
    return Result<Ellipse>::failure(Status::not_ellipse, "the conic has no quadratic part (a line)");
  if (disc >= -1e-14 * scale * scale)
    return Result<Ellipse>::failure(
        Status::not_ellipse, std::string(disc > 1e-14 * scale * scale ? "the fitted conic is a hyperbola"
                                                                       : "the fitted conic is a parabola") +
                                 " (B^2 - 4AC = " + std::to_string(disc / (scale * scale)) + " after normalisation)");
  Mat2 Q;
  Q << c.A, c.B / 2, c.B / 2, c.C;
  const Vec2 g(c.D, c.E);
  const Vec2 centre = -0.5 * Q.ldlt().solve(g);
  // (p - centre)^T Q (p - centre) = centre^T Q centre - F
  const double s = centre.dot(Q * centre) - c.F;
  Mat2 Qn = Q / s;
  if (!std::isfinite(s) || s == 0 || !(Qn(0, 0) > 0) || !(Qn.determinant() > 0))
    return Result<Ellipse>::failure(Status::not_ellipse, "the fitted conic is an imaginary or point ellipse");
  Ellipse e;
  e.centre = centre;
  e.Q = 0.5 * (Qn + Qn.transpose());
  Eigen::SelfAdjointEigenSolver<Mat2> es(e.Q);
  const Vec2 lam = es.eigenvalues();  // ascending: lam(0) belongs to the major axis
  e.semi_major = 1 / std::sqrt(lam(0));
  e.semi_minor = 1 / std::sqrt(lam(1));
  const Vec2 major = es.eigenvectors().col(0);
  double ang = std::atan2(major.y(), major.x()) * 180.0 / M_PI;
  if (ang <= -90) ang += 180;
  if (ang > 90) ang -= 180;
  e.angle_deg = ang;
  if (!e.centre.allFinite() || !std::isfinite(e.semi_major) || !std::isfinite(e.semi_minor))
    return Result<Ellipse>::failure(Status::not_ellipse, "the fitted ellipse is not finite");
  return Result<Ellipse>::success(e);
}

Conic conic_from_ellipse(const Ellipse& e) {
  // (p-c)^T Q (p-c) - 1 = p^T Q p - 2 c^T Q p + c^T Q c - 1
  const Vec2 g = -2 * e.Q * e.centre;
  const double F = e.centre.dot(e.Q * e.centre) - 1;
  Conic c{e.Q(0, 0), 2 * e.Q(0, 1), e.Q(1, 1), g.x(), g.y(), F};
  const double norm = std::sqrt(c.A * c.A + c.B * c.B + c.C * c.C + c.D * c.D + c.E * c.E + c.F * c.F);
  // The document's form (constant = 1) only when the origin is clearly off the conic.
  const double k = std::abs(F) > 1e-9 * norm ? -1.0 / F : 1.0 / norm;
  c.A *= k, c.B *= k, c.C *= k, c.D *= k, c.E *= k, c.F *= k;
  return c;
}

Ellipse make_ellipse(const Vec2& centre, double semi_major, double semi_minor, double angle_deg) {
  const double t = angle_deg * M_PI / 180.0;
  Mat2 U;
  U << std::cos(t), -std::sin(t), std::sin(t), std::cos(t);
  Ellipse e;
  e.centre = centre;
  e.Q = U * Vec2(1 / (semi_major * semi_major), 1 / (semi_minor * semi_minor)).asDiagonal() * U.transpose();
  e.semi_major = semi_major;
  e.semi_minor = semi_minor;
  e.angle_deg = angle_deg;
  return e;
}

}  // namespace magcal
