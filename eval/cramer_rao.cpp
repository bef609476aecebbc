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

// The fitting capture's noise-free samples of set `s`, each with its set's
// centre subtracted (the turn's centre: drift inside a turn is not modelled).
std::vector<Vec2> true_offsets(const SimSet& s, const Mat2& S, const Vec2& centre, double saturation) {
  std::vector<Vec2> w;
  for (const SimTurn& t : s.turns)
    for (std::size_t j = t.first; j < t.first + t.count; ++j) {
      const double a = s.true_roll_deg[j] * M_PI / 180.0;
      const Vec2 x = t.true_centre + S * Vec2(s.true_radius * std::cos(a), s.true_radius * std::sin(a));
      if (saturation > 0 && (std::abs(x.x()) >= saturation || std::abs(x.y()) >= saturation)) continue;
      w.push_back(x - centre);
    }
  return w;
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
  // n: 6); with it each set's centre is its own (2 per set).
  const Eigen::Index nc = drift ? Eigen::Index(2 * n) : 6;
  const Eigen::Index c0 = Eigen::Index(2 + n), dim = c0 + nc;
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(dim, dim);
  Vec2 oracle_b = Vec2::Zero();
  std::size_t turns = 0;
  std::vector<Eigen::MatrixXd> G(n);  // d c_i / d (centre parameters)
  for (std::size_t i = 0; i < n; ++i) {
    const SimSet& s = fitting.sets[i];
    Vec2 c = Vec2::Zero();
    std::size_t samples = 0;
    for (const SimTurn& t : s.turns) c += t.true_centre * double(t.count), samples += t.count, oracle_b += t.true_centre, ++turns;
    if (samples == 0) return {};
    c /= double(samples);
    G[i] = Eigen::MatrixXd::Zero(2, nc);
    if (drift) {
      G[i].block(0, Eigen::Index(2 * i), 2, 2).setIdentity();
    } else {
      const double psi = s.azimuth_deg * M_PI / 180.0;
      G[i].block(0, 0, 2, 2).setIdentity();
      G[i].block(0, 2, 2, 2) = std::cos(psi) * Mat2::Identity();
      G[i].block(0, 4, 2, 2) = std::sin(psi) * Mat2::Identity();
    }
    Eigen::VectorXd g(dim);
    for (const Vec2& w : true_offsets(s, fitting.truth.S, c, saturation)) {
      const Vec2 Qw = Q * w;
      const double n2 = 4 * Qw.squaredNorm();
      if (!(n2 > 0)) continue;
      g.setZero();
      g(0) = w.dot(dQp * w), g(1) = w.dot(dQq * w);
      g(Eigen::Index(2 + i)) = -1;
      g.tail(nc) = G[i].transpose() * (-2 * Qw);
      J.noalias() += g * g.transpose() / (var * n2);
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
      // The oracle's b (the mean of the true centres) and the mean of the
      // centres' errors: the centres carry the drift, only their mean is b.
      Vec2 db = Vec2::Zero();
      for (std::size_t i = 0; i < n; ++i) db += G[i] * tc;
      cal.b = oracle_b + db / double(n);
    } else {
      cal.b = fitting.truth.b + tc.segment<2>(0);
      cal.m += tc.segment<2>(2), cal.n += tc.segment<2>(4);
    }
    out.push_back(cal);
  }
  return out;
}

}  // namespace magcal::eval
