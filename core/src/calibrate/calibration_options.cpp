// The calibration options: the document's preset and the one rule that
// says which option values are valid (every layer reports it).
#include <cmath>
#include <cstring>
#include <string>

#include "magcal/calibration.hpp"
#include "magcal/option_table.hpp"

namespace magcal {

CalibrationOptions document_options() {
  CalibrationOptions o;
  o.method = Method::mse;
  o.fit = FitMethod::lsq;
  o.k_form = KForm::document;
  o.radius = RadiusMode::mean;
  o.bias = BiasModel::mean;
  o.reject_outliers = false;
  o.exclude_saturated = false;
  return o;
}

// The table's ranges (magcal/option_table.hpp), in its order: the first
// option out of range is the one named.
Error validate(const CalibrationOptions& o) {
  std::size_t n = 0;
  const OptionSpec* specs = option_specs(OptionFamily::calibration, &n);
  for (std::size_t i = 0; i < n; ++i) {
    if (specs[i].applies && !specs[i].applies(&o)) continue;
    Error e = check_option(specs[i], get_option(o, specs[i]), /*hidden_ok=*/true);
    if (e.status != Status::ok) return e;
  }
  return {};
}

}  // namespace magcal
