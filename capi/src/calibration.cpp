// The calibration handle and magcal_apply.
#include <cmath>
#include <limits>
#include <memory>

#include "boundary.hpp"
#include "magcal/limits.hpp"

using namespace magcal_capi;

extern "C" {

magcal_status magcal_calibration_from_report(const magcal_report* r, magcal_calibration** out) {
  static const char* fn = "magcal_calibration_from_report";
  return guard(fn, [&]() -> magcal_status {
    MAGCAL_REQUIRE(fn, out != nullptr, "out is NULL");
    *out = nullptr;
    MAGCAL_REQUIRE(fn, r != nullptr, "report is NULL");
    *out = new magcal_calibration{magcal::calibration_of(r->report)};
    return MAGCAL_OK;
  });
}

magcal_status magcal_calibration_create(const double K[4], const double b[2], magcal_calibration** out) {
  static const char* fn = "magcal_calibration_create";
  return guard(fn, [&]() -> magcal_status {
    MAGCAL_REQUIRE(fn, out != nullptr, "out is NULL");
    *out = nullptr;
    MAGCAL_REQUIRE(fn, K != nullptr, "K is NULL");
    MAGCAL_REQUIRE(fn, b != nullptr, "b is NULL");
    magcal::Calibration c;
    c.K << K[0], K[1], K[2], K[3];
    c.b << b[0], b[1];
    const magcal::Error e = magcal::validate(c);
    if (e.status != magcal::Status::ok) return fail(fn, e);
    *out = new magcal_calibration{c};
    return MAGCAL_OK;
  });
}

void magcal_calibration_free(magcal_calibration* c) { delete c; }

magcal_status magcal_calibration_get(const magcal_calibration* c, double K[4], double b[2],
                                     magcal_azimuth_offset* offset) {
  MAGCAL_REQUIRE("magcal_calibration_get", c != nullptr, "calibration is NULL");
  const magcal::Calibration& cal = c->cal;
  if (K) {
    K[0] = cal.K(0, 0);
    K[1] = cal.K(0, 1);
    K[2] = cal.K(1, 0);
    K[3] = cal.K(1, 1);
  }
  if (b) {
    b[0] = cal.b(0);
    b[1] = cal.b(1);
  }
  if (offset) {
    offset->valid = cal.has_azimuth_offset ? 1 : 0;
    offset->b[0] = cal.b(0);
    offset->b[1] = cal.b(1);
    offset->m[0] = cal.m(0);
    offset->m[1] = cal.m(1);
    offset->n[0] = cal.n(0);
    offset->n[1] = cal.n(1);
  }
  clear_last_error();
  return MAGCAL_OK;
}

magcal_status magcal_calibration_set_azimuth_offset(magcal_calibration* c, const magcal_azimuth_offset* offset) {
  static const char* fn = "magcal_calibration_set_azimuth_offset";
  MAGCAL_REQUIRE(fn, c != nullptr, "calibration is NULL");
  MAGCAL_REQUIRE(fn, offset != nullptr, "offset is NULL");
  if (!offset->valid) {
    c->cal.has_azimuth_offset = false;
    c->cal.m.setZero();
    c->cal.n.setZero();
  } else {
    magcal::Calibration next = c->cal;
    next.has_azimuth_offset = true;
    next.m << offset->m[0], offset->m[1];
    next.n << offset->n[0], offset->n[1];
    const magcal::Error e = magcal::validate(next);
    if (e.status != magcal::Status::ok) return fail(fn, e);
    c->cal = next;
  }
  clear_last_error();
  return MAGCAL_OK;
}

magcal_status magcal_calibration_correction(const magcal_calibration* c, int* order, double* constant_deg,
                                            double* sin_deg, double* cos_deg) {
  static const char* fn = "magcal_calibration_correction";
  MAGCAL_REQUIRE(fn, c != nullptr, "calibration is NULL");
  const magcal::RollCorrection& r = c->cal.correction;
  if (order) *order = r.order;
  if (constant_deg) *constant_deg = r.constant_deg;
  for (int k = 0; k < r.order; ++k) {
    if (sin_deg) sin_deg[k] = r.sin_deg[k];
    if (cos_deg) cos_deg[k] = r.cos_deg[k];
  }
  clear_last_error();
  return MAGCAL_OK;
}

magcal_status magcal_calibration_set_correction(magcal_calibration* c, int order, double constant_deg,
                                                const double* sin_deg, const double* cos_deg) {
  static const char* fn = "magcal_calibration_set_correction";
  MAGCAL_REQUIRE(fn, c != nullptr, "calibration is NULL");
  MAGCAL_REQUIRE(fn, order >= 0 && order <= magcal::limits::max_roll_correction_order,
                 "order is outside [0, MAGCAL_MAX_ROLL_CORRECTION_ORDER]");
  MAGCAL_REQUIRE(fn, order == 0 || (sin_deg != nullptr && cos_deg != nullptr), "sin_deg or cos_deg is NULL");
  magcal::Calibration next = c->cal;
  next.correction = magcal::RollCorrection{};
  next.correction.order = order;
  next.correction.constant_deg = constant_deg;
  for (int k = 0; k < order; ++k) next.correction.sin_deg[k] = sin_deg[k], next.correction.cos_deg[k] = cos_deg[k];
  const magcal::Error e = magcal::validate(next);
  if (e.status != magcal::Status::ok) return fail(fn, e);
  c->cal = next;
  clear_last_error();
  return MAGCAL_OK;
}

magcal_status magcal_apply(const magcal_calibration* c, const double* xy, size_t n, double* out_xy,
                           double* out_roll_deg, double heading_deg) {
  static const char* fn = "magcal_apply";
  return guard(fn, [&]() -> magcal_status {
    MAGCAL_REQUIRE(fn, c != nullptr, "calibration is NULL");
    MAGCAL_REQUIRE(fn, xy != nullptr, "xy is NULL");
    MAGCAL_REQUIRE(fn, n != 0, "n is 0");
    MAGCAL_REQUIRE(fn, out_xy != nullptr || out_roll_deg != nullptr, "out_xy and out_roll_deg are both NULL");
    MAGCAL_REQUIRE(fn, n <= std::numeric_limits<std::size_t>::max() / (2 * sizeof(double)), "n is too large");
    magcal::PointSpan in;
    in.xy = xy;
    in.count = n;
    const magcal::Error e = magcal::apply_calibration(c->cal, in, out_xy, out_roll_deg, heading_deg);
    if (e.status != magcal::Status::ok) return fail(fn, e);
    return MAGCAL_OK;
  });
}

}  // extern "C"
