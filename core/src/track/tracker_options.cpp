// The one rule for the tracker's options.
#include <cstring>

#include "magcal/option_table.hpp"
#include "magcal/tracker.hpp"

namespace magcal {

// The table's ranges, then the combinations no single range expresses.
Error validate(const TrackerOptions& o) {
  std::size_t n = 0;
  const OptionSpec* specs = option_specs(OptionFamily::tracker, &n);
  for (std::size_t i = 0; i < n; ++i) {
    Error e = check_option(specs[i], get_option(o, specs[i]));
    if (e.status != Status::ok) return e;
  }
  if (o.smooth_lag_deg > 0 && o.method != TrackerMethod::kalman)
    return {Status::invalid_argument,
            "option smooth_lag_deg > 0 needs method kalman (the window method keeps no filter history to smooth)"};
  if (o.min_arc_deg > o.window_deg)
    return {Status::invalid_argument, "option min_arc_deg: must be at most window_deg"};
  return {};
}

}  // namespace magcal
