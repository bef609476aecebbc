/* A tiny C99 test harness: failures are counted and printed with the last
 * library error, and main returns non-zero if any check failed. */
#ifndef MAGCAL_TEST_CHECK_H
#define MAGCAL_TEST_CHECK_H

#include <stdio.h>
#include <string.h>

#include "magcal.h"

static int g_failures = 0;
static int g_checks = 0;

#define CHECK(cond)                                                                       \
  do {                                                                                    \
    ++g_checks;                                                                           \
    if (!(cond)) {                                                                        \
      fprintf(stderr, "%s:%d: CHECK(%s) failed; last error: %s\n", __FILE__, __LINE__, #cond, \
              magcal_last_error());                                                       \
      ++g_failures;                                                                       \
    }                                                                                     \
  } while (0)

#define CHECK_STATUS(expr, expected)                                                      \
  do {                                                                                    \
    magcal_status s_ = (expr);                                                            \
    ++g_checks;                                                                           \
    if (s_ != (expected)) {                                                               \
      fprintf(stderr, "%s:%d: %s gave %s, expected %s; last error: %s\n", __FILE__, __LINE__, \
              #expr, magcal_status_string(s_), magcal_status_string(expected),            \
              magcal_last_error());                                                       \
      ++g_failures;                                                                       \
    }                                                                                     \
  } while (0)

/* The last error mentions `needle` (names the function, field, version...). */
#define CHECK_ERROR_MENTIONS(needle)                                                      \
  do {                                                                                    \
    ++g_checks;                                                                           \
    if (strstr(magcal_last_error(), (needle)) == NULL) {                                  \
      fprintf(stderr, "%s:%d: last error '%s' does not mention '%s'\n", __FILE__, __LINE__, \
              magcal_last_error(), (needle));                                             \
      ++g_failures;                                                                       \
    }                                                                                     \
  } while (0)

#define TEST_SUMMARY(name)                                                                \
  (fprintf(g_failures ? stderr : stdout, "%s: %d checks, %d failed\n", (name), g_checks,  \
           g_failures),                                                                   \
   g_failures ? 1 : 0)

#endif
