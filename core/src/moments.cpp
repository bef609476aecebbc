#include "magcal/moments.hpp"

#include <cmath>

namespace magcal {
namespace {

constexpr double kBinom[5][5] = {
    {1, 0, 0, 0, 0}, {1, 1, 0, 0, 0}, {1, 2, 1, 0, 0}, {1, 3, 3, 1, 0}, {1, 4, 6, 4, 1}};

// Exponents of xi = [u^2, uv, v^2, u, v, 1].
constexpr int kExpU[6] = {2, 1, 0, 1, 0, 0};
constexpr int kExpV[6] = {0, 1, 2, 0, 1, 0};

}  // namespace

void Moments::add(double x, double y) noexcept {
  if (n_ == 0) origin_ = Vec2(x, y);
  const double u = x - origin_.x(), v = y - origin_.y();
  const double u2 = u * u, v2 = v * v, uv = u * v;
  s_[0][0] += 1;
  s_[1][0] += u;
  s_[0][1] += v;
  s_[2][0] += u2;
  s_[1][1] += uv;
  s_[0][2] += v2;
  s_[3][0] += u2 * u;
  s_[2][1] += u2 * v;
  s_[1][2] += u * v2;
  s_[0][3] += v2 * v;
  s_[4][0] += u2 * u2;
  s_[3][1] += u2 * uv;
  s_[2][2] += u2 * v2;
  s_[1][3] += uv * v2;
  s_[0][4] += v2 * v2;
  ++n_;
}

void Moments::add(const PointSpan& p) noexcept {
  std::size_t i = 0;
  // The first used sample sets the origin; the rest go through a loop with
  // the sums in locals, so that the compiler keeps them in registers and
  // vectorises (the member array would alias the input).
  while (n_ == 0 && i < p.count) {
    if (p.used(i)) add(p.xy[2 * i], p.xy[2 * i + 1]);
    ++i;
  }
  const double ox = origin_.x(), oy = origin_.y();
  double s10 = 0, s01 = 0, s20 = 0, s11 = 0, s02 = 0, s30 = 0, s21 = 0, s12 = 0, s03 = 0;
  double s40 = 0, s31 = 0, s22 = 0, s13 = 0, s04 = 0, cnt = 0;
  const double* xy = p.xy;
  const std::uint8_t* ex = p.excluded;
  if (ex == nullptr) {
    // No mask: the same sums in the same order, without the per-sample select.
    for (; i < p.count; ++i) {
      const double u = xy[2 * i] - ox, v = xy[2 * i + 1] - oy;
      const double u2 = u * u, v2 = v * v, uv = u * v;
      cnt += 1.0;
      s10 += u, s01 += v;
      s20 += u2, s11 += uv, s02 += v2;
      s30 += u2 * u, s21 += u2 * v, s12 += uv * v, s03 += v2 * v;
      s40 += u2 * u * u, s31 += u2 * u * v, s22 += u2 * v * v, s13 += uv * v * v, s04 += v2 * v * v;
    }
  }
  for (; i < p.count; ++i) {
    const double w = ex[i] == 0 ? 1.0 : 0.0;
    // Excluded samples may hold anything (NaN included): select, never multiply.
    const double u = w != 0 ? xy[2 * i] - ox : 0.0, v = w != 0 ? xy[2 * i + 1] - oy : 0.0;
    const double uw = u * w, vw = v * w;
    const double u2 = u * uw, v2 = v * vw, uv = u * vw;
    cnt += w;
    s10 += uw, s01 += vw;
    s20 += u2, s11 += uv, s02 += v2;
    s30 += u2 * u, s21 += u2 * v, s12 += uv * v, s03 += v2 * v;
    s40 += u2 * u * u, s31 += u2 * u * v, s22 += u2 * v * v, s13 += uv * v * v, s04 += v2 * v * v;
  }
  s_[0][0] += cnt, s_[1][0] += s10, s_[0][1] += s01, s_[2][0] += s20, s_[1][1] += s11, s_[0][2] += s02;
  s_[3][0] += s30, s_[2][1] += s21, s_[1][2] += s12, s_[0][3] += s03;
  s_[4][0] += s40, s_[3][1] += s31, s_[2][2] += s22, s_[1][3] += s13, s_[0][4] += s04;
  n_ += static_cast<std::size_t>(cnt);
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
