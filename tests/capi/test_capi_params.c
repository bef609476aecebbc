/* Options by parameter and report fields by name (the ABI that grows). */
#include <math.h>
#include <stdlib.h>

#include "check.h"

/* Every parameter the header names, with the option name the library gives
 * it: the header's numbers equal the core's table ids, and the library has
 * no parameter the header lacks. */
static const struct { int id; const char* name; } kParams[] = {
    {MAGCAL_PARAM_METHOD, "method"}, {MAGCAL_PARAM_FIT, "fit"}, {MAGCAL_PARAM_K_FORM, "k_form"},
    {MAGCAL_PARAM_RADIUS, "radius"}, {MAGCAL_PARAM_REFERENCE_RADIUS, "reference_radius"},
    {MAGCAL_PARAM_BIAS, "bias"}, {MAGCAL_PARAM_MIN_COVERAGE_DEG, "min_coverage_deg"},
    {MAGCAL_PARAM_REJECT_OUTLIERS, "reject_outliers"}, {MAGCAL_PARAM_OUTLIER_SIGMA, "outlier_sigma"},
    {MAGCAL_PARAM_EXCLUDE_SATURATED, "exclude_saturated"}, {MAGCAL_PARAM_SATURATION_LOW, "saturation_low"},
    {MAGCAL_PARAM_SATURATION_HIGH, "saturation_high"}, {MAGCAL_PARAM_MAX_ITERATIONS, "max_iterations"},
    {MAGCAL_PARAM_COMPUTE_UNCERTAINTY, "compute_uncertainty"}, {MAGCAL_PARAM_OFFSET_MODEL, "offset_model"},
    {MAGCAL_PARAM_CENTRE_DRIFT, "centre_drift"},
    {MAGCAL_PARAM_TRACKER_METHOD, "method"}, {MAGCAL_PARAM_DRIFT_PER_TURN, "drift_per_turn"},
    {MAGCAL_PARAM_NOISE, "noise"}, {MAGCAL_PARAM_GATE_SIGMA, "gate_sigma"}, {MAGCAL_PARAM_MAX_WINDOW, "max_window"},
    {MAGCAL_PARAM_REFIT_SWEEP_DEG, "refit_sweep_deg"}, {MAGCAL_PARAM_MIN_ARC_DEG, "min_arc_deg"},
    {MAGCAL_PARAM_SMOOTHING, "smoothing"}, {MAGCAL_PARAM_WINDOW_DEG, "window_deg"},
    {MAGCAL_PARAM_PREDICT_DRIFT, "predict_drift"}, {MAGCAL_PARAM_SMOOTH_LAG_DEG, "smooth_lag_deg"},
    {MAGCAL_PARAM_SMOOTH_MAX_SAMPLES, "smooth_max_samples"},
};
#define N_PARAMS (sizeof kParams / sizeof kParams[0])

static void test_table(void) {
  size_t listed = 0;
  for (int id = 0; id < 1000; ++id)
    if (magcal_param_name(id) != NULL) ++listed;
  CHECK(listed == N_PARAMS);
  for (size_t i = 0; i < N_PARAMS; ++i) {
    const char* name = magcal_param_name(kParams[i].id);
    CHECK(name != NULL && strcmp(name, kParams[i].name) == 0);
    const int preset = kParams[i].id >= 200 ? MAGCAL_OPTIONS_TRACKER : MAGCAL_OPTIONS_DEFAULT;
    CHECK(magcal_param_id(preset, kParams[i].name) == kParams[i].id);
  }
  CHECK(magcal_param_id(MAGCAL_OPTIONS_DEFAULT, "no_such_option") == -1);
  CHECK(magcal_param_id(7, "method") == -1);
  CHECK(strcmp(magcal_param_value_name(MAGCAL_PARAM_METHOD, MAGCAL_METHOD_JOINT), "joint") == 0);
  CHECK(strcmp(magcal_param_value_name(MAGCAL_PARAM_TRACKER_METHOD, MAGCAL_TRACKER_WINDOW), "window") == 0);
  CHECK(magcal_param_value_name(MAGCAL_PARAM_METHOD, 3) == NULL);
  CHECK(magcal_param_value_name(MAGCAL_PARAM_K_FORM, 2) == NULL); /* document_raw is not offered */
  CHECK(magcal_param_value_name(MAGCAL_PARAM_NOISE, 0) == NULL);

  double lo = 0, hi = 0;
  CHECK_STATUS(magcal_param_bounds(MAGCAL_PARAM_MIN_COVERAGE_DEG, &lo, &hi), MAGCAL_OK);
  CHECK(lo == 0 && hi == 360);
  CHECK_STATUS(magcal_param_bounds(MAGCAL_PARAM_MAX_ITERATIONS, &lo, &hi), MAGCAL_OK);
  CHECK(lo == 1 && hi == 10000);
  CHECK_STATUS(magcal_param_bounds(MAGCAL_PARAM_BIAS, &lo, &hi), MAGCAL_OK);
  CHECK(lo == 0 && hi == MAGCAL_BIAS_AUTOMATIC);
  CHECK_STATUS(magcal_param_bounds(MAGCAL_PARAM_SMOOTH_MAX_SAMPLES, &lo, &hi), MAGCAL_OK);
  CHECK(lo == 64 && hi == 1 << 20);
  CHECK_STATUS(magcal_param_bounds(99, &lo, &hi), MAGCAL_INVALID_ARGUMENT);
  CHECK_ERROR_MENTIONS("unknown parameter 99");
}

static void test_options(void) {
  magcal_options* o = NULL;
  CHECK_STATUS(magcal_options_create(5, &o), MAGCAL_INVALID_ARGUMENT);
  CHECK(o == NULL);
  CHECK_STATUS(magcal_options_create(MAGCAL_OPTIONS_DEFAULT, NULL), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_options_create(MAGCAL_OPTIONS_DEFAULT, &o), MAGCAL_OK);
  /* The handle holds the defaults the struct API gives. */
  const magcal_calibration_options d = magcal_calibration_default_options();
  double v = -1;
  CHECK_STATUS(magcal_options_get(o, MAGCAL_PARAM_METHOD, &v), MAGCAL_OK);
  CHECK(v == d.method);
  CHECK_STATUS(magcal_options_get(o, MAGCAL_PARAM_OUTLIER_SIGMA, &v), MAGCAL_OK);
  CHECK(v == d.outlier_sigma);
  CHECK_STATUS(magcal_options_get(o, MAGCAL_PARAM_COMPUTE_UNCERTAINTY, &v), MAGCAL_OK);
  CHECK(v == 1);

  CHECK_STATUS(magcal_options_set(o, MAGCAL_PARAM_MIN_COVERAGE_DEG, 400), MAGCAL_INVALID_ARGUMENT);
  CHECK_ERROR_MENTIONS("min_coverage_deg");
  CHECK_ERROR_MENTIONS("[0, 360]");
  CHECK_STATUS(magcal_options_get(o, MAGCAL_PARAM_MIN_COVERAGE_DEG, &v), MAGCAL_OK);
  CHECK(v == d.min_coverage_deg); /* unchanged after a refused set */
  CHECK_STATUS(magcal_options_set(o, MAGCAL_PARAM_OUTLIER_SIGMA, 0), MAGCAL_INVALID_ARGUMENT);
  CHECK_ERROR_MENTIONS("> 0");
  CHECK_STATUS(magcal_options_set(o, MAGCAL_PARAM_MAX_ITERATIONS, 2.5), MAGCAL_INVALID_ARGUMENT);
  CHECK_ERROR_MENTIONS("whole number");
  CHECK_STATUS(magcal_options_set(o, MAGCAL_PARAM_SATURATION_LOW, NAN), MAGCAL_INVALID_ARGUMENT);
  CHECK_ERROR_MENTIONS("finite");
  CHECK_STATUS(magcal_options_set(o, MAGCAL_PARAM_METHOD, 3), MAGCAL_INVALID_ARGUMENT);
  CHECK_ERROR_MENTIONS("mse, traditional, joint");
  CHECK_STATUS(magcal_options_set(o, MAGCAL_PARAM_K_FORM, 2), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_options_set(o, MAGCAL_PARAM_NOISE, 1), MAGCAL_INVALID_ARGUMENT);
  CHECK_ERROR_MENTIONS("does not apply to calibration options");
  CHECK_STATUS(magcal_options_set(o, 12345, 1), MAGCAL_INVALID_ARGUMENT);
  CHECK_ERROR_MENTIONS("unknown parameter 12345");
  CHECK_STATUS(magcal_options_set(o, MAGCAL_PARAM_MAX_ITERATIONS, 50), MAGCAL_OK);
  CHECK_STATUS(magcal_options_get(o, MAGCAL_PARAM_MAX_ITERATIONS, &v), MAGCAL_OK);
  CHECK(v == 50);
  magcal_options_free(o);
  magcal_options_free(NULL);

  CHECK_STATUS(magcal_options_create(MAGCAL_OPTIONS_DOCUMENT, &o), MAGCAL_OK);
  CHECK_STATUS(magcal_options_get(o, MAGCAL_PARAM_K_FORM, &v), MAGCAL_OK);
  CHECK(v == MAGCAL_K_DOCUMENT);
  magcal_options_free(o);

  CHECK_STATUS(magcal_options_create(MAGCAL_OPTIONS_TRACKER, &o), MAGCAL_OK);
  CHECK_STATUS(magcal_options_get(o, MAGCAL_PARAM_MAX_WINDOW, &v), MAGCAL_OK);
  CHECK(v == 4096);
  CHECK_STATUS(magcal_options_set(o, MAGCAL_PARAM_METHOD, 0), MAGCAL_INVALID_ARGUMENT);
  CHECK_ERROR_MENTIONS("does not apply to tracker options");
  CHECK_STATUS(magcal_options_set(o, MAGCAL_PARAM_GATE_SIGMA, 1), MAGCAL_INVALID_ARGUMENT);
  CHECK_ERROR_MENTIONS(">= 2");
  magcal_options_free(o);
}

static void test_calibrate_and_fields(void) {
  magcal_sim_options so = magcal_sim_default_options();
  so.seed = 3;
  so.samples_per_turn = 90;
  magcal_simulation* sim = NULL;
  CHECK_STATUS(magcal_simulate(&so, &sim), MAGCAL_OK);
  const double* xy;
  const size_t* counts;
  const double* az;
  size_t n_sets = 0, total = 0;
  CHECK_STATUS(magcal_simulation_data(sim, &xy, &counts, &az, &n_sets), MAGCAL_OK);
  for (size_t i = 0; i < n_sets; ++i) total += counts[i];

  /* The same options both ways give the same report, to the byte. */
  magcal_calibration_options s = magcal_calibration_default_options();
  s.method = MAGCAL_METHOD_TRADITIONAL;
  s.fit = MAGCAL_FIT_DIRECT;
  magcal_report *by_struct = NULL, *by_param = NULL;
  CHECK_STATUS(magcal_calibrate_checked(xy, total, counts, az, n_sets, &s, &by_struct), MAGCAL_OK);
  magcal_options* o = NULL;
  CHECK_STATUS(magcal_options_create(MAGCAL_OPTIONS_DEFAULT, &o), MAGCAL_OK);
  CHECK_STATUS(magcal_options_set(o, MAGCAL_PARAM_METHOD, MAGCAL_METHOD_TRADITIONAL), MAGCAL_OK);
  CHECK_STATUS(magcal_options_set(o, MAGCAL_PARAM_FIT, MAGCAL_FIT_DIRECT), MAGCAL_OK);
  CHECK_STATUS(magcal_calibrate_with(xy, total, counts, az, n_sets, o, &by_param), MAGCAL_OK);
  magcal_report* mismatched = NULL;
  CHECK_STATUS(magcal_calibrate_with(xy, total + 1, counts, az, n_sets, o, &mismatched), MAGCAL_SIZE_MISMATCH);
  CHECK(mismatched == NULL);
  magcal_options_free(o);
  size_t n1 = 0, n2 = 0;
  CHECK_STATUS(magcal_report_json(by_struct, NULL, 0, &n1), MAGCAL_OK);
  CHECK_STATUS(magcal_report_json(by_param, NULL, 0, &n2), MAGCAL_OK);
  char* j1 = malloc(n1);
  char* j2 = malloc(n2);
  CHECK_STATUS(magcal_report_json(by_struct, j1, n1, NULL), MAGCAL_OK);
  CHECK_STATUS(magcal_report_json(by_param, j2, n2, NULL), MAGCAL_OK);
  CHECK(n1 == n2 && strcmp(j1, j2) == 0);
  free(j1);
  free(j2);

  magcal_options* tracker = NULL;
  CHECK_STATUS(magcal_options_create(MAGCAL_OPTIONS_TRACKER, &tracker), MAGCAL_OK);
  magcal_report* r = NULL;
  CHECK_STATUS(magcal_calibrate_with(xy, total, counts, az, n_sets, tracker, &r), MAGCAL_INVALID_ARGUMENT);
  CHECK_ERROR_MENTIONS("tracker options");

  /* Fields by name agree with the getters. */
  double v[8];
  size_t n = 0;
  double K[4], se[4], roll = 0;
  CHECK_STATUS(magcal_report_K(by_param, K), MAGCAL_OK);
  CHECK_STATUS(magcal_report_K_stderr(by_param, se), MAGCAL_OK);
  CHECK_STATUS(magcal_report_predicted_roll(by_param, &roll), MAGCAL_OK);
  CHECK_STATUS(magcal_report_field(by_param, "K_stderr", MAGCAL_WHOLE, v, 8, &n), MAGCAL_OK);
  CHECK(n == 4 && v[0] == se[0] && v[1] == se[1] && v[2] == se[2] && v[3] == se[3]);
  CHECK_STATUS(magcal_report_field(by_param, "predicted_roll_rms_deg", MAGCAL_WHOLE, v, 8, &n), MAGCAL_OK);
  CHECK(n == 1 && v[0] == roll);
  CHECK_STATUS(magcal_report_field(by_param, "roll_error_budget.noise_deg", MAGCAL_WHOLE, NULL, 0, &n), MAGCAL_OK);
  CHECK(n == 1);
  CHECK_STATUS(magcal_report_field(by_param, "azimuths", MAGCAL_WHOLE, v, 8, &n), MAGCAL_OK);
  CHECK(n == 1 && v[0] == (double)n_sets);
  /* The calibration's K and b by name are the calibration's, not a set's. */
  double b[2];
  CHECK_STATUS(magcal_report_b(by_param, b), MAGCAL_OK);
  CHECK_STATUS(magcal_report_field(by_param, "b", MAGCAL_WHOLE, v, 8, &n), MAGCAL_OK);
  CHECK(n == 2 && v[0] == b[0] && v[1] == b[1]);
  CHECK_STATUS(magcal_report_field(by_param, "K", MAGCAL_WHOLE, v, 8, &n), MAGCAL_OK);
  CHECK(n == 4 && v[0] == K[0] && v[1] == K[1] && v[2] == K[2] && v[3] == K[3]);
  magcal_azimuth_offset off;
  CHECK_STATUS(magcal_report_azimuth_offset(by_param, &off), MAGCAL_OK);
  CHECK_STATUS(magcal_report_field(by_param, "azimuth_offset.m", MAGCAL_WHOLE, v, 8, &n), MAGCAL_OK);
  CHECK(off.valid ? n == 2 && v[0] == off.m[0] && v[1] == off.m[1] : n == 0);
  CHECK_STATUS(magcal_report_field(by_param, "azimuth_offset.n", MAGCAL_WHOLE, v, 8, &n), MAGCAL_OK);
  CHECK(off.valid ? n == 2 && v[0] == off.n[0] && v[1] == off.n[1] : n == 0);
  magcal_azimuth_info info;
  CHECK_STATUS(magcal_report_azimuth(by_param, 2, &info), MAGCAL_OK);
  CHECK_STATUS(magcal_report_field(by_param, "azimuths.b", 2, v, 8, &n), MAGCAL_OK);
  CHECK(n == 2 && v[0] == info.b[0] && v[1] == info.b[1]);
  CHECK(v[0] != b[0]); /* a set's b is its own (simulated drift and noise) */
  CHECK_STATUS(magcal_report_field(by_param, "azimuths.coverage_deg", 2, v, 8, &n), MAGCAL_OK);
  CHECK(n == 1 && v[0] == info.coverage_deg);
  CHECK_STATUS(magcal_report_field(by_param, "azimuths.samples", 2, v, 8, &n), MAGCAL_OK);
  CHECK(n == 1 && v[0] == (double)counts[2]);
  /* A field added after the ABI rule, read with no new function: the roll
   * error the offset model's coupling causes at azimuth 2 (8 azimuths
   * spread around the circle: a model was fitted). */
  CHECK_STATUS(magcal_report_field(by_param, "azimuths.offset_roll_error_deg", 2, v, 8, &n), MAGCAL_OK);
  CHECK(n == 1 && v[0] >= 0 && v[0] < 90);
  CHECK_STATUS(magcal_report_field(by_param, "azimuths.rows", 2, v, 8, &n), MAGCAL_OK);
  CHECK(n == 0); /* not from text: null */
  CHECK_STATUS(magcal_report_field(by_param, "input.lines", MAGCAL_WHOLE, v, 8, &n), MAGCAL_OK);
  CHECK(n == 0); /* the input group is null without parsed text */

  /* An address that does not say which value is refused, with the way to ask. */
  v[0] = 12345;
  n = 77;
  CHECK_STATUS(magcal_report_field(by_param, "b", 0, v, 8, &n), MAGCAL_INVALID_ARGUMENT);
  CHECK_ERROR_MENTIONS("calibration-wide");
  CHECK_ERROR_MENTIONS("MAGCAL_WHOLE");
  CHECK_ERROR_MENTIONS("'azimuths.b'");
  CHECK(v[0] == 12345 && n == 77); /* out-parameters untouched */
  CHECK_STATUS(magcal_report_field(by_param, "predicted_roll_rms_deg", 0, v, 8, &n), MAGCAL_INVALID_ARGUMENT);
  CHECK_ERROR_MENTIONS("MAGCAL_WHOLE");
  CHECK_STATUS(magcal_report_field(by_param, "azimuths", 3, v, 8, &n), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_report_field(by_param, "coverage_deg", 2, v, 8, &n), MAGCAL_INVALID_ARGUMENT);
  CHECK_ERROR_MENTIONS("'azimuths.coverage_deg'");
  CHECK_STATUS(magcal_report_field(by_param, "azimuths.b", MAGCAL_WHOLE, v, 8, &n), MAGCAL_INVALID_ARGUMENT);
  CHECK_ERROR_MENTIONS("field of one set");
  CHECK_STATUS(magcal_report_field(by_param, "azimuths.coverage_deg", n_sets, v, 8, &n), MAGCAL_INVALID_ARGUMENT);
  CHECK_ERROR_MENTIONS("out of range");
  CHECK_STATUS(magcal_report_field(by_param, "azimuths.no_such", 0, v, 8, &n), MAGCAL_INVALID_ARGUMENT);
  CHECK_ERROR_MENTIONS("no_such");
  CHECK_STATUS(magcal_report_field(by_param, "no_such_field", MAGCAL_WHOLE, v, 8, &n), MAGCAL_INVALID_ARGUMENT);
  CHECK_ERROR_MENTIONS("no_such_field");
  CHECK_STATUS(magcal_report_field(by_param, "quality", MAGCAL_WHOLE, v, 8, &n), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_report_field(by_param, "quality.grade", MAGCAL_WHOLE, v, 8, &n), MAGCAL_INVALID_ARGUMENT);
  CHECK_ERROR_MENTIONS("magcal_report_field_text");

  char grade[4];
  size_t needed = 0;
  CHECK_STATUS(magcal_report_field_text(by_param, "quality.grade", MAGCAL_WHOLE, 0, grade, sizeof grade, &needed),
               MAGCAL_OK);
  CHECK(needed == 2 && grade[0] == magcal_report_quality_grade(by_param));
  CHECK_STATUS(magcal_report_field_text(by_param, "quality.grade", 0, 0, grade, sizeof grade, &needed),
               MAGCAL_INVALID_ARGUMENT);
  if (magcal_report_quality_reason_count(by_param) > 0) {
    char reason[512];
    CHECK_STATUS(magcal_report_field_text(by_param, "quality.reasons", MAGCAL_WHOLE, 0, reason, sizeof reason, NULL),
                 MAGCAL_OK);
    CHECK(strcmp(reason, magcal_report_quality_reason(by_param, 0)) == 0);
  }
  CHECK_STATUS(magcal_report_field_text(by_param, "quality.reasons", MAGCAL_WHOLE, 999, grade, sizeof grade, NULL),
               MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_report_field_text(by_param, "azimuths.label", 0, 0, grade, sizeof grade, &needed), MAGCAL_OK);
  CHECK(needed == 1 && grade[0] == '\0'); /* a numeric azimuth has no label */
  CHECK_STATUS(magcal_report_field_text(by_param, "label", 0, 0, grade, sizeof grade, &needed),
               MAGCAL_INVALID_ARGUMENT);
  CHECK_ERROR_MENTIONS("'azimuths.label'");
  CHECK_STATUS(magcal_report_field_text(by_param, "K", MAGCAL_WHOLE, 0, grade, sizeof grade, NULL),
               MAGCAL_INVALID_ARGUMENT);

  /* A tracker from a handle; calibration options refused. */
  magcal_calibration* cal = NULL;
  CHECK_STATUS(magcal_calibration_from_report(by_param, &cal), MAGCAL_OK);
  magcal_tracker* t = NULL;
  CHECK_STATUS(magcal_options_set(tracker, MAGCAL_PARAM_TRACKER_METHOD, MAGCAL_TRACKER_WINDOW), MAGCAL_OK);
  CHECK_STATUS(magcal_options_set(tracker, MAGCAL_PARAM_SMOOTH_LAG_DEG, 90), MAGCAL_OK);
  CHECK_STATUS(magcal_tracker_create_with(cal, tracker, &t), MAGCAL_INVALID_ARGUMENT);
  CHECK_ERROR_MENTIONS("smooth_lag_deg");
  CHECK_STATUS(magcal_options_set(tracker, MAGCAL_PARAM_SMOOTH_LAG_DEG, 0), MAGCAL_OK);
  CHECK_STATUS(magcal_tracker_create_with(cal, tracker, &t), MAGCAL_OK);
  magcal_tracker_free(t);
  CHECK_STATUS(magcal_options_create(MAGCAL_OPTIONS_DEFAULT, &o), MAGCAL_OK);
  CHECK_STATUS(magcal_tracker_create_with(cal, o, &t), MAGCAL_INVALID_ARGUMENT);
  magcal_options_free(o);
  magcal_options_free(tracker);
  magcal_calibration_free(cal);
  magcal_report_free(by_struct);
  magcal_report_free(by_param);
  magcal_simulation_free(sim);
}

int main(void) {
  test_table();
  test_options();
  test_calibrate_and_fields();
  return TEST_SUMMARY("test_capi_params");
}
