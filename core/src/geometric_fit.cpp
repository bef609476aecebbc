// Geometric (maximum-likelihood to first order) ellipse fit: Levenberg-
// Marquardt on Sampson distances. The Sampson distance f / |grad f| equals the
// orthogonal distance to first order, which is exact enough for the axis
// ratios of magnetometer ellipses and costs one pass per iteration with no
// per-sample unknowns and no allocation.
#include <Eigen/Dense>
#include <cmath>

#include "magcal/ellipse_fit.hpp"

namespace magcal {
namespace {

using Mat5 = Eigen::Matrix<double, 5, 5>;
using Vec5 = Eigen::Matrix<double, 5, 1>;

struct Frame {
  Vec2 c;
  double s;
};

// Residual and its gradient for parameters t = [cx, cy, q11, q12, q22] at u.
inline double residual(const Vec5& t, const Vec2& u, Vec5* grad) {
  const Vec2 w(u.x() - t(0), u.y() - t(1));
  Mat2 Q;
  Q << t(2), t(3), t(3), t(4);
  const Vec2 g = Q * w;
  const double f = w.dot(g) - 1;
  const double n = g.norm();
  if (!(n > 0)) {
    if (grad) grad->setZero();
    return 0;
  }
  const double r = f / (2 * n);
  if (grad) {
    Vec5 df, dn;
    df << -2 * g.x(), -2 * g.y(), w.x() * w.x(), 2 * w.x() * w.y(), w.y() * w.y();
    // dg/dc = -Q, dg/dq11 = [w0, 0], dg/dq12 = [w1, w0], dg/dq22 = [0, w1]
    const Vec2 gq = -Q.transpose() * g;
    dn << gq.x(), gq.y(), g.x() * w.x(), g.x() * w.y() + g.y() * w.x(), g.y() * w.y();
    dn /= n;
    *grad = df / (2 * n) - f * dn / (2 * n * n);
  }
  return r;
}

double accumulate(const PointSpan& p, const Vec2& shift, const Frame& fr, const Vec5& t, Mat5* JtJ, Vec5* Jtr,
                  std::size_t* used) {
  double cost = 0;
  if (JtJ) JtJ->setZero();
  if (Jtr) Jtr->setZero();
  std::size_t n = 0;
  Vec5 g;
  double h[5][5] = {}, gr[5] = {};  // locals: see joint_fit.cpp
  for (std::size_t i = 0; i < p.count; ++i) {
    if (!p.used(i)) continue;
    const Vec2 u = (p.at(i) + shift - fr.c) / fr.s;
    const double r = residual(t, u, JtJ ? &g : nullptr);
    cost += r * r;
    if (JtJ) {
      for (int a = 0; a < 5; ++a) {
        gr[a] += g(a) * r;
        for (int b = a; b < 5; ++b) h[a][b] += g(a) * g(b);
      }
    }
    ++n;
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

Result<EllipseFit> refine_geometric(const PointSpan& points, const Ellipse& start, const Vec2& shift,
                                    int max_iterations) {
  const Frame fr{start.centre, start.mean_radius()};
  if (!(fr.s > 0) || !std::isfinite(fr.s))
    return Result<EllipseFit>::failure(Status::degenerate, "the starting ellipse has no size");
  Vec5 t = from_ellipse(start, fr);
  Mat5 JtJ;
  Vec5 Jtr;
  std::size_t used = 0;
  double cost = accumulate(points, shift, fr, t, &JtJ, &Jtr, &used);
  double lambda = 1e-3;
  int it = 0;
  bool converged = false;
  for (; it < max_iterations && !converged; ++it) {
    bool improved = false;
    for (int tries = 0; tries < 12 && !improved; ++tries) {
      Mat5 A = JtJ;
      A.diagonal() += lambda * JtJ.diagonal().cwiseMax(1e-12);
      const Vec5 step = A.ldlt().solve(-Jtr);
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
        const double rel = (cost - cn) / (cost > 0 ? cost : 1);
        t = tn;
        const bool small = step.norm() < 1e-10;  // see joint_fit.cpp
        (void)rel;
        cost = cn, JtJ = Hn, Jtr = gn, used = un;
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
  for (int k = 0; k < 6; ++k) {
    const Vec5 step = JtJ.ldlt().solve(-Jtr);
    if (!step.allFinite() || step.norm() > 1e-6 || !valid_shape(t + step)) break;
    t += step;
    cost = accumulate(points, shift, fr, t, &JtJ, &Jtr, &used);
    if (step.norm() < 1e-15) break;  // polish steps are not counted: their number is rounding's
  }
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
  return u;
}

}  // namespace magcal
