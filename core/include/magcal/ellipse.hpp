// A conic and the ellipse it describes.
#pragma once

#include "magcal/geometry.hpp"
#include "magcal/status.hpp"

namespace magcal {

// General conic A x^2 + B x y + C y^2 + D x + E y + F = 0, in input units.
struct Conic {
  double A = 0, B = 0, C = 0, D = 0, E = 0, F = 0;
};

// Ellipse in centre form: (p - centre)^T Q (p - centre) = 1, Q symmetric
// positive definite. Semi-axes in input units; angle of the major axis from
// the x axis in degrees, in (-90, 90].
struct Ellipse {
  Vec2 centre{0.0, 0.0};
  Mat2 Q = Mat2::Identity();
  double semi_major = 1, semi_minor = 1, angle_deg = 0;
  double mean_radius() const;  // sqrt(semi_major * semi_minor)
};

// Centre form of a conic. Fails with not_ellipse for a hyperbola, parabola,
// imaginary or degenerate conic (message says which).
Result<Ellipse> ellipse_from_conic(const Conic& c);

// Conic of an ellipse, scaled so that F = -1 when that is representable
// (the document's form A x^2 + ... + E y = 1), otherwise so that |coeffs| = 1.
Conic conic_from_ellipse(const Ellipse& e);

// Ellipse with the given centre, semi-axes and major-axis angle.
Ellipse make_ellipse(const Vec2& centre, double semi_major, double semi_minor, double angle_deg);

}  // namespace magcal
