// calibrate() and fit through the C API with arbitrary doubles (NaN,
// infinities, 1e300, denormals, repeats) and arbitrary options.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "magcal.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 8) return 0;
  magcal_calibration_options o = magcal_calibration_default_options();
  o.method = data[0] % 4;  // 3 is out of range on purpose
  o.fit = data[1] % 6;
  o.k_form = data[2] % 3;
  o.radius = data[3] % 3;
  o.bias = data[4] % 3;
  o.reject_outliers = data[5] & 1;
  o.exclude_saturated = (data[5] >> 1) & 1;
  o.min_coverage_deg = (data[5] >> 2) * 6.0;
  o.max_iterations = 1 + data[6] % 30;
  const size_t n_sets = 1 + data[7] % 8;
  data += 8, size -= 8;
  const size_t n_doubles = size / 8;
  std::vector<double> xy(n_doubles & ~size_t(1));
  if (!xy.empty()) std::memcpy(xy.data(), data, xy.size() * 8);
  const size_t n_points = xy.size() / 2;
  std::vector<size_t> counts(n_sets, n_points / n_sets);
  counts[0] += n_points % n_sets;
  std::vector<double> az(n_sets);
  for (size_t i = 0; i < n_sets; ++i) az[i] = 45.0 * i;
  magcal_report* r = nullptr;
  if (magcal_calibrate_checked(xy.data(), n_points, counts.data(), az.data(), n_sets, &o, &r) == MAGCAL_OK) {
    size_t need = 0;
    magcal_report_json(r, nullptr, 0, &need);
    std::vector<char> buf(need);
    magcal_report_json(r, buf.data(), buf.size(), &need);
    magcal_calibration* c = nullptr;
    if (magcal_calibration_from_json(buf.data(), buf.size() ? buf.size() - 1 : 0, &c) == MAGCAL_OK) {
      std::vector<double> out(xy.size()), roll(n_points);
      magcal_apply(c, xy.data(), n_points, out.data(), roll.data(), 10.0);
      magcal_calibration_free(c);
    }
  }
  magcal_report_free(r);
  magcal_ellipse e;
  magcal_fit_ellipse(xy.data(), n_points, o.fit, &e);
  return 0;
}
