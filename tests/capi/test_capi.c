/* C API test, plain C99: version, options, calibration on simulated data,
 * JSON round trip, and every error path with its specific status code. */
#include <math.h>
#include <stdlib.h>

#include "check.h"

static magcal_simulation* simulate_default(uint64_t seed) {
  magcal_sim_options o = magcal_sim_default_options();
  magcal_simulation* sim = NULL;
  o.seed = seed;
  CHECK_STATUS(magcal_simulate(&o, &sim), MAGCAL_OK);
  return sim;
}

static void test_version_and_status(void) {
  char expect[32];
  sprintf(expect, "%d.%d.%d", MAGCAL_VERSION_MAJOR, MAGCAL_VERSION_MINOR, MAGCAL_VERSION_PATCH);
  CHECK(strcmp(magcal_version(), expect) == 0);
  CHECK(magcal_version_number() == MAGCAL_VERSION_NUMBER);
  CHECK(strcmp(magcal_status_string(MAGCAL_OK), "OK") == 0);
  CHECK(strcmp(magcal_status_string(MAGCAL_TOO_FEW_SAMPLES), "TOO_FEW_SAMPLES") == 0);
  CHECK(strcmp(magcal_status_string(MAGCAL_INTERNAL), "INTERNAL") == 0);
  CHECK(strcmp(magcal_status_string((magcal_status)99), "UNKNOWN") == 0);
  CHECK(MAGCAL_SCHEMA_ERROR == 12 && MAGCAL_OUT_OF_MEMORY == 14);
  CHECK(magcal_last_error() != NULL);
}

static void test_options(void) {
  magcal_calibration_options d = magcal_calibration_default_options();
  magcal_calibration_options doc = magcal_document_options();
  magcal_calibration_options bad;
  CHECK(d.method == MAGCAL_METHOD_JOINT);
  CHECK(d.k_form == MAGCAL_K_SYMMETRIC);
  CHECK(d.min_coverage_deg == 90.0 && d.outlier_sigma == 5.0 && d.max_iterations == 100);
  CHECK(d.reject_outliers == 1 && d.exclude_saturated == 1);
  CHECK(doc.method == MAGCAL_METHOD_MSE && doc.fit == MAGCAL_FIT_LSQ && doc.k_form == MAGCAL_K_DOCUMENT);
  CHECK(doc.bias == MAGCAL_BIAS_MEAN);
  CHECK_STATUS(magcal_validate_options(&d), MAGCAL_OK);
  CHECK_STATUS(magcal_validate_options(NULL), MAGCAL_INVALID_ARGUMENT);
  bad = d; bad.method = 7;
  CHECK_STATUS(magcal_validate_options(&bad), MAGCAL_INVALID_ARGUMENT);
  CHECK_ERROR_MENTIONS("method");
  bad = d; bad.fit = -1;
  CHECK_STATUS(magcal_validate_options(&bad), MAGCAL_INVALID_ARGUMENT);
  CHECK_ERROR_MENTIONS("fit");
  bad = d; bad.outlier_sigma = -1;
  CHECK_STATUS(magcal_validate_options(&bad), MAGCAL_INVALID_ARGUMENT);
  bad = d; bad.min_coverage_deg = 400;
  CHECK_STATUS(magcal_validate_options(&bad), MAGCAL_INVALID_ARGUMENT);
  bad = d; bad.max_iterations = 0;
  CHECK_STATUS(magcal_validate_options(&bad), MAGCAL_INVALID_ARGUMENT);
}

/* K S should be a scaled rotation: M = K S / sqrt|det|, M^T M = I. */
static double shape_error(const double K[4], const double S[4]) {
  double M[4], det, s, a, b, c;
  M[0] = K[0] * S[0] + K[1] * S[2];
  M[1] = K[0] * S[1] + K[1] * S[3];
  M[2] = K[2] * S[0] + K[3] * S[2];
  M[3] = K[2] * S[1] + K[3] * S[3];
  det = fabs(M[0] * M[3] - M[1] * M[2]);
  s = 1.0 / sqrt(det);
  a = (M[0] * M[0] + M[2] * M[2]) * s * s - 1;
  b = (M[0] * M[1] + M[2] * M[3]) * s * s;
  c = (M[1] * M[1] + M[3] * M[3]) * s * s - 1;
  return sqrt(a * a + 2 * b * b + c * c);
}

static void test_calibrate_and_json(void) {
  magcal_simulation* sim = simulate_default(11);
  const double* xy; const size_t* counts; const double* az; size_t n_sets = 0, i, needed = 0;
  magcal_sim_truth truth;
  magcal_report* r = NULL;
  magcal_calibration *cal = NULL, *back = NULL;
  double K[4], b[2], K2[4], b2[2], spread_raw = -1, spread_tr = -1;
  magcal_azimuth_info info;
  magcal_sim_set set;
  char* json;
  char tiny[8] = "xxxxxxx";

  CHECK_STATUS(magcal_simulation_data(sim, &xy, &counts, &az, &n_sets), MAGCAL_OK);
  CHECK(n_sets == 8 && magcal_simulation_set_count(sim) == 8);
  CHECK_STATUS(magcal_simulation_truth(sim, &truth), MAGCAL_OK);
  CHECK_STATUS(magcal_calibrate(xy, counts, az, n_sets, NULL, &r), MAGCAL_OK);
  CHECK(r != NULL);
  CHECK(strcmp(magcal_last_error(), "") == 0);
  CHECK_STATUS(magcal_report_K(r, K), MAGCAL_OK);
  CHECK_STATUS(magcal_report_b(r, b), MAGCAL_OK);
  CHECK(fabs(b[0] - truth.b[0]) < 5 && fabs(b[1] - truth.b[1]) < 5);
  CHECK(shape_error(K, truth.S) < 0.01);
  CHECK(magcal_report_azimuth_count(r) == 8);
  CHECK_STATUS(magcal_report_azimuth(r, 3, &info), MAGCAL_OK);
  CHECK(info.azimuth_deg == az[3] && info.samples == counts[3] && info.used <= info.samples);
  CHECK(info.semi_axes[0] >= info.semi_axes[1] && info.radius > 0 && info.coverage_deg > 300);
  CHECK_STATUS(magcal_report_azimuth(r, 8, &info), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_report_centre_spread(r, &spread_raw, &spread_tr), MAGCAL_OK);
  CHECK(spread_raw >= 0 && spread_tr >= 0);
  CHECK(magcal_report_quality_grade(r) >= 'A' && magcal_report_quality_grade(r) <= 'E');
  for (i = 0; i < magcal_report_quality_reason_count(r); ++i) CHECK(magcal_report_quality_reason(r, i) != NULL);
  CHECK(magcal_report_quality_reason(r, 1000) == NULL);
  {
    /* The predicted error and its budget: a root sum of squares of the parts. */
    magcal_prediction pr;
    double rms = 0, sum;
    CHECK_STATUS(magcal_report_prediction(r, &pr), MAGCAL_OK);
    CHECK_STATUS(magcal_report_predicted_roll(r, &rms), MAGCAL_OK);
    CHECK(pr.roll_rms_deg == rms && rms > 0 && pr.roll_sigma_deg > 0);
    sum = pr.noise_deg * pr.noise_deg + pr.k_deg * pr.k_deg + pr.b_deg * pr.b_deg + pr.scatter_deg * pr.scatter_deg;
    CHECK(fabs(sqrt(sum) - rms) < 1e-9 * rms);
    CHECK(pr.tracker_rms_deg > 0 && pr.tracker_rms_deg < rms);
    CHECK(fabs(pr.frame_rotation_deg) < 1e-9); /* the default K is symmetric */
    CHECK_STATUS(magcal_report_prediction(NULL, &pr), MAGCAL_INVALID_ARGUMENT);
    CHECK_STATUS(magcal_report_prediction(r, NULL), MAGCAL_INVALID_ARGUMENT);
  }

  /* Calibrated roll tracks the true roll up to one constant rotation. */
  CHECK_STATUS(magcal_calibration_from_report(r, &cal), MAGCAL_OK);
  CHECK_STATUS(magcal_simulation_set(sim, 2, &set), MAGCAL_OK);
  {
    double* roll = (double*)malloc(set.count * sizeof(double));
    double mean_s = 0, mean_c = 0, offset, ss = 0, d;
    CHECK_STATUS(magcal_apply(cal, set.xy, set.count, NULL, roll, set.azimuth_deg), MAGCAL_OK);
    for (i = 0; i < set.count; ++i) {
      d = magcal_angle_diff_deg(roll[i], set.true_roll_deg[i]) * 3.14159265358979 / 180;
      mean_s += sin(d); mean_c += cos(d);
    }
    offset = atan2(mean_s, mean_c) * 180 / 3.14159265358979;
    for (i = 0; i < set.count; ++i) {
      d = magcal_angle_diff_deg(magcal_angle_diff_deg(roll[i], set.true_roll_deg[i]), offset);
      ss += d * d;
    }
    CHECK(sqrt(ss / set.count) < 1.0);
    free(roll);
  }

  /* JSON: size query, too-small buffer untouched, then a bit-exact round trip. */
  CHECK_STATUS(magcal_report_json(r, NULL, 0, &needed), MAGCAL_OK);
  CHECK(needed > 100);
  CHECK_STATUS(magcal_report_json(r, tiny, sizeof tiny, NULL), MAGCAL_LIMIT_EXCEEDED);
  CHECK(strcmp(tiny, "xxxxxxx") == 0);
  json = (char*)malloc(needed);
  CHECK_STATUS(magcal_report_json(r, json, needed, NULL), MAGCAL_OK);
  CHECK(strlen(json) + 1 == needed);
  CHECK(strstr(json, "\"schema\": \"magcal.calibration\"") != NULL);
  CHECK_STATUS(magcal_calibration_from_json(json, needed - 1, &back), MAGCAL_OK);
  CHECK_STATUS(magcal_calibration_get(back, K2, b2, NULL), MAGCAL_OK);
  CHECK(memcmp(K, K2, sizeof K) == 0 && memcmp(b, b2, sizeof b) == 0);
  free(json);
  magcal_calibration_free(back);
  back = NULL;
  /* The calibration-only document round-trips too. */
  CHECK_STATUS(magcal_calibration_json(cal, NULL, 0, &needed), MAGCAL_OK);
  json = (char*)malloc(needed);
  CHECK_STATUS(magcal_calibration_json(cal, json, needed, &needed), MAGCAL_OK);
  CHECK_STATUS(magcal_calibration_from_json(json, strlen(json), &back), MAGCAL_OK);
  CHECK_STATUS(magcal_calibration_get(back, K2, b2, NULL), MAGCAL_OK);
  CHECK(memcmp(K, K2, sizeof K) == 0 && memcmp(b, b2, sizeof b) == 0);
  free(json);

  magcal_calibration_free(back);
  magcal_calibration_free(cal);
  magcal_report_free(r);
  magcal_simulation_free(sim);
}

static void test_calibrate_errors(void) {
  magcal_simulation* sim = simulate_default(3);
  const double* xy; const size_t* counts; const double* az; size_t n_sets, total = 0, i;
  magcal_report* r = (magcal_report*)&total; /* must be reset to NULL on failure */
  magcal_calibration_options o = magcal_calibration_default_options();
  double pts[40], one_az = 0;
  size_t five = 5, four = 4, bad_counts[8];

  CHECK_STATUS(magcal_simulation_data(sim, &xy, &counts, &az, &n_sets), MAGCAL_OK);
  for (i = 0; i < n_sets; ++i) total += counts[i];
  CHECK_STATUS(magcal_calibrate(xy, counts, az, n_sets, &o, NULL), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_calibrate(NULL, counts, az, n_sets, &o, &r), MAGCAL_INVALID_ARGUMENT);
  CHECK(r == NULL);
  CHECK_ERROR_MENTIONS("magcal_calibrate");
  CHECK_ERROR_MENTIONS("xy");
  CHECK_STATUS(magcal_calibrate(xy, NULL, az, n_sets, &o, &r), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_calibrate(xy, counts, NULL, n_sets, &o, &r), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_calibrate(xy, counts, az, 0, &o, &r), MAGCAL_TOO_FEW_SAMPLES);
  o.method = 9;
  CHECK_STATUS(magcal_calibrate(xy, counts, az, n_sets, &o, &r), MAGCAL_INVALID_ARGUMENT);
  CHECK_ERROR_MENTIONS("method");
  o = magcal_calibration_default_options();
  o.outlier_sigma = 0;
  CHECK_STATUS(magcal_calibrate(xy, counts, az, n_sets, &o, &r), MAGCAL_INVALID_ARGUMENT);
  o = magcal_calibration_default_options();
  /* mismatched counts */
  CHECK_STATUS(magcal_calibrate_checked(xy, total - 1, counts, az, n_sets, &o, &r), MAGCAL_SIZE_MISMATCH);
  memcpy(bad_counts, counts, sizeof bad_counts);
  bad_counts[7] = (size_t)-1;
  CHECK_STATUS(magcal_calibrate_checked(xy, total, bad_counts, az, n_sets, &o, &r), MAGCAL_SIZE_MISMATCH);
  CHECK_STATUS(magcal_calibrate_checked(xy, total, counts, az, n_sets, &o, &r), MAGCAL_OK);
  magcal_report_free(r);
  r = NULL;

  /* data errors; outlier and clipping detection off so the fit sees the raw points */
  o.reject_outliers = 0;
  o.exclude_saturated = 0;
  o.min_coverage_deg = 0;
  memcpy(pts, xy, sizeof pts);
  CHECK_STATUS(magcal_calibrate(pts, &four, &one_az, 1, &o, &r), MAGCAL_TOO_FEW_SAMPLES);
  pts[3] = NAN;
  CHECK_STATUS(magcal_calibrate(pts, &five, &one_az, 1, &o, &r), MAGCAL_NON_FINITE);
  for (i = 0; i < 20; ++i) { pts[2 * i] = 7; pts[2 * i + 1] = -3; }
  five = 20;
  CHECK_STATUS(magcal_calibrate(pts, &five, &one_az, 1, &o, &r), MAGCAL_DEGENERATE);
  for (i = 0; i < 20; ++i) { pts[2 * i] = (double)i; pts[2 * i + 1] = 2.0 * i + 1; }
  CHECK_STATUS(magcal_calibrate(pts, &five, &one_az, 1, &o, &r), MAGCAL_DEGENERATE);
  CHECK(r == NULL);

  /* getters on NULL */
  CHECK_STATUS(magcal_report_K(NULL, pts), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_report_b(NULL, pts), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_report_json(NULL, NULL, 0, NULL), MAGCAL_INVALID_ARGUMENT);
  CHECK(magcal_report_azimuth_count(NULL) == 0 && magcal_report_quality_grade(NULL) == 0);
  magcal_simulation_free(sim);
}

static magcal_status from_json(const char* text) {
  magcal_calibration* c = NULL;
  magcal_status s = magcal_calibration_from_json(text, strlen(text), &c);
  magcal_calibration_free(c);
  return s;
}

static void test_json_errors(void) {
  const char* ok = "{\"schema\":\"magcal.calibration\",\"version\":1,\"K\":[[1,0],[0,1]],\"b\":[1,2],\"extra\":5}";
  char deep[400];
  magcal_calibration* c = NULL;
  int i;
  CHECK_STATUS(from_json(ok), MAGCAL_OK);
  CHECK_STATUS(from_json("{\"schema\":\"magcal.calibration\",\"version\":1,\"K\":[[1,0],[0,1]]"), MAGCAL_PARSE_ERROR);
  CHECK_ERROR_MENTIONS("byte");
  CHECK_STATUS(from_json("not json"), MAGCAL_PARSE_ERROR);
  CHECK_STATUS(from_json("{\"schema\":\"magcal.calibration\",\"version\":3,\"K\":[[1,0],[0,1]],\"b\":[1,2]}"),
               MAGCAL_SCHEMA_ERROR);
  CHECK_ERROR_MENTIONS("calibration schema version 3 is newer than this library (2)");
  CHECK_STATUS(from_json("{\"schema\":\"magcal.calibration\",\"version\":2,\"K\":[[1,0],[0,1]],\"b\":[1,2]}"), MAGCAL_OK);
  CHECK_STATUS(from_json("{\"schema\":\"magcal.calibration\",\"version\":1,\"b\":[1,2]}"), MAGCAL_SCHEMA_ERROR);
  CHECK_ERROR_MENTIONS("\"K\"");
  CHECK_STATUS(from_json("{\"schema\":\"magcal.calibration\",\"K\":[[1,0],[0,1]],\"b\":[1,2]}"), MAGCAL_SCHEMA_ERROR);
  CHECK_ERROR_MENTIONS("\"version\"");
  CHECK_STATUS(from_json("{\"version\":1,\"K\":[[1,0],[0,1]],\"b\":[1,2]}"), MAGCAL_SCHEMA_ERROR);
  CHECK_STATUS(from_json("{\"schema\":\"other\",\"version\":1,\"K\":[[1,0],[0,1]],\"b\":[1,2]}"), MAGCAL_SCHEMA_ERROR);
  CHECK_STATUS(from_json("{\"schema\":\"magcal.calibration\",\"version\":1,\"K\":[[1,0]],\"b\":[1,2]}"),
               MAGCAL_SCHEMA_ERROR);
  CHECK_ERROR_MENTIONS("K");
  CHECK_STATUS(from_json("{\"schema\":\"magcal.calibration\",\"version\":1,\"K\":[[1,0],[0,\"x\"]],\"b\":[1,2]}"),
               MAGCAL_SCHEMA_ERROR);
  CHECK_ERROR_MENTIONS("K[1][1]");
  CHECK_STATUS(from_json("{\"schema\":\"magcal.calibration\",\"version\":1,\"K\":[[1,0],[0,1]],\"b\":[1]}"),
               MAGCAL_SCHEMA_ERROR);
  CHECK_STATUS(from_json("[1,2]"), MAGCAL_SCHEMA_ERROR);
  for (i = 0; i < 200; ++i) deep[i] = '[';
  deep[200] = 0;
  CHECK_STATUS(from_json(deep), MAGCAL_LIMIT_EXCEEDED);
  CHECK_STATUS(magcal_calibration_from_json(NULL, 3, &c), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_calibration_from_json(ok, 0, &c), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_calibration_from_json(ok, strlen(ok), NULL), MAGCAL_INVALID_ARGUMENT);
}

static void test_calibration_handle(void) {
  const double K[4] = {2, 0, 0, 0.5}, b[2] = {10, -20}, sing[4] = {1, 2, 2, 4};
  double bad[4] = {1, 0, 0, 1}, xy[4] = {12, -20, 10, -18}, out[4], roll[2];
  magcal_calibration* c = NULL;
  magcal_azimuth_offset off;
  bad[2] = NAN;
  CHECK_STATUS(magcal_calibration_create(sing, b, &c), MAGCAL_SINGULAR);
  CHECK_STATUS(magcal_calibration_create(bad, b, &c), MAGCAL_NON_FINITE);
  CHECK_STATUS(magcal_calibration_create(NULL, b, &c), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_calibration_create(K, b, &c), MAGCAL_OK);
  CHECK_STATUS(magcal_apply(c, NULL, 2, out, roll, NAN), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_apply(c, xy, 0, out, roll, NAN), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_apply(c, xy, 2, NULL, NULL, NAN), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_apply(NULL, xy, 2, out, roll, NAN), MAGCAL_INVALID_ARGUMENT);
  /* still usable after the errors */
  CHECK_STATUS(magcal_apply(c, xy, 2, out, roll, NAN), MAGCAL_OK);
  CHECK(out[0] == 4 && out[1] == 0 && out[2] == 0 && out[3] == 1);
  CHECK(fabs(roll[0]) < 1e-12 && fabs(roll[1] - 90) < 1e-12);
  CHECK_STATUS(magcal_calibration_get(c, NULL, NULL, &off), MAGCAL_OK);
  CHECK(off.valid == 0);
  off.valid = 1; off.m[0] = 1; off.m[1] = 0; off.n[0] = 0; off.n[1] = 0;
  CHECK_STATUS(magcal_calibration_set_azimuth_offset(c, &off), MAGCAL_OK);
  CHECK_STATUS(magcal_apply(c, xy, 2, out, NULL, 0.0), MAGCAL_OK); /* heading 0: b + m */
  CHECK(out[0] == 2 && out[1] == 0);
  magcal_calibration_free(c);
}

/* The report of a calibration large enough for worker threads is the
 * same JSON, byte for byte, on one thread and on the machine's cores. */
static char* report_json_on(unsigned threads, const double* xy, const size_t* counts, const double* az, size_t n) {
  magcal_report* r = NULL;
  size_t needed = 0;
  char* json;
  CHECK(magcal_set_worker_threads(threads) >= 1);
  CHECK_STATUS(magcal_calibrate(xy, counts, az, n, NULL, &r), MAGCAL_OK);
  CHECK_STATUS(magcal_report_json(r, NULL, 0, &needed), MAGCAL_OK);
  json = (char*)malloc(needed);
  CHECK_STATUS(magcal_report_json(r, json, needed, &needed), MAGCAL_OK);
  magcal_report_free(r);
  return json;
}

static void test_worker_threads(void) {
  magcal_sim_options o = magcal_sim_default_options();
  magcal_simulation* sim = NULL;
  const double* xy; const size_t* counts; const double* az; size_t n = 0;
  char *one, *all;
  o.seed = 5;
  o.samples_per_turn = 6000; /* 48,000 samples: threads start */
  CHECK_STATUS(magcal_simulate(&o, &sim), MAGCAL_OK);
  CHECK_STATUS(magcal_simulation_data(sim, &xy, &counts, &az, &n), MAGCAL_OK);
  CHECK(magcal_set_worker_threads(1) == 1);
  one = report_json_on(1, xy, counts, az, n);
  all = report_json_on(0, xy, counts, az, n);
  CHECK(one && all && strlen(one) > 1000 && strcmp(one, all) == 0);
  free(one);
  free(all);
  magcal_simulation_free(sim);
}

/* Many captures at once: each report equals magcal_calibrate_with's, on any
 * number of threads; a bad capture fails alone, with its own message. */
static void test_calibrate_many(void) {
  enum { N = 6 };
  magcal_simulation* sims[N];
  const double* xy[N]; const size_t* counts[N]; const double* az[N];
  size_t n_points[N], n_sets[N];
  const double bad_xy[4] = {1, 2, 3, 4};
  const size_t bad_count = 2;
  const double bad_az = 0;
  magcal_batch* b = NULL;
  magcal_report* r = NULL;
  magcal_status s;
  const char* message = NULL;
  size_t i, k;
  unsigned jobs;
  for (i = 0; i < N; ++i) {
    sims[i] = simulate_default(40 + i);
    CHECK_STATUS(magcal_simulation_data(sims[i], &xy[i], &counts[i], &az[i], &n_sets[i]), MAGCAL_OK);
    for (n_points[i] = 0, k = 0; k < n_sets[i]; ++k) n_points[i] += counts[i][k];
  }
  /* Capture 2: two samples, too few. */
  xy[2] = bad_xy; counts[2] = &bad_count; az[2] = &bad_az; n_sets[2] = 1; n_points[2] = 2;
  for (jobs = 0; jobs <= 3; ++jobs) {
    CHECK_STATUS(magcal_calibrate_many(N, xy, n_points, counts, az, n_sets, NULL, jobs, &b), MAGCAL_OK);
    for (i = 0; i < N; ++i) {
      CHECK_STATUS(magcal_batch_result(b, i, &s, &message), MAGCAL_OK);
      if (i == 2) {
        CHECK(s == MAGCAL_TOO_FEW_SAMPLES && strstr(message, "magcal_calibrate_with") != NULL);
        CHECK_STATUS(magcal_batch_take_report(b, i, &r), MAGCAL_INVALID_ARGUMENT);
        CHECK(r == NULL);
        continue;
      }
      CHECK(s == MAGCAL_OK && message[0] == 0);
      CHECK_STATUS(magcal_batch_take_report(b, i, &r), MAGCAL_OK);
      {
        magcal_report* alone = NULL;
        char *a = NULL, *m = NULL;
        size_t na = 0, nm = 0;
        CHECK_STATUS(magcal_calibrate_with(xy[i], n_points[i], counts[i], az[i], n_sets[i], NULL, &alone), MAGCAL_OK);
        magcal_report_json(alone, NULL, 0, &na);
        magcal_report_json(r, NULL, 0, &nm);
        a = (char*)malloc(na);
        m = (char*)malloc(nm);
        CHECK_STATUS(magcal_report_json(alone, a, na, &na), MAGCAL_OK);
        CHECK_STATUS(magcal_report_json(r, m, nm, &nm), MAGCAL_OK);
        CHECK(strcmp(a, m) == 0);
        free(a);
        free(m);
        magcal_report_free(alone);
      }
      magcal_report_free(r);
      CHECK_STATUS(magcal_batch_take_report(b, i, &r), MAGCAL_INVALID_ARGUMENT); /* taken already */
    }
    CHECK_STATUS(magcal_batch_result(b, N, &s, &message), MAGCAL_INVALID_ARGUMENT);
    CHECK(strstr(magcal_last_error(), "out of range") != NULL);
    magcal_batch_free(b);
    b = NULL;
  }
  /* Reports not taken are freed with the batch; an empty batch is fine. */
  CHECK_STATUS(magcal_calibrate_many(N, xy, n_points, counts, az, n_sets, NULL, 2, &b), MAGCAL_OK);
  magcal_batch_free(b);
  CHECK_STATUS(magcal_calibrate_many(0, NULL, NULL, NULL, NULL, NULL, NULL, 0, &b), MAGCAL_OK);
  magcal_batch_free(b);
  CHECK_STATUS(magcal_calibrate_many(N, NULL, n_points, counts, az, n_sets, NULL, 0, &b), MAGCAL_INVALID_ARGUMENT);
  CHECK(b == NULL);
  CHECK_STATUS(magcal_calibrate_many(N, xy, n_points, counts, az, n_sets, NULL, 0, NULL), MAGCAL_INVALID_ARGUMENT);
  for (i = 0; i < N; ++i) magcal_simulation_free(sims[i]);
}

static void test_free_null(void) {
  magcal_report_free(NULL);
  magcal_calibration_free(NULL);
  magcal_parser_free(NULL);
  magcal_simulation_free(NULL);
  magcal_batch_free(NULL);
  CHECK(1);
}

int main(void) {
  test_version_and_status();
  test_options();
  test_calibrate_and_json();
  test_calibrate_errors();
  test_json_errors();
  test_calibration_handle();
  test_worker_threads();
  test_calibrate_many();
  test_free_null();
  return TEST_SUMMARY("test_capi");
}
