#include "magcal/moments.hpp"

#include <cmath>
#include <cstring>

namespace magcal {
namespace {

constexpr double kBinom[5][5] = {
    {1, 0, 0, 0, 0}, {1, 1, 0, 0, 0}, {1, 2, 1, 0, 0}, {1, 3, 3, 1, 0}, {1, 4, 6, 4, 1}};

// Exponents of xi = [u^2, uv, v^2, u, v, 1].
constexpr int kExpU[6] = {2, 1, 0, 1, 0, 0};
constexpr int kExpV[6] = {0, 1, 2, 0, 1, 0};

// The sums in pairs: w = [u, v] and its swap give [u^k, v^k] and
// [u^(k-1) v, v^(k-1) u] lane by lane. GCC and Clang vector types lower to
// SSE2 natively and to f64x2 in wasm (-msimd128 on this file); each lane is
// the same IEEE operation on every target, so the digits do not depend on
// it. A sample is one vector load: building vectors lane by lane from
// scalars cost more in wasm than the arithmetic. One formula per sample for
// every path (single sample, batch, masked).
#if defined(__GNUC__) || defined(__clang__)
using D2 = double __attribute__((vector_size(16)));
inline D2 load2(const double* p) {
  D2 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline D2 swap2(D2 v) { return __builtin_shufflevector(v, v, 1, 0); }
inline double lane(D2 v, int k) { return v[k]; }
inline D2 pair(double a, double b) { return D2{a, b}; }
#else
struct D2 {
  double v[2];
  D2 operator*(const D2& o) const { return {{v[0] * o.v[0], v[1] * o.v[1]}}; }
  D2 operator-(const D2& o) const { return {{v[0] - o.v[0], v[1] - o.v[1]}}; }
  D2& operator+=(const D2& o) { v[0] += o.v[0], v[1] += o.v[1]; return *this; }
};
inline D2 load2(const double* p) { return {{p[0], p[1]}}; }
inline D2 swap2(D2 a) { return {{a.v[1], a.v[0]}}; }
inline double lane(D2 a, int k) { return a.v[k]; }
inline D2 pair(double a, double b) { return {{a, b}}; }
#endif

}  // namespace

struct Moments::PairSums {
  D2 a1 = pair(0, 0), a2 = pair(0, 0), a3 = pair(0, 0), b3 = pair(0, 0);
  D2 a4 = pair(0, 0), b4 = pair(0, 0), c11 = pair(0, 0), c22 = pair(0, 0);
  double cnt = 0;

  // One sample w = [u, v] about the origin; w = 0 (an excluded sample) adds nothing.
  inline void add(D2 w, double weight) {
    const D2 ws = swap2(w);
    const D2 p2 = w * w;    // u^2, v^2
    const D2 p3 = p2 * w;   // u^3, v^3
    const D2 q3 = p2 * ws;  // u^2 v, v^2 u
    cnt += weight;
    a1 += w, a2 += p2, a3 += p3, b3 += q3;
    a4 += p3 * w;    // u^4, v^4
    b4 += p3 * ws;   // u^3 v, v^3 u
    c11 += w * ws;   // u v (both lanes)
    c22 += q3 * ws;  // u^2 v^2 in lane 0
  }
};

void Moments::store(const PairSums& p) noexcept {
  s_[0][0] += p.cnt;
  s_[1][0] += lane(p.a1, 0), s_[0][1] += lane(p.a1, 1);
  s_[2][0] += lane(p.a2, 0), s_[1][1] += lane(p.c11, 0), s_[0][2] += lane(p.a2, 1);
  s_[3][0] += lane(p.a3, 0), s_[2][1] += lane(p.b3, 0);
  s_[1][2] += lane(p.b3, 1), s_[0][3] += lane(p.a3, 1);
  s_[4][0] += lane(p.a4, 0), s_[3][1] += lane(p.b4, 0), s_[2][2] += lane(p.c22, 0);
  s_[1][3] += lane(p.b4, 1), s_[0][4] += lane(p.a4, 1);
  n_ += static_cast<std::size_t>(p.cnt);
}

void Moments::add(double x, double y) noexcept {
  if (n_ == 0) origin_ = Vec2(x, y);
  PairSums p;
  p.add(pair(x - origin_.x(), y - origin_.y()), 1.0);
  store(p);
}

void Moments::add(const PointSpan& p) noexcept {
  std::size_t i = 0;
  // The first used sample sets the origin; the rest go through a loop with
  // the sums in locals, so that the compiler keeps them in registers (the
  // member array would alias the input).
  while (n_ == 0 && i < p.count) {
    if (p.used(i)) add(p.xy[2 * i], p.xy[2 * i + 1]);
    ++i;
  }
  const D2 o = pair(origin_.x(), origin_.y());
  const double* xy = p.xy;
  const std::uint8_t* ex = p.excluded;
  PairSums s;
  if (ex == nullptr) {
    for (; i < p.count; ++i) s.add(load2(xy + 2 * i) - o, 1.0);
  } else {
    const D2 zero = pair(0, 0);
    for (; i < p.count; ++i) {
      // Excluded samples may hold anything (NaN included): select, never multiply.
      const bool use = ex[i] == 0;
      s.add(use ? load2(xy + 2 * i) - o : zero, use ? 1.0 : 0.0);
    }
  }
  store(s);
}

void Moments::clear() noexcept { *this = Moments(); }

Vec2 Moments::mean() const noexcept {
  if (n_ == 0) return Vec2::Zero();
  return origin_ + Vec2(s_[1][0], s_[0][1]) / static_cast<double>(n_);
}

double Moments::rms_radius() const noexcept {
  if (n_ == 0) return 0;
  const Vec2 c = mean();
  const double v = central(2, 0, c, 1.0) + central(0, 2, c, 1.0);
  return v > 0 ? std::sqrt(v) : 0.0;
}

Moments Moments::translated(const Vec2& d) const noexcept {
  Moments m = *this;
  m.origin_ += d;
  return m;
}

double Moments::central(int a, int b, const Vec2& centre, double scale) const noexcept {
  if (n_ == 0) return 0;
  // (q - delta)^a (r - eps)^b expanded binomially over the sums about the origin.
  const double dx = centre.x() - origin_.x(), dy = centre.y() - origin_.y();
  double pdx[5] = {1, -dx, dx * dx, -dx * dx * dx, dx * dx * dx * dx};
  double pdy[5] = {1, -dy, dy * dy, -dy * dy * dy, dy * dy * dy * dy};
  double acc = 0;
  for (int i = 0; i <= a; ++i)
    for (int j = 0; j <= b; ++j) acc += kBinom[a][i] * kBinom[b][j] * pdx[a - i] * pdy[b - j] * s_[i][j];
  return acc / static_cast<double>(n_) / std::pow(scale, a + b);
}

Scatter6 Moments::scatter(const Vec2& centre, double scale) const noexcept {
  double c[5][5] = {};
  for (int a = 0; a <= 4; ++a)
    for (int b = 0; a + b <= 4; ++b) c[a][b] = central(a, b, centre, scale);
  Scatter6 S;
  for (int j = 0; j < 6; ++j)
    for (int k = 0; k < 6; ++k) S(j, k) = c[kExpU[j] + kExpU[k]][kExpV[j] + kExpV[k]];
  return S;
}

bool Moments::finite() const noexcept {
  for (int a = 0; a <= 4; ++a)
    for (int b = 0; a + b <= 4; ++b)
      if (!std::isfinite(s_[a][b])) return false;
  return std::isfinite(origin_.x()) && std::isfinite(origin_.y());
}

}  // namespace magcal
