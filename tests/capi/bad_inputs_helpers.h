/* Helpers shared by the two bad-input test files of the C API layer
 * (test_capi_bad_inputs.c: samples, options, pointers; test_capi_bad_text.c:
 * text input, the parser and calibration JSON). */
#ifndef MAGCAL_TESTS_BAD_INPUTS_HELPERS_H
#define MAGCAL_TESTS_BAD_INPUTS_HELPERS_H

#include <string.h>

#include "check.h"

/* The parser reads a good line after whatever it was fed before. */
static inline void parser_still_works(magcal_parser* p) {
  magcal_sample s[8];
  size_t n = 0, i, last = 0;
  CHECK_STATUS(magcal_parser_feed(p, "\n11,22\n", 7), MAGCAL_OK);
  CHECK_STATUS(magcal_parser_finish(p), MAGCAL_OK);
  do {
    CHECK_STATUS(magcal_parser_take_samples(p, s, 8, &n), MAGCAL_OK);
    for (i = 0; i < n; ++i) last = (s[i].x == 11 && s[i].y == 22) ? 1 : 0;
  } while (n == 8);
  CHECK(last == 1);
}

static inline magcal_parser* new_parser(const magcal_parser_options* o) {
  magcal_parser* p = NULL;
  CHECK_STATUS(magcal_parser_create(o, &p), MAGCAL_OK);
  return p;
}

static inline magcal_status json_status(const char* text, size_t len) {
  magcal_calibration* c = (magcal_calibration*)&len; /* must come back NULL on failure */
  magcal_status s = magcal_calibration_from_json(text, len, &c);
  CHECK((s == MAGCAL_OK) == (c != NULL));
  magcal_calibration_free(c);
  return s;
}
#define JSON_STATUS(lit) json_status((lit), strlen(lit))

#endif
