// Version, status names, the per-thread error message and the options
// conversions: the parts of the C API that own no handle.
#include "boundary.hpp"

#include <cmath>
#include <cstring>

#include "magcal/threads.hpp"

namespace {
thread_local std::string t_last_error;
}

namespace magcal_capi {

void set_last_error(std::string message) {
  try {
    t_last_error = std::move(message);
  } catch (...) {
    t_last_error.clear();  // no memory for the message: an empty one beats a throw
  }
}

void clear_last_error() { t_last_error.clear(); }

magcal_status fail(const char* fn, magcal_status s, const std::string& message) {
  try {
    set_last_error(std::string(fn) + ": " + message);
  } catch (...) {
    set_last_error({});
  }
  return s;
}

magcal_status fail(const char* fn, magcal_status s, const char* message) noexcept {
  try {
    set_last_error(std::string(fn) + ": " + message);
  } catch (...) {
    set_last_error({});
  }
  return s;
}

magcal_status fail(const char* fn, const magcal::Error& e) { return fail(fn, to_c(e.status), e.message); }

magcal_status write_text(const char* fn, const std::string& text, char* buf, std::size_t cap,
                         std::size_t* needed) {
  const std::size_t size = text.size() + 1;
  if (needed) *needed = size;
  if (buf == nullptr && cap == 0) return MAGCAL_OK;  // a size query
  MAGCAL_REQUIRE(fn, buf != nullptr, "buf is NULL but cap is not 0");
  if (cap < size)
    return fail(fn, MAGCAL_LIMIT_EXCEEDED,
                "buffer of " + std::to_string(cap) + " bytes is too small; " + std::to_string(size) +
                    " needed");
  std::memcpy(buf, text.data(), text.size());
  buf[text.size()] = '\0';
  return MAGCAL_OK;
}

magcal::Error options_from_c(const magcal_calibration_options& in, magcal::CalibrationOptions* out) {
  using magcal::Error;
  using magcal::Status;
  auto bad = [](const char* name, int v, const char* range) {
    return Error{Status::invalid_argument,
                 std::string("option ") + name + " = " + std::to_string(v) + " is out of range " + range};
  };
  if (in.method < 0 || in.method > 2) return bad("method", in.method, "[0, 2]");
  if (in.fit < 0 || in.fit > 4) return bad("fit", in.fit, "[0, 4]");
  if (in.k_form < 0 || in.k_form > 1) return bad("k_form", in.k_form, "[0, 1]");
  if (in.radius < 0 || in.radius > 2) return bad("radius", in.radius, "[0, 2]");
  if (in.bias < 0 || in.bias > 2) return bad("bias", in.bias, "[0, 2]");
  magcal::CalibrationOptions o;
  o.method = static_cast<magcal::Method>(in.method);
  o.fit = static_cast<magcal::FitMethod>(in.fit);
  o.k_form = static_cast<magcal::KForm>(in.k_form);
  o.radius = static_cast<magcal::RadiusMode>(in.radius);
  o.reference_radius = in.reference_radius;
  o.bias = static_cast<magcal::BiasModel>(in.bias);
  o.min_coverage_deg = in.min_coverage_deg;
  o.reject_outliers = in.reject_outliers != 0;
  o.outlier_sigma = in.outlier_sigma;
  o.exclude_saturated = in.exclude_saturated != 0;
  o.saturation_low = in.saturation_low;
  o.saturation_high = in.saturation_high;
  o.max_iterations = in.max_iterations;
  o.compute_uncertainty = in.compute_uncertainty != 0;
  // The core names the offending option; we add nothing but the C spelling.
  Error e = magcal::validate(o);
  if (e.status != Status::ok) return e;
  *out = o;
  return {};
}

magcal_calibration_options options_to_c(const magcal::CalibrationOptions& in) {
  magcal_calibration_options o;
  o.method = static_cast<int>(in.method);
  o.fit = static_cast<int>(in.fit);
  o.k_form = static_cast<int>(in.k_form);
  o.radius = static_cast<int>(in.radius);
  o.reference_radius = in.reference_radius;
  o.bias = static_cast<int>(in.bias);
  o.min_coverage_deg = in.min_coverage_deg;
  o.reject_outliers = in.reject_outliers ? 1 : 0;
  o.outlier_sigma = in.outlier_sigma;
  o.exclude_saturated = in.exclude_saturated ? 1 : 0;
  o.saturation_low = in.saturation_low;
  o.saturation_high = in.saturation_high;
  o.max_iterations = in.max_iterations;
  o.compute_uncertainty = in.compute_uncertainty ? 1 : 0;
  return o;
}

}  // namespace magcal_capi

using namespace magcal_capi;

#define MAGCAL_STR2(x) #x
#define MAGCAL_STR(x) MAGCAL_STR2(x)

extern "C" {

const char* magcal_version(void) {
  return MAGCAL_STR(MAGCAL_VERSION_MAJOR) "." MAGCAL_STR(MAGCAL_VERSION_MINOR) "." MAGCAL_STR(
      MAGCAL_VERSION_PATCH);
}

int magcal_version_number(void) { return MAGCAL_VERSION_NUMBER; }

unsigned magcal_set_worker_threads(unsigned n) {
  magcal::set_worker_threads(n);
  return magcal::worker_threads();
}

const char* magcal_status_string(magcal_status s) {
  // A C caller may pass any int; reading it as the C++ enum would be
  // undefined past the enum's range, so its bits are read as an int.
  static_assert(sizeof(magcal_status) == sizeof(int), "a C enum is an int");
  int v;
  std::memcpy(&v, &s, sizeof v);
  if (v < 0 || v > MAGCAL_INTERNAL) return "UNKNOWN";
  return magcal::status_name(static_cast<magcal::Status>(v));
}

const char* magcal_last_error(void) { return t_last_error.c_str(); }

magcal_calibration_options magcal_calibration_default_options(void) {
  return options_to_c(magcal::CalibrationOptions{});
}

magcal_calibration_options magcal_document_options(void) {
  // document_options() builds a small struct; it cannot fail in practice,
  // but nothing may throw out of a C function.
  try {
    return options_to_c(magcal::document_options());
  } catch (...) {
    return options_to_c(magcal::CalibrationOptions{});
  }
}

magcal_status magcal_validate_options(const magcal_calibration_options* options) {
  static const char* fn = "magcal_validate_options";
  return guard(fn, [&]() -> magcal_status {
    MAGCAL_REQUIRE(fn, options != nullptr, "options is NULL");
    magcal::CalibrationOptions o;
    magcal::Error e = options_from_c(*options, &o);
    if (e.status != magcal::Status::ok) return fail(fn, e);
    return MAGCAL_OK;
  });
}

double magcal_angle_diff_deg(double a, double b) { return magcal::angle_diff_deg(a, b); }

}  // extern "C"
