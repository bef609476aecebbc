/* One program, built twice: against the 0.2 header (tests/capi/abi/
 * magcal-0.2.h.frozen, the option structs) and against the current header with
 * MAGCAL_ABI_PARAMETERS (options by parameter, report fields by name). Both
 * builds link the current library and must print the same lines: a program
 * built against the older header keeps working, and the two styles agree to
 * the last digit. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "magcal.h"

#define CHECK(call)                                                                         \
  do {                                                                                      \
    magcal_status s_ = (call);                                                              \
    if (s_ != MAGCAL_OK) {                                                                  \
      fprintf(stderr, "%s:%d: %s: %s\n", __FILE__, __LINE__, #call, magcal_last_error()); \
      exit(1);                                                                              \
    }                                                                                       \
  } while (0)

static void print_report(const char* what, const magcal_report* r) {
  double K[4], b[2], roll = 0;
  CHECK(magcal_report_K(r, K));
  CHECK(magcal_report_b(r, b));
  CHECK(magcal_report_predicted_roll(r, &roll));
  printf("%s K = %.17g %.17g %.17g %.17g\n", what, K[0], K[1], K[2], K[3]);
  printf("%s b = %.17g %.17g\n", what, b[0], b[1]);
  printf("%s predicted roll %.17g deg, grade %c, %zu sets\n", what, roll, magcal_report_quality_grade(r),
         magcal_report_azimuth_count(r));
#ifdef MAGCAL_ABI_PARAMETERS
  {
    /* The same figures by name, the way fields added after 0.2 are read. */
    double v[4];
    size_t n = 0;
    CHECK(magcal_report_field(r, "predicted_roll_rms_deg", MAGCAL_WHOLE, v, 4, &n));
    if (n != 1 || v[0] != roll) {
      fprintf(stderr, "predicted_roll_rms_deg by name: %zu values, %.17g vs %.17g\n", n, v[0], roll);
      exit(1);
    }
    CHECK(magcal_report_field(r, "azimuths.K", 3, v, 4, &n));
    if (n != 4) exit(1);
    CHECK(magcal_report_field(r, "K", MAGCAL_WHOLE, v, 4, &n));
    if (n != 4 || v[0] != K[0] || v[1] != K[1] || v[2] != K[2] || v[3] != K[3]) {
      fprintf(stderr, "K by name differs from magcal_report_K\n");
      exit(1);
    }
  }
#endif
}

int main(void) {
  printf("library %s\n", magcal_version() != NULL ? "loaded" : "missing");
  magcal_sim_options so = magcal_sim_default_options();
  so.seed = 7;
  so.samples_per_turn = 120;
  magcal_simulation* sim = NULL;
  CHECK(magcal_simulate(&so, &sim));
  const double* xy;
  const size_t* counts;
  const double* az;
  size_t n_sets = 0, total = 0;
  CHECK(magcal_simulation_data(sim, &xy, &counts, &az, &n_sets));
  for (size_t i = 0; i < n_sets; ++i) total += counts[i];

  magcal_report *def = NULL, *doc = NULL, *tuned = NULL;
#ifndef MAGCAL_ABI_PARAMETERS
  CHECK(magcal_calibrate_checked(xy, total, counts, az, n_sets, NULL, &def));
  magcal_calibration_options d = magcal_document_options();
  CHECK(magcal_calibrate_checked(xy, total, counts, az, n_sets, &d, &doc));
  magcal_calibration_options t = magcal_calibration_default_options();
  t.method = MAGCAL_METHOD_MSE;
  t.fit = MAGCAL_FIT_TAUBIN;
  t.bias = MAGCAL_BIAS_HARMONIC;
  t.min_coverage_deg = 200;
  CHECK(magcal_calibrate_checked(xy, total, counts, az, n_sets, &t, &tuned));
  t.outlier_sigma = -1;
  printf("bad option: %s\n", magcal_status_string(magcal_validate_options(&t)));
#else
  CHECK(magcal_calibrate_with(xy, total, counts, az, n_sets, NULL, &def));
  magcal_options* o = NULL;
  CHECK(magcal_options_create(MAGCAL_OPTIONS_DOCUMENT, &o));
  CHECK(magcal_calibrate_with(xy, total, counts, az, n_sets, o, &doc));
  magcal_options_free(o);
  CHECK(magcal_options_create(MAGCAL_OPTIONS_DEFAULT, &o));
  CHECK(magcal_options_set(o, MAGCAL_PARAM_METHOD, MAGCAL_METHOD_MSE));
  CHECK(magcal_options_set(o, MAGCAL_PARAM_FIT, MAGCAL_FIT_TAUBIN));
  CHECK(magcal_options_set(o, MAGCAL_PARAM_BIAS, MAGCAL_BIAS_HARMONIC));
  CHECK(magcal_options_set(o, magcal_param_id(MAGCAL_OPTIONS_DEFAULT, "min_coverage_deg"), 200));
  CHECK(magcal_calibrate_with(xy, total, counts, az, n_sets, o, &tuned));
  printf("bad option: %s\n", magcal_status_string(magcal_options_set(o, MAGCAL_PARAM_OUTLIER_SIGMA, -1)));
  magcal_options_free(o);
#endif
  print_report("default", def);
  print_report("document", doc);
  print_report("mse taubin harmonic", tuned);

  magcal_calibration* cal = NULL;
  CHECK(magcal_calibration_from_report(def, &cal));
  magcal_tracker* tr = NULL;
#ifndef MAGCAL_ABI_PARAMETERS
  magcal_tracker_options to = magcal_tracker_default_options();
  to.smooth_lag_deg = 90;
  CHECK(magcal_tracker_create(cal, &to, &tr));
#else
  CHECK(magcal_options_create(MAGCAL_OPTIONS_TRACKER, &o));
  CHECK(magcal_options_set(o, MAGCAL_PARAM_SMOOTH_LAG_DEG, 90));
  CHECK(magcal_tracker_create_with(cal, o, &tr));
  magcal_options_free(o);
#endif
  double* roll = malloc(counts[0] * sizeof(double));
  CHECK(magcal_tracker_push(tr, xy, counts[0], roll));
  double sum = 0;
  for (size_t i = 0; i < counts[0]; ++i) sum += roll[i];
  printf("tracker: %zu rolls, sum %.17g\n", counts[0], sum);
  free(roll);
  magcal_tracker_free(tr);
  magcal_calibration_free(cal);
  magcal_report_free(def);
  magcal_report_free(doc);
  magcal_report_free(tuned);
  magcal_simulation_free(sim);
  return 0;
}
