// The compensation coefficient K and zero bias b of one ellipse (docs/method.md, section 3):
// h = K (h_m - b) maps the ellipse onto a circle of radius R.
#pragma once

#include "magcal/ellipse.hpp"
#include "magcal/geometry.hpp"
#include "magcal/status.hpp"

namespace magcal {

enum class KForm : int {
  symmetric = 0,  // K = R U Lambda^1/2 U^T: unique, no rotation; safe to average
  document = 1,   // K = R Lambda^1/2 U^T, U a proper rotation within 45 degrees of identity
  // K = R Lambda^1/2 U^T with U exactly as the eigen solver returns it (det may
  // be -1, sign and order left to rounding): the document as printed. Only for
  // reproducing the reflection pitfall (docs/method.md, section 8); never average it.
  document_raw = 2,
};
constexpr int k_form_count = 3;
// The forms offered to users (CLI choices, JS names): document_raw, the last,
// exists only to reproduce the pitfall in tests.
constexpr int k_form_public_count = 2;

enum class RadiusMode : int {
  mean = 0,       // R = the ellipse's own mean radius sqrt(a1 a2): output stays in input units
  unit = 1,       // R = 1
  reference = 2,  // R = a given reference field magnitude
};
constexpr int radius_mode_count = 3;

const char* k_form_name(KForm f) noexcept;
bool parse_k_form(const char* name, KForm* out) noexcept;
const char* radius_mode_name(RadiusMode r) noexcept;
bool parse_radius_mode(const char* name, RadiusMode* out) noexcept;  // "mean", "unit", "reference" 

// Canonical eigen-decomposition Q = U diag(lambda) U^T with det U = +1 and the
// rotation angle of U in (-45, 45] degrees, so that the choice is the same for
// every azimuth whatever the solver returns (docs/method.md, section 8).
void canonical_eigen(const Mat2& Q, Mat2* U, Vec2* lambda);

// K for a normalised ellipse matrix Q ((p-c)^T Q (p-c) = 1) and radius R.
Mat2 compensation_matrix(const Mat2& Q, double R, KForm form);

// Polar decomposition K = Rot * P: the rotation part (used to compare K's).
Mat2 rotation_part(const Mat2& K);

// Shape error of a calibration up to scale and rotation: with M = K S / sqrt|det(K S)|,
// the Frobenius norm of M^T M - I. 0 for a perfect K.
double shape_error(const Mat2& K, const Mat2& S_true);

}  // namespace magcal
