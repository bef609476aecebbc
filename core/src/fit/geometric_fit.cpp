// Geometric (maximum-likelihood to first order) ellipse fit: Levenberg-
// Marquardt on Sampson distances. The Sampson distance f / |grad f| equals the
// orthogonal distance to first order, which is exact enough for the axis
// ratios of magnetometer ellipses and costs one pass per iteration with no
// per-sample unknowns and no allocation.
#include <Eigen/Dense>
#include <cmath>
#include <vector>

#include "fit/subsample.hpp"
#include "magcal/ellipse_fit.hpp"

namespace magcal {
namespace {

using Mat5 = Eigen::Matrix<double, 5, 5>;
using Vec5 = Eigen::Matrix<double, 5, 1>;

struct Frame {
  Vec2 c;
  double s;
};

// Parameters t = [cx, cy, q11, q12, q22] in the frame: u = (p + shift - c) / s,
// residual f / (2 |Q (u - c)|) with f = (u - c)^T Q (u - c) - 1.
double accumulate(const PointSpan& p, const Vec2& shift, const Frame& fr, const Vec5& t, Mat5* JtJ, Vec5* Jtr,
                  std::size_t* used) {
  // The residual() arithmetic in scalars with the sums in locals (as in
  // joint_fit.cpp): Eigen's small temporaries per sample cost twice as much.
  double cost = 0;
  std::size_t n = 0;
  double h[5][5] = {}, gr[5] = {};
  const double cx = t(0), cy = t(1), q11 = t(2), q12 = t(3), q22 = t(4);
  const double sx = shift.x(), sy = shift.y(), fx = fr.c.x(), fy = fr.c.y(), isc = 1 / fr.s;
  for (std::size_t i = 0; i < p.count; ++i) {
    if (!p.used(i)) continue;
    ++n;
    const double wx = (p.xy[2 * i] + sx - fx) * isc - cx, wy = (p.xy[2 * i + 1] + sy - fy) * isc - cy;
    const double gx = q11 * wx + q12 * wy, gy = q12 * wx + q22 * wy;
    const double f = wx * gx + wy * gy - 1;
    const double nn = std::sqrt(gx * gx + gy * gy);
    if (!(nn > 0)) continue;
    const double rn = 1 / nn, inv = 0.5 * rn;  // one division per sample
    const double r = f * inv;
    cost += r * r;
    if (!JtJ) continue;
    // d f = [-2 g, w_x^2, 2 w_x w_y, w_y^2]; d|g| = [-Q g, g_x w_x, g_x w_y + g_y w_x, g_y w_y] / |g|.
    const double fin = r * rn;
    const double df[5] = {-2 * gx, -2 * gy, wx * wx, 2 * wx * wy, wy * wy};
    const double dn[5] = {-(q11 * gx + q12 * gy) * rn, -(q12 * gx + q22 * gy) * rn, gx * wx * rn,
                          (gx * wy + gy * wx) * rn, gy * wy * rn};
    double g[5];
    for (int a = 0; a < 5; ++a) g[a] = df[a] * inv - dn[a] * fin;
    for (int a = 0; a < 5; ++a) {
      gr[a] += g[a] * r;
      for (int b = a; b < 5; ++b) h[a][b] += g[a] * g[b];
    }
  }
  if (JtJ) {
    for (int a = 0; a < 5; ++a) {
      (*Jtr)(a) = gr[a];
      for (int b = 0; b < 5; ++b) (*JtJ)(a, b) = a <= b ? h[a][b] : h[b][a];
    }
  }
  if (used) *used = n;
  return cost;
}

bool valid_shape(const Vec5& t) { return t(2) > 0 && t(2) * t(4) - t(3) * t(3) > 0 && t.allFinite(); }

Ellipse to_ellipse(const Vec5& t, const Frame& fr) {
  Mat2 Q;
  Q << t(2), t(3), t(3), t(4);
  Ellipse e;
  e.centre = fr.c + fr.s * Vec2(t(0), t(1));
  e.Q = Q / (fr.s * fr.s);
  Eigen::SelfAdjointEigenSolver<Mat2> es(e.Q);
  e.semi_major = 1 / std::sqrt(es.eigenvalues()(0));
  e.semi_minor = 1 / std::sqrt(es.eigenvalues()(1));
  const Vec2 major = es.eigenvectors().col(0);
  double ang = std::atan2(major.y(), major.x()) * 180.0 / M_PI;
  if (ang <= -90) ang += 180;
  if (ang > 90) ang -= 180;
  e.angle_deg = ang;
  return e;
}

Vec5 from_ellipse(const Ellipse& e, const Frame& fr) {
  const Vec2 c = (e.centre - fr.c) / fr.s;
  const Mat2 Q = e.Q * fr.s * fr.s;
  Vec5 t;
  t << c.x(), c.y(), Q(0, 0), Q(0, 1), Q(1, 1);
  return t;
}

}  // namespace

namespace {

// Levenberg-Marquardt from t to a step below 1e-10; then (when polish) plain
// Gauss-Newton steps (see joint_fit.cpp). Returns the LM iterations.
int levenberg_marquardt(const PointSpan& points, const Vec2& shift, const Frame& fr, Vec5& t, int max_iterations,
                        bool polish, std::size_t* used) {
  Mat5 JtJ;
  Vec5 Jtr;
  double cost = accumulate(points, shift, fr, t, &JtJ, &Jtr, used);
  double lambda = 1e-3;
  int it = 0;
  bool converged = false;
  for (; it < max_iterations && !converged; ++it) {
    bool improved = false;
    for (int tries = 0; tries < 12 && !improved; ++tries) {
      Mat5 A = JtJ;
      A.diagonal() += lambda * JtJ.diagonal().cwiseMax(1e-12);
      const Vec5 step = A.ldlt().solve(-Jtr);
      // A step this small cannot be judged by the cost, which is flat to
      // rounding here: retrying with more damping only repeated passes
      // (up to 12). The polish below places the last digits.
      if (step.norm() < 1e-10) {
        converged = improved = true;
        break;
      }
      const Vec5 tn = t + step;
      if (!valid_shape(tn)) {
        lambda *= 8;
        continue;
      }
      Mat5 Hn;
      Vec5 gn;
      std::size_t un = 0;
      const double cn = accumulate(points, shift, fr, tn, &Hn, &gn, &un);
      if (cn <= cost) {
        t = tn;
        const bool small = step.norm() < 1e-10;  // see joint_fit.cpp
        cost = cn, JtJ = Hn, Jtr = gn, *used = un;
        lambda = std::max(lambda / 4, 1e-12);
        improved = true;
        converged = small;
      } else {
        lambda *= 8;
      }
    }
    if (!improved) break;  // no step lowers the cost: a minimum to rounding
  }
  // Gauss-Newton polish: see joint_fit.cpp.
  for (int k = 0; k < 6 && polish; ++k) {
    const Vec5 step = JtJ.ldlt().solve(-Jtr);
    if (!step.allFinite() || step.norm() > 1e-6 || !valid_shape(t + step)) break;
    t += step;
    cost = accumulate(points, shift, fr, t, &JtJ, &Jtr, used);
    if (step.norm() < 1e-15) break;  // polish steps are not counted: their number is rounding's
  }
  return it;
}

// Undamped Gauss-Newton on all samples from a start next to the minimum
// (the coarse fit's); false (t unchanged) when a step is large or raises the
// cost. A step below 1e-9 is taken without another pass (joint_fit.cpp).
bool gauss_newton(const PointSpan& points, const Vec2& shift, const Frame& fr, Vec5& t, std::size_t* used) {
  Mat5 JtJ;
  Vec5 Jtr;
  Vec5 cur = t;
  double cost = accumulate(points, shift, fr, cur, &JtJ, &Jtr, used);
  for (int k = 0; k < 10; ++k) {
    const Vec5 step = JtJ.ldlt().solve(-Jtr);
    if (!step.allFinite() || step.norm() > 1e-2 || !valid_shape(cur + step)) return false;
    if (step.norm() < 1e-9) {
      cur += step;
      break;
    }
    Mat5 Hn;
    Vec5 gn;
    std::size_t un = 0;
    const double cn = accumulate(points, shift, fr, cur + step, &Hn, &gn, &un);
    if (cn > cost * (1 + 1e-9)) return false;
    cur += step;
    cost = cn, JtJ = Hn, Jtr = gn, *used = un;
  }
  t = cur;
  return true;
}

}  // namespace

Result<EllipseFit> refine_geometric(const PointSpan& points, const Ellipse& start, const Vec2& shift,
                                    int max_iterations) {
  const Frame fr{start.centre, start.mean_radius()};
  if (!(fr.s > 0) || !std::isfinite(fr.s))
    return Result<EllipseFit>::failure(Status::degenerate, "the starting ellipse has no size");
  Vec5 t = from_ellipse(start, fr);
  std::size_t used = 0, candidates = 0;
  for (std::size_t i = 0; i < points.count; ++i) candidates += points.used(i);
  // Long sets: converge on every k-th sample (at most kCoarse), then finish
  // with Gauss-Newton on all of them, as the joint fit does: the iterations
  // far from the minimum are paid on the subsample, and only the last few
  // full passes see every sample.
  constexpr std::size_t kCoarse = 4096;
  int it = 0;
  bool done = false;
  if (candidates > 2 * kCoarse) {
    const std::vector<double> sub = detail::strided_used(points, candidates, kCoarse);
    std::size_t sub_used = 0;
    it = levenberg_marquardt(PointSpan{sub.data(), sub.size() / 2, nullptr}, shift, fr, t, max_iterations, false,
                             &sub_used);
    done = gauss_newton(points, shift, fr, t, &used);
    if (!done) t = from_ellipse(start, fr);  // back to the start: LM on all samples
  }
  if (!done) it = levenberg_marquardt(points, shift, fr, t, max_iterations, true, &used);
  EllipseFit f;
  f.ellipse = to_ellipse(t, fr);
  f.conic = conic_from_ellipse(f.ellipse);
  f.used = used;
  f.iterations = it;
  if (!f.ellipse.centre.allFinite())
    return Result<EllipseFit>::failure(Status::no_convergence, "the geometric refinement diverged");
  return Result<EllipseFit>::success(f);
}

EllipseUncertainty ellipse_uncertainty(const PointSpan& points, const Ellipse& e, const Vec2& shift) {
  EllipseUncertainty u;
  const Frame fr{e.centre, e.mean_radius()};
  if (!(fr.s > 0)) return u;
  const Vec5 t = from_ellipse(e, fr);
  Mat5 JtJ;
  Vec5 Jtr;
  std::size_t n = 0;
  const double cost = accumulate(points, shift, fr, t, &JtJ, &Jtr, &n);
  if (n <= 5) return u;
  const double sigma2 = cost / static_cast<double>(n - 5);
  Eigen::LDLT<Mat5> ldlt(JtJ);
  if (ldlt.info() != Eigen::Success || !(ldlt.rcond() > 1e-14)) return u;
  const Mat5 cov = ldlt.solve(Mat5::Identity()) * sigma2;
  u.sigma = std::sqrt(sigma2) * fr.s;
  u.centre = Vec2(std::sqrt(std::max(cov(0, 0), 0.0)), std::sqrt(std::max(cov(1, 1), 0.0))) * fr.s;
  // In this frame Q is about the identity: log axis ratio ~ sqrt((q11-q22)^2 + 4 q12^2),
  // radius ~ (q11 + q22)^(-1/2).
  const double d11 = cov(2, 2), d22 = cov(4, 4), d12 = cov(3, 3), c1122 = cov(2, 4);
  u.shape = std::sqrt(std::max(0.0, d11 + d22 - 2 * c1122 + 4 * d12)) / 2;
  u.radius = std::sqrt(std::max(0.0, d11 + d22 + 2 * c1122)) / 4;
  // Shape known, size free: the parameters (cx, cy, e) with Q = (1 + e) Q0.
  Eigen::Matrix<double, 5, 3> T = Eigen::Matrix<double, 5, 3>::Zero();
  T(0, 0) = T(1, 1) = 1;
  T(2, 2) = t(2), T(3, 2) = t(3), T(4, 2) = t(4);
  const Eigen::Matrix3d I3 = T.transpose() * JtJ * T;
  Eigen::LDLT<Eigen::Matrix3d> l3(I3);
  if (l3.info() == Eigen::Success && l3.rcond() > 1e-14) {
    const Eigen::Matrix3d c3 = l3.solve(Eigen::Matrix3d::Identity()) * sigma2;
    u.centre_cov_shared_shape = c3.topLeftCorner<2, 2>() * (fr.s * fr.s);
  }
  return u;
}

}  // namespace magcal
