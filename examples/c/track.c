/* The run-time tracker through the C API: calibrate once, then follow a
 * carrier whose offset drifts turn by turn, as a rig streaming samples
 * would. Prints the roll error of the fixed calibration, of the immediate
 * (causal) tracker rolls and of the refined (smoothed, half a turn later)
 * ones against the simulator's truth.
 * Build: cc track.c -lmagcal -lm */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "magcal.h"

static int check(magcal_status s, const char* what) {
  if (s == MAGCAL_OK) return 0;
  fprintf(stderr, "%s failed: %s: %s\n", what, magcal_status_string(s), magcal_last_error());
  return 1;
}

/* RMS of the roll error from sample `from` on, after one constant rotation
 * (the calibration fixes the roll only up to the mounting angle). */
static double rms_error(const double* roll, const double* truth, size_t from, size_t n) {
  double s = 0, c = 0, off, ss = 0, d;
  size_t i;
  for (i = from; i < n; ++i) {
    d = magcal_angle_diff_deg(roll[i], truth[i]) * 3.14159265358979323846 / 180;
    s += sin(d), c += cos(d);
  }
  off = atan2(s, c) * 180 / 3.14159265358979323846;
  for (i = from; i < n; ++i) {
    d = magcal_angle_diff_deg(magcal_angle_diff_deg(roll[i], truth[i]), off);
    ss += d * d;
  }
  return sqrt(ss / (double)(n - from));
}

int main(void) {
  magcal_sim_options so = magcal_sim_default_options();
  magcal_simulation *fit = NULL, *run = NULL;
  magcal_report* report = NULL;
  magcal_calibration* cal = NULL;
  magcal_tracker* tracker = NULL;
  magcal_tracker_options to = magcal_tracker_default_options();
  magcal_sim_set set;
  const double *xy, *az;
  const size_t* counts;
  size_t n_sets = 0, i, got = 0, k = 0;
  double *fixed = NULL, *now = NULL, *refined = NULL;
  const double heading = 30;
  int status = 1;

  /* The calibration capture: one turn at each of 8 azimuths. */
  so.seed = 7;
  if (check(magcal_simulate(&so, &fit), "magcal_simulate") ||
      check(magcal_simulation_data(fit, &xy, &counts, &az, &n_sets), "magcal_simulation_data") ||
      check(magcal_calibrate(xy, counts, az, n_sets, NULL, &report), "magcal_calibrate") ||
      check(magcal_calibration_from_report(report, &cal), "magcal_calibration_from_report"))
    goto done;

  /* In operation: 12 turns at one heading, the offset drifting 20 counts a turn. */
  so.seed = 8;
  so.azimuths_deg = &heading;
  so.n_azimuths = 1;
  so.turns_per_azimuth = 12;
  so.drift_per_turn = 20;
  if (check(magcal_simulate(&so, &run), "magcal_simulate") || check(magcal_simulation_set(run, 0, &set), "set"))
    goto done;
  fixed = malloc(set.count * sizeof *fixed);
  now = malloc(set.count * sizeof *now);
  refined = malloc(set.count * sizeof *refined);
  if (!fixed || !now || !refined) goto done;
  if (check(magcal_apply(cal, set.xy, set.count, NULL, fixed, NAN), "magcal_apply")) goto done;

  to.smooth_lag_deg = 180; /* refined rolls half a turn later; 0 keeps only the immediate ones */
  if (check(magcal_tracker_create(cal, &to, &tracker), "magcal_tracker_create")) goto done;
  /* Stream in blocks of 64 samples, taking the refined rolls as they come. */
  for (i = 0; i < set.count; i += 64) {
    const size_t n = set.count - i < 64 ? set.count - i : 64;
    if (check(magcal_tracker_push(tracker, set.xy + 2 * i, n, now + i), "magcal_tracker_push") ||
        check(magcal_tracker_smoothed(tracker, refined + got, set.count - got, &k), "magcal_tracker_smoothed"))
      goto done;
    got += k;
  }
  /* End of the log: the last half turn. */
  if (check(magcal_tracker_finish(tracker), "magcal_tracker_finish") ||
      check(magcal_tracker_smoothed(tracker, refined + got, set.count - got, &k), "magcal_tracker_smoothed"))
    goto done;
  got += k;
  if (got != set.count) {
    fprintf(stderr, "expected %zu refined rolls, got %zu\n", set.count, got);
    goto done;
  }
  /* Turns 2..12: the tracker has locked on after the first. */
  printf("roll error, turns 2-12 with drift: fixed calibration %.3f deg, tracker %.3f deg, smoothed %.3f deg\n",
         rms_error(fixed, set.true_roll_deg, set.count / 12, set.count),
         rms_error(now, set.true_roll_deg, set.count / 12, set.count),
         rms_error(refined, set.true_roll_deg, set.count / 12, set.count));
  status = 0;
done:
  magcal_tracker_free(tracker);
  free(fixed);
  free(now);
  free(refined);
  magcal_calibration_free(cal);
  magcal_report_free(report);
  magcal_simulation_free(run);
  magcal_simulation_free(fit);
  return status;
}
