/* Numbers are read the same whatever the host program's locale: a host
 * that sets a comma-decimal LC_NUMERIC (as a German GUI may) still gets
 * 1.5e3 and 17-digit numbers through the C API, and the parser's line
 * accounting and info ids work the same. */
#include <locale.h>
#include <math.h>
#include <stdlib.h>

#include "check.h"

static const char* kText =
    "x;y\n1.5e3;-2.25\n0.12345678901234567;98765.432109876543\n1,5;2\n";

int main(void) {
  magcal_parser* p = NULL;
  magcal_sample s[4];
  size_t n = 0;
  const char* locales[] = {"de_DE.UTF-8", "de_DE.utf8", "fr_FR.UTF-8", NULL};
  const char* got = NULL;
  char name[64] = "";
  int i;
  for (i = 0; locales[i] && !got; ++i) got = setlocale(LC_NUMERIC, locales[i]);
  if (!got) {
    /* scripts/setup.sh --full generates de_DE.UTF-8; without it this test cannot show anything. */
    fprintf(stderr, "test_capi_locale: no comma-decimal locale installed (run scripts/setup.sh --full)\n");
    return getenv("MAGCAL_ALLOW_NO_LOCALE") ? 77 : 1;
  }
  strncpy(name, got, sizeof name - 1);
  CHECK(strtod("1,5", NULL) == 1.5); /* the locale is really comma-decimal */
  CHECK_STATUS(magcal_parser_create(NULL, &p), MAGCAL_OK);
  CHECK_STATUS(magcal_parser_feed(p, kText, strlen(kText)), MAGCAL_OK);
  CHECK_STATUS(magcal_parser_take_samples(p, s, 4, &n), MAGCAL_OK);
  CHECK(n == 2);
  CHECK(s[0].x == 1500.0 && s[0].y == -2.25);
  CHECK(s[1].x == 0.12345678901234567 && s[1].y == 98765.432109876543);
  /* "1,5" is not a number in any locale here: ';' separates, ',' is no decimal point */
  CHECK(magcal_parser_info(p, MAGCAL_PARSER_REJECTED) == 1);
  CHECK(magcal_parser_info(p, MAGCAL_PARSER_LINES) == 4);
  CHECK(magcal_parser_info(p, MAGCAL_PARSER_SAMPLES) + magcal_parser_info(p, MAGCAL_PARSER_SKIPPED) +
            magcal_parser_info(p, MAGCAL_PARSER_HEADER) + magcal_parser_info(p, MAGCAL_PARSER_REJECTED) ==
        4);
  CHECK(magcal_parser_info(p, MAGCAL_PARSER_DELIMITER) == ';');
  CHECK(magcal_parser_info(p, 999) == -1);
  magcal_parser_free(p);
  setlocale(LC_NUMERIC, "C");
  printf("test_capi_locale: %d checks, %d failed (locale %s)\n", g_checks, g_failures, name);
  return g_failures ? 1 : 0;
}
