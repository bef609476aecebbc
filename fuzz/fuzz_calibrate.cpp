// calibrate() through the C++ core and through the C API, with everything
// drawn from the fuzz input (fuzz/fuzz_input.hpp): the number of sets
// (1..64), each set's azimuth (any double: huge, tiny, negative, NaN and
// infinity bit patterns), each set's sample count and samples, and every
// CalibrationOptions field, out-of-range enum values and doubles included.
//
// Samples come in one of three modes: raw doubles from the bytes; points
// near an ellipse with fuzzed centre, axes, tilt, per-azimuth offset, arc
// and noise (so that the fits succeed and the deep code runs: the joint
// fit, the offset model, the uncertainty); or such an ellipse with raw
// doubles spliced in.
//
// Invariants (abort() on violation, so libFuzzer reports it):
// - an error has a non-empty message and is not INTERNAL;
// - a report has finite K (non-singular), b and every other reported
//   value; standard errors are finite and >= 0, or NaN (unknown);
// - the C API gives the same status, and on success bit-identical K and b,
//   with every getter consistent; its JSON reads back to the same K and b;
// - applying the calibration to the samples it was made from gives finite
//   outputs and rolls in [-180, 180].
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <vector>

#include "fuzz_input.hpp"
#include "magcal.h"
#include "magcal/calibration.hpp"

namespace {

using fuzz::all_finite;
using fuzz::fin;
using fuzz::stderr_ok;

constexpr std::size_t kMaxSets = 64;
constexpr std::size_t kMaxTotalSamples = 2048;

struct Case {
  int method, fit, k_form, radius, bias;  // raw ints: out of range on purpose sometimes
  magcal::CalibrationOptions o;
  std::vector<double> az;
  std::vector<std::size_t> counts;
  std::vector<double> xy;
};

int draw_iterations(fuzz::Input& in) {
  const std::uint8_t b = in.byte();
  if (b < 240) return 1 + b % 25;  // capped small: a run must stay fast
  static const int kBad[] = {0, -1, 10001, std::numeric_limits<int>::min(), std::numeric_limits<int>::max(), -100};
  return kBad[b % 6];
}

double draw_azimuth(fuzz::Input& in, std::size_t i, std::size_t n, double step_jitter) {
  const std::uint8_t sel = in.byte();
  if (sel < 128) return (360.0 / double(n)) * double(i) + step_jitter;  // evenly spread
  if (sel < 160) return 45.0 * double(i);
  if (sel < 200) return in.uniform(-1080, 1080);
  if (sel < 208) return 0;  // a repeated azimuth
  return in.any_double();
}

Case draw(fuzz::Input& in) {
  Case c;
  c.method = in.enum_value(3);
  c.fit = in.enum_value(5);
  c.k_form = in.enum_value(3);
  c.radius = in.enum_value(3);
  c.bias = in.enum_value(3);
  magcal::CalibrationOptions& o = c.o;
  o.method = static_cast<magcal::Method>(c.method);
  o.fit = static_cast<magcal::FitMethod>(c.fit);
  o.k_form = static_cast<magcal::KForm>(c.k_form);
  o.radius = static_cast<magcal::RadiusMode>(c.radius);
  o.bias = static_cast<magcal::BiasModel>(c.bias);
  o.reference_radius = in.option_double(1e-3, 1e5);
  o.min_coverage_deg = in.option_double(0, 360);
  o.reject_outliers = in.boolean();
  o.outlier_sigma = in.option_double(0.5, 12);
  o.exclude_saturated = in.boolean();
  switch (in.byte() % 4) {
    case 0: o.saturation_low = o.saturation_high = 0; break;  // auto
    case 1: o.saturation_low = in.uniform(-40000, 0), o.saturation_high = in.uniform(0, 40000); break;
    case 2: o.saturation_low = in.uniform(-5000, 5000), o.saturation_high = in.uniform(-5000, 5000); break;
    default: o.saturation_low = in.any_double(), o.saturation_high = in.any_double(); break;
  }
  o.max_iterations = draw_iterations(in);
  o.compute_uncertainty = in.boolean();

  const std::size_t n = 1 + in.size_in_range(0, kMaxSets - 1);
  const int mode = in.byte() % 4;  // 0 raw, 1-2 ellipse, 3 ellipse with raw doubles spliced in
  // The shared shape and the per-azimuth offset (used by the ellipse modes).
  const bool sane_centre = in.byte() < 224;
  const double cx = sane_centre ? in.uniform(-8000, 8000) : in.any_double();
  const double cy = sane_centre ? in.uniform(-8000, 8000) : in.any_double();
  const bool sane_axes = in.byte() < 232;
  const double a1 = sane_axes ? in.uniform(5, 6000) : in.any_double();
  const double ratio = sane_axes ? in.uniform(0.05, 1) : in.any_double();
  const double tilt = in.uniform(-M_PI, M_PI);
  const double mx = in.uniform(-0.3, 0.3) * a1, my = in.uniform(-0.3, 0.3) * a1;
  const double nx = in.uniform(-0.3, 0.3) * a1, ny = in.uniform(-0.3, 0.3) * a1;
  const double noise = in.uniform(0, 0.05) * a1;
  const double step_jitter = in.uniform(-10, 10);
  const double quant = in.byte() < 128 ? 0 : in.uniform(0, 50);
  const double ct = std::cos(tilt), st = std::sin(tilt);

  c.az.resize(n);
  c.counts.resize(n);
  std::size_t total = 0;
  for (std::size_t i = 0; i < n; ++i) {
    c.az[i] = draw_azimuth(in, i, n, step_jitter);
    std::size_t k = in.size_in_range(0, 260);
    if (total + k > kMaxTotalSamples) k = kMaxTotalSamples - total;
    c.counts[i] = k;
    total += k;
    if (mode == 0) {
      for (std::size_t j = 0; j < 2 * k; ++j) c.xy.push_back(in.any_double());
      continue;
    }
    const double arc = in.uniform(20, 800) * M_PI / 180.0;  // > 360 degrees: several turns
    const double start = in.uniform(-M_PI, M_PI);
    const double dir = in.boolean() ? -1 : 1;
    const double psi = std::isfinite(c.az[i]) ? std::fmod(c.az[i], 360.0) * M_PI / 180.0 : 0;
    const double ox = cx + mx * std::cos(psi) + nx * std::sin(psi);
    const double oy = cy + my * std::cos(psi) + ny * std::sin(psi);
    for (std::size_t j = 0; j < k; ++j) {
      const std::uint8_t b0 = in.byte(), b1 = in.byte();
      const double t = start + dir * arc * double(j) / double(k ? k : 1);
      const double u = a1 * std::cos(t), v = a1 * ratio * std::sin(t);
      double x = ox + ct * u - st * v + noise * (static_cast<std::int8_t>(b0) / 128.0);
      double y = oy + st * u + ct * v + noise * (static_cast<std::int8_t>(b1) / 128.0);
      if (quant > 0) x = std::round(x / quant) * quant, y = std::round(y / quant) * quant;
      if (mode == 3 && (b0 & 0x7f) == 0x7f) (b0 & 0x80 ? x : y) = in.any_double();
      c.xy.push_back(x);
      c.xy.push_back(y);
    }
  }
  return c;
}

void check_azimuth(const magcal::AzimuthReport& a, std::size_t count) {
  FUZZ_CHECK(a.samples == count);
  FUZZ_CHECK(a.used <= a.samples);
  for (std::uint32_t k : a.outliers) FUZZ_CHECK(k < count);
  for (std::uint32_t k : a.saturated) FUZZ_CHECK(k < count);
  FUZZ_CHECK(all_finite(a.raw_centre));
  FUZZ_CHECK(all_finite(a.translation));
  FUZZ_CHECK(all_finite(a.K));
  FUZZ_CHECK(all_finite(a.b));
  FUZZ_CHECK(all_finite(a.ellipse.centre));
  FUZZ_CHECK(all_finite(a.ellipse.Q));
  FUZZ_CHECK(fin(a.ellipse.semi_major) && fin(a.ellipse.semi_minor) && fin(a.ellipse.angle_deg));
  FUZZ_CHECK(a.ellipse.semi_minor > 0 && a.ellipse.semi_major >= a.ellipse.semi_minor);
  FUZZ_CHECK(fin(a.radius) && a.radius > 0);
  FUZZ_CHECK(fin(a.rms_algebraic) && a.rms_algebraic >= 0);
  FUZZ_CHECK(fin(a.rms_geometric) && a.rms_geometric >= 0);
  FUZZ_CHECK(fin(a.coverage.covered_deg) && a.coverage.covered_deg >= 0 && a.coverage.covered_deg <= 360);
  FUZZ_CHECK(fin(a.coverage.largest_gap_deg) && fin(a.coverage.gap_start_deg) && fin(a.coverage.swept_deg));
  FUZZ_CHECK(fin(a.turn_centre_spread) && a.turn_centre_spread >= 0);
  FUZZ_CHECK(stderr_ok(a.centre_stderr.x()) && stderr_ok(a.centre_stderr.y()));
  FUZZ_CHECK(stderr_ok(a.predicted_roll_rms_deg));
}

void check_report(const Case& c, const magcal::CalibrationReport& r) {
  FUZZ_CHECK(all_finite(r.K));
  FUZZ_CHECK(all_finite(r.b));
  const double det = r.K.determinant();
  FUZZ_CHECK(fin(det) && det != 0);
  FUZZ_CHECK(r.azimuths.size() == c.counts.size());
  for (std::size_t i = 0; i < r.azimuths.size(); ++i) check_azimuth(r.azimuths[i], c.counts[i]);
  FUZZ_CHECK(all_finite(r.optimal_centre));
  FUZZ_CHECK(fin(r.centre_spread_raw) && r.centre_spread_raw >= 0);
  FUZZ_CHECK(fin(r.centre_spread_translated) && r.centre_spread_translated >= 0);
  for (int k = 0; k < 2; ++k) FUZZ_CHECK(stderr_ok(r.b_stderr(k)));
  for (int k = 0; k < 4; ++k) FUZZ_CHECK(stderr_ok(r.K_stderr.data()[k]));
  FUZZ_CHECK(stderr_ok(r.predicted_roll_rms_deg));
  FUZZ_CHECK(fin(r.output_radius) && r.output_radius > 0);
  if (r.azimuth_offset.valid) {
    FUZZ_CHECK(all_finite(r.azimuth_offset.b) && all_finite(r.azimuth_offset.m) && all_finite(r.azimuth_offset.n));
    for (double e : r.azimuth_offset.roll_error_deg) FUZZ_CHECK(fin(e) && e >= 0 && e <= 90);
  }
  FUZZ_CHECK(r.quality.grade >= 'A' && r.quality.grade <= 'E');
  for (const auto& why : r.quality.reasons) FUZZ_CHECK(!why.empty());
  FUZZ_CHECK(r.joint_iterations >= 0 && r.joint_iterations <= c.o.max_iterations);

}

void check_c_api(const Case& c, bool checked, bool mismatch, const magcal::Result<magcal::CalibrationReport>& cpp) {
  magcal_calibration_options co = magcal_calibration_default_options();
  co.method = c.method;
  co.fit = c.fit;
  co.k_form = c.k_form;
  co.radius = c.radius;
  co.reference_radius = c.o.reference_radius;
  co.bias = c.bias;
  co.min_coverage_deg = c.o.min_coverage_deg;
  co.reject_outliers = c.o.reject_outliers;
  co.outlier_sigma = c.o.outlier_sigma;
  co.exclude_saturated = c.o.exclude_saturated;
  co.saturation_low = c.o.saturation_low;
  co.saturation_high = c.o.saturation_high;
  co.max_iterations = c.o.max_iterations;
  co.compute_uncertainty = c.o.compute_uncertainty;
  const std::size_t n_points = c.xy.size() / 2;
  const double* xy = c.xy.empty() ? nullptr : c.xy.data();
  magcal_report* r = reinterpret_cast<magcal_report*>(&co);  // must be overwritten
  magcal_status s;
  if (checked)
    s = magcal_calibrate_checked(xy, n_points + (mismatch ? 1 : 0), c.counts.data(), c.az.data(), c.counts.size(),
                                 &co, &r);
  else
    s = magcal_calibrate(xy, c.counts.data(), c.az.data(), c.counts.size(), &co, &r);
  if (s != MAGCAL_OK) {
    FUZZ_CHECK(r == nullptr);
    FUZZ_CHECK(magcal_last_error()[0] != '\0');
    FUZZ_CHECK(s != MAGCAL_INTERNAL);
    FUZZ_CHECK(s > MAGCAL_OK && s <= MAGCAL_INTERNAL);
    FUZZ_CHECK(std::strcmp(magcal_status_string(s), "UNKNOWN") != 0);
  }
  const bool c_stricter = c.k_form == 2 && s == MAGCAL_INVALID_ARGUMENT;  // the C API has no document_raw
  if (checked && mismatch) {
    // Options are checked first, then the counts.
    FUZZ_CHECK(s == MAGCAL_SIZE_MISMATCH || s == MAGCAL_INVALID_ARGUMENT);
    return;
  }
  if (!c_stricter) FUZZ_CHECK(static_cast<int>(s) == static_cast<int>(cpp.error.status));
  if (s != MAGCAL_OK) return;
  FUZZ_CHECK(r != nullptr);

  double K[4], b[2];
  FUZZ_CHECK(magcal_report_K(r, K) == MAGCAL_OK && magcal_report_b(r, b) == MAGCAL_OK);
  const double Kc[4] = {cpp.value.K(0, 0), cpp.value.K(0, 1), cpp.value.K(1, 0), cpp.value.K(1, 1)};
  const double bc[2] = {cpp.value.b(0), cpp.value.b(1)};
  FUZZ_CHECK(std::memcmp(K, Kc, sizeof K) == 0 && std::memcmp(b, bc, sizeof b) == 0);
  magcal_calibration_options back;
  FUZZ_CHECK(magcal_report_options(r, &back) == MAGCAL_OK);
  FUZZ_CHECK(back.method == co.method && back.fit == co.fit && back.k_form == co.k_form && back.bias == co.bias &&
             back.max_iterations == co.max_iterations);

  const std::size_t na = magcal_report_azimuth_count(r);
  FUZZ_CHECK(na == c.counts.size());
  std::size_t samples = 0, used = 0;
  FUZZ_CHECK(magcal_report_sample_counts(r, &samples, &used) == MAGCAL_OK);
  FUZZ_CHECK(samples == n_points && used <= samples);
  for (std::size_t i = 0; i < na; ++i) {
    magcal_azimuth_info a;
    FUZZ_CHECK(magcal_report_azimuth(r, i, &a) == MAGCAL_OK);
    FUZZ_CHECK(a.samples == c.counts[i] && a.used <= a.samples);
    FUZZ_CHECK(a.n_outliers + a.n_saturated <= a.samples);
    for (double v : {a.raw_centre[0], a.raw_centre[1], a.translation[0], a.translation[1], a.K[0], a.K[1], a.K[2],
                     a.K[3], a.b[0], a.b[1], a.semi_axes[0], a.semi_axes[1], a.angle_deg, a.radius, a.rms_algebraic,
                     a.rms_geometric, a.coverage_deg, a.largest_gap_deg, a.gap_start_deg, a.turn_centre_spread})
      FUZZ_CHECK(fin(v));
    FUZZ_CHECK(stderr_ok(a.centre_stderr[0]) && stderr_ok(a.centre_stderr[1]) && stderr_ok(a.predicted_roll_rms_deg));
    std::size_t total = 0;
    FUZZ_CHECK(magcal_report_outliers(r, i, nullptr, 0, &total) == MAGCAL_OK && total == a.n_outliers);
    std::vector<std::uint32_t> idx(total + 1);
    FUZZ_CHECK(magcal_report_outliers(r, i, idx.data(), idx.size(), &total) == MAGCAL_OK);
    for (std::size_t k = 0; k < total; ++k) FUZZ_CHECK(idx[k] < a.samples);
    FUZZ_CHECK(magcal_report_saturated(r, i, nullptr, 0, &total) == MAGCAL_OK && total == a.n_saturated);
  }
  magcal_azimuth_info dummy;
  FUZZ_CHECK(magcal_report_azimuth(r, na, &dummy) == MAGCAL_INVALID_ARGUMENT);
  double raw = 0, tr = 0, oc[2], bse[2], kse[4], pr = 0, rad = 0;
  FUZZ_CHECK(magcal_report_centre_spread(r, &raw, &tr) == MAGCAL_OK && fin(raw) && fin(tr));
  FUZZ_CHECK(magcal_report_optimal_centre(r, oc) == MAGCAL_OK && fin(oc[0]) && fin(oc[1]));
  FUZZ_CHECK(magcal_report_b_stderr(r, bse) == MAGCAL_OK && stderr_ok(bse[0]) && stderr_ok(bse[1]));
  FUZZ_CHECK(magcal_report_K_stderr(r, kse) == MAGCAL_OK);
  for (double v : kse) FUZZ_CHECK(stderr_ok(v));
  FUZZ_CHECK(magcal_report_predicted_roll(r, &pr) == MAGCAL_OK && stderr_ok(pr));
  FUZZ_CHECK(magcal_report_output_radius(r, &rad) == MAGCAL_OK && fin(rad) && rad > 0);
  const char g = magcal_report_quality_grade(r);
  FUZZ_CHECK(g >= 'A' && g <= 'E');
  const std::size_t nr = magcal_report_quality_reason_count(r);
  for (std::size_t k = 0; k < nr; ++k) FUZZ_CHECK(magcal_report_quality_reason(r, k) != nullptr);
  FUZZ_CHECK(magcal_report_quality_reason(r, nr) == nullptr);
  magcal_azimuth_offset ao;
  FUZZ_CHECK(magcal_report_azimuth_offset(r, &ao) == MAGCAL_OK);
  if (ao.valid)
    for (double v : {ao.b[0], ao.b[1], ao.m[0], ao.m[1], ao.n[0], ao.n[1]}) FUZZ_CHECK(fin(v));

  // The report's JSON must read back to the same K and b (the reader may not
  // refuse what calibrate produced), and so must the calibration's.
  std::size_t need = 0;
  FUZZ_CHECK(magcal_report_json(r, nullptr, 0, &need) == MAGCAL_OK && need > 1);
  std::vector<char> buf(need);
  FUZZ_CHECK(magcal_report_json(r, buf.data(), buf.size() - 1, &need) == MAGCAL_LIMIT_EXCEEDED);
  FUZZ_CHECK(magcal_report_json(r, buf.data(), buf.size(), &need) == MAGCAL_OK);
  FUZZ_CHECK(buf[need - 1] == '\0');
  magcal_calibration* cal = nullptr;
  FUZZ_CHECK(magcal_calibration_from_json(buf.data(), need - 1, &cal) == MAGCAL_OK);
  double K2[4], b2[2];
  magcal_azimuth_offset ao2;
  FUZZ_CHECK(magcal_calibration_get(cal, K2, b2, &ao2) == MAGCAL_OK);
  FUZZ_CHECK(std::memcmp(K, K2, sizeof K) == 0 && std::memcmp(b, b2, sizeof b) == 0);
  FUZZ_CHECK(ao2.valid == ao.valid);
  magcal_calibration* fr = nullptr;
  FUZZ_CHECK(magcal_calibration_from_report(r, &fr) == MAGCAL_OK);
  // magcal_calibration_create must accept what calibrate produced, too.
  magcal_calibration* cr = nullptr;
  FUZZ_CHECK(magcal_calibration_create(K, b, &cr) == MAGCAL_OK);
  // The calibration on the samples it was made from, each set at its own
  // azimuth as the heading (calibrate accepted it, so apply must too).
  std::size_t off = 0;
  for (std::size_t i = 0; i < c.counts.size(); ++i) {
    const std::size_t k = c.counts[i];
    if (k == 0) continue;
    std::vector<double> out(2 * k), roll(k);
    for (magcal_calibration* h : {cal, fr}) {
      const magcal_status sa = magcal_apply(h, c.xy.data() + 2 * off, k, out.data(), roll.data(), c.az[i]);
      if (sa != MAGCAL_OK) {
        std::fprintf(stderr, "magcal_apply: %s\n", magcal_last_error());
        fuzz::fail("magcal_apply refuses a set's azimuth (as heading) that calibrate accepted");
      }
      for (std::size_t j = 0; j < k; ++j)
        FUZZ_CHECK(fin(out[2 * j]) && fin(out[2 * j + 1]) && roll[j] >= -180 && roll[j] <= 180);
    }
    off += k;
  }
  magcal_calibration_free(cr);
  magcal_calibration_free(fr);
  magcal_calibration_free(cal);
  magcal_report_free(r);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  fuzz::Input in(data, size);
  const std::uint8_t flags = in.byte();
  const Case c = draw(in);

  std::vector<magcal::AzimuthInput> sets(c.counts.size());
  std::size_t off = 0;
  for (std::size_t i = 0; i < sets.size(); ++i) {
    sets[i].azimuth_deg = c.az[i];
    sets[i].points = magcal::PointSpan{c.xy.data() + 2 * off, c.counts[i], nullptr};
    off += c.counts[i];
  }
  const magcal::Result<magcal::CalibrationReport> r = magcal::calibrate(sets, c.o);
  if (std::getenv("FUZZ_VERBOSE")) {  // what a reproducer holds
    std::fprintf(stderr, "method %d fit %d k_form %d radius %d bias %d max_iterations %d, %zu sets:", c.method, c.fit,
                 c.k_form, c.radius, c.bias, c.o.max_iterations, c.counts.size());
    for (std::size_t i = 0; i < c.counts.size(); ++i) std::fprintf(stderr, " %.17g(%zu)", c.az[i], c.counts[i]);
    std::fprintf(stderr, "\n-> %s: %s\n", magcal::status_name(r.error.status), r.error.message.c_str());
  }
  if (r.ok()) {
    check_report(c, r.value);
  } else {
    FUZZ_CHECK(!r.error.message.empty());
    FUZZ_CHECK(r.error.status != magcal::Status::internal);
  }
  check_c_api(c, flags & 1, (flags & 6) == 6, r);

  // One ellipse through the C API, on the first set.
  if (!c.counts.empty() && c.counts[0] > 0) {
    magcal_ellipse e;
    if (magcal_fit_ellipse(c.xy.data(), c.counts[0], c.fit, &e) == MAGCAL_OK) {
      bool all = true;
      for (double v : {e.centre[0], e.centre[1], e.Q[0], e.Q[1], e.Q[2], e.Q[3], e.semi_major, e.semi_minor,
                       e.angle_deg, e.rms_algebraic, e.rms_geometric})
        all = all && fin(v);
      if (!all || std::getenv("FUZZ_VERBOSE"))
        std::fprintf(stderr,
                     "magcal_fit_ellipse(fit %d, %zu samples): centre %g %g Q %g %g %g %g axes %g %g angle %g "
                     "rms %g %g used %zu\n",
                     c.fit, c.counts[0], e.centre[0], e.centre[1], e.Q[0], e.Q[1], e.Q[2], e.Q[3], e.semi_major,
                     e.semi_minor, e.angle_deg, e.rms_algebraic, e.rms_geometric, e.used);
      if (!all) fuzz::fail("magcal_fit_ellipse succeeded with a non-finite field");
      FUZZ_CHECK(e.semi_minor > 0 && e.semi_major >= e.semi_minor);
      FUZZ_CHECK(e.used <= c.counts[0]);
    } else {
      if (std::getenv("FUZZ_VERBOSE")) std::fprintf(stderr, "magcal_fit_ellipse(fit %d): %s\n", c.fit, magcal_last_error());
      FUZZ_CHECK(magcal_last_error()[0] != '\0');
    }
  }
  return 0;
}
