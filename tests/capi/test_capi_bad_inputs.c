/* The bad-input table of docs/bad-inputs.md, C API layer (plain C99): one
 * function per row (test_<row>), each asserting the specific status, the
 * gist of magcal_last_error(), that out-handles are NULL after a failure,
 * and that the handle given (parser, calibration, report) still works. The
 * rows about text input and JSON are in test_capi_bad_text.c.
 * Leaks are caught by the ASan build (detect_leaks=1) and scripts/valgrind.sh. */
#include <math.h>
#include <stdlib.h>

#include "bad_inputs_helpers.h"

#define N_RING 120

/* An exact ellipse (semi-axes 100 and 80, tilted 10 deg) at (cx, cy), over `arc` degrees. */
static void ring(double* xy, int n, double arc_deg, double cx, double cy) {
  const double t = 10 * 3.14159265358979 / 180;
  int i;
  for (i = 0; i < n; ++i) {
    const double ph = arc_deg * i / n * 3.14159265358979 / 180;
    const double u = 100 * cos(ph), v = 80 * sin(ph);
    xy[2 * i] = cx + u * cos(t) - v * sin(t);
    xy[2 * i + 1] = cy + u * sin(t) + v * cos(t);
  }
}

/* Options that let the fit see raw points (no outlier/clipping removal, no coverage minimum). */
static magcal_calibration_options raw_options(void) {
  magcal_calibration_options o = magcal_calibration_default_options();
  o.reject_outliers = 0;
  o.exclude_saturated = 0;
  o.min_coverage_deg = 0;
  return o;
}

static magcal_status calibrate_one(const double* xy, size_t n, const magcal_calibration_options* o) {
  magcal_report* r = NULL;
  const double az = 45;
  magcal_status s = magcal_calibrate(xy, &n, &az, 1, o, &r);
  CHECK((s == MAGCAL_OK) == (r != NULL));
  magcal_report_free(r);
  return s;
}

/* A good two-azimuth calibration still succeeds (the library keeps no bad state). */
static void good_calibration_still_works(void) {
  double xy[4 * N_RING];
  const size_t counts[2] = {N_RING, N_RING};
  const double az[2] = {0, 180};
  magcal_report* r = NULL;
  ring(xy, N_RING, 360, 500, 300);
  ring(xy + 2 * N_RING, N_RING, 360, 510, 290);
  CHECK_STATUS(magcal_calibrate_checked(xy, 2 * N_RING, counts, az, 2, NULL, &r), MAGCAL_OK);
  CHECK(r != NULL && magcal_report_azimuth_count(r) == 2);
  CHECK(strcmp(magcal_last_error(), "") == 0);
  magcal_report_free(r);
}

/* A calibration handle that must survive the errors made with it. */
static magcal_calibration* identity(void) {
  const double K[4] = {1, 0, 0, 1}, b[2] = {0, 0};
  magcal_calibration* c = NULL;
  CHECK_STATUS(magcal_calibration_create(K, b, &c), MAGCAL_OK);
  return c;
}
static void calibration_still_works(const magcal_calibration* c) {
  const double xy[2] = {0, 5};
  double out[2] = {0, 0}, roll = 0;
  double K[4] = {0, 0, 0, 0}, b[2] = {1, 1};
  CHECK_STATUS(magcal_apply(c, xy, 1, out, &roll, NAN), MAGCAL_OK);
  CHECK(isfinite(out[0]) && isfinite(out[1]) && isfinite(roll));
  CHECK_STATUS(magcal_calibration_get(c, K, b, NULL), MAGCAL_OK);
  if (K[0] == 1 && K[1] == 0 && K[2] == 0 && K[3] == 1 && b[0] == 0 && b[1] == 0)
    CHECK(out[0] == 0 && out[1] == 5 && fabs(roll - 90) < 1e-12);
}

static void test_empty_input(void) {
  double xy[10] = {0};
  size_t zero = 0;
  const double az = 0;
  magcal_report* r = NULL;
  magcal_ellipse e;
  magcal_parser* p = new_parser(NULL);
  magcal_calibration* c = identity();
  CHECK_STATUS(magcal_calibrate(xy, &zero, &az, 0, NULL, &r), MAGCAL_TOO_FEW_SAMPLES);
  CHECK_ERROR_MENTIONS("n_sets is 0");
  CHECK(r == NULL);
  CHECK_STATUS(magcal_calibrate(NULL, &zero, &az, 1, NULL, &r), MAGCAL_TOO_FEW_SAMPLES);
  CHECK_ERROR_MENTIONS("set 0");
  CHECK_STATUS(magcal_fit_ellipse(xy, 0, MAGCAL_FIT_LSQ, &e), MAGCAL_TOO_FEW_SAMPLES);
  CHECK_STATUS(magcal_parser_feed(p, NULL, 0), MAGCAL_OK);
  CHECK_STATUS(magcal_parser_finish(p), MAGCAL_OK);
  CHECK(magcal_parser_pending(p) == 0 && magcal_parser_rejected_count(p) == 0);
  CHECK_STATUS(json_status("", 0), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(JSON_STATUS(" "), MAGCAL_PARSE_ERROR);
  CHECK_STATUS(magcal_apply(c, xy, 0, xy, NULL, NAN), MAGCAL_INVALID_ARGUMENT);
  CHECK_ERROR_MENTIONS("n is 0");
  parser_still_works(p);
  calibration_still_works(c);
  good_calibration_still_works();
  magcal_parser_free(p);
  magcal_calibration_free(c);
}

static void test_fewer_than_5_samples(void) {
  double xy[2 * (N_RING + 4)];
  const size_t counts[2] = {N_RING, 4};
  const double az[2] = {0, 90};
  magcal_report* r = NULL;
  magcal_ellipse e;
  ring(xy, N_RING, 360, 500, 300);
  ring(xy + 2 * N_RING, 4, 360, 500, 300);
  CHECK_STATUS(magcal_calibrate(xy, counts, az, 2, NULL, &r), MAGCAL_TOO_FEW_SAMPLES);
  CHECK_ERROR_MENTIONS("set 1 (azimuth 90 deg)");
  CHECK_ERROR_MENTIONS("4 usable samples");
  CHECK(r == NULL);
  CHECK_STATUS(magcal_fit_ellipse(xy, 4, MAGCAL_FIT_TAUBIN, &e), MAGCAL_TOO_FEW_SAMPLES);
  good_calibration_still_works();
}

static void test_one_set(void) {
  double xy[2 * N_RING];
  size_t n = N_RING, i;
  const double az = 30;
  magcal_report* r = NULL;
  magcal_calibration_options o = magcal_calibration_default_options();
  int said = 0;
  ring(xy, N_RING, 360, 500, 300);
  CHECK_STATUS(magcal_calibrate(xy, &n, &az, 1, NULL, &r), MAGCAL_OK);
  CHECK(magcal_report_quality_grade(r) > 'A');
  for (i = 0; i < magcal_report_quality_reason_count(r); ++i)
    said |= strstr(magcal_report_quality_reason(r, i), "only 1 azimuth") != NULL;
  CHECK(said);
  magcal_report_free(r);
  r = NULL;
  o.bias = MAGCAL_BIAS_HARMONIC;
  CHECK_STATUS(magcal_calibrate(xy, &n, &az, 1, &o, &r), MAGCAL_INVALID_ARGUMENT);
  CHECK_ERROR_MENTIONS("bias");
  CHECK(r == NULL);
  good_calibration_still_works();
}

static void test_nan_inf_anywhere(void) {
  double xy[2 * N_RING], K[4] = {1, 0, 0, 1}, b[2] = {0, 0}, out[2], roll;
  const double bad[3] = {NAN, INFINITY, -INFINITY};
  size_t n = N_RING, got = 0;
  double az = INFINITY;  /* NaN is an unknown azimuth (a labelled set), not an error */
  int k;
  magcal_report* r = NULL;
  magcal_ellipse e;
  magcal_calibration_options o = raw_options();
  magcal_calibration* c = identity();
  magcal_calibration* c2 = NULL;
  magcal_azimuth_offset off;
  magcal_parser* p = new_parser(NULL);
  magcal_sample s[4];
  const char text[] = "x,y\nnan,1\n1,inf\n1e999,2\n-Infinity,3\n";
  for (k = 0; k < 3; ++k) {
    ring(xy, N_RING, 360, 500, 300);
    xy[2 * 17 + 1] = bad[k];
    CHECK_STATUS(calibrate_one(xy, N_RING, &o), MAGCAL_NON_FINITE);
    CHECK_ERROR_MENTIONS("sample 17");
    CHECK_STATUS(magcal_fit_ellipse(xy, N_RING, MAGCAL_FIT_GEOMETRIC, &e), MAGCAL_NON_FINITE);
  }
  ring(xy, N_RING, 360, 500, 300);
  CHECK_STATUS(magcal_calibrate(xy, &n, &az, 1, NULL, &r), MAGCAL_NON_FINITE);
  CHECK_ERROR_MENTIONS("azimuth is infinite");
  CHECK(r == NULL);
  o.outlier_sigma = NAN;
  CHECK_STATUS(magcal_validate_options(&o), MAGCAL_INVALID_ARGUMENT);
  CHECK_ERROR_MENTIONS("outlier_sigma");
  o = raw_options();
  o.saturation_low = -INFINITY;
  o.saturation_high = INFINITY;
  CHECK_STATUS(calibrate_one(xy, N_RING, &o), MAGCAL_INVALID_ARGUMENT);
  CHECK_ERROR_MENTIONS("saturation");
  K[3] = INFINITY;
  CHECK_STATUS(magcal_calibration_create(K, b, &c2), MAGCAL_NON_FINITE);
  CHECK_ERROR_MENTIONS("K[1][1]");
  CHECK(c2 == NULL);
  K[3] = 1;
  b[1] = NAN;
  CHECK_STATUS(magcal_calibration_create(K, b, &c2), MAGCAL_NON_FINITE);
  CHECK_ERROR_MENTIONS("b[1]");
  off.valid = 1;
  off.m[0] = NAN; off.m[1] = 0; off.n[0] = 0; off.n[1] = 0;
  CHECK_STATUS(magcal_calibration_set_azimuth_offset(c, &off), MAGCAL_NON_FINITE);
  /* JSON: NaN is not JSON; a number past the double range is not finite. */
  CHECK_STATUS(JSON_STATUS("{\"schema\":\"magcal.calibration\",\"version\":1,\"K\":[[NaN,0],[0,1]],\"b\":[0,0]}"),
               MAGCAL_PARSE_ERROR);
  CHECK_STATUS(JSON_STATUS("{\"schema\":\"magcal.calibration\",\"version\":1,\"K\":[[1e999,0],[0,1]],\"b\":[0,0]}"),
               MAGCAL_SCHEMA_ERROR);
  CHECK_ERROR_MENTIONS("number overflow parsing '1e999'");
  /* Text: rejected lines, never samples. */
  CHECK_STATUS(magcal_parser_feed(p, text, sizeof text - 1), MAGCAL_OK);
  CHECK(magcal_parser_pending(p) == 0 && magcal_parser_rejected_count(p) == 4);
  CHECK_STATUS(magcal_parser_take_samples(p, s, 4, &got), MAGCAL_OK);
  CHECK(got == 0);
  /* Applying to a NaN sample gives NaN, not an error. */
  xy[0] = NAN;
  CHECK_STATUS(magcal_apply(c, xy, 1, out, &roll, NAN), MAGCAL_OK);
  CHECK(isnan(out[0]) && isnan(roll));
  calibration_still_works(c); /* the failed set_azimuth_offset left it unchanged */
  parser_still_works(p);
  good_calibration_still_works();
  magcal_parser_free(p);
  magcal_calibration_free(c);
}

static void test_all_samples_equal(void) {
  double xy[40];
  magcal_calibration_options o = raw_options();
  magcal_ellipse e;
  int i, m;
  for (i = 0; i < 20; ++i) { xy[2 * i] = 7; xy[2 * i + 1] = -3; }
  for (m = MAGCAL_FIT_LSQ; m <= MAGCAL_FIT_LSQ_ORIGIN; ++m) {
    CHECK_STATUS(magcal_fit_ellipse(xy, 20, m, &e), MAGCAL_DEGENERATE);
    CHECK_ERROR_MENTIONS("all samples are equal");
  }
  CHECK_STATUS(calibrate_one(xy, 20, &o), MAGCAL_DEGENERATE);
  /* Default options: the constant set is a clipping plateau, all excluded. */
  CHECK_STATUS(calibrate_one(xy, 20, NULL), MAGCAL_TOO_FEW_SAMPLES);
  CHECK_ERROR_MENTIONS("0 usable samples");
  good_calibration_still_works();
}

static void test_collinear(void) {
  double xy[60];
  magcal_calibration_options o = raw_options();
  magcal_ellipse e;
  int i;
  for (i = 0; i < 30; ++i) { xy[2 * i] = i; xy[2 * i + 1] = 2.0 * i + 1; }
  CHECK_STATUS(calibrate_one(xy, 30, &o), MAGCAL_DEGENERATE);
  CHECK_ERROR_MENTIONS("collinear");
  CHECK_STATUS(calibrate_one(xy, 30, NULL), MAGCAL_DEGENERATE);
  CHECK_STATUS(magcal_fit_ellipse(xy, 30, MAGCAL_FIT_DIRECT, &e), MAGCAL_DEGENERATE);
  good_calibration_still_works();
}

static void test_tiny_arc(void) {
  double xy[200];
  ring(xy, 100, 20, 500, 300);
  CHECK_STATUS(calibrate_one(xy, 100, NULL), MAGCAL_INSUFFICIENT_COVERAGE);
  CHECK_ERROR_MENTIONS("covers only");
  CHECK_ERROR_MENTIONS("minimum 90");
  good_calibration_still_works();
}

static void test_hyperbola_parabola(void) {
  double h[2 * 82], par[2 * 61];
  magcal_ellipse e;
  magcal_calibration_options doc = magcal_document_options();
  int i, m;
  for (i = 0; i <= 40; ++i) {
    const double t = (i - 20) * 0.1;
    h[4 * i] = cosh(t); h[4 * i + 1] = sinh(t);
    h[4 * i + 2] = -cosh(t); h[4 * i + 3] = sinh(t);
  }
  for (i = 0; i <= 60; ++i) { par[2 * i] = i - 30; par[2 * i + 1] = 0.1 * (i - 30) * (i - 30); }
  for (m = MAGCAL_FIT_LSQ; m <= MAGCAL_FIT_TAUBIN; m += MAGCAL_FIT_TAUBIN - MAGCAL_FIT_LSQ) {
    CHECK_STATUS(magcal_fit_ellipse(h, 82, m, &e), MAGCAL_NOT_ELLIPSE);
    CHECK_ERROR_MENTIONS("hyperbola");
    CHECK_STATUS(magcal_fit_ellipse(par, 61, m, &e), MAGCAL_NOT_ELLIPSE);
  }
  CHECK_STATUS(calibrate_one(h, 82, NULL), MAGCAL_NOT_ELLIPSE);
  CHECK_STATUS(calibrate_one(h, 82, &doc), MAGCAL_NOT_ELLIPSE);
  CHECK_STATUS(calibrate_one(par, 61, NULL), MAGCAL_NOT_ELLIPSE);
  CHECK_STATUS(calibrate_one(par, 61, &doc), MAGCAL_NOT_ELLIPSE);
  good_calibration_still_works();
}

static void test_conic_through_origin(void) {
  double xy[200];
  magcal_ellipse e;
  magcal_calibration_options o = magcal_document_options();
  int i;
  for (i = 0; i < 100; ++i) {
    const double ph = 2 * 3.14159265358979 * i / 100;
    xy[2 * i] = 1000 + 1000 * cos(ph); /* passes through (0, 0) */
    xy[2 * i + 1] = 800 * sin(ph);
  }
  CHECK_STATUS(magcal_fit_ellipse(xy, 100, MAGCAL_FIT_LSQ_ORIGIN, &e), MAGCAL_SINGULAR);
  CHECK_ERROR_MENTIONS("passes through the origin");
  o.fit = MAGCAL_FIT_LSQ_ORIGIN;
  CHECK_STATUS(calibrate_one(xy, 100, &o), MAGCAL_SINGULAR);
  CHECK_STATUS(magcal_fit_ellipse(xy, 100, MAGCAL_FIT_LSQ, &e), MAGCAL_OK);
  CHECK(fabs(e.centre[0] - 1000) < 1e-6);
  good_calibration_still_works();
}

static void test_values_near_double_range(void) {
  double xy[2 * N_RING], out[2], roll;
  const double scales[3] = {1e300, 1e150, 1e100};
  magcal_ellipse e;
  magcal_calibration* c = identity();
  int k, i;
  for (k = 0; k < 3; ++k) {
    ring(xy, N_RING, 360, 500, 300);
    for (i = 0; i < 2 * N_RING; ++i) xy[i] *= scales[k];
    /* past the library's coordinate limit (1e15): refused where it enters */
    CHECK_STATUS(calibrate_one(xy, N_RING, NULL), MAGCAL_INVALID_ARGUMENT);
    CHECK_ERROR_MENTIONS("beyond the limit");
    CHECK_STATUS(magcal_fit_ellipse(xy, N_RING, MAGCAL_FIT_GEOMETRIC, &e), MAGCAL_NON_FINITE);
  }
  ring(xy, N_RING, 360, 500, 300);
  for (i = 0; i < 2 * N_RING; ++i) xy[i] *= 1e-310; /* denormals */
  CHECK_STATUS(calibrate_one(xy, N_RING, NULL), MAGCAL_DEGENERATE);
  xy[0] = 1.7e308; xy[1] = -1.7e308;
  CHECK_STATUS(magcal_apply(c, xy, 1, out, &roll, NAN), MAGCAL_OK);
  CHECK(out[0] == 1.7e308 && fabs(roll + 45) < 1e-9);
  calibration_still_works(c);
  good_calibration_still_works();
  magcal_calibration_free(c);
}

static void test_mismatched_lengths(void) {
  double xy[4 * N_RING];
  size_t counts[2] = {N_RING, N_RING};
  const double az[2] = {0, 180};
  magcal_report* r = NULL;
  ring(xy, N_RING, 360, 500, 300);
  ring(xy + 2 * N_RING, N_RING, 360, 510, 290);
  CHECK_STATUS(magcal_calibrate_checked(xy, 2 * N_RING - 1, counts, az, 2, NULL, &r), MAGCAL_SIZE_MISMATCH);
  CHECK_ERROR_MENTIONS("add up to 240 samples but n_points is 239");
  CHECK(r == NULL);
  counts[1] = (size_t)-1;
  CHECK_STATUS(magcal_calibrate_checked(xy, 2 * N_RING, counts, az, 2, NULL, &r), MAGCAL_SIZE_MISMATCH);
  CHECK_ERROR_MENTIONS("overflow at set 1");
  CHECK_STATUS(magcal_calibrate(xy, counts, az, 2, NULL, &r), MAGCAL_SIZE_MISMATCH);
  counts[1] = N_RING;
  CHECK_STATUS(magcal_calibrate_checked(xy, 2 * N_RING, counts, az, 2, NULL, &r), MAGCAL_OK);
  magcal_report_free(r);
}

static void test_null_pointers_and_zero_counts(void) {
  double xy[2 * N_RING], K[4], b[2], v = 0;
  size_t n = N_RING, total = 0, needed = 0;
  const double az = 0;
  uint32_t idx[4];
  magcal_report* r = NULL;
  magcal_calibration *c = NULL, *c2 = NULL;
  magcal_parser* p = new_parser(NULL);
  magcal_sample s[2];
  magcal_ellipse e;
  magcal_azimuth_info info;
  char small[4];
  ring(xy, N_RING, 360, 500, 300);
  /* calibrate */
  CHECK_STATUS(magcal_calibrate(xy, &n, &az, 1, NULL, NULL), MAGCAL_INVALID_ARGUMENT);
  CHECK_ERROR_MENTIONS("out is NULL");
  CHECK_STATUS(magcal_calibrate(NULL, &n, &az, 1, NULL, &r), MAGCAL_INVALID_ARGUMENT);
  CHECK_ERROR_MENTIONS("xy is NULL");
  CHECK_STATUS(magcal_calibrate(xy, NULL, &az, 1, NULL, &r), MAGCAL_INVALID_ARGUMENT);
  CHECK_ERROR_MENTIONS("set_counts is NULL");
  CHECK_STATUS(magcal_calibrate(xy, &n, NULL, 1, NULL, &r), MAGCAL_INVALID_ARGUMENT);
  CHECK_ERROR_MENTIONS("azimuths_deg is NULL");
  CHECK_STATUS(magcal_calibrate_checked(NULL, 0, NULL, NULL, 0, NULL, &r), MAGCAL_TOO_FEW_SAMPLES);
  CHECK(r == NULL);
  /* report getters */
  CHECK_STATUS(magcal_calibrate(xy, &n, &az, 1, NULL, &r), MAGCAL_OK);
  CHECK_STATUS(magcal_report_K(r, NULL), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_report_K(NULL, K), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_report_b(r, NULL), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_report_options(r, NULL), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_report_sample_counts(NULL, &total, &total), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_report_azimuth(r, 0, NULL), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_report_azimuth(r, 1, &info), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_report_outliers(r, 0, NULL, 4, &total), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_report_outliers(r, 0, NULL, 0, &total), MAGCAL_OK);
  CHECK_STATUS(magcal_report_saturated(r, 5, idx, 4, &total), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_report_predicted_roll(r, NULL), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_report_output_radius(NULL, &v), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_report_azimuth_offset(r, NULL), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_report_json(r, NULL, 10, &needed), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_report_json(r, small, sizeof small, &needed), MAGCAL_LIMIT_EXCEEDED);
  CHECK(magcal_report_quality_reason(NULL, 0) == NULL);
  CHECK(magcal_report_quality_reason_count(NULL) == 0);
  /* the report is intact after every failed getter */
  CHECK_STATUS(magcal_report_K(r, K), MAGCAL_OK);
  CHECK_STATUS(magcal_report_json(r, NULL, 0, &needed), MAGCAL_OK);
  CHECK(needed > 100);
  CHECK_STATUS(magcal_calibration_from_report(NULL, &c), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_calibration_from_report(r, NULL), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_calibration_from_report(r, &c), MAGCAL_OK);
  magcal_report_free(r);
  /* calibration handle */
  CHECK_STATUS(magcal_calibration_create(K, NULL, &c2), MAGCAL_INVALID_ARGUMENT);
  CHECK(c2 == NULL);
  CHECK_STATUS(magcal_calibration_create(K, b, NULL), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_calibration_get(NULL, K, b, NULL), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_calibration_set_azimuth_offset(c, NULL), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_calibration_set_azimuth_offset(NULL, NULL), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_calibration_json(NULL, NULL, 0, &needed), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_calibration_json(c, NULL, 5, &needed), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_apply(c, NULL, 1, xy, NULL, NAN), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_apply(c, xy, 1, NULL, NULL, NAN), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_apply(NULL, xy, 1, xy, NULL, NAN), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_calibration_get(c, K, b, NULL), MAGCAL_OK);
  CHECK(isfinite(K[0]) && isfinite(b[0]));
  /* fit */
  CHECK_STATUS(magcal_fit_ellipse(NULL, 10, MAGCAL_FIT_LSQ, &e), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_fit_ellipse(xy, N_RING, MAGCAL_FIT_LSQ, NULL), MAGCAL_INVALID_ARGUMENT);
  /* parser */
  CHECK_STATUS(magcal_parser_create(NULL, NULL), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_parser_feed(NULL, "1,2\n", 4), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_parser_feed(p, NULL, 4), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_parser_finish(NULL), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_parser_take_samples(p, NULL, 2, &n), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_parser_take_samples(p, s, 2, NULL), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_parser_take_samples(p, s, 0, &n), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_parser_rejected(NULL, 0, NULL, NULL, NULL), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_parser_reset(NULL), MAGCAL_INVALID_ARGUMENT);
  CHECK(magcal_parser_has_azimuth(NULL) == 0 && magcal_parser_rejected_kept(NULL) == 0);
  /* simulator */
  CHECK_STATUS(magcal_simulate(NULL, NULL), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_simulation_set(NULL, 0, NULL), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_simulation_data(NULL, NULL, NULL, NULL, NULL), MAGCAL_INVALID_ARGUMENT);
  CHECK(magcal_simulation_set_count(NULL) == 0);
  CHECK_STATUS(magcal_validate_options(NULL), MAGCAL_INVALID_ARGUMENT);
  parser_still_works(p);
  calibration_still_works(c);
  good_calibration_still_works();
  magcal_parser_free(p);
  magcal_calibration_free(c);
}

static void test_options_out_of_range(void) {
  double xy[2 * N_RING];
  const magcal_calibration_options d = magcal_calibration_default_options();
  magcal_calibration_options o;
  magcal_parser_options po;
  magcal_parser* p = NULL;
  const char bad_delims[] = {'7', '.', '-', '+', 'e', '#', '\n'};
  size_t i;
  ring(xy, N_RING, 360, 500, 300);
#define BAD_OPTION(assign, name)                                  \
  do {                                                            \
    o = d;                                                        \
    assign;                                                       \
    CHECK_STATUS(magcal_validate_options(&o), MAGCAL_INVALID_ARGUMENT); \
    CHECK_ERROR_MENTIONS(name);                                   \
    CHECK_STATUS(calibrate_one(xy, N_RING, &o), MAGCAL_INVALID_ARGUMENT); \
    CHECK_ERROR_MENTIONS(name);                                   \
  } while (0)
  BAD_OPTION(o.method = 3, "method");
  BAD_OPTION(o.method = -1, "method");
  BAD_OPTION(o.fit = 5, "fit");
  BAD_OPTION(o.k_form = 2, "k_form");
  BAD_OPTION(o.radius = 3, "radius");
  BAD_OPTION(o.bias = 3, "bias");
  BAD_OPTION((o.radius = MAGCAL_RADIUS_REFERENCE, o.reference_radius = 0), "reference_radius");
  BAD_OPTION(o.min_coverage_deg = -1, "min_coverage_deg");
  BAD_OPTION(o.min_coverage_deg = 360.5, "min_coverage_deg");
  BAD_OPTION(o.outlier_sigma = 0, "outlier_sigma");
  BAD_OPTION(o.max_iterations = 0, "max_iterations");
  BAD_OPTION(o.max_iterations = 10001, "max_iterations");
#undef BAD_OPTION
  po = magcal_parser_default_options();
  po.max_line_length = 15;
  CHECK_STATUS(magcal_parser_create(&po, &p), MAGCAL_INVALID_ARGUMENT);
  CHECK_ERROR_MENTIONS("max_line_length");
  CHECK(p == NULL);
  po.max_line_length = ((size_t)1 << 24) + 1;
  CHECK_STATUS(magcal_parser_create(&po, &p), MAGCAL_INVALID_ARGUMENT);
  po = magcal_parser_default_options();
  po.max_samples = 0;
  CHECK_STATUS(magcal_parser_create(&po, &p), MAGCAL_INVALID_ARGUMENT);
  CHECK_ERROR_MENTIONS("max_samples");
  for (i = 0; i < sizeof bad_delims; ++i) {
    po = magcal_parser_default_options();
    po.delimiter = bad_delims[i];
    CHECK_STATUS(magcal_parser_create(&po, &p), MAGCAL_INVALID_ARGUMENT);
    CHECK_ERROR_MENTIONS("delimiter");
    CHECK(p == NULL);
  }
  good_calibration_still_works();
}

int main(void) {
  test_empty_input();
  test_fewer_than_5_samples();
  test_one_set();
  test_nan_inf_anywhere();
  test_all_samples_equal();
  test_collinear();
  test_tiny_arc();
  test_hyperbola_parabola();
  test_conic_through_origin();
  test_values_near_double_range();
  test_mismatched_lengths();
  test_null_pointers_and_zero_counts();
  test_options_out_of_range();
  return TEST_SUMMARY("test_capi_bad_inputs");
}
