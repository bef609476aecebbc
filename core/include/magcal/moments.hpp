// Sums of monomials up to degree 4 of one set of samples: everything the
// algebraic ellipse fits need, gathered in one pass and O(1) to update.
//
// Why moments: a fit then costs one pass plus a 6x6 solve, a live capture can
// refit in constant time per new sample, and translating a set (the document's
// steps 24-25) is a change of origin rather than a copy of the samples.
#pragma once

#include <Eigen/Core>
#include <cstddef>

#include "magcal/geometry.hpp"

namespace magcal {

using Scatter6 = Eigen::Matrix<double, 6, 6>;

class Moments {
 public:
  // Sums are taken about a provisional origin (the first sample added) so
  // that raw counts far from zero do not lose digits when raised to the 4th
  // power. Not thread safe for concurrent add(); copies are independent.
  void add(double x, double y) noexcept;
  void add(const PointSpan& points) noexcept;
  void clear() noexcept;

  std::size_t count() const noexcept { return n_; }
  Vec2 mean() const noexcept;
  // Root-mean-square distance of the samples from their mean.
  double rms_radius() const noexcept;

  // The same samples moved by `d` (every sample + d), in O(1).
  Moments translated(const Vec2& d) const noexcept;

  // Mean of xi xi^T with xi = [u^2, uv, v^2, u, v, 1] and u = (p - centre) / scale.
  Scatter6 scatter(const Vec2& centre, double scale) const noexcept;

  // Mean of (u^a v^b) about `centre` scaled by `scale`, a + b <= 4.
  double central(int a, int b, const Vec2& centre, double scale) const noexcept;

  bool finite() const noexcept;

 private:
  struct PairSums;  // a batch's sums in pairs (moments.cpp)
  void store(const PairSums& sums) noexcept;
  double s_[5][5] = {};  // s_[a][b] = sum (x - ox)^a (y - oy)^b, a + b <= 4
  Vec2 origin_{0.0, 0.0};
  std::size_t n_ = 0;
};

}  // namespace magcal
