/*
 * magcal_device_*: the host side of the device protocol against
 * tests/data/device-protocol.golden (the bytes the JS encoder writes) and
 * against the reference receiver (examples/firmware, compiled in with
 * MAGCAL_FW_REAL double or float): every SET line byte for byte, the ACK
 * the receiver answers read back as the ACK the host expects, the CAL
 * read-back compared equal, a changed read-back found, broken lines
 * refused with their reason, and the MotionCal packet byte for byte.
 *
 *   test_capi_device GOLDEN
 */
#include <math.h>
#include <stdlib.h>

#include "check.h"
#include "magcal_receiver.h"

static char golden_line[4096];

static const char *fw_feed(magcal_fw_receiver *rx, const char *s) {
  static char reply[MAGCAL_FW_REPLY_MAX];
  char r[MAGCAL_FW_REPLY_MAX];
  size_t i, n = strlen(s);
  reply[0] = '\0';
  for (i = 0; i < n; i++) {
    size_t k = magcal_fw_feed(rx, (unsigned char)s[i], r, sizeof r);
    if (k) {
      memcpy(reply, r, k);
      reply[k] = '\0';
    }
  }
  return reply;
}

static void strip(char *s) {
  size_t n = strlen(s);
  while (n && (s[n - 1] == '\n' || s[n - 1] == '\r')) s[--n] = '\0';
}

/* Field `i` of a parsed line as a NUL-terminated copy. */
static const char *field(const char *line, const size_t *st, const size_t *len, size_t i) {
  static char out[64];
  size_t n = len[i] < sizeof out - 1 ? len[i] : sizeof out - 1;
  memcpy(out, line + st[i], n);
  out[n] = '\0';
  return out;
}

static void check_numbers(void) {
  /* ECMAScript's String(v) layout: plain from 1e-6 up to 1e21, exponent outside. */
  const double K[4] = {1e21, 123456789012345680000.0, 1e-7, 0.000001};
  const double b[2] = {-5e-324, 1.7976931348623157e308};
  const double mn[4] = {-0.0, 100, 0.1, 1.5e-10};
  char line[512];
  size_t needed = 0;
  CHECK_STATUS(magcal_device_encode_set(K, b, mn, "nums", line, sizeof line, &needed, NULL, NULL), MAGCAL_OK);
  CHECK(strstr(line, ",nums,1e+21,123456789012345680000,1e-7,0.000001,-5e-324,1.7976931348623157e+308,1,0,100,0.1,"
                     "1.5e-10*") != NULL);
  CHECK(needed == strlen(line) + 1);
}

static void check_errors(void) {
  const double K[4] = {1, 0, 0, 1}, b[2] = {0, 0}, sing[4] = {1, 2, 2, 4};
  double nanK[4] = {1, 0, 0, 1};
  char line[512], small[8];
  size_t st[4], ln[4], nf = 99;
  nanK[2] = NAN;
  CHECK_STATUS(magcal_device_encode_set(nanK, b, NULL, NULL, line, sizeof line, NULL, NULL, NULL),
               MAGCAL_INVALID_ARGUMENT);
  CHECK_ERROR_MENTIONS("K[1][0] must be a finite number");
  CHECK_STATUS(magcal_device_encode_set(sing, b, NULL, NULL, line, sizeof line, NULL, NULL, NULL),
               MAGCAL_INVALID_ARGUMENT);
  CHECK_ERROR_MENTIONS("singular");
  CHECK_STATUS(magcal_device_encode_set(K, b, NULL, "bad id!", line, sizeof line, NULL, NULL, NULL),
               MAGCAL_INVALID_ARGUMENT);
  CHECK_ERROR_MENTIONS("calibration id must be 1 to 32");
  CHECK_STATUS(magcal_device_encode_set(K, b, NULL, NULL, small, sizeof small, NULL, NULL, NULL),
               MAGCAL_LIMIT_EXCEEDED);
  CHECK_STATUS(magcal_device_encode_set(NULL, b, NULL, NULL, line, sizeof line, NULL, NULL, NULL),
               MAGCAL_INVALID_ARGUMENT);
  CHECK_ERROR_MENTIONS("K is NULL");
  /* The device's own output is not an error: no fields. */
  CHECK_STATUS(magcal_device_parse_line("1520,-880,45\r\n", 14, st, ln, 4, &nf), MAGCAL_OK);
  CHECK(nf == 0);
  CHECK_STATUS(magcal_device_parse_line("$MAGCAL,1,ACK,x,00000000*00000000", 33, st, ln, 4, &nf),
               MAGCAL_PARSE_ERROR);
  CHECK_ERROR_MENTIONS("checksum mismatch");
  CHECK_STATUS(magcal_device_parse_line("$MAGCAL,1,ACK", 13, st, ln, 4, &nf), MAGCAL_PARSE_ERROR);
  CHECK_ERROR_MENTIONS("no *CRC");
  CHECK(magcal_device_nak_meaning("VALUE") != NULL && strstr(magcal_device_nak_meaning("VALUE"), "finite"));
  CHECK(magcal_device_nak_meaning("NOPE") == NULL);
  CHECK(magcal_device_crc32((const unsigned char *)"123456789", 9) == 0xCBF43926u);
  CHECK(magcal_device_crc16((const unsigned char *)"123456789", 9) == 0x4B37u);
}

int main(int argc, char **argv) {
  FILE *f;
  double values[11] = {0};
  char sent[512] = "", id[MAGCAL_DEVICE_ID_CAP], crc[MAGCAL_DEVICE_CRC_CAP];
  int cases = 0, bads = 0, motioncal = 0, readbacks = 0;
  double all[11 + 2 + 2 * 8] = {0};
  int nall = 0, fallbacks = 0;
  magcal_fw_receiver rx_d;
  if (argc != 2) {
    fprintf(stderr, "usage: test_capi_device GOLDEN\n");
    return 2;
  }
  f = fopen(argv[1], "rb");
  if (!f) {
    fprintf(stderr, "test_capi_device: cannot open %s\n", argv[1]);
    return 2;
  }
  magcal_fw_init(&rx_d);
  while (fgets(golden_line, sizeof golden_line, f)) {
    char *rest;
    strip(golden_line);
    rest = strchr(golden_line, ' ');
    if (!rest || golden_line[0] == '#') continue;
    *rest++ = '\0';
    if (strcmp(golden_line, "values") == 0) {
      int i;
      char *p = rest, *end;
      for (nall = 0; nall < (int)(sizeof all / sizeof all[0]); nall++) {
        all[nall] = strtod(p, &end);
        if (end == p) break;
        p = end;
      }
      for (i = 0; i < 11; i++) values[i] = all[i];
      cases++;
    } else if (strcmp(golden_line, "tx") == 0 && nall > 11) {
      /* Version 2: the calibration handle with its correction, the core's choice of version. */
      magcal_calibration *c = NULL;
      magcal_azimuth_offset off;
      double s[8], co[8];
      int k, order = (int)all[11], version = 0;
      const char *id_start = rest + strlen("$MAGCAL,2,SET,");
      char want_id[40];
      size_t n = (size_t)(strchr(id_start, ',') - id_start);
      memcpy(want_id, id_start, n);
      want_id[n] = '\0';
      for (k = 0; k < order; k++) s[k] = all[13 + 2 * k], co[k] = all[14 + 2 * k];
      memset(&off, 0, sizeof off);
      off.valid = values[6] != 0;
      off.b[0] = values[4], off.b[1] = values[5];
      off.m[0] = values[7], off.m[1] = values[8], off.n[0] = values[9], off.n[1] = values[10];
      CHECK_STATUS(magcal_calibration_create(values, values + 4, &c), MAGCAL_OK);
      CHECK_STATUS(magcal_calibration_set_azimuth_offset(c, &off), MAGCAL_OK);
      CHECK_STATUS(magcal_calibration_set_correction(c, order, all[12], s, co), MAGCAL_OK);
      CHECK_STATUS(magcal_device_encode_calibration(c, want_id, 0, 0, sent, sizeof sent, NULL, id, crc, &version), MAGCAL_OK);
      strip(sent);
      CHECK(version == 2 && strcmp(sent, rest) == 0);
      if (strcmp(sent, rest) != 0) fprintf(stderr, "sent   %s\ngolden %s\n", sent, rest);
      /* Known to speak version 1 only: version 1 at once. */
      {
        char v1[512];
        CHECK_STATUS(magcal_device_encode_calibration(c, want_id, 0, 1, v1, sizeof v1, NULL, NULL, NULL, &version), MAGCAL_OK);
        CHECK(version == 1 && strncmp(v1, "$MAGCAL,1,SET,", 14) == 0);
      }
      magcal_calibration_free(c);
    } else if (strcmp(golden_line, "fallback") == 0) {
      /* The core's rule through the C ABI: NAK VERSION to version 2 from an unknown device: retry in version 1. */
      int retry = 0;
      char note[512];
      CHECK_STATUS(magcal_device_fallback_after_nak(2, 0, "VERSION", (int)all[11], &retry, note, sizeof note, NULL), MAGCAL_OK);
      CHECK(retry == 1 && strstr(note, "stays on the host") != NULL);
      CHECK_STATUS(magcal_device_fallback_after_nak(2, 2, "FORMAT", (int)all[11], &retry, NULL, 0, NULL), MAGCAL_OK);
      CHECK(retry == 0);
      CHECK_STATUS(magcal_device_fallback_after_nak(2, 0, "CRC", (int)all[11], &retry, NULL, 0, NULL), MAGCAL_OK);
      CHECK(retry == 0);
      fallbacks++;
    } else if (strcmp(golden_line, "tx") == 0) {
      /* The id is the golden's (the default one in the plain case: id NULL must give it). */
      const char *id_start = rest + strlen("$MAGCAL,1,SET,"); /* a version-1 case */
      char want_id[40];
      size_t k = (size_t)(strchr(id_start, ',') - id_start), needed = 0;
      const double mn[4] = {values[7], values[8], values[9], values[10]};
      memcpy(want_id, id_start, k);
      want_id[k] = '\0';
      CHECK_STATUS(magcal_device_encode_set(values, values + 4, values[6] != 0 ? mn : NULL,
                                            strcmp(want_id, "51C407BF") == 0 ? NULL : want_id, sent, sizeof sent,
                                            &needed, id, crc),
                   MAGCAL_OK);
      strip(sent);
      CHECK(strcmp(sent, rest) == 0);
      if (strcmp(sent, rest) != 0) fprintf(stderr, "sent   %s\ngolden %s\n", sent, rest);
      CHECK(strcmp(id, want_id) == 0);
      CHECK(strcmp(crc, rest + strlen(rest) - 8) == 0);
    } else if (strcmp(golden_line, "rx") == 0) {
      /* The receiver's ACK for the host's line is the golden one and names what was sent. */
      char line[520];
      const char *ack;
      size_t st[8], ln[8], nf = 0;
      snprintf(line, sizeof line, "%s\n", sent);
      ack = fw_feed(&rx_d, line);
      CHECK(strncmp(ack, rest, strlen(rest)) == 0);
      CHECK_STATUS(magcal_device_parse_line(ack, strlen(ack), st, ln, 8, &nf), MAGCAL_OK);
      CHECK(nf == 3);
      CHECK(strcmp(field(ack, st, ln, 0), "ACK") == 0);
      CHECK(strcmp(field(ack, st, ln, 1), id) == 0);
      CHECK(strcmp(field(ack, st, ln, 2), crc) == 0);
    } else if (strcmp(golden_line, "get") == 0) {
      char get[64], line[520], probs[1024];
      const char *cal;
      int matches = 0;
      double back[11];
      CHECK_STATUS(magcal_device_encode_get(get, sizeof get, NULL), MAGCAL_OK);
      CHECK(strncmp(get, rest, strlen(rest)) == 0 && get[strlen(rest)] == '\n');
      cal = fw_feed(&rx_d, get);
      snprintf(line, sizeof line, "%s\n", sent);
      CHECK_STATUS(magcal_device_check_readback(line, strlen(line), cal, strlen(cal), &matches, back, probs,
                                                sizeof probs, NULL),
                   MAGCAL_OK);
      CHECK(matches == 1);
      /* Exact from a double receiver; within float's rounding from a float one. */
      {
        int i;
        const double tol = sizeof(magcal_fw_real) == sizeof(float) ? ldexp(1.0, -24) : 0.0;
        for (i = 0; i < 11; i++) CHECK(fabs(back[i] - values[i]) <= tol * fabs(values[i]));
      }
      readbacks++;
      /* A read-back with one digit changed is a mismatch that names the field. */
      {
        char changed[MAGCAL_FW_REPLY_MAX + 16], body[MAGCAL_FW_REPLY_MAX];
        char *star;
        snprintf(body, sizeof body, "%s", cal + 1);
        star = strrchr(body, '*');
        *star = '\0';
        star = strstr(body, ",1499.9");
        CHECK(star != NULL);
        if (star) star[3] = '5'; /* 1499.9... -> 1459.9... */
        snprintf(changed, sizeof changed, "$%s*%08X\n", body,
                 (unsigned)magcal_device_crc32((const unsigned char *)body, strlen(body)));
        CHECK_STATUS(magcal_device_check_readback(line, strlen(line), changed, strlen(changed), &matches, NULL,
                                                  probs, sizeof probs, NULL),
                     MAGCAL_OK);
        CHECK(matches == 0 && strstr(probs, "b0 read back 1459.9") != NULL);
      }
    } else if (strcmp(golden_line, "bad") == 0) {
      /* Lines the receiver refuses: the host's reader refuses the broken frames too. */
      char *code = rest, *text = strchr(rest, ' ');
      size_t nf = 0;
      magcal_status s;
      *text++ = '\0';
      s = magcal_device_parse_line(text, strlen(text), NULL, NULL, 0, &nf);
      if (strcmp(code, "CRC") == 0 || strcmp(code, "VERSION") == 0 || strcmp(code, "LENGTH") == 0) CHECK(s == MAGCAL_PARSE_ERROR);
      bads++;
    } else if (strcmp(golden_line, "motioncal") == 0) {
      char *p = rest;
      double field_strength = strtod(p, &p), rot = 0;
      unsigned char pkt[68];
      char hex[137];
      int i;
      CHECK_STATUS(magcal_device_encode_motioncal(values, values + 4, NULL, field_strength, pkt, &rot), MAGCAL_OK);
      for (i = 0; i < 68; i++) snprintf(hex + 2 * i, 3, "%02x", pkt[i]);
      CHECK(strcmp(hex, p + 1) == 0);
      CHECK(fabs(rot) < 90);
      motioncal++;
    }
  }
  fclose(f);
  CHECK(cases == 3 && readbacks == 3 && bads >= 9 && motioncal == 1 && fallbacks == 1);
  check_numbers();
  check_errors();
  printf("device: %d cases, %d read-backs, %d bad lines, %d MotionCal packet\n", cases, readbacks, bads, motioncal);
  return TEST_SUMMARY("test_capi_device");
}
