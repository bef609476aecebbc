// Fitting one ellipse to one set of samples.
//
// Every estimator works on data centred on their mean and scaled to unit RMS
// radius, then maps the result back, except `lsq_origin`, which reproduces the
// document's fit literally (scaled but not centred) so that its behaviour can
// be measured.
#pragma once

#include <cstddef>
#include <vector>

#include "magcal/ellipse.hpp"
#include "magcal/geometry.hpp"
#include "magcal/moments.hpp"
#include "magcal/status.hpp"

namespace magcal {

enum class FitMethod : int {
  lsq = 0,         // the document's A x^2+Bxy+Cy^2+Dx+Ey = 1 least squares (eq. 9), on centred data
  direct = 1,      // Fitzgibbon's ellipse-specific fit, Halir and Flusser's stable form
  taubin = 2,      // Taubin's gradient-weighted algebraic fit (bias-corrected to first order)
  geometric = 3,   // Levenberg-Marquardt on Sampson distances, started from Taubin
  lsq_origin = 4,  // the document's fit on raw coordinates (not translation-equivariant)
};
constexpr int fit_method_count = 5;

const char* fit_method_name(FitMethod m) noexcept;  // "lsq", "direct", ...
bool parse_fit_method(const char* name, FitMethod* out) noexcept;

struct EllipseFit {
  Conic conic;          // in input units
  Ellipse ellipse;
  std::size_t used = 0;  // samples that entered the fit
  double rms_algebraic = 0;  // RMS of (p-c)^T Q (p-c) - 1 (dimensionless)
  double rms_geometric = 0;  // RMS Sampson distance, input units
  int iterations = 0;        // geometric fit only
};

// Fits one ellipse from moments alone (lsq, direct, taubin, lsq_origin).
// `geometric` needs the samples: use fit_ellipse. Thread safe; O(1).
Result<EllipseFit> fit_ellipse_moments(const Moments& m, FitMethod method);

// Fits one ellipse to `points` (excluded samples skipped). Validates input:
// non-finite values give non_finite with the sample index; fewer than 5 used
// samples give too_few_samples; collinear or equal samples give degenerate.
// `shift` is added to every sample first (a translation without a copy).
// Thread safe; safe on untrusted input.
Result<EllipseFit> fit_ellipse(const PointSpan& points, FitMethod method,
                               const Vec2& shift = Vec2::Zero(), int max_iterations = 100);

// Levenberg-Marquardt refinement of `start` on Sampson distances of the used
// samples (+ shift). Returns the refined ellipse and its iteration count.
Result<EllipseFit> refine_geometric(const PointSpan& points, const Ellipse& start, const Vec2& shift,
                                    int max_iterations);

// Standard errors of an ellipse's parameters from the Sampson-distance
// Jacobian at that ellipse: centre (input units) and the relative error of
// its shape (axis ratio) and of its mean radius. Zero when underdetermined.
struct EllipseUncertainty {
  Vec2 centre{0, 0};
  double shape = 0;   // std error of log(semi_major / semi_minor)
  double radius = 0;  // std error of the mean radius, relative
  double sigma = 0;   // residual std dev, input units
  // Covariance of the centre (input units^2) with the shape known and the
  // size free: what a fit sharing its shape with other azimuths knows of
  // this azimuth's centre. Zero when it cannot be computed.
  Mat2 centre_cov_shared_shape = Mat2::Zero();
};
EllipseUncertainty ellipse_uncertainty(const PointSpan& points, const Ellipse& e, const Vec2& shift);

// Residual statistics of an ellipse against samples (+ shift). With `drift`
// the centre moves linearly by that much (input units) from the first
// sample to the last, as AzimuthReport::centre_drift; e.centre is where it
// is at the middle of the span.
void ellipse_residuals(const PointSpan& points, const Ellipse& e, const Vec2& shift,
                       double* rms_algebraic, double* rms_geometric, const Vec2& drift = Vec2::Zero());

// Sampson distance of one point from an ellipse (input units, signed).
double sampson_distance(const Ellipse& e, const Vec2& p);

// Checks every sample of `points` is finite; names the first bad index.
Error check_finite(const PointSpan& points);

}  // namespace magcal
