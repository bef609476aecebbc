#include "util/set_label.hpp"

#include <cmath>
#include <cstdio>

namespace magcal::detail {

std::string set_label(std::size_t i, double azimuth_deg, const std::string& label) {
  char buf[64];
  if (!label.empty()) return "set " + std::to_string(i) + " (" + label + ")";
  if (std::isnan(azimuth_deg)) return "set " + std::to_string(i) + " (azimuth unknown)";
  std::snprintf(buf, sizeof buf, "set %zu (azimuth %g deg)", i, azimuth_deg);
  return buf;
}

}  // namespace magcal::detail
