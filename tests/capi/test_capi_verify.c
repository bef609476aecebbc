/* magcal_verify over the C ABI against the native CLI: the rig capture
 * tests/data/verify-rig.csv (magcal simulate --seed 41 with an encoder
 * column that reads the true roll of t - 0.02 s; scripts/make-verify-rig.py)
 * gives the same JSON bytes as `magcal verify --json`, the fields by name
 * hold the CLI's numbers, the lag is found within 10%, no correction is
 * fitted (no deviation that is a function of the roll: order 0, with the
 * reason), and bad input is named. The deviation correction is fitted on
 * tests/data/verify-rig-distorted.csv (the same with the field bent by roll
 * and heading, --distortion 1 --pauses 2).
 * Usage: test_capi_verify RIG.csv CAL.json MAGCAL_CLI DISTORTED.csv DISTORTED_CAL.json */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "magcal.h"

static char* slurp(FILE* f, size_t* len) {
  size_t cap = 1 << 16, n = 0;
  char* s = malloc(cap);
  size_t got;
  while (s && (got = fread(s + n, 1, cap - n - 1, f)) > 0) {
    n += got;
    if (cap - n < 2) s = realloc(s, cap *= 2);
  }
  if (s) s[n] = '\0';
  *len = n;
  return s;
}

/* The number after the first occurrence of `key` at or after `from` in the JSON text. */
static double json_number(const char* text, const char* from_key, const char* key) {
  const char* p = strstr(text, from_key);
  p = p ? strstr(p, key) : NULL;
  return p ? strtod(p + strlen(key), NULL) : NAN;
}

/* A capture azimuth_deg,x,y,t_s,encoder: its sample count. */
static size_t read_rig(const char* path, double* xy, double* az, double* ref, double* t) {
  FILE* f = fopen(path, "r");
  CHECK(f != NULL);
  if (!f) return 0;
  size_t n = 0;
  char line[256];
  CHECK(fgets(line, sizeof line, f) != NULL); /* header */
  while (n < 4000 && fgets(line, sizeof line, f))
    if (sscanf(line, "%lf,%lf,%lf,%lf,%lf", &az[n], &xy[2 * n], &xy[2 * n + 1], &t[n], &ref[n]) == 5) ++n;
  fclose(f);
  return n;
}

static magcal_calibration* read_calibration(const char* path, char** text) {
  size_t len = 0;
  FILE* f = fopen(path, "r");
  CHECK(f != NULL);
  if (!f) return NULL;
  *text = slurp(f, &len);
  fclose(f);
  magcal_calibration* cal = NULL;
  CHECK(magcal_calibration_from_json(*text, len, &cal) == MAGCAL_OK);
  return cal;
}

int main(int argc, char** argv) {
  if (argc < 6) {
    fprintf(stderr, "usage: test_capi_verify RIG.csv CAL.json MAGCAL_CLI DISTORTED.csv DISTORTED_CAL.json\n");
    return 2;
  }
  static double xy[2 * 4000], az[4000], ref[4000], t[4000];
  const size_t n = read_rig(argv[1], xy, az, ref, t);
  CHECK(n == 2880);
  size_t len = 0;
  char* cal_text = NULL;
  magcal_calibration* cal = read_calibration(argv[2], &cal_text);
  CHECK(cal != NULL);

  magcal_verification* v = NULL;
  CHECK(magcal_verify(cal, xy, n, az, ref, t, NULL, NULL, 0, &v) == MAGCAL_OK);
  size_t needed = 0;
  CHECK(magcal_verification_report(v, 1, argv[1], "encoder", NULL, 0, &needed) == MAGCAL_OK);
  char* json = malloc(needed + 1);
  CHECK(magcal_verification_report(v, 1, argv[1], "encoder", json, needed + 1, &needed) == MAGCAL_OK);

  /* The CLI on the same files. */
  char cmd[4096];
  snprintf(cmd, sizeof cmd, "'%s' verify --calibration '%s' '%s' --reference encoder --json", argv[3], argv[2], argv[1]);
  FILE* p = popen(cmd, "r");
  CHECK(p != NULL);
  char* cli = slurp(p, &len);
  CHECK(pclose(p) == 0);
  CHECK(strcmp(json, cli) == 0);

  /* Fields by name hold the CLI's numbers. */
  double x = 0;
  CHECK(magcal_verification_field(v, "samples", MAGCAL_WHOLE, &x) == MAGCAL_OK && x == 2880);
  CHECK(magcal_verification_field(v, "overall.rms_deg", MAGCAL_WHOLE, &x) == MAGCAL_OK);
  CHECK(fabs(x - json_number(cli, "\"overall\"", "\"rmsDeg\": ")) <= 1e-12 * x);
  CHECK(magcal_verification_field(v, "lag.lag", MAGCAL_WHOLE, &x) == MAGCAL_OK);
  CHECK(fabs(x - json_number(cli, "\"reason\"", "\"lag\": ")) <= 1e-12 * fabs(x));
  printf("lag %.6g s (true 0.02)\n", x);
  CHECK(fabs(x - 0.02) < 0.002);
  double se = 0;
  CHECK(magcal_verification_field(v, "lag.standard_error", MAGCAL_WHOLE, &se) == MAGCAL_OK && se > 0 && se < 0.001);
  CHECK(magcal_verification_field(v, "lag.determined", MAGCAL_WHOLE, &x) == MAGCAL_OK && x == 1);
  double removed = 0, without = 0;
  CHECK(magcal_verification_field(v, "lag.removed.rms_deg", MAGCAL_WHOLE, &removed) == MAGCAL_OK);
  CHECK(magcal_verification_field(v, "overall.rms_deg", MAGCAL_WHOLE, &without) == MAGCAL_OK);
  CHECK(removed < 0.5 * without);
  CHECK(magcal_verification_field(v, "azimuths", MAGCAL_WHOLE, &x) == MAGCAL_OK && x == 8);
  CHECK(magcal_verification_field(v, "azimuths.azimuth_deg", 7, &x) == MAGCAL_OK && x == 315);
  CHECK(magcal_verification_field(v, "card.count", 11, &x) == MAGCAL_OK && x > 0);
  CHECK(magcal_verification_field(v, "card.count", 12, &x) == MAGCAL_INVALID_ARGUMENT);
  CHECK(strstr(magcal_last_error(), "entry 12 is out of range ('card' has 12 entries)") != NULL);
  CHECK(magcal_verification_field(v, "overall", MAGCAL_WHOLE, &x) == MAGCAL_INVALID_ARGUMENT);
  /* An index a field would ignore is refused, and so is MAGCAL_WHOLE for a
   * list's member; each message names the way to ask (magcal_report_field's rule). */
  x = -1;
  CHECK(magcal_verification_field(v, "samples", 0, &x) == MAGCAL_INVALID_ARGUMENT && x == -1);
  CHECK(strstr(magcal_last_error(), "verification field 'samples' has one value: pass MAGCAL_WHOLE as entry, not 0") != NULL);
  CHECK(magcal_verification_field(v, "azimuths", 3, &x) == MAGCAL_INVALID_ARGUMENT);
  CHECK(strstr(magcal_last_error(), "'azimuths' has one value: pass MAGCAL_WHOLE as entry, not 3") != NULL);
  CHECK(magcal_verification_field(v, "lag.removed.rms_deg", 7, &x) == MAGCAL_INVALID_ARGUMENT);
  CHECK(magcal_verification_field(v, "azimuths.azimuth_deg", MAGCAL_WHOLE, &x) == MAGCAL_INVALID_ARGUMENT);
  CHECK(strstr(magcal_last_error(), "verification field 'azimuths.azimuth_deg' is one per entry of 'azimuths': pass "
                                    "the entry's index (0 .. 8 - 1), not MAGCAL_WHOLE") != NULL);
  CHECK(magcal_verification_field(v, "azimuths.azimuth_deg", 8, &x) == MAGCAL_INVALID_ARGUMENT);
  CHECK(strstr(magcal_last_error(), "entry 8 is out of range ('azimuths' has 8 entries)") != NULL);
  CHECK(x == -1);
  CHECK(magcal_verification_field(v, "zero", MAGCAL_WHOLE, &x) == MAGCAL_INVALID_ARGUMENT);
  char text[64];
  CHECK(magcal_verification_field_text(v, "zero", text, sizeof text, &needed) == MAGCAL_OK && strcmp(text, "overall") == 0);
  CHECK(magcal_verification_field_text(v, "lag.reason", text, sizeof text, &needed) == MAGCAL_OK && text[0] == '\0');
  const double *roll = NULL, *err = NULL;
  CHECK(magcal_verification_samples(v, &roll, &err, &needed) == MAGCAL_OK && needed == n && isfinite(roll[0]));
  magcal_verification_free(v);

  /* Options by name; without time stamps the lag is not determined, and says why. */
  const char* names[] = {"zero", "bins"};
  const double values[] = {1, 36};
  CHECK(magcal_verify(cal, xy, n, az, ref, NULL, names, values, 2, &v) == MAGCAL_OK);
  CHECK(magcal_verification_field(v, "card", MAGCAL_WHOLE, &x) == MAGCAL_OK && x == 36);
  CHECK(magcal_verification_field(v, "lag.lag", MAGCAL_WHOLE, &x) == MAGCAL_OK && isnan(x));
  CHECK(magcal_verification_field_text(v, "lag.reason", text, sizeof text, &needed) == MAGCAL_OK &&
        strcmp(text, "no time column") == 0);
  CHECK(magcal_verification_field_text(v, "zero", text, sizeof text, &needed) == MAGCAL_OK && strcmp(text, "azimuth") == 0);
  magcal_verification_free(v);

  /* No deviation that is a function of the roll (the lag removed, the
   * noise is what is left): no harmonic order predicts the held-out
   * azimuths better than none, so no correction, and the reason. */
  const char* corr[] = {"fit_correction"};
  const double one[] = {1};
  CHECK(magcal_verify(cal, xy, n, az, ref, t, corr, one, 1, &v) == MAGCAL_OK);
  CHECK(magcal_verification_field(v, "correction.fitted", MAGCAL_WHOLE, &x) == MAGCAL_OK && x == 0);
  CHECK(magcal_verification_field(v, "correction.order", MAGCAL_WHOLE, &x) == MAGCAL_OK && x == 0);
  CHECK(magcal_verification_field(v, "correction.held_out.order", 0, &x) == MAGCAL_OK && x == 0);
  char reason[256];
  CHECK(magcal_verification_field_text(v, "correction.reason", reason, sizeof reason, &needed) == MAGCAL_OK);
  CHECK(strstr(reason, "no harmonic order predicts held-out samples better than none") != NULL);
  printf("no distortion: %s\n", reason);
  magcal_calibration* none = NULL;
  CHECK(magcal_calibration_corrected(cal, v, &none) == MAGCAL_INVALID_ARGUMENT && none == NULL);
  magcal_verification_free(v);

  /* The deviation correction by option on the distorted capture: its order
   * and card by name, the CLI's JSON bytes. */
  static double dxy[2 * 4000], daz[4000], dref[4000], dt[4000];
  const size_t dn = read_rig(argv[4], dxy, daz, dref, dt);
  CHECK(dn == 2880);
  char* dcal_text = NULL;
  magcal_calibration* dcal = read_calibration(argv[5], &dcal_text);
  CHECK(dcal != NULL);
  CHECK(magcal_verify(dcal, dxy, dn, daz, dref, dt, corr, one, 1, &v) == MAGCAL_OK);
  CHECK(magcal_verification_field(v, "correction.fitted", MAGCAL_WHOLE, &x) == MAGCAL_OK && x == 1);
  CHECK(magcal_verification_field(v, "correction.order", MAGCAL_WHOLE, &x) == MAGCAL_OK && x >= 2 && x <= 8);
  CHECK(magcal_verification_field(v, "correction.card", MAGCAL_WHOLE, &x) == MAGCAL_OK && x == 12);
  CHECK(magcal_verification_field(v, "correction.card.rms_deg", 11, &x) == MAGCAL_OK && x > 0);
  CHECK(magcal_verification_field(v, "correction.terms.sin_deg", 0, &x) == MAGCAL_OK && isfinite(x));
  CHECK(magcal_verification_report(v, 1, argv[4], "encoder", NULL, 0, &needed) == MAGCAL_OK);
  char* cjson = malloc(needed + 1);
  CHECK(magcal_verification_report(v, 1, argv[4], "encoder", cjson, needed + 1, &needed) == MAGCAL_OK);
  snprintf(cmd, sizeof cmd, "'%s' verify --calibration '%s' '%s' --reference encoder --fit-correction --json", argv[3], argv[5], argv[4]);
  p = popen(cmd, "r");
  CHECK(p != NULL);
  char* ccli = slurp(p, &len);
  CHECK(pclose(p) == 0);
  CHECK(strcmp(cjson, ccli) == 0);
  free(cjson);
  free(ccli);

  /* The correction stored: a calibration of schema version 2 that applies it,
   * read back term for term, the bytes the CLI's --out writes. */
  magcal_calibration* corrected = NULL;
  CHECK(magcal_calibration_corrected(dcal, v, &corrected) == MAGCAL_OK && corrected != NULL);
  int order = -1;
  double c0 = NAN, sn[MAGCAL_MAX_ROLL_CORRECTION_ORDER], cs[MAGCAL_MAX_ROLL_CORRECTION_ORDER];
  CHECK(magcal_calibration_correction(corrected, &order, &c0, sn, cs) == MAGCAL_OK);
  CHECK(magcal_verification_field(v, "correction.order", MAGCAL_WHOLE, &x) == MAGCAL_OK && order == (int)x);
  CHECK(magcal_verification_field(v, "correction.terms.sin_deg", 0, &x) == MAGCAL_OK && sn[0] == x);
  CHECK(magcal_calibration_json(corrected, NULL, 0, &needed) == MAGCAL_OK);
  char* v2 = malloc(needed);
  CHECK(magcal_calibration_json(corrected, v2, needed, &needed) == MAGCAL_OK);
  CHECK(strstr(v2, "\"version\": 2") != NULL && strstr(v2, "\"correction\": {") != NULL);
  snprintf(cmd, sizeof cmd, "'%s' verify --calibration '%s' '%s' --reference encoder --fit-correction --out /dev/fd/3 3>&1 >/dev/null",
           argv[3], argv[5], argv[4]);
  p = popen(cmd, "r");
  CHECK(p != NULL);
  char* cli_v2 = slurp(p, &len);
  CHECK(pclose(p) == 0);
  CHECK(strcmp(v2, cli_v2) == 0);
  free(cli_v2);
  magcal_calibration* back = NULL;
  CHECK(magcal_calibration_from_json(v2, strlen(v2), &back) == MAGCAL_OK);
  double roll_a[8], roll_b[8], roll_plain[8];
  CHECK(magcal_apply(corrected, dxy, 8, NULL, roll_a, NAN) == MAGCAL_OK);
  CHECK(magcal_apply(back, dxy, 8, NULL, roll_b, NAN) == MAGCAL_OK);
  CHECK(magcal_apply(dcal, dxy, 8, NULL, roll_plain, NAN) == MAGCAL_OK);
  for (int i = 0; i < 8; ++i) CHECK(roll_a[i] == roll_b[i] && roll_a[i] != roll_plain[i]);
  free(v2);
  /* A second correction on top of the first is refused; a folding one too. */
  magcal_calibration* twice = NULL;
  CHECK(magcal_calibration_corrected(corrected, v, &twice) == MAGCAL_INVALID_ARGUMENT && twice == NULL);
  CHECK(strstr(magcal_last_error(), "already has a roll correction") != NULL);
  const double steep[2] = {0, 20}, flat[2] = {0, 0};
  CHECK(magcal_calibration_set_correction(back, 2, 0, steep, flat) == MAGCAL_INVALID_ARGUMENT);
  CHECK(strstr(magcal_last_error(), "would not turn once per turn") != NULL);
  CHECK(magcal_calibration_set_correction(back, 0, 0, NULL, NULL) == MAGCAL_OK);
  CHECK(magcal_calibration_correction(back, &order, NULL, NULL, NULL) == MAGCAL_OK && order == 0);
  magcal_calibration_free(back);
  magcal_calibration_free(corrected);
  magcal_verification_free(v);
  magcal_calibration_free(dcal);
  free(dcal_text);

  /* Non-finite references are counted, bad options and input named. */
  ref[3] = NAN;
  ref[4] = INFINITY;
  CHECK(magcal_verify(cal, xy, n, az, ref, t, NULL, NULL, 0, &v) == MAGCAL_OK);
  CHECK(magcal_verification_field(v, "reference_not_finite", MAGCAL_WHOLE, &x) == MAGCAL_OK && x == 2);
  CHECK(magcal_verification_field(v, "skipped", MAGCAL_WHOLE, &x) == MAGCAL_OK && x == 2);
  magcal_verification_free(v);
  const char* bad[] = {"bins"};
  const double zero_bins[] = {0};
  CHECK(magcal_verify(cal, xy, n, az, ref, t, bad, zero_bins, 1, &v) == MAGCAL_INVALID_ARGUMENT && v == NULL);
  CHECK(strstr(magcal_last_error(), "option bins") != NULL);
  const char* unknown[] = {"lag"};
  CHECK(magcal_verify(cal, xy, n, az, ref, t, unknown, zero_bins, 1, &v) == MAGCAL_INVALID_ARGUMENT);
  CHECK(strstr(magcal_last_error(), "no verify option named 'lag'") != NULL);
  CHECK(magcal_verify(cal, xy, n, az, NULL, t, NULL, NULL, 0, &v) == MAGCAL_INVALID_ARGUMENT);
  CHECK(magcal_verify(NULL, xy, n, az, ref, t, NULL, NULL, 0, &v) == MAGCAL_INVALID_ARGUMENT);
  for (size_t i = 0; i < n; ++i) ref[i] = NAN;
  CHECK(magcal_verify(cal, xy, n, az, ref, t, NULL, NULL, 0, &v) == MAGCAL_TOO_FEW_SAMPLES);

  magcal_calibration_free(cal);
  free(cal_text);
  free(json);
  free(cli);
  printf("test_capi_verify: %d checks, %d failed\n", g_checks, g_failures);
  return g_failures ? 1 : 0;
}
