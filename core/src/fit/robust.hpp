// Clipped samples and the robust refit (fit/saturation.cpp, fit/robust.cpp). Not installed.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "magcal/calibration.hpp"

namespace magcal::detail {

// Marks clipped samples (core/src/fit/saturation.cpp): explicit limits when
// low < high, else a plateau at a channel's extreme value that the ellipse
// fitted to the other samples would go beyond (a natural, quantised extreme
// repeats its value too, but the curve turns there). Samples the span
// excludes are set in `mask` as well and never count. Returns how many
// samples were marked as clipped.
std::size_t mark_saturated(const PointSpan& p, double low, double high, std::vector<std::uint8_t>& mask);

// Robust refit: drops samples whose Sampson distance exceeds sigma_k robust
// sigmas (MAD) and refits, until nothing changes (at most 5 rounds).
Result<EllipseFit> robust_fit(const PointSpan& p, std::vector<std::uint8_t>& mask, FitMethod method,
                              double sigma_k, int max_iterations, std::size_t* rejected);

}  // namespace magcal::detail
