/* C API test, plain C99: magcal_parser_take_columns gives the same samples,
 * to the bit, as magcal_parser_take_labelled, in separate or interleaved
 * columns, whole or in partial takes, and rejects bad arguments. */
#include <math.h>
#include <stdlib.h>

#include "check.h"

enum { N_MAX = 20000 };

typedef struct columns {
  double xy[2 * N_MAX], x[N_MAX], y[N_MAX], az[N_MAX], t[N_MAX];
  uint64_t line[N_MAX];
  int32_t label[N_MAX];
  size_t n;
} columns;

static magcal_sample g_ref[N_MAX];
static int32_t g_ref_label[N_MAX];
static columns g_a, g_b;

static magcal_parser* fed(const char* text, size_t len, size_t block) {
  magcal_parser* p = NULL;
  size_t at;
  CHECK_STATUS(magcal_parser_create(NULL, &p), MAGCAL_OK);
  for (at = 0; at < len; at += block)
    CHECK_STATUS(magcal_parser_feed(p, text + at, at + block <= len ? block : len - at), MAGCAL_OK);
  CHECK_STATUS(magcal_parser_finish(p), MAGCAL_OK);
  return p;
}

/* The reference: the whole queue through magcal_parser_take_labelled. */
static size_t reference(const char* text, size_t len) {
  magcal_parser* p = fed(text, len, len);
  size_t got = 0;
  CHECK_STATUS(magcal_parser_take_labelled(p, g_ref, g_ref_label, N_MAX, &got), MAGCAL_OK);
  CHECK(magcal_parser_pending(p) == 0);
  magcal_parser_free(p);
  return got;
}

/* Feeds `block` bytes at a time and takes after every feed in takes of at
 * most `cap` samples: interleaved xy into c->xy (stride 2), or separate x
 * and y (stride 1) when `separate`. */
static void take_all(const char* text, size_t len, size_t block, size_t cap, int separate, columns* c) {
  magcal_parser* p = NULL;
  size_t at, got = 0;
  int finished = 0;
  c->n = 0;
  CHECK_STATUS(magcal_parser_create(NULL, &p), MAGCAL_OK);
  for (at = 0; !finished; at += block) {
    if (at < len) {
      CHECK_STATUS(magcal_parser_feed(p, text + at, at + block <= len ? block : len - at), MAGCAL_OK);
    } else {
      CHECK_STATUS(magcal_parser_finish(p), MAGCAL_OK);
      finished = 1;
    }
    while (magcal_parser_pending(p) > 0 && c->n < N_MAX) {
      const size_t room = N_MAX - c->n < cap ? N_MAX - c->n : cap;
      const size_t n = c->n;
      if (separate)
        CHECK_STATUS(magcal_parser_take_columns(p, c->x + n, c->y + n, 1, c->az + n, c->t + n, c->line + n,
                                                c->label + n, room, &got), MAGCAL_OK);
      else
        CHECK_STATUS(magcal_parser_take_columns(p, c->xy + 2 * n, c->xy + 2 * n + 1, 2, c->az + n, c->t + n,
                                                c->line + n, c->label + n, room, &got), MAGCAL_OK);
      CHECK(got > 0 && got <= room);
      c->n += got;
    }
  }
  CHECK(magcal_parser_pending(p) == 0);
  magcal_parser_free(p);
}

static int same_bits(double a, double b) { return memcmp(&a, &b, sizeof a) == 0; }

/* Every field of every sample equals the reference's, bit for bit (NaN too). */
static int equal_to_reference(const columns* c, size_t n_ref, int separate) {
  size_t i;
  if (c->n != n_ref) return 0;
  for (i = 0; i < n_ref; ++i) {
    const double x = separate ? c->x[i] : c->xy[2 * i], y = separate ? c->y[i] : c->xy[2 * i + 1];
    if (!same_bits(x, g_ref[i].x) || !same_bits(y, g_ref[i].y) || !same_bits(c->az[i], g_ref[i].azimuth_deg) ||
        !same_bits(c->t[i], g_ref[i].t) || c->line[i] != g_ref[i].line || c->label[i] != g_ref_label[i]) {
      fprintf(stderr, "sample %lu differs (line %lu)\n", (unsigned long)i, (unsigned long)g_ref[i].line);
      return 0;
    }
  }
  return 1;
}

static void check_text(const char* what, const char* text, size_t expect_n) {
  const size_t len = strlen(text);
  const size_t n = reference(text, len);
  static const size_t blocks[] = {1, 7, 4096, 1 << 16};
  static const size_t caps[] = {1, 3, N_MAX};
  size_t b, k;
  CHECK(n == expect_n);
  for (b = 0; b < sizeof blocks / sizeof blocks[0]; ++b)
    for (k = 0; k < sizeof caps / sizeof caps[0]; ++k) {
      if (blocks[b] == 1 && len > 5000) continue; /* byte by byte: the short texts are enough */
      take_all(text, len, blocks[b], caps[k], 0, &g_a);
      take_all(text, len, blocks[b], caps[k], 1, &g_b);
      if (!equal_to_reference(&g_a, n, 0) || !equal_to_reference(&g_b, n, 1)) {
        fprintf(stderr, "%s: block %lu cap %lu differs from take_labelled\n", what, (unsigned long)blocks[b],
                (unsigned long)caps[k]);
        ++g_failures;
      }
      ++g_checks;
    }
}

static void bad_arguments(void) {
  static const char text[] = "azimuth_deg,x,y\n0,1,2\n0,3,4\n";
  magcal_parser* p = fed(text, sizeof text - 1, sizeof text - 1);
  double x[4], y[4], az[4];
  size_t got = 99;
  CHECK_STATUS(magcal_parser_take_columns(NULL, x, y, 1, az, NULL, NULL, NULL, 4, &got), MAGCAL_INVALID_ARGUMENT);
  CHECK_ERROR_MENTIONS("parser is NULL");
  CHECK(got == 99); /* n_out untouched only when the parser itself is missing */
  CHECK_STATUS(magcal_parser_take_columns(p, NULL, y, 1, az, NULL, NULL, NULL, 4, &got), MAGCAL_INVALID_ARGUMENT);
  CHECK_ERROR_MENTIONS("x is NULL");
  CHECK(got == 0);
  CHECK_STATUS(magcal_parser_take_columns(p, x, NULL, 1, az, NULL, NULL, NULL, 4, &got), MAGCAL_INVALID_ARGUMENT);
  CHECK_ERROR_MENTIONS("y is NULL");
  CHECK_STATUS(magcal_parser_take_columns(p, x, y, 0, az, NULL, NULL, NULL, 4, &got), MAGCAL_INVALID_ARGUMENT);
  CHECK_ERROR_MENTIONS("xy_stride is 0");
  CHECK_STATUS(magcal_parser_take_columns(p, x, y, 1, az, NULL, NULL, NULL, 0, &got), MAGCAL_INVALID_ARGUMENT);
  CHECK_ERROR_MENTIONS("cap is 0");
  CHECK_STATUS(magcal_parser_take_columns(p, x, y, 1, az, NULL, NULL, NULL, 4, NULL), MAGCAL_INVALID_ARGUMENT);
  CHECK_ERROR_MENTIONS("n_out is NULL");
  CHECK(magcal_parser_pending(p) == 2); /* failed calls take nothing */
  /* Optional columns may all be NULL; the error is cleared on success. */
  CHECK_STATUS(magcal_parser_take_columns(p, x, y, 1, NULL, NULL, NULL, NULL, 4, &got), MAGCAL_OK);
  CHECK(got == 2 && x[0] == 1 && y[0] == 2 && x[1] == 3 && y[1] == 4);
  CHECK(strcmp(magcal_last_error(), "") == 0);
  CHECK_STATUS(magcal_parser_take_columns(p, x, y, 1, NULL, NULL, NULL, NULL, 4, &got), MAGCAL_OK);
  CHECK(got == 0);
  /* The drained queue is reused: more input goes on with the line numbers. */
  CHECK_STATUS(magcal_parser_feed(p, "90,5,6\n", 7), MAGCAL_OK);
  {
    uint64_t line = 0;
    CHECK_STATUS(magcal_parser_take_columns(p, x, y, 1, az, NULL, &line, NULL, 4, &got), MAGCAL_OK);
    CHECK(got == 1 && x[0] == 5 && az[0] == 90 && line == 4);
  }
  magcal_parser_free(p);
}

int main(void) {
  /* Numbers, a time column, a rejected line, CRLF, no final newline. */
  check_text("numeric", "# log\r\nt,azimuth_deg,x,y\r\n0.5,0,1.5,-2\r\n0.6,0,3,4e2\n\n0.7,45,garbage,1\n"
                        "0.8,45,-7.25,8\r\n0.9,90,0.1,0.30000000000000004",
             4);
  /* Text azimuths: labels, NaN azimuth. */
  check_text("labelled", "heading: north mx: 1802 my: 1138\nheading: east mx: 1 my: 2\nheading: north mx: 3 my: 4\n", 3);
  /* No azimuth column: NaN azimuths. */
  check_text("x,y only", "1,2\n3,4\n5,6\n", 3);
  {
    /* Many samples across many blocks: 17-digit values round-trip exactly. */
    static char big[N_MAX * 64];
    size_t at = 0, i;
    at += (size_t)sprintf(big, "azimuth_deg,x,y\n");
    for (i = 0; i < N_MAX - 10; ++i)
      at += (size_t)sprintf(big + at, "%d,%.17g,%.17g\n", (int)(i / 2000) * 45, sin(0.001 * (double)i) * 2500.0 + 1500.0,
                            cos(0.001 * (double)i) * 2000.0 - 900.0);
    check_text("big", big, N_MAX - 10);
  }
  bad_arguments();
  printf("%d checks, %d failures\n", g_checks, g_failures);
  return g_failures != 0;
}
