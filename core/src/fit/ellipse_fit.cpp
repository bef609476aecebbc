#include "magcal/ellipse_fit.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <cstring>
#include <string>

#include "fit/subsample.hpp"

namespace magcal {
namespace {

using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;
using Mat5 = Eigen::Matrix<double, 5, 5>;
using Vec5 = Eigen::Matrix<double, 5, 1>;
using Vec6 = Eigen::Matrix<double, 6, 1>;

// Conic coefficients in the normalised frame u = (p - c) / s, mapped back.
Result<EllipseFit> from_normalised(const Vec6& t, const Vec2& c, double s) {
  if (!t.allFinite()) return Result<EllipseFit>::failure(Status::singular, "the fit produced non-finite coefficients");
  Conic cu{t(0), t(1), t(2), t(3), t(4), t(5)};
  auto eu = ellipse_from_conic(cu);
  if (!eu.ok()) return Result<EllipseFit>::failure(eu.error);
  EllipseFit f;
  f.ellipse.centre = c + s * eu.value.centre;
  f.ellipse.Q = eu.value.Q / (s * s);
  f.ellipse.semi_major = eu.value.semi_major * s;
  f.ellipse.semi_minor = eu.value.semi_minor * s;
  f.ellipse.angle_deg = eu.value.angle_deg;
  f.conic = conic_from_ellipse(f.ellipse);
  return Result<EllipseFit>::success(f);
}

Error check_spread(const Moments& m) {
  if (m.count() < 5)
    return {Status::too_few_samples, std::to_string(m.count()) + " usable samples; an ellipse fit needs at least 5"};
  if (!m.finite()) return {Status::non_finite, "sums of the samples overflow (values too large)"};
  const Vec2 c = m.mean();
  Mat2 cov;
  cov << m.central(2, 0, c, 1), m.central(1, 1, c, 1), m.central(1, 1, c, 1), m.central(0, 2, c, 1);
  const double tr = cov.trace();
  if (!(tr > 0) || !std::isfinite(tr)) return {Status::degenerate, "all samples are equal"};
  const double det = cov.determinant();
  if (!(det > 1e-10 * tr * tr)) return {Status::degenerate, "the samples are collinear (no spread across a line)"};
  return {};
}

Result<EllipseFit> fit_lsq(const Scatter6& S, const Vec2& c, double s) {
  const Mat5 A = S.topLeftCorner<5, 5>();
  const Vec5 rhs = S.col(5).head<5>();
  Eigen::LDLT<Mat5> ldlt(A);
  if (ldlt.info() != Eigen::Success || !(ldlt.rcond() > 1e-15))
    return Result<EllipseFit>::failure(Status::singular,
                                       "the least-squares system is singular (the conic passes through the origin "
                                       "of the fitting frame, or the data are degenerate)");
  Vec6 t;
  t.head<5>() = ldlt.solve(rhs);
  t(5) = -1;
  return from_normalised(t, c, s);
}

Result<EllipseFit> fit_direct(const Scatter6& S, const Vec2& c, double s) {
  const Mat3 S1 = S.block<3, 3>(0, 0), S2 = S.block<3, 3>(0, 3), S3 = S.block<3, 3>(3, 3);
  Eigen::LDLT<Mat3> l3(S3);
  if (l3.info() != Eigen::Success || !(l3.rcond() > 1e-15))
    return Result<EllipseFit>::failure(Status::singular, "the linear part of the direct fit is singular");
  const Mat3 T = -l3.solve(S2.transpose());
  const Mat3 M = S1 + S2 * T;
  Mat3 Mc;  // C1^-1 M with C1 the ellipse constraint 4AC - B^2
  Mc.row(0) = M.row(2) / 2;
  Mc.row(1) = -M.row(1);
  Mc.row(2) = M.row(0) / 2;
  Eigen::EigenSolver<Mat3> es(Mc);
  if (es.info() != Eigen::Success)
    return Result<EllipseFit>::failure(Status::singular, "the direct fit's eigenproblem did not converge");
  int best = -1;
  double best_err = 0;
  Vec3 a_best = Vec3::Zero();
  for (int k = 0; k < 3; ++k) {
    const Vec3 a = es.eigenvectors().col(k).real();
    const double cond = 4 * a(0) * a(2) - a(1) * a(1);
    if (!(cond > 0)) continue;
    const double err = a.dot(M * a) / cond;
    if (best < 0 || err < best_err) best = k, best_err = err, a_best = a;
  }
  if (best < 0) return Result<EllipseFit>::failure(Status::not_ellipse, "the direct fit found no ellipse");
  Vec6 t;
  t.head<3>() = a_best;
  t.tail<3>() = T * a_best;
  return from_normalised(t, c, s);
}

Result<EllipseFit> fit_taubin(const Moments& m, const Scatter6& S, const Vec2& c, double s) {
  const Vec5 sv = S.col(5).head<5>();
  const Mat5 Sr = S.topLeftCorner<5, 5>() - sv * sv.transpose() / S(5, 5);
  const double u2 = m.central(2, 0, c, s), uv = m.central(1, 1, c, s), v2 = m.central(0, 2, c, s);
  const double u1 = m.central(1, 0, c, s), v1 = m.central(0, 1, c, s);
  Mat5 N;
  N << 4 * u2, 2 * uv, 0, 2 * u1, 0,   //
      2 * uv, u2 + v2, 2 * uv, v1, u1,  //
      0, 2 * uv, 4 * v2, 0, 2 * v1,     //
      2 * u1, v1, 0, 1, 0,              //
      0, u1, 2 * v1, 0, 1;
  Eigen::GeneralizedSelfAdjointEigenSolver<Mat5> ges(Sr, N);
  if (ges.info() != Eigen::Success)
    return Result<EllipseFit>::failure(Status::singular, "Taubin's eigenproblem failed (degenerate data)");
  const Vec5 t5 = ges.eigenvectors().col(0);
  Vec6 t;
  t.head<5>() = t5;
  t(5) = -sv.dot(t5) / S(5, 5);
  return from_normalised(t, c, s);
}

}  // namespace

Error check_finite(const PointSpan& p) {
  if (p.count > 0 && p.xy == nullptr) return {Status::invalid_argument, "null sample pointer with a non-zero count"};
  for (std::size_t i = 0; i < p.count; ++i)
    if (!std::isfinite(p.xy[2 * i]) || !std::isfinite(p.xy[2 * i + 1]))
      return {Status::non_finite, "sample " + std::to_string(i) + " is not finite (NaN or infinity)"};
  return {};
}

Result<EllipseFit> fit_ellipse_moments(const Moments& m, FitMethod method) {
  Error e = check_spread(m);
  if (e.status != Status::ok) return Result<EllipseFit>::failure(e);
  Vec2 c = m.mean();
  double s = m.rms_radius();
  if (method == FitMethod::lsq_origin) {
    c = Vec2::Zero();
    s = std::sqrt(m.central(2, 0, c, 1) + m.central(0, 2, c, 1));
  }
  const Scatter6 S = m.scatter(c, s);
  if (!S.allFinite()) return Result<EllipseFit>::failure(Status::non_finite, "moments overflow (values too large)");
  Result<EllipseFit> r;
  switch (method) {
    case FitMethod::lsq:
    case FitMethod::lsq_origin: r = fit_lsq(S, c, s); break;
    case FitMethod::direct: r = fit_direct(S, c, s); break;
    case FitMethod::taubin: r = fit_taubin(m, S, c, s); break;
    case FitMethod::geometric:
      return Result<EllipseFit>::failure(Status::invalid_argument, "the geometric fit needs samples, not moments");
    default: return Result<EllipseFit>::failure(Status::invalid_argument, "unknown fit method");
  }
  if (r.ok()) r.value.used = m.count();
  return r;
}

double sampson_distance(const Ellipse& e, const Vec2& p) {
  const Vec2 w = p - e.centre;
  const Vec2 g = e.Q * w;
  const double f = w.dot(g) - 1;
  const double n = g.norm();
  return n > 0 ? f / (2 * n) : 0.0;
}

void ellipse_residuals(const PointSpan& p, const Ellipse& e, const Vec2& shift, double* rms_alg, double* rms_geo,
                       const Vec2& drift) {
  // Squared Sampson distance f^2 / (4 |Q w|^2) needs no square root per sample.
  double sa = 0, sg = 0, n = 0;
  const double cx = e.centre.x() - shift.x(), cy = e.centre.y() - shift.y();
  const double q11 = e.Q(0, 0), q12 = e.Q(0, 1), q22 = e.Q(1, 1);
  const bool drifting = drift != Vec2::Zero();
  for (std::size_t i = 0; i < p.count; ++i) {
    const double wt = p.excluded == nullptr || p.excluded[i] == 0 ? 1.0 : 0.0;
    const double tau = drifting ? detail::set_time(i, p.count) : 0.0;
    const double ux = drifting ? cx + tau * drift.x() : cx, uy = drifting ? cy + tau * drift.y() : cy;
    const double wx = wt != 0 ? p.xy[2 * i] - ux : 1.0, wy = wt != 0 ? p.xy[2 * i + 1] - uy : 0.0;
    const double gx = q11 * wx + q12 * wy, gy = q12 * wx + q22 * wy;
    const double f = wx * gx + wy * gy - 1;
    const double g2 = gx * gx + gy * gy;
    sa += wt * f * f;
    sg += g2 > 0 ? wt * f * f / (4 * g2) : 0.0;
    n += wt;
  }
  if (rms_alg) *rms_alg = n ? std::sqrt(sa / n) : 0;
  if (rms_geo) *rms_geo = n ? std::sqrt(sg / n) : 0;
}

Result<EllipseFit> fit_ellipse(const PointSpan& points, FitMethod method, const Vec2& shift, int max_iterations) {
  if (points.count > 0 && points.xy == nullptr)
    return Result<EllipseFit>::failure(Status::invalid_argument, "null sample pointer with a non-zero count");
  if (!shift.allFinite()) return Result<EllipseFit>::failure(Status::non_finite, "the translation is not finite");
  Moments m;
  m.add(points);
  // A NaN or infinity anywhere makes the sums non-finite; only then pay a
  // second pass to name the sample.
  if (!m.finite()) {
    Error e = check_finite(points);
    if (e.status != Status::ok) return Result<EllipseFit>::failure(e);
  }
  m = m.translated(shift);
  Result<EllipseFit> r;
  if (method == FitMethod::geometric) {
    r = fit_ellipse_moments(m, FitMethod::taubin);
    if (!r.ok() && r.error.status == Status::not_ellipse) r = fit_ellipse_moments(m, FitMethod::direct);
    if (!r.ok()) return r;
    r = refine_geometric(points, r.value.ellipse, shift, max_iterations);
  } else {
    r = fit_ellipse_moments(m, method);
  }
  if (!r.ok()) return r;
  // Every estimator ends here: a result is an ellipse with finite, positive
  // axes, or an error (a refinement can drift onto a line, Q singular).
  const Ellipse& e = r.value.ellipse;
  if (!(std::isfinite(e.semi_major) && std::isfinite(e.semi_minor) && e.semi_major > 0 && e.semi_minor > 0 &&
        e.centre.allFinite() && e.Q.allFinite() && std::isfinite(e.angle_deg)))
    return Result<EllipseFit>::failure(Status::degenerate,
                                       "the fit degenerates to a line or a point (an ellipse axis is zero or not finite)");
  r.value.used = m.count();
  ellipse_residuals(points, r.value.ellipse, shift, &r.value.rms_algebraic, &r.value.rms_geometric);
  return r;
}

}  // namespace magcal
