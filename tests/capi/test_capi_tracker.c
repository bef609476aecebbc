/* C API test, plain C99: the run-time re-centring tracker. A calibration
 * from drift-free turns is applied to turns whose offset drifts; the
 * tracker's roll must follow the true roll better than the fixed
 * calibration's, and every error path gives its status. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"

static const double kPi = 3.14159265358979323846;

/* RMS of the roll error after removing one constant rotation. */
static double roll_rms(const double* roll, const double* truth, size_t n, size_t skip) {
  double ms = 0, mc = 0, off, ss = 0, d;
  size_t i;
  for (i = skip; i < n; ++i) {
    d = magcal_angle_diff_deg(roll[i], truth[i]) * kPi / 180;
    ms += sin(d);
    mc += cos(d);
  }
  off = atan2(ms, mc) * 180 / kPi;
  for (i = skip; i < n; ++i) {
    d = magcal_angle_diff_deg(magcal_angle_diff_deg(roll[i], truth[i]), off);
    ss += d * d;
  }
  return sqrt(ss / (double)(n - skip));
}

static magcal_calibration* calibration_without_drift(void) {
  magcal_sim_options o = magcal_sim_default_options();
  magcal_simulation* sim = NULL;
  magcal_report* r = NULL;
  magcal_calibration* cal = NULL;
  const double* xy; const size_t* counts; const double* az; size_t n_sets = 0;
  o.seed = 5;
  CHECK_STATUS(magcal_simulate(&o, &sim), MAGCAL_OK);
  CHECK_STATUS(magcal_simulation_data(sim, &xy, &counts, &az, &n_sets), MAGCAL_OK);
  CHECK_STATUS(magcal_calibrate(xy, counts, az, n_sets, NULL, &r), MAGCAL_OK);
  CHECK_STATUS(magcal_calibration_from_report(r, &cal), MAGCAL_OK);
  magcal_report_free(r);
  magcal_simulation_free(sim);
  return cal;
}

static void test_options(void) {
  magcal_tracker_options d = magcal_tracker_default_options();
  CHECK(d.max_window == 4096 && d.refit_sweep_deg == 45 && d.min_arc_deg == 200 && d.smoothing == 1);
  CHECK(d.window_deg == 270 && d.predict_drift == 1);
  CHECK(d.method == MAGCAL_TRACKER_KALMAN && d.drift_per_turn == 0.01 && d.noise == 0 && d.gate_sigma == 5);
  CHECK(d.smooth_lag_deg == 0 && d.smooth_max_samples == 4096);
}

/* The smoother: one refined roll per pushed sample, in order (NaN kept in
 * place), taken in small pieces; closer to the truth than the causal roll
 * on drifting turns. */
static void test_smoothing(magcal_calibration* cal) {
  magcal_sim_options o = magcal_sim_default_options();
  magcal_simulation* sim = NULL;
  magcal_sim_set set;
  magcal_tracker_options to = magcal_tracker_default_options();
  magcal_tracker* t = NULL;
  double *causal, *smooth, piece[7], rms_causal, rms_smooth;
  size_t i, got = 0, k = 0;
  o.seed = 11;
  o.turns_per_azimuth = 12;
  o.drift_per_turn = 20;
  o.noise = 1;
  o.axial_coupling[0] = 0;
  o.axial_coupling[1] = 0;
  CHECK_STATUS(magcal_simulate(&o, &sim), MAGCAL_OK);
  CHECK_STATUS(magcal_simulation_set(sim, 0, &set), MAGCAL_OK);
  causal = (double*)malloc(set.count * sizeof(double));
  smooth = (double*)malloc((set.count + 1) * sizeof(double));
  to.smooth_lag_deg = 180;
  CHECK_STATUS(magcal_tracker_create(cal, &to, &t), MAGCAL_OK);
  for (i = 0; i < set.count; i += 100) {
    const size_t n = set.count - i < 100 ? set.count - i : 100;
    double xy[200];
    memcpy(xy, set.xy + 2 * i, 2 * n * sizeof(double));
    if (i == 500) xy[0] = NAN;
    CHECK_STATUS(magcal_tracker_push(t, xy, n, causal + i), MAGCAL_OK);
    do {
      CHECK_STATUS(magcal_tracker_smoothed(t, piece, 7, &k), MAGCAL_OK);
      if (got + k <= set.count) memcpy(smooth + got, piece, k * sizeof(double));
      got += k;
    } while (k > 0);
  }
  CHECK(got < set.count); /* the last half turn or more waits for finish */
  CHECK(magcal_tracker_smoothed_available(t) == 0);
  CHECK_STATUS(magcal_tracker_finish(t), MAGCAL_OK);
  CHECK(magcal_tracker_smoothed_available(t) == set.count - got);
  CHECK_STATUS(magcal_tracker_smoothed(t, smooth + got, set.count + 1 - got, &k), MAGCAL_OK);
  got += k;
  CHECK(got == set.count);
  CHECK(isnan(causal[500]) && isnan(smooth[500]));
  causal[500] = smooth[500] = set.true_roll_deg[500];
  /* Against the truth after the first turn; the calibration comes from
   * other data, so the constant rotation is removed as usual. */
  rms_causal = roll_rms(causal, set.true_roll_deg, set.count, set.count / 12);
  rms_smooth = roll_rms(smooth, set.true_roll_deg, set.count, set.count / 12);
  fprintf(stderr, "roll RMS, drift 20/turn, noise 1: causal %.4f deg, smoothed (lag 180) %.4f deg\n", rms_causal,
          rms_smooth);
  CHECK(rms_smooth < 0.8 * rms_causal);

  /* Errors. */
  CHECK_STATUS(magcal_tracker_smoothed(t, NULL, 0, &k), MAGCAL_OK);
  CHECK(k == 0);
  CHECK_STATUS(magcal_tracker_smoothed(t, NULL, 3, &k), MAGCAL_INVALID_ARGUMENT);
  CHECK_ERROR_MENTIONS("out_roll_deg");
  CHECK_STATUS(magcal_tracker_smoothed(t, piece, 3, NULL), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_tracker_smoothed(NULL, piece, 3, &k), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_tracker_finish(NULL), MAGCAL_INVALID_ARGUMENT);
  CHECK(magcal_tracker_smoothed_available(NULL) == 0);
  magcal_tracker_free(t);

  to.smooth_lag_deg = 4000;
  CHECK_STATUS(magcal_tracker_create(cal, &to, &t), MAGCAL_INVALID_ARGUMENT);
  CHECK_ERROR_MENTIONS("smooth_lag_deg");
  to.smooth_lag_deg = NAN;
  CHECK_STATUS(magcal_tracker_create(cal, &to, &t), MAGCAL_INVALID_ARGUMENT);
  to.smooth_lag_deg = 90;
  to.method = MAGCAL_TRACKER_WINDOW;
  CHECK_STATUS(magcal_tracker_create(cal, &to, &t), MAGCAL_INVALID_ARGUMENT);
  CHECK_ERROR_MENTIONS("kalman");
  to.method = MAGCAL_TRACKER_KALMAN;
  to.smooth_max_samples = (size_t)1 << 21;
  CHECK_STATUS(magcal_tracker_create(cal, &to, &t), MAGCAL_INVALID_ARGUMENT);
  CHECK_ERROR_MENTIONS("smooth_max_samples");
  free(causal);
  free(smooth);
  magcal_simulation_free(sim);
}

static void test_tracking(magcal_calibration* cal) {
  magcal_sim_options o = magcal_sim_default_options();
  magcal_simulation* sim = NULL;
  magcal_sim_set set;
  magcal_tracker* t = NULL;
  double *fixed, *tracked, *batch, off[2] = {0, 0}, rms_fixed, rms_tracked;
  size_t i, half;
  const double one[2] = {1000, 2000};
  double one_roll = 0;

  /* One azimuth, many turns, a strong random-walk offset drift. */
  o.seed = 99;
  o.n_azimuths = 1;
  {
    static const double az[1] = {30};
    o.azimuths_deg = az;
  }
  o.turns_per_azimuth = 12;
  o.drift_per_turn = 40;
  CHECK_STATUS(magcal_simulate(&o, &sim), MAGCAL_OK);
  CHECK_STATUS(magcal_simulation_set(sim, 0, &set), MAGCAL_OK);
  fixed = (double*)malloc(set.count * sizeof(double));
  tracked = (double*)malloc(set.count * sizeof(double));
  batch = (double*)malloc(2 * set.count * sizeof(double));

  CHECK_STATUS(magcal_apply(cal, set.xy, set.count, NULL, fixed, NAN), MAGCAL_OK);
  CHECK_STATUS(magcal_tracker_create(cal, NULL, &t), MAGCAL_OK);
  CHECK(t != NULL);
  CHECK(magcal_tracker_refits(t) == 0);
  /* Pushed in two uneven batches: the result does not depend on batching. */
  half = set.count / 3;
  CHECK_STATUS(magcal_tracker_push(t, set.xy, half, tracked), MAGCAL_OK);
  CHECK_STATUS(magcal_tracker_push(t, set.xy + 2 * half, set.count - half, tracked + half), MAGCAL_OK);
  CHECK(magcal_tracker_refits(t) >= 12 * 8 - 16);
  CHECK(strcmp(magcal_tracker_state(t), "recentring") == 0); /* white noise about a drifting centre */
  CHECK_STATUS(magcal_tracker_offset(t, off), MAGCAL_OK);
  CHECK(isfinite(off[0]) && isfinite(off[1]) && (off[0] != 0 || off[1] != 0));
  for (i = 0; i < set.count; ++i) CHECK(tracked[i] > -180.0000001 && tracked[i] <= 180);
  /* Skip the first turn: the tracker has not re-centred yet. */
  rms_fixed = roll_rms(fixed, set.true_roll_deg, set.count, set.count / 12);
  rms_tracked = roll_rms(tracked, set.true_roll_deg, set.count, set.count / 12);
  fprintf(stderr, "roll RMS: fixed calibration %.3f deg, tracker %.3f deg\n", rms_fixed, rms_tracked);
  CHECK(rms_tracked < rms_fixed);

  /* The window method also tracks, less closely than the default filter. */
  {
    magcal_tracker_options w = magcal_tracker_default_options();
    magcal_tracker* tw = NULL;
    double rms_window;
    w.method = MAGCAL_TRACKER_WINDOW;
    CHECK_STATUS(magcal_tracker_create(cal, &w, &tw), MAGCAL_OK);
    CHECK_STATUS(magcal_tracker_push(tw, set.xy, set.count, batch), MAGCAL_OK);
    rms_window = roll_rms(batch, set.true_roll_deg, set.count, set.count / 12);
    fprintf(stderr, "roll RMS: window tracker %.3f deg\n", rms_window);
    CHECK(rms_window < rms_fixed);
    CHECK(rms_tracked < rms_window);
    CHECK(magcal_tracker_refits(tw) >= 12 * 8 - 16);
    magcal_tracker_free(tw);
  }

  /* reset() forgets: the same input gives the same output again, and the
   * output may alias the input. */
  CHECK_STATUS(magcal_tracker_reset(t), MAGCAL_OK);
  CHECK(magcal_tracker_refits(t) == 0);
  CHECK(strcmp(magcal_tracker_state(t), "not_observable") == 0);
  CHECK_STATUS(magcal_tracker_offset(t, off), MAGCAL_OK);
  CHECK(off[0] == 0 && off[1] == 0);
  for (i = 0; i < 2 * set.count; ++i) batch[i] = set.xy[i];
  CHECK_STATUS(magcal_tracker_push(t, batch, set.count, batch), MAGCAL_OK);
  for (i = 0; i < set.count; ++i) CHECK(batch[i] == tracked[i]);

  /* A non-finite sample gives NaN and does not disturb the window. */
  {
    const double bad[2] = {NAN, 1};
    double r = 0;
    CHECK_STATUS(magcal_tracker_push(t, bad, 1, &r), MAGCAL_OK);
    CHECK(isnan(r));
  }

  /* Errors. */
  CHECK_STATUS(magcal_tracker_push(NULL, one, 1, &one_roll), MAGCAL_INVALID_ARGUMENT);
  CHECK_ERROR_MENTIONS("magcal_tracker_push");
  CHECK_STATUS(magcal_tracker_push(t, NULL, 1, &one_roll), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_tracker_push(t, one, 0, &one_roll), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_tracker_push(t, one, 1, NULL), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_tracker_offset(NULL, off), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_tracker_offset(t, NULL), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_tracker_reset(NULL), MAGCAL_INVALID_ARGUMENT);
  CHECK(magcal_tracker_refits(NULL) == 0);
  CHECK(magcal_tracker_state(NULL) == NULL);
  CHECK_STATUS(magcal_tracker_push(t, one, 1, &one_roll), MAGCAL_OK); /* still usable */
  CHECK(strcmp(magcal_last_error(), "") == 0);

  magcal_tracker_free(t);
  magcal_tracker_free(NULL);
  free(fixed);
  free(tracked);
  free(batch);
  magcal_simulation_free(sim);
}

static void test_create_errors(magcal_calibration* cal) {
  magcal_tracker* t = (magcal_tracker*)&t;
  magcal_tracker_options o = magcal_tracker_default_options();
  CHECK_STATUS(magcal_tracker_create(NULL, NULL, &t), MAGCAL_INVALID_ARGUMENT);
  CHECK(t == NULL);
  CHECK_ERROR_MENTIONS("calibration");
  CHECK_STATUS(magcal_tracker_create(cal, NULL, NULL), MAGCAL_INVALID_ARGUMENT);
  o.max_window = (size_t)1 << 30;
  CHECK_STATUS(magcal_tracker_create(cal, &o, &t), MAGCAL_INVALID_ARGUMENT);
  CHECK_ERROR_MENTIONS("max_window");
  o = magcal_tracker_default_options();
  o.method = 9;
  CHECK_STATUS(magcal_tracker_create(cal, &o, &t), MAGCAL_INVALID_ARGUMENT);
  CHECK_ERROR_MENTIONS("method");
  /* Every other range is the core's (magcal::validate): each value out of
   * range is refused and named, as in every layer; none is replaced. */
  {
    const char* names[] = {"max_window", "refit_sweep_deg", "smoothing", "drift_per_turn", "gate_sigma", "noise",
                           "window_deg", "min_arc_deg"};
    for (int i = 0; i < 8; ++i) {
      o = magcal_tracker_default_options();
      if (i == 0) o.max_window = 4;
      if (i == 1) o.refit_sweep_deg = -1;
      if (i == 2) o.smoothing = 7;
      if (i == 3) o.drift_per_turn = -3;
      if (i == 4) o.gate_sigma = 0;
      if (i == 5) o.noise = -1;
      if (i == 6) o.window_deg = 10;
      if (i == 7) o.min_arc_deg = 300; /* past window_deg (270) */
      CHECK_STATUS(magcal_tracker_create(cal, &o, &t), MAGCAL_INVALID_ARGUMENT);
      CHECK_ERROR_MENTIONS(names[i]);
    }
  }
}

int main(void) {
  magcal_calibration* cal = calibration_without_drift();
  test_options();
  test_tracking(cal);
  test_create_errors(cal);
  test_smoothing(cal);
  magcal_calibration_free(cal);
  return TEST_SUMMARY("test_capi_tracker");
}
