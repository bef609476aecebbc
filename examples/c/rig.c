/*
 * A rig session with a reference angle through the C API: read the capture
 * (azimuth_deg,x,y,t_s,encoder, as tests/data/verify-rig-distorted.csv: a
 * field bent by roll and heading, an encoder 20 ms late), verify the
 * calibration against the encoder with a fitted deviation correction, print
 * the report (the deviation card before and after the correction: the
 * bytes `magcal verify --fit-correction` prints) and save the corrected
 * calibration (JSON schema v2).
 *
 *   example_c_rig CALIBRATION.json SESSION.csv OUT.json
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "magcal.h"

#define MAX_SAMPLES 200000

static int die(const char *what) {
  fprintf(stderr, "example_c_rig: %s: %s\n", what, magcal_last_error());
  return 1;
}

/* The whole file into a heap buffer (NUL-terminated); NULL on failure. */
static char *slurp(const char *path, size_t *len) {
  FILE *f = fopen(path, "rb");
  char *buf;
  long n;
  if (!f) return NULL;
  fseek(f, 0, SEEK_END);
  n = ftell(f);
  fseek(f, 0, SEEK_SET);
  buf = n >= 0 ? malloc((size_t)n + 1) : NULL;
  if (buf && fread(buf, 1, (size_t)n, f) != (size_t)n) {
    free(buf);
    buf = NULL;
  }
  fclose(f);
  if (buf) buf[n] = '\0';
  *len = (size_t)n;
  return buf;
}

/* The session's columns, after its header line; the number of samples, or -1. */
static long read_session(const char *path, double *xy, double *az, double *t, double *ref) {
  FILE *f = fopen(path, "r");
  char line[256];
  long n = 0;
  if (!f) return -1;
  if (!fgets(line, sizeof line, f)) n = -1; /* the header */
  while (n >= 0 && n < MAX_SAMPLES && fgets(line, sizeof line, f))
    if (sscanf(line, "%lf,%lf,%lf,%lf,%lf", &az[n], &xy[2 * n], &xy[2 * n + 1], &t[n], &ref[n]) == 5) n++;
  fclose(f);
  return n;
}

/* Writes the report, asking for its size first. */
static int print_report(const magcal_verification *v, const char *input) {
  size_t needed = 0;
  char *text;
  if (magcal_verification_report(v, 0, input, "encoder", NULL, 0, &needed) != MAGCAL_OK) return die("report");
  text = malloc(needed);
  if (!text || magcal_verification_report(v, 0, input, "encoder", text, needed, NULL) != MAGCAL_OK) return die("report");
  fputs(text, stdout);
  free(text);
  return 0;
}

static int save_json(const magcal_calibration *c, const char *path) {
  size_t needed = 0;
  char *text;
  FILE *f;
  if (magcal_calibration_json(c, NULL, 0, &needed) != MAGCAL_OK) return die("calibration JSON");
  text = malloc(needed);
  if (!text || magcal_calibration_json(c, text, needed, NULL) != MAGCAL_OK) return die("calibration JSON");
  f = fopen(path, "w");
  if (!f || fputs(text, f) < 0 || fclose(f) != 0) {
    fprintf(stderr, "example_c_rig: %s: cannot write\n", path);
    free(text);
    return 1;
  }
  free(text);
  return 0;
}

int main(int argc, char **argv) {
  static double xy[2 * MAX_SAMPLES], az[MAX_SAMPLES], t[MAX_SAMPLES], ref[MAX_SAMPLES];
  const char *names[] = {"fit_correction"};
  const double values[] = {1};
  magcal_calibration *cal = NULL, *corrected = NULL;
  magcal_verification *v = NULL;
  size_t len = 0;
  char *json;
  long n;
  int rc;
  if (argc != 4) {
    fprintf(stderr, "usage: example_c_rig CALIBRATION.json SESSION.csv OUT.json\n");
    return 2;
  }
  json = slurp(argv[1], &len);
  if (!json) return fprintf(stderr, "example_c_rig: %s: cannot read\n", argv[1]), 1;
  if (magcal_calibration_from_json(json, len, &cal) != MAGCAL_OK) return free(json), die(argv[1]);
  free(json);
  n = read_session(argv[2], xy, az, t, ref);
  if (n <= 0) return fprintf(stderr, "example_c_rig: %s: no samples\n", argv[2]), 1;
  if (magcal_verify(cal, xy, (size_t)n, az, ref, t, names, values, 1, &v) != MAGCAL_OK) return die("verify");
  rc = print_report(v, argv[2]);
  if (!rc && magcal_calibration_corrected(cal, v, &corrected) != MAGCAL_OK) rc = die("corrected calibration");
  if (!rc) rc = save_json(corrected, argv[3]);
  magcal_calibration_free(corrected);
  magcal_verification_free(v);
  magcal_calibration_free(cal);
  return rc;
}
