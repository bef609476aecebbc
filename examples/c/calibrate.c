/* The C API end to end: simulate a capture with known truth, calibrate it,
 * print K and b, and measure the calibrated roll error against the truth.
 * Build: cc calibrate.c -lmagcal -lm */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "magcal.h"

#ifndef M_PI /* not in strict C99 */
#define M_PI 3.14159265358979323846
#endif

static int check(magcal_status s, const char* what) {
  if (s == MAGCAL_OK) return 0;
  fprintf(stderr, "%s failed: %s: %s\n", what, magcal_status_string(s), magcal_last_error());
  return 1;
}

int main(void) {
  magcal_sim_options so = magcal_sim_default_options();
  magcal_simulation* sim = NULL;
  magcal_report* report = NULL;
  magcal_calibration* cal = NULL;
  magcal_sim_truth truth;
  const double *xy, *az;
  const size_t* counts;
  size_t n_sets = 0, i, k, total = 0;
  double K[4], b[2], sum_sq = 0;
  int status = 1;

  so.seed = 42;
  so.drift_per_turn = 3;
  if (check(magcal_simulate(&so, &sim), "magcal_simulate") ||
      check(magcal_simulation_data(sim, &xy, &counts, &az, &n_sets), "magcal_simulation_data") ||
      check(magcal_calibrate(xy, counts, az, n_sets, NULL, &report), "magcal_calibrate") ||
      check(magcal_calibration_from_report(report, &cal), "magcal_calibration_from_report"))
    goto done;
  magcal_report_K(report, K);
  magcal_report_b(report, b);
  magcal_simulation_truth(sim, &truth);
  printf("K = [%10.6f %10.6f]\n    [%10.6f %10.6f]\n", K[0], K[1], K[2], K[3]);
  printf("b = [%10.3f %10.3f]   (true [%g %g])\n", b[0], b[1], truth.b[0], truth.b[1]);

  /* K is defined up to a rotation, so the roll error is measured after
   * removing each set's mean offset against the true roll. */
  for (i = 0; i < n_sets; ++i) {
    magcal_sim_set set;
    double *roll, s = 0, c = 0, offset;
    if (check(magcal_simulation_set(sim, i, &set), "magcal_simulation_set")) goto done;
    roll = (double*)malloc(set.count * sizeof(double));
    if (!roll || check(magcal_apply(cal, set.xy, set.count, NULL, roll, set.azimuth_deg), "magcal_apply")) {
      free(roll);
      goto done;
    }
    for (k = 0; k < set.count; ++k) {
      double d = magcal_angle_diff_deg(roll[k], set.true_roll_deg[k]) * M_PI / 180;
      s += sin(d);
      c += cos(d);
    }
    offset = atan2(s, c) * 180 / M_PI;
    for (k = 0; k < set.count; ++k) {
      double d = magcal_angle_diff_deg(magcal_angle_diff_deg(roll[k], set.true_roll_deg[k]), offset);
      sum_sq += d * d;
    }
    total += set.count;
    free(roll);
  }
  printf("roll error: %.3f deg RMS over %lu samples, quality %c\n", sqrt(sum_sq / (double)total),
         (unsigned long)total, magcal_report_quality_grade(report));
  status = 0;
done:
  magcal_calibration_free(cal);
  magcal_report_free(report);
  magcal_simulation_free(sim);
  return status;
}
