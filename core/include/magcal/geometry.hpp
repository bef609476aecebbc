// Small value types shared by the whole core.
#pragma once

#include <Eigen/Dense>
#include <cstddef>
#include <cstdint>

namespace magcal {

using Vec2 = Eigen::Vector2d;
using Mat2 = Eigen::Matrix2d;

// A borrowed view of interleaved samples x0, y0, x1, y1, ... in ADC counts
// (or any consistent unit). The caller owns the memory and keeps it alive for
// the call. `excluded`, when not null, has `count` entries; a non-zero entry
// leaves that sample out of every fit (used for outliers and clipped samples).
struct PointSpan {
  const double* xy = nullptr;
  std::size_t count = 0;
  const std::uint8_t* excluded = nullptr;

  Vec2 at(std::size_t i) const { return Vec2(xy[2 * i], xy[2 * i + 1]); }
  bool used(std::size_t i) const { return excluded == nullptr || excluded[i] == 0; }
};

}  // namespace magcal
