/*
 * Native test of the reference receiver against tests/data/device-protocol.golden
 * (the exact bytes the core's encoder writes; examples/firmware/make-golden.mjs):
 * each SET is stored and acknowledged with the expected bytes, read back
 * equal, every corrupted, truncated or malformed line is refused with its
 * NAK code and changes nothing, apply() equals the library's apply within
 * the precision of magcal_fw_real, the corrected roll equals the library's,
 * and the MotionCal packet decodes. Built with MAGCAL_FW_PROTOCOL=1, the
 * version-2 case must be refused with NAK,VERSION and its fallback (the same
 * calibration in version 1) stored.
 *
 *   test_receiver GOLDEN          run the test (exit 0 when all pass)
 *   test_receiver --pipe          a receiver on stdin/stdout (replies only),
 *                                 for the browser test's byte-for-byte check
 */
#include "magcal_receiver.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define IS_FLOAT (sizeof(magcal_fw_real) == sizeof(float))

static int failures = 0, checks = 0;
#define CHECK(cond, ...)                   \
  do {                                     \
    checks++;                              \
    if (!(cond)) {                         \
      failures++;                          \
      fprintf(stderr, "FAIL %s:%d: ", __FILE__, __LINE__); \
      fprintf(stderr, __VA_ARGS__);        \
      fputc('\n', stderr);                 \
    }                                      \
  } while (0)

/* Feeds a string (and '\n' if nl); returns the last reply (empty if none). */
static const char *feed(magcal_fw_receiver *rx, const char *s, int nl) {
  static char reply[MAGCAL_FW_REPLY_MAX];
  char r[MAGCAL_FW_REPLY_MAX];
  size_t i, n = strlen(s);
  reply[0] = '\0';
  for (i = 0; i <= n; i++) {
    size_t k;
    if (i == n && !nl) break;
    k = magcal_fw_feed(rx, (unsigned char)(i < n ? s[i] : '\n'), r, sizeof r);
    if (k) {
      memcpy(reply, r, k);
      reply[k] = '\0';
    }
  }
  return reply;
}

/* "$MAGCAL,<1 or 2>,NAK,<code>*": a NAK in either version. */
static int is_nak(const char *reply, const char *code) {
  char want[64];
  snprintf(want, sizeof want, "$MAGCAL,1,NAK,%s*", code);
  if (strncmp(reply, want, strlen(want)) == 0) return 1;
  want[8] = '2';
  return strncmp(reply, want, strlen(want)) == 0;
}

#define VALUES_MAX (11 + 2 + 2 * MAGCAL_FW_CORRECTION_MAX)

/* The CAL read-back's fields: id, crc and the numbers (count returned, -1 if unreadable). */
static int parse_cal(const char *reply, char id[40], char crc[16], double v[VALUES_MAX]) {
  char buf[MAGCAL_FW_REPLY_MAX];
  char *p, *tok;
  int i = 0;
  if (strncmp(reply, "$MAGCAL,1,CAL,", 14) != 0 && strncmp(reply, "$MAGCAL,2,CAL,", 14) != 0) return -1;
  strncpy(buf, reply + 14, sizeof buf - 1);
  buf[sizeof buf - 1] = '\0';
  p = strrchr(buf, '*');
  if (!p) return -1;
  *p = '\0';
  for (tok = strtok(buf, ","); tok; tok = strtok(NULL, ","), i++) {
    if (i == 0) snprintf(id, 40, "%s", tok);
    else if (i == 1) snprintf(crc, 16, "%s", tok);
    else if (i - 2 < VALUES_MAX) v[i - 2] = strtod(tok, NULL);
  }
  return i >= 13 && i - 2 <= VALUES_MAX ? i - 2 : -1;
}

static int pipe_mode(void) {
  magcal_fw_receiver rx;
  char r[MAGCAL_FW_REPLY_MAX];
  int c;
  magcal_fw_init(&rx);
  while ((c = getchar()) != EOF) {
    size_t k = magcal_fw_feed(&rx, (unsigned char)c, r, sizeof r);
    if (k) {
      fwrite(r, 1, k, stdout);
      fflush(stdout);
    }
  }
  return 0;
}

int main(int argc, char **argv) {
  static char line[4096];
  FILE *f;
  magcal_fw_receiver rx;
  double values[VALUES_MAX] = {0};
  char tx[1024] = "", rxline[512] = "", id[40] = "", crc[16] = "";
  int cases = 0, applies = 0, bads = 0, motioncal = 0, rolls = 0, fallbacks = 0, nvalues = 0;
  int skip = 0; /* a version-1 build past the refusal of a version-2 case */
  double worst_apply = 0, worst_roll = 0;
  if (argc == 2 && strcmp(argv[1], "--pipe") == 0) return pipe_mode();
  if (argc != 2) {
    fprintf(stderr, "usage: test_receiver GOLDEN | --pipe\n");
    return 2;
  }
  f = fopen(argv[1], "rb");
  if (!f) {
    fprintf(stderr, "test_receiver: cannot open %s\n", argv[1]);
    return 2;
  }
  magcal_fw_init(&rx);
  while (fgets(line, sizeof line, f)) {
    char *sp, *payload;
    size_t n = strlen(line);
    if (n && line[n - 1] == '\n') line[--n] = '\0';
    if (!n || line[0] == '#') continue;
    sp = strchr(line, ' ');
    payload = sp ? sp + 1 : line + n;
    if (sp) *sp = '\0';
    if (strcmp(line, "case") == 0) {
      magcal_fw_init(&rx);
      cases++;
      skip = 0;
    } else if (skip) {
      continue; /* the version-2 case's refusals are the version-2 build's to check */
    } else if (strcmp(line, "values") == 0) {
      char *p = payload, *end;
      for (nvalues = 0; nvalues < VALUES_MAX; nvalues++) {
        values[nvalues] = strtod(p, &end);
        if (end == p) break;
        p = end;
      }
    } else if (strcmp(line, "tx") == 0) {
      snprintf(tx, sizeof tx, "%s", payload);
    } else if (strcmp(line, "rx") == 0 && MAGCAL_FW_PROTOCOL == 1 && strncmp(tx, "$MAGCAL,2,", 10) == 0) {
      continue; /* a version-1 receiver's answer is the rx1 line */
    } else if (strcmp(line, "rx1") == 0) {
      if (MAGCAL_FW_PROTOCOL == 1) {
        const char *r = feed(&rx, tx, 1);
        snprintf(rxline, sizeof rxline, "%s\n", payload);
        CHECK(strcmp(r, rxline) == 0, "version-1 receiver, case %d: got '%s', want '%s'", cases, r, rxline);
        CHECK(rx.stored == 0, "nothing stored after NAK,VERSION");
      }
    } else if (strcmp(line, "fallback") == 0) {
      if (MAGCAL_FW_PROTOCOL == 1) {
        /* The host's fallback: the same calibration in version 1, stored without the correction. */
        const char *r = feed(&rx, payload, 1);
        CHECK(strncmp(r, "$MAGCAL,1,ACK,", 14) == 0, "the version-1 fallback is acknowledged: '%s'", r);
        CHECK(rx.stored == 1 && rx.cal.correction_order == 0 && rx.cal.version == 1, "the fallback stores no correction");
        fallbacks++;
        skip = 1;
      }
    } else if (strcmp(line, "roll") == 0) {
      double raw, want;
      if (sscanf(payload, "%lf %lf", &raw, &want) != 2) {
        CHECK(0, "unreadable roll line '%s'", payload);
        continue;
      }
      {
        const double got = (double)magcal_fw_corrected_roll(&rx.cal, (magcal_fw_real)raw);
        const double e = fabs(fmod(got - want + 540.0, 360.0) - 180.0);
        worst_roll = fmax(worst_roll, e);
        CHECK(e <= (IS_FLOAT ? 2e-4 : 1e-9), "corrected roll of %.17g: %.17g, library %.17g", raw, got, want);
      }
      rolls++;
    } else if (strcmp(line, "rx") == 0) {
      /* The SET bytes stored and acknowledged with exactly these bytes. */
      const char *r = feed(&rx, tx, 1);
      snprintf(rxline, sizeof rxline, "%s\n", payload);
      CHECK(strcmp(r, rxline) == 0, "ACK for case %d: got '%s', want '%s'", cases, r, rxline);
      CHECK(rx.stored == 1, "stored after the ACK");
    } else if (strcmp(line, "get") == 0) {
      const char *r = feed(&rx, payload, 1);
      double v[VALUES_MAX];
      int i;
      CHECK(parse_cal(r, id, crc, v) == nvalues, "read-back is a CAL line with %d numbers: '%s'", nvalues, r);
      for (i = 0; i < nvalues; i++) {
        /* %.9g of a float reads back as the same float; %.17g of a double as the same double. */
        if (IS_FLOAT) CHECK((float)v[i] == (float)values[i], "read-back value %d: %.9g, sent %.17g", i, v[i], values[i]);
        else CHECK(v[i] == values[i], "read-back value %d: %.17g, sent %.17g", i, v[i], values[i]);
      }
    } else if (strcmp(line, "readback") == 0) {
      char wid[40], wcrc[16];
      sscanf(payload, "%39s %15s", wid, wcrc);
      CHECK(strcmp(id, wid) == 0 && strcmp(crc, wcrc) == 0, "read-back id/crc %s %s, want %s %s", id, crc, wid, wcrc);
    } else if (strcmp(line, "apply") == 0) {
      double x, y, hx, hy, scale;
      char psi[32];
      magcal_fw_real out[2];
      const magcal_fw_calibration *c = &rx.cal;
      if (sscanf(payload, "%lf %lf %31s %lf %lf", &x, &y, psi, &hx, &hy) != 5) {
        CHECK(0, "unreadable apply line '%s'", payload);
        continue;
      }
      CHECK(magcal_fw_apply(c, (magcal_fw_real)x, (magcal_fw_real)y, psi[0] != '-', (magcal_fw_real)strtod(psi, NULL), out) == 0, "apply");
      /* The rounding a calibrated value can carry: K's size times the raw magnitudes. */
      scale = (fabs(values[0]) + fabs(values[1]) + fabs(values[2]) + fabs(values[3])) *
              (fabs(x) + fabs(y) + fabs(values[4]) + fabs(values[5]) + fabs(values[7]) + fabs(values[8]) + fabs(values[9]) + fabs(values[10]));
      {
        const double tol = (IS_FLOAT ? 4.0 * 1.1920929e-7 : 8.0 * 2.220446e-16) * scale;
        const double e = fmax(fabs((double)out[0] - hx), fabs((double)out[1] - hy));
        worst_apply = fmax(worst_apply, e / scale);
        CHECK(e <= tol, "apply(%g, %g, %s) = (%.17g, %.17g), library (%.17g, %.17g), error %g > %g", x, y, psi, (double)out[0], (double)out[1], hx, hy, e, tol);
      }
      applies++;
    } else if (strcmp(line, "bad") == 0) {
      /* "CODE line": refused with CODE; the stored calibration is unchanged. */
      char code[16];
      const char *l = strchr(payload, ' ');
      magcal_fw_calibration before = rx.cal;
      const int stored = rx.stored;
      const char *r;
      if (!l) continue;
      snprintf(code, sizeof code, "%.*s", (int)(l - payload), payload);
      if (strcmp(code, "EMPTY-GET") == 0) {
        magcal_fw_receiver fresh;
        magcal_fw_init(&fresh);
        r = feed(&fresh, l + 1, 1);
        CHECK(is_nak(r, "EMPTY"), "GET on an empty receiver: '%s'", r);
        bads++;
        continue;
      }
      r = feed(&rx, l + 1, 1);
      CHECK(is_nak(r, code), "case %d: expected NAK %s for '%.60s...', got '%s'", cases, code, l + 1, r);
      CHECK(rx.stored == stored && memcmp(&before, &rx.cal, sizeof before) == 0, "a refused line changed the stored calibration");
      bads++;
    } else if (strcmp(line, "cut") == 0) {
      /* A packet cut short, then at once a whole one: the cut one is dropped unanswered. */
      const char *r = feed(&rx, payload, 0);
      CHECK(r[0] == '\0', "a cut line got a reply: '%s'", r);
      r = feed(&rx, tx, 1);
      CHECK(strcmp(r, rxline) == 0, "after a cut packet the next one is stored: '%s'", r);
      bads++;
    } else if (strcmp(line, "motioncal") == 0) {
      /* "FIELD HEX": the field strength sent (the output radius), the 68 bytes. */
      unsigned char pkt[68];
      magcal_fw_calibration mc;
      int i;
      char *hexp = strchr(payload, ' ');
      if (!hexp) {
        CHECK(0, "motioncal line without field strength");
        continue;
      }
      payload = hexp + 1;
      CHECK(strlen(payload) == 136, "MotionCal packet is 68 bytes");
      for (i = 0; i < 68; i++) {
        unsigned v;
        sscanf(payload + 2 * i, "%2x", &v);
        pkt[i] = (unsigned char)v;
      }
      CHECK(magcal_fw_motioncal(pkt, &mc) == 0, "MotionCal packet accepted");
      CHECK(mc.b[0] == (magcal_fw_real)(float)values[4] && mc.b[1] == (magcal_fw_real)(float)values[5], "MotionCal hard iron");
      /* The simulated K is symmetric: the soft iron is K itself (to float). */
      for (i = 0; i < 4; i++) {
        const double k = (double)(&mc.K[0][0])[i];
        CHECK(fabs(k - values[i]) <= 2e-7 * (fabs(values[0]) + fabs(values[3])), "MotionCal K[%d] %.9g vs %.17g", i, k, values[i]);
      }
      pkt[20] ^= 0x10;
      CHECK(magcal_fw_motioncal(pkt, &mc) != 0, "a corrupted MotionCal packet is refused");
      motioncal++;
    }
  }
  fclose(f);
  CHECK(cases == 3 && applies >= 10 && bads >= (MAGCAL_FW_PROTOCOL == 1 ? 20 : 30) && motioncal == 1, "golden file complete: %d cases, %d applies, %d refusals, %d MotionCal", cases, applies, bads, motioncal);
  CHECK(MAGCAL_FW_PROTOCOL == 1 ? fallbacks == 1 : rolls >= 5, "version %d: %d fallbacks, %d corrected rolls", MAGCAL_FW_PROTOCOL, fallbacks, rolls);
  printf("test_receiver (%s, version %d): %d checks, %d failed; %d cases, %d applies (worst relative error %.3g), %d corrected rolls (worst %.3g deg), %d refused lines, %d fallbacks, %d MotionCal packet\n",
         IS_FLOAT ? "float" : "double", MAGCAL_FW_PROTOCOL, checks, failures, cases, applies, worst_apply, rolls, worst_roll, bads, fallbacks, motioncal);
  return failures ? 1 : 0;
}
