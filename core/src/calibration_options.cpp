// The calibration options: their names, the document's preset and the one
// rule that says which option values are valid (every layer reports it).
#include <cmath>
#include <cstring>
#include <string>

#include "magcal/calibration.hpp"
#include "magcal/limits.hpp"

namespace magcal {

const char* method_name(Method m) noexcept {
  switch (m) {
    case Method::mse: return "mse";
    case Method::traditional: return "traditional";
    case Method::joint: return "joint";
  }
  return "unknown";
}

bool parse_method(const char* name, Method* out) noexcept {
  if (!name || !out) return false;
  for (Method m : {Method::mse, Method::traditional, Method::joint})
    if (std::strcmp(name, method_name(m)) == 0) return *out = m, true;
  return false;
}

const char* bias_model_name(BiasModel b) noexcept {
  switch (b) {
    case BiasModel::mean: return "mean";
    case BiasModel::harmonic: return "harmonic";
    case BiasModel::automatic: return "automatic";
  }
  return "unknown";
}

bool parse_bias_model(const char* name, BiasModel* out) noexcept {
  if (!name || !out) return false;
  for (BiasModel b : {BiasModel::mean, BiasModel::harmonic, BiasModel::automatic})
    if (std::strcmp(name, bias_model_name(b)) == 0) return *out = b, true;
  return false;
}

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

Error validate(const CalibrationOptions& o) {
  auto bad = [](const char* what) { return Error{Status::invalid_argument, what}; };
  if (static_cast<int>(o.method) < 0 || static_cast<int>(o.method) >= method_count) return bad("option method: unknown value");
  if (static_cast<int>(o.fit) < 0 || static_cast<int>(o.fit) >= fit_method_count) return bad("option fit: unknown value");
  if (static_cast<int>(o.k_form) < 0 || static_cast<int>(o.k_form) >= k_form_count) return bad("option k_form: unknown value");
  if (static_cast<int>(o.radius) < 0 || static_cast<int>(o.radius) >= radius_mode_count) return bad("option radius: unknown value");
  if (static_cast<int>(o.bias) < 0 || static_cast<int>(o.bias) >= bias_model_count) return bad("option bias: unknown value");
  // K scales with the reference radius; past these bounds K itself leaves
  // the range in which a calibration can be applied (magcal::validate).
  if (o.radius == RadiusMode::reference && !(o.reference_radius >= 1e-12 && o.reference_radius <= 1e12))
    return bad("option reference_radius: must be in [1e-12, 1e12]");
  if (!(o.min_coverage_deg >= 0 && o.min_coverage_deg <= 360))
    return bad("option min_coverage_deg: must be in [0, 360]");
  if (!(o.outlier_sigma > 0 && std::isfinite(o.outlier_sigma))) return bad("option outlier_sigma: must be > 0");
  if (!std::isfinite(o.saturation_low) || !std::isfinite(o.saturation_high))
    return bad("option saturation_low/high: must be finite");
  if (o.max_iterations < 1 || o.max_iterations > limits::max_iterations)
    return Error{Status::invalid_argument,
                 "option max_iterations: must be in [1, " + std::to_string(limits::max_iterations) + "]"};
  return {};
}

}  // namespace magcal
