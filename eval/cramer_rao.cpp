// The Cramér-Rao bound of the joint model (see cramer_rao.hpp). For an
// implicit model f(x; theta) = (x - c)^T Q (x - c) - e = 0 and isotropic
// Gaussian noise sigma on x, a sample's information is, to first order in
// sigma, grad_theta f grad_theta f^T / (sigma^2 |grad_x f|^2): the
// Gauss-Newton matrix of the Sampson cost, here at the truth.
#include "cramer_rao.hpp"

#include <Eigen/Dense>
#include <cmath>

namespace magcal::eval {

namespace {

// Shape with det 1 from two parameters, as the joint fit has it.
Mat2 shape_of(double p, double q) {
  Mat2 Q;
  Q << p, q, q, (1 + q * q) / p;
  return Q;
}

// A K whose K^T K is Q (the symmetric root; a rotation of K only turns
// every roll by one angle, which the evaluation's reference offset removes).
Mat2 k_of(const Mat2& Q) {
  Eigen::SelfAdjointEigenSolver<Mat2> es(Q);
  return es.eigenvectors() * es.eigenvalues().cwiseSqrt().asDiagonal() * es.eigenvectors().transpose();
}

// The fitting capture's noise-free samples of one turn about the turn's
// centre at each sample (the drift inside the turn moves it linearly), with
// each sample's place in the turn, -0.5 to 0.5.
struct TrueOffset {
  Vec2 w;
  double tau;
};

std::vector<TrueOffset> true_offsets(const SimSet& s, const SimTurn& t, const Mat2& S, double saturation) {
  std::vector<TrueOffset> out;
  for (std::size_t j = t.first; j < t.first + t.count; ++j) {
    const double a = s.true_roll_deg[j] * M_PI / 180.0;
    const Vec2 w = S * Vec2(s.true_radius * std::cos(a), s.true_radius * std::sin(a));
    const Vec2 x = t.true_centre + w;  // the shape's extent about the turn's mean centre decides clipping
    if (saturation > 0 && (std::abs(x.x()) >= saturation || std::abs(x.y()) >= saturation)) continue;
    out.push_back({w, (double(j - t.first) + 0.5) / double(t.count) - 0.5});
  }
  return out;
}

}  // namespace

std::vector<Calibration> cramer_rao_draws(const Simulation& fitting, double noise, double quantisation,
                                          double saturation, bool drift, int draws, std::uint64_t seed) {
  const Mat2& K = fitting.truth.K;
  const Mat2 KtK = K.transpose() * K;
  const Mat2 Q = KtK / std::sqrt(KtK.determinant());
  const double p = Q(0, 0), q = Q(0, 1);
  Mat2 dQp, dQq;
  dQp << 1, 0, 0, -(1 + q * q) / (p * p);
  dQq << 0, 1, 1, 2 * q / p;
  const double var = noise * noise + quantisation * quantisation / 12;
  const std::size_t n = fitting.sets.size();
  if (n == 0 || !(var > 0)) return {};
  // Parameters: p, q, each set's squared radius e_i, then the centres':
  // without drift the centres are b + m cos psi + n sin psi exactly (b, m,
  // n: 6); with it each turn has its own centre and, since the drift moves
  // it during the turn, its own linear drift (4 per turn).
  std::size_t turns = 0;
  for (const SimSet& s : fitting.sets) turns += s.turns.size();
  const Eigen::Index nc = drift ? Eigen::Index(4 * turns) : 6;
  const Eigen::Index c0 = Eigen::Index(2 + n), dim = c0 + nc;
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(dim, dim);
  Vec2 oracle_b = Vec2::Zero();
  std::vector<Eigen::Index> turn_column;  // drift: each turn's centre columns
  Eigen::VectorXd g(dim);
  for (std::size_t i = 0; i < n; ++i) {
    const SimSet& s = fitting.sets[i];
    if (s.turns.empty()) return {};
    const double psi = s.azimuth_deg * M_PI / 180.0;
    for (const SimTurn& t : s.turns) {
      oracle_b += t.true_centre;
      const Eigen::Index col = Eigen::Index(4 * turn_column.size());
      turn_column.push_back(col);
      for (const TrueOffset& o : true_offsets(s, t, fitting.truth.S, saturation)) {
        const Vec2 Qw = Q * o.w;
        const double n2 = 4 * Qw.squaredNorm();
        if (!(n2 > 0)) continue;
        const Vec2 dc = -2 * Qw;  // d f / d centre
        g.setZero();
        g(0) = o.w.dot(dQp * o.w), g(1) = o.w.dot(dQq * o.w);
        g(Eigen::Index(2 + i)) = -1;
        if (drift) {
          g.segment<2>(c0 + col) = dc;
          g.segment<2>(c0 + col + 2) = o.tau * dc;
        } else {
          g.segment<2>(c0) = dc;
          g.segment<2>(c0 + 2) = std::cos(psi) * dc;
          g.segment<2>(c0 + 4) = std::sin(psi) * dc;
        }
        J.noalias() += g * g.transpose() / (var * n2);
      }
    }
  }
  oracle_b /= double(turns);
  // Scaled to a unit diagonal first: p is about 1, e about the radius squared.
  const Eigen::VectorXd d = J.diagonal().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd Js = d.asDiagonal() * J * d.asDiagonal();
  Eigen::LLT<Eigen::MatrixXd> info(Js);
  if (info.info() != Eigen::Success) return {};
  const Eigen::MatrixXd cov = d.asDiagonal() * info.solve(Eigen::MatrixXd::Identity(dim, dim)) * d.asDiagonal();
  Eigen::LLT<Eigen::MatrixXd> root(cov);
  if (root.info() != Eigen::Success) return {};
  const Eigen::MatrixXd L = root.matrixL();
  Rng rng(seed);
  std::vector<Calibration> out;
  out.reserve(std::size_t(draws));
  Eigen::VectorXd z(dim);
  for (int k = 0; k < draws; ++k) {
    for (Eigen::Index j = 0; j < dim; ++j) z(j) = rng.gaussian();
    const Eigen::VectorXd t = L * z;
    if (!(p + t(0) > 0)) continue;
    Calibration cal;
    cal.K = k_of(shape_of(p + t(0), q + t(1)));
    cal.has_azimuth_offset = true;
    cal.m = fitting.truth.m, cal.n = fitting.truth.n;
    const Eigen::VectorXd tc = t.tail(nc);
    if (drift) {
      // The oracle's b (the mean of the true turn centres) and the mean of
      // the turn centres' errors: the centres carry the drift, only their
      // mean is b.
      Vec2 db = Vec2::Zero();
      for (const Eigen::Index col : turn_column) db += tc.segment<2>(col);
      cal.b = oracle_b + db / double(turns);
    } else {
      cal.b = fitting.truth.b + tc.segment<2>(0);
      cal.m += tc.segment<2>(2), cal.n += tc.segment<2>(4);
    }
    out.push_back(cal);
  }
  return out;
}

}  // namespace magcal::eval
