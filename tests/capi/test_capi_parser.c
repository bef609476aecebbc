/* C API test, plain C99: the stream parser (fed whole, split at every byte,
 * byte by byte), the ellipse fit and the simulator's argument checks. */
#include <math.h>
#include <stdlib.h>

#include "check.h"

static const char kText[] =
    "\xEF\xBB\xBF# capture\r\n"
    "azimuth_deg,x,y\r\n"
    "0,1.5,-2\r\n"
    "0,3,4e2\n"
    "\n"
    "45,garbage,1\n"
    "45,-7.25,8\r\n"
    "90,1,2"; /* no final newline: finish() must flush it */

typedef struct parsed {
  magcal_sample s[16];
  size_t n;
  uint64_t rejected;
  uint64_t reject_line;
} parsed;

/* Feeds kText in pieces of `step` bytes, or split once at `split` when step is 0. */
static parsed parse(size_t split, size_t step) {
  parsed r;
  magcal_parser* p = NULL;
  size_t len = sizeof kText - 1, pos = 0, got = 0;
  memset(&r, 0, sizeof r);
  CHECK_STATUS(magcal_parser_create(NULL, &p), MAGCAL_OK);
  if (step == 0) {
    CHECK_STATUS(magcal_parser_feed(p, kText, split), MAGCAL_OK);
    CHECK_STATUS(magcal_parser_feed(p, kText + split, len - split), MAGCAL_OK);
  } else {
    for (pos = 0; pos < len; pos += step)
      CHECK_STATUS(magcal_parser_feed(p, kText + pos, pos + step <= len ? step : len - pos), MAGCAL_OK);
  }
  CHECK_STATUS(magcal_parser_finish(p), MAGCAL_OK);
  /* drain in two takes to exercise the queue */
  CHECK_STATUS(magcal_parser_take_samples(p, r.s, 2, &got), MAGCAL_OK);
  r.n = got;
  CHECK_STATUS(magcal_parser_take_samples(p, r.s + r.n, 16 - r.n, &got), MAGCAL_OK);
  r.n += got;
  CHECK(magcal_parser_pending(p) == 0);
  r.rejected = magcal_parser_rejected_count(p);
  if (magcal_parser_rejected_kept(p) > 0)
    CHECK_STATUS(magcal_parser_rejected(p, 0, &r.reject_line, NULL, NULL), MAGCAL_OK);
  magcal_parser_free(p);
  return r;
}

static int same(const parsed* a, const parsed* b) {
  size_t i;
  if (a->n != b->n || a->rejected != b->rejected || a->reject_line != b->reject_line) return 0;
  for (i = 0; i < a->n; ++i)
    if (a->s[i].x != b->s[i].x || a->s[i].y != b->s[i].y || a->s[i].azimuth_deg != b->s[i].azimuth_deg ||
        a->s[i].line != b->s[i].line)
      return 0;
  return 1;
}

static void test_parser_splits(void) {
  parsed whole = parse(sizeof kText - 1, 0), piece;
  size_t k, bad_splits = 0;
  CHECK(whole.n == 4);
  CHECK(whole.rejected == 1 && whole.reject_line == 6);
  if (whole.n == 4) {
    CHECK(whole.s[0].x == 1.5 && whole.s[0].y == -2 && whole.s[0].azimuth_deg == 0 && whole.s[0].line == 3);
    CHECK(whole.s[1].y == 400 && whole.s[1].line == 4);
    CHECK(whole.s[2].x == -7.25 && whole.s[2].azimuth_deg == 45 && whole.s[2].line == 7);
    CHECK(whole.s[3].azimuth_deg == 90 && whole.s[3].line == 8);
  }
  for (k = 0; k <= sizeof kText - 1; ++k) {
    piece = parse(k, 0);
    if (!same(&whole, &piece)) {
      fprintf(stderr, "split at byte %lu differs\n", (unsigned long)k);
      ++bad_splits;
    }
  }
  CHECK(bad_splits == 0);
  piece = parse(0, 1);
  CHECK(same(&whole, &piece));
  piece = parse(0, 3);
  CHECK(same(&whole, &piece));
}

static void test_parser_options_and_errors(void) {
  magcal_parser_options o = magcal_parser_default_options();
  magcal_parser* p = NULL;
  magcal_sample s[4];
  size_t n = 0;
  uint64_t line = 0;
  magcal_status why = MAGCAL_OK;
  const char* msg = NULL;
  char longline[200];
  const char by_name[] = "t;mx;my\n0.5;10;20\n";
  const char by_index[] = "9 8 7 6\n";

  CHECK_STATUS(magcal_parser_create(&o, NULL), MAGCAL_INVALID_ARGUMENT);
  o.max_line_length = 3;
  CHECK_STATUS(magcal_parser_create(&o, &p), MAGCAL_INVALID_ARGUMENT);
  CHECK_ERROR_MENTIONS("max_line_length");
  CHECK(p == NULL);
  o = magcal_parser_default_options();
  o.delimiter = '7';
  CHECK_STATUS(magcal_parser_create(&o, &p), MAGCAL_INVALID_ARGUMENT);

  /* columns by name */
  o = magcal_parser_default_options();
  o.x_name = "my"; o.y_name = "mx"; o.time_name = "t";
  CHECK_STATUS(magcal_parser_create(&o, &p), MAGCAL_OK);
  CHECK_STATUS(magcal_parser_feed(p, by_name, sizeof by_name - 1), MAGCAL_OK);
  CHECK_STATUS(magcal_parser_take_samples(p, s, 4, &n), MAGCAL_OK);
  CHECK(n == 1 && s[0].x == 20 && s[0].y == 10 && s[0].t == 0.5 && isnan(s[0].azimuth_deg));
  CHECK(magcal_parser_has_azimuth(p) == 0);
  magcal_parser_free(p);

  /* columns by index */
  o = magcal_parser_default_options();
  o.x_index = 3; o.y_index = 1; o.azimuth_index = 0;
  CHECK_STATUS(magcal_parser_create(&o, &p), MAGCAL_OK);
  CHECK_STATUS(magcal_parser_feed(p, by_index, sizeof by_index - 1), MAGCAL_OK);
  CHECK_STATUS(magcal_parser_take_samples(p, s, 4, &n), MAGCAL_OK);
  CHECK(n == 1 && s[0].x == 6 && s[0].y == 8 && s[0].azimuth_deg == 9);
  CHECK(magcal_parser_has_azimuth(p) == 1);

  /* a line past the limit is rejected with its number; the parser goes on */
  CHECK_STATUS(magcal_parser_reset(p), MAGCAL_OK);
  magcal_parser_free(p);
  o = magcal_parser_default_options();
  o.max_line_length = 64;
  CHECK_STATUS(magcal_parser_create(&o, &p), MAGCAL_OK);
  memset(longline, '1', sizeof longline);
  longline[sizeof longline - 1] = '\n';
  CHECK_STATUS(magcal_parser_feed(p, "1,2\n", 4), MAGCAL_OK);
  CHECK_STATUS(magcal_parser_feed(p, longline, sizeof longline), MAGCAL_OK);
  CHECK_STATUS(magcal_parser_feed(p, "3,4\n", 4), MAGCAL_OK);
  CHECK_STATUS(magcal_parser_feed(p, NULL, 0), MAGCAL_OK);
  CHECK_STATUS(magcal_parser_feed(p, NULL, 5), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_parser_finish(p), MAGCAL_OK);
  CHECK(magcal_parser_rejected_count(p) == 1);
  CHECK_STATUS(magcal_parser_rejected(p, 0, &line, &why, &msg), MAGCAL_OK);
  CHECK(line == 2 && why == MAGCAL_LINE_TOO_LONG && msg != NULL);
  CHECK_STATUS(magcal_parser_rejected(p, 1, &line, &why, &msg), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_parser_take_samples(p, s, 4, &n), MAGCAL_OK);
  CHECK(n == 2 && s[1].x == 3 && s[1].line == 3);
  CHECK_STATUS(magcal_parser_take_samples(p, s, 0, &n), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_parser_take_samples(NULL, s, 4, &n), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_parser_feed(NULL, "1", 1), MAGCAL_INVALID_ARGUMENT);
  CHECK(magcal_parser_lines(NULL) == 0 && magcal_parser_pending(NULL) == 0);
  magcal_parser_free(p);
}

static void test_fit_ellipse(void) {
  double xy[2 * 64];
  magcal_ellipse e;
  int i, m;
  for (i = 0; i < 64; ++i) {
    double t = 2 * 3.14159265358979 * i / 64;
    xy[2 * i] = 100 + 30 * cos(t);
    xy[2 * i + 1] = -50 + 10 * sin(t);
  }
  for (m = MAGCAL_FIT_LSQ; m <= MAGCAL_FIT_LSQ_ORIGIN; ++m) {
    CHECK_STATUS(magcal_fit_ellipse(xy, 64, m, &e), MAGCAL_OK);
    CHECK(fabs(e.centre[0] - 100) < 1e-6 && fabs(e.centre[1] + 50) < 1e-6);
    CHECK(fabs(e.semi_major - 30) < 1e-6 && fabs(e.semi_minor - 10) < 1e-6);
    CHECK(e.used == 64 && fabs(e.Q[1] - e.Q[2]) < 1e-12);
  }
  CHECK_STATUS(magcal_fit_ellipse(xy, 4, MAGCAL_FIT_LSQ, &e), MAGCAL_TOO_FEW_SAMPLES);
  CHECK_STATUS(magcal_fit_ellipse(xy, 0, MAGCAL_FIT_LSQ, &e), MAGCAL_TOO_FEW_SAMPLES);
  CHECK_STATUS(magcal_fit_ellipse(NULL, 64, MAGCAL_FIT_LSQ, &e), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_fit_ellipse(xy, 64, 17, &e), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_fit_ellipse(xy, 64, MAGCAL_FIT_LSQ, NULL), MAGCAL_INVALID_ARGUMENT);
  xy[10] = INFINITY;
  CHECK_STATUS(magcal_fit_ellipse(xy, 64, MAGCAL_FIT_DIRECT, &e), MAGCAL_NON_FINITE);
  for (i = 0; i < 64; ++i) { xy[2 * i] = i; xy[2 * i + 1] = 3 * i; }
  CHECK_STATUS(magcal_fit_ellipse(xy, 64, MAGCAL_FIT_TAUBIN, &e), MAGCAL_DEGENERATE);
}

static void test_simulator(void) {
  magcal_sim_options o = magcal_sim_default_options();
  magcal_simulation *a = NULL, *b = NULL;
  const double az[3] = {10, 130, 250};
  magcal_sim_set sa, sb;
  o.azimuths_deg = az; o.n_azimuths = 3; o.samples_per_turn = 100; o.seed = 5;
  CHECK_STATUS(magcal_simulate(&o, &a), MAGCAL_OK);
  CHECK_STATUS(magcal_simulate(&o, &b), MAGCAL_OK);
  CHECK(magcal_simulation_set_count(a) == 3);
  CHECK_STATUS(magcal_simulation_set(a, 1, &sa), MAGCAL_OK);
  CHECK_STATUS(magcal_simulation_set(b, 1, &sb), MAGCAL_OK);
  CHECK(sa.count == 100 && sa.azimuth_deg == 130 && memcmp(sa.xy, sb.xy, 200 * sizeof(double)) == 0);
  CHECK_STATUS(magcal_simulation_set(a, 3, &sa), MAGCAL_INVALID_ARGUMENT);
  magcal_simulation_free(a);
  magcal_simulation_free(b);
  b = NULL;
  o.samples_per_turn = 2;
  CHECK_STATUS(magcal_simulate(&o, &b), MAGCAL_INVALID_ARGUMENT);
  CHECK(b == NULL);
  o = magcal_sim_default_options();
  o.n_azimuths = 2;
  CHECK_STATUS(magcal_simulate(&o, &b), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_simulate(NULL, &b), MAGCAL_INVALID_ARGUMENT);
  CHECK_STATUS(magcal_simulation_truth(NULL, NULL), MAGCAL_INVALID_ARGUMENT);
}

/* Lines outside the row selection are their own count (UNSELECTED), not
 * blank or comment lines (SKIPPED); the five counts add up to LINES. */
static void test_parser_unselected(void) {
  static const char text[] = "# rig\nx,y\n1,2\n3,4\n\n5,6\n7,8\n";
  magcal_parser* p = NULL;
  magcal_sample s[8];
  size_t n = 0;
  CHECK_STATUS(magcal_parser_create(NULL, &p), MAGCAL_OK);
  CHECK_STATUS(magcal_parser_set(p, MAGCAL_PARSER_FIRST_LINE, 4), MAGCAL_OK);
  CHECK_STATUS(magcal_parser_set(p, MAGCAL_PARSER_LAST_LINE, 6), MAGCAL_OK);
  CHECK_STATUS(magcal_parser_feed(p, text, sizeof text - 1), MAGCAL_OK);
  CHECK_STATUS(magcal_parser_take_samples(p, s, 8, &n), MAGCAL_OK);
  CHECK(n == 2);
  CHECK(magcal_parser_info(p, MAGCAL_PARSER_LINES) == 7);
  CHECK(magcal_parser_info(p, MAGCAL_PARSER_SKIPPED) == 2);    /* line 1 (comment), line 5 (blank) */
  CHECK(magcal_parser_info(p, MAGCAL_PARSER_UNSELECTED) == 2); /* lines 3 and 7 */
  CHECK(magcal_parser_info(p, MAGCAL_PARSER_SAMPLES) + magcal_parser_info(p, MAGCAL_PARSER_SKIPPED) +
            magcal_parser_info(p, MAGCAL_PARSER_UNSELECTED) + magcal_parser_info(p, MAGCAL_PARSER_HEADER) +
            magcal_parser_info(p, MAGCAL_PARSER_REJECTED) ==
        7);
  magcal_parser_free(p);
}

int main(void) {
  test_parser_unselected();
  test_parser_splits();
  test_parser_options_and_errors();
  test_fit_ellipse();
  test_simulator();
  return TEST_SUMMARY("test_capi_parser");
}
