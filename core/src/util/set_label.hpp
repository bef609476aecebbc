// How a report names a set in its reasons and errors. Not installed.
#pragma once

#include <cstddef>
#include <string>

namespace magcal::detail {

// "set 3 (azimuth 135 deg)", "set 3 (north)" for a label, "set 3 (azimuth unknown)".
std::string set_label(std::size_t i, double azimuth_deg, const std::string& label = {});

}  // namespace magcal::detail
