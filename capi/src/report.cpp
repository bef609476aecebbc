// magcal_calibrate and the report getters.
#include <cstring>
#include <limits>
#include <memory>

#include "boundary.hpp"

using namespace magcal_capi;

namespace {

void put2(const magcal::Vec2& v, double* out) {
  out[0] = v(0);
  out[1] = v(1);
}

magcal_status calibrate_impl(const char* fn, const double* xy, const std::size_t* n_points,
                             const std::size_t* set_counts, const double* azimuths_deg,
                             std::size_t n_sets, const magcal_calibration_options* options,
                             magcal_report** out) {
  MAGCAL_REQUIRE(fn, out != nullptr, "out is NULL");
  *out = nullptr;
  magcal::CalibrationOptions opt;
  if (options != nullptr) {
    magcal::Error e = options_from_c(*options, &opt);
    if (e.status != magcal::Status::ok) return fail(fn, e);
  }
  return calibrate_sets(fn, xy, n_points, set_counts, azimuths_deg, n_sets, opt, out);
}

}  // namespace

namespace magcal_capi {

magcal::Error gather_sets(const double* xy, const std::size_t* n_points, const std::size_t* set_counts,
                          const double* azimuths_deg, std::size_t n_sets, std::vector<magcal::AzimuthInput>* sets) {
  using magcal::Status;
  if (n_sets == 0) return {Status::too_few_samples, "n_sets is 0: no azimuth set given"};
  if (set_counts == nullptr) return {Status::invalid_argument, "set_counts is NULL"};
  if (azimuths_deg == nullptr) return {Status::invalid_argument, "azimuths_deg is NULL"};
  // Sum with an overflow check: counts come from the caller and may be garbage.
  std::size_t total = 0;
  const std::size_t max_points = std::numeric_limits<std::size_t>::max() / (2 * sizeof(double));
  for (std::size_t i = 0; i < n_sets; ++i) {
    if (set_counts[i] > max_points - total)
      return {Status::size_mismatch, "set_counts overflow at set " + std::to_string(i)};
    total += set_counts[i];
  }
  if (n_points != nullptr && *n_points != total)
    return {Status::size_mismatch, "set_counts add up to " + std::to_string(total) + " samples but n_points is " +
                                       std::to_string(*n_points)};
  if (xy == nullptr && total != 0) return {Status::invalid_argument, "xy is NULL"};
  sets->assign(n_sets, magcal::AzimuthInput{});
  std::size_t offset = 0;
  for (std::size_t i = 0; i < n_sets; ++i) {
    (*sets)[i].azimuth_deg = azimuths_deg[i];
    (*sets)[i].points.xy = xy ? xy + 2 * offset : nullptr;
    (*sets)[i].points.count = set_counts[i];
    offset += set_counts[i];
  }
  return {};
}

magcal_status calibrate_sets(const char* fn, const double* xy, const std::size_t* n_points,
                             const std::size_t* set_counts, const double* azimuths_deg, std::size_t n_sets,
                             const magcal::CalibrationOptions& opt, magcal_report** out) {
  MAGCAL_REQUIRE(fn, out != nullptr, "out is NULL");
  *out = nullptr;
  std::vector<magcal::AzimuthInput> sets;
  if (magcal::Error e = gather_sets(xy, n_points, set_counts, azimuths_deg, n_sets, &sets);
      e.status != magcal::Status::ok)
    return fail(fn, e);
  magcal::Result<magcal::CalibrationReport> r = magcal::calibrate(sets, opt);
  if (!r.ok()) return fail(fn, r.error);
  auto handle = std::make_unique<magcal_report>();
  handle->report = std::move(r.value);
  *out = handle.release();
  return MAGCAL_OK;
}

}  // namespace magcal_capi

extern "C" {

magcal_status magcal_calibrate(const double* xy, const size_t* set_counts, const double* azimuths_deg,
                               size_t n_sets, const magcal_calibration_options* options,
                               magcal_report** out) {
  static const char* fn = "magcal_calibrate";
  return guard(fn, [&] {
    return calibrate_impl(fn, xy, nullptr, set_counts, azimuths_deg, n_sets, options, out);
  });
}

magcal_status magcal_calibrate_checked(const double* xy, size_t n_points, const size_t* set_counts,
                                       const double* azimuths_deg, size_t n_sets,
                                       const magcal_calibration_options* options, magcal_report** out) {
  static const char* fn = "magcal_calibrate_checked";
  return guard(fn, [&] {
    return calibrate_impl(fn, xy, &n_points, set_counts, azimuths_deg, n_sets, options, out);
  });
}

void magcal_report_free(magcal_report* report) { delete report; }

magcal_status magcal_report_K(const magcal_report* r, double K[4]) {
  static const char* fn = "magcal_report_K";
  MAGCAL_REQUIRE(fn, r && K, r ? "K is NULL" : "report is NULL");
  put4(r->report.K, K);
  clear_last_error();
  return MAGCAL_OK;
}

magcal_status magcal_report_b(const magcal_report* r, double b[2]) {
  static const char* fn = "magcal_report_b";
  MAGCAL_REQUIRE(fn, r && b, r ? "b is NULL" : "report is NULL");
  put2(r->report.b, b);
  clear_last_error();
  return MAGCAL_OK;
}

magcal_status magcal_report_options(const magcal_report* r, magcal_calibration_options* out) {
  static const char* fn = "magcal_report_options";
  MAGCAL_REQUIRE(fn, r && out, r ? "out is NULL" : "report is NULL");
  *out = options_to_c(r->report.options);
  clear_last_error();
  return MAGCAL_OK;
}

size_t magcal_report_azimuth_count(const magcal_report* r) { return r ? r->report.azimuths.size() : 0; }

magcal_status magcal_report_sample_counts(const magcal_report* r, size_t* samples, size_t* used) {
  static const char* fn = "magcal_report_sample_counts";
  MAGCAL_REQUIRE(fn, r != nullptr, "report is NULL");
  std::size_t s = 0, u = 0;
  for (const auto& a : r->report.azimuths) {
    s += a.samples;
    u += a.used;
  }
  if (samples) *samples = s;
  if (used) *used = u;
  clear_last_error();
  return MAGCAL_OK;
}

magcal_status magcal_report_azimuth(const magcal_report* r, size_t index, magcal_azimuth_info* out) {
  static const char* fn = "magcal_report_azimuth";
  return guard(fn, [&]() -> magcal_status {
  MAGCAL_REQUIRE(fn, r && out, r ? "out is NULL" : "report is NULL");
  MAGCAL_REQUIRE(fn, index < r->report.azimuths.size(),
                 "index " + std::to_string(index) + " >= azimuth count " +
                     std::to_string(r->report.azimuths.size()));
  const magcal::AzimuthReport& a = r->report.azimuths[index];
  magcal_azimuth_info i;
  std::memset(&i, 0, sizeof i);
  i.azimuth_deg = a.azimuth_deg;
  i.samples = a.samples;
  i.used = a.used;
  i.n_outliers = a.outliers.size();
  i.n_saturated = a.saturated.size();
  put2(a.raw_centre, i.raw_centre);
  put2(a.translation, i.translation);
  put4(a.K, i.K);
  put2(a.b, i.b);
  i.semi_axes[0] = a.ellipse.semi_major;
  i.semi_axes[1] = a.ellipse.semi_minor;
  i.angle_deg = a.ellipse.angle_deg;
  i.radius = a.radius;
  i.rms_algebraic = a.rms_algebraic;
  i.rms_geometric = a.rms_geometric;
  i.coverage_deg = a.coverage.covered_deg;
  i.largest_gap_deg = a.coverage.largest_gap_deg;
  i.gap_start_deg = a.coverage.gap_start_deg;
  i.turns = a.coverage.turns;
  i.turn_centre_spread = a.turn_centre_spread;
  put2(a.centre_stderr, i.centre_stderr);
  i.predicted_roll_rms_deg = a.predicted_roll_rms_deg;
  *out = i;
  return MAGCAL_OK;
  });
}

static magcal_status copy_indices(const char* fn, const magcal_report* r, size_t index, bool outliers,
                                  uint32_t* out, size_t cap, size_t* n_total) {
  MAGCAL_REQUIRE(fn, r != nullptr, "report is NULL");
  MAGCAL_REQUIRE(fn, n_total != nullptr, "n_total is NULL");
  MAGCAL_REQUIRE(fn, out != nullptr || cap == 0, "out is NULL but cap is not 0");
  MAGCAL_REQUIRE(fn, index < r->report.azimuths.size(),
                 "index " + std::to_string(index) + " >= azimuth count " +
                     std::to_string(r->report.azimuths.size()));
  const auto& a = r->report.azimuths[index];
  const std::vector<std::uint32_t>& v = outliers ? a.outliers : a.saturated;
  const std::size_t n = v.size() < cap ? v.size() : cap;
  if (n) std::memcpy(out, v.data(), n * sizeof(uint32_t));
  *n_total = v.size();
  clear_last_error();
  return MAGCAL_OK;
}

magcal_status magcal_report_outliers(const magcal_report* r, size_t index, uint32_t* out, size_t cap,
                                     size_t* n_total) {
  return guard("magcal_report_outliers", [&] {
    return copy_indices("magcal_report_outliers", r, index, true, out, cap, n_total);
  });
}

magcal_status magcal_report_saturated(const magcal_report* r, size_t index, uint32_t* out, size_t cap,
                                      size_t* n_total) {
  return guard("magcal_report_saturated", [&] {
    return copy_indices("magcal_report_saturated", r, index, false, out, cap, n_total);
  });
}

magcal_status magcal_report_centre_spread(const magcal_report* r, double* raw, double* translated) {
  MAGCAL_REQUIRE("magcal_report_centre_spread", r != nullptr, "report is NULL");
  if (raw) *raw = r->report.centre_spread_raw;
  if (translated) *translated = r->report.centre_spread_translated;
  clear_last_error();
  return MAGCAL_OK;
}

#define VEC_GETTER(fname, field, put, argname)                                    \
  magcal_status fname(const magcal_report* r, double* argname) {                  \
    MAGCAL_REQUIRE(#fname, r&& argname, r ? #argname " is NULL" : "report is NULL"); \
    put(r->report.field, argname);                                                \
    clear_last_error();                                                           \
    return MAGCAL_OK;                                                             \
  }

VEC_GETTER(magcal_report_optimal_centre, optimal_centre, put2, c)
VEC_GETTER(magcal_report_b_stderr, b_stderr, put2, se)
VEC_GETTER(magcal_report_K_stderr, K_stderr, put4, se)

static void put1(double v, double* out) { *out = v; }
VEC_GETTER(magcal_report_predicted_roll, predicted_roll_rms_deg, put1, rms_deg)
VEC_GETTER(magcal_report_output_radius, output_radius, put1, radius)

magcal_status magcal_report_prediction(const magcal_report* r, magcal_prediction* out) {
  MAGCAL_REQUIRE("magcal_report_prediction", r && out, r ? "out is NULL" : "report is NULL");
  const magcal::CalibrationReport& p = r->report;
  out->roll_rms_deg = p.predicted_roll_rms_deg;
  out->roll_sigma_deg = p.predicted_roll_sigma_deg;
  out->heading_rms_deg = p.predicted_heading_rms_deg;
  out->tracker_rms_deg = p.predicted_tracker_rms_deg;
  out->noise_deg = p.roll_error_noise_deg, out->k_deg = p.roll_error_k_deg;
  out->b_deg = p.roll_error_b_deg, out->scatter_deg = p.roll_error_scatter_deg;
  out->frame_rotation_deg = p.frame_rotation_deg;
  out->b_from_model = p.azimuth_offset.used_for_b ? 1 : 0;
  clear_last_error();
  return MAGCAL_OK;
}

char magcal_report_quality_grade(const magcal_report* r) { return r ? r->report.quality.grade : 0; }

size_t magcal_report_quality_reason_count(const magcal_report* r) {
  return r ? r->report.quality.reasons.size() : 0;
}

const char* magcal_report_quality_reason(const magcal_report* r, size_t index) {
  if (!r || index >= r->report.quality.reasons.size()) return nullptr;
  return r->report.quality.reasons[index].c_str();
}

magcal_status magcal_report_azimuth_offset(const magcal_report* r, magcal_azimuth_offset* out) {
  static const char* fn = "magcal_report_azimuth_offset";
  MAGCAL_REQUIRE(fn, r && out, r ? "out is NULL" : "report is NULL");
  const magcal::AzimuthOffset& o = r->report.azimuth_offset;
  out->valid = o.valid ? 1 : 0;
  put2(o.b, out->b);
  put2(o.m, out->m);
  put2(o.n, out->n);
  clear_last_error();
  return MAGCAL_OK;
}

}  // extern "C"
