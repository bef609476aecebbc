/* Reference receiver of the magcal device protocol; see magcal_receiver.h. */
#include "magcal_receiver.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* strtof for float builds: a double parsed then rounded could differ from
 * the nearest float in a double-rounding case. */
#define MAGCAL_FW_IS_FLOAT (sizeof(magcal_fw_real) == sizeof(float))

static const char HEX[] = "0123456789ABCDEF";

uint32_t magcal_fw_crc32(const unsigned char *p, size_t n) {
  uint32_t c = 0xFFFFFFFFu;
  size_t i;
  int k;
  for (i = 0; i < n; i++) {
    c ^= p[i];
    for (k = 0; k < 8; k++) c = (c & 1u) ? (0xEDB88320u ^ (c >> 1)) : (c >> 1);
  }
  return c ^ 0xFFFFFFFFu;
}

static void hex8(uint32_t v, char out[9]) {
  int i;
  for (i = 7; i >= 0; i--) {
    out[i] = HEX[v & 0xFu];
    v >>= 4;
  }
  out[8] = '\0';
}

void magcal_fw_init(magcal_fw_receiver *rx) {
  memset(rx, 0, sizeof *rx);
}

/* Frames body as "$body*CRC\n" into out; returns the length, 0 if it does not fit. */
static size_t frame(const char *body, char *out, size_t cap) {
  size_t n = strlen(body);
  char crc[9];
  if (n + 12 > cap) return 0;
  hex8(magcal_fw_crc32((const unsigned char *)body, n), crc);
  out[0] = '$';
  memcpy(out + 1, body, n);
  out[n + 1] = '*';
  memcpy(out + n + 2, crc, 8);
  out[n + 10] = '\n';
  out[n + 11] = '\0';
  return n + 11;
}

/* A reply goes out in the version of the line it answers (1 when that is
 * not known or not spoken), so a version-1 host reads every answer to it. */
static size_t nak(int version, const char *code, char *out, size_t cap) {
  char body[32];
  snprintf(body, sizeof body, "MAGCAL,%d,NAK,%s", version, code);
  return frame(body, out, cap);
}

/* The version field of "$MAGCAL,<v>,...": 1 or 2 when this receiver speaks
 * it, 0 for any other text (read from the line's first bytes, so that a
 * line too long or with too many fields is still told apart by version). */
static int line_version(const char *s, size_t len) {
  if (len < 10 || (s[9] != ',' && s[9] != '*')) return 0;
  if (s[8] == '1') return 1;
  if (MAGCAL_FW_PROTOCOL >= 2 && s[8] == '2') return 2;
  return 0;
}

/* One number field [s, e): fully read, finite. */
static int read_real(const char *s, const char *e, magcal_fw_real *v) {
  char buf[64];
  char *end;
  size_t n = (size_t)(e - s);
  if (n == 0 || n >= sizeof buf) return -1;
  memcpy(buf, s, n);
  buf[n] = '\0';
  if (MAGCAL_FW_IS_FLOAT) *v = (magcal_fw_real)strtof(buf, &end);
  else *v = (magcal_fw_real)strtod(buf, &end);
  if (end != buf + n) return -1;
  return 0;
}

static int id_ok(const char *s, size_t n) {
  size_t i;
  if (n < 1 || n > 32) return 0;
  for (i = 0; i < n; i++) {
    char c = s[i];
    if (!((c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '.' || c == '_' || c == '-')) return 0;
  }
  return 1;
}

static int real_finite(magcal_fw_real v) {
  return isfinite((double)v);
}

/* A whole number 0..MAGCAL_FW_CORRECTION_MAX written as one digit. */
static int read_order(const char *s, const char *e, int *order) {
  if (e - s != 1 || s[0] < '0' || s[0] > '0' + MAGCAL_FW_CORRECTION_MAX) return -1;
  *order = s[0] - '0';
  return 0;
}

/* The host library's rule for a correction (magcal::validate_correction):
 * terms within +-180 deg, slope sum k hypot(s_k, c_k) pi/180 within 0.5. */
static int correction_ok(const magcal_fw_calibration *c) {
  double slope = 0;
  int k;
  if (!(fabs((double)c->correction_c0) <= 180)) return 0;
  for (k = 0; k < c->correction_order; k++) {
    const double a = (double)c->correction_s[k], b = (double)c->correction_c[k];
    if (!(fabs(a) <= 180 && fabs(b) <= 180)) return 0;
    slope += (k + 1) * hypot(a, b) * (3.14159265358979323846 / 180.0); /* as the library sums it */
  }
  return slope <= 0.5;
}

/* Appends ",%.*g" of v to body at *n (nothing once it is full). */
static void put_real(char *body, size_t cap, int *n, int digits, magcal_fw_real v) {
  if (*n >= 0 && (size_t)*n < cap) {
    int k = snprintf(body + *n, cap - (size_t)*n, ",%.*g", digits, (double)v);
    *n = k < 0 ? -1 : *n + k;
  }
}

/* The read-back: CAL with the stored id, CRC and values, in the version the
 * calibration came in (version 2 with the correction's fields). */
static size_t readback(const magcal_fw_receiver *rx, char *out, size_t cap) {
  char body[MAGCAL_FW_REPLY_MAX];
  const magcal_fw_calibration *c = &rx->cal;
  const int digits = MAGCAL_FW_IS_FLOAT ? 9 : 17; /* enough to read back the same value */
  int n = snprintf(body, sizeof body, "MAGCAL,%d,CAL,%s,%s", c->version, c->id, c->crc);
  int k;
  put_real(body, sizeof body, &n, digits, c->K[0][0]);
  put_real(body, sizeof body, &n, digits, c->K[0][1]);
  put_real(body, sizeof body, &n, digits, c->K[1][0]);
  put_real(body, sizeof body, &n, digits, c->K[1][1]);
  put_real(body, sizeof body, &n, digits, c->b[0]);
  put_real(body, sizeof body, &n, digits, c->b[1]);
  if (n >= 0 && (size_t)n < sizeof body) n += snprintf(body + n, sizeof body - (size_t)n, ",%d", c->has_offset);
  put_real(body, sizeof body, &n, digits, c->m[0]);
  put_real(body, sizeof body, &n, digits, c->m[1]);
  put_real(body, sizeof body, &n, digits, c->n[0]);
  put_real(body, sizeof body, &n, digits, c->n[1]);
  if (c->version >= 2) {
    if (n >= 0 && (size_t)n < sizeof body) n += snprintf(body + n, sizeof body - (size_t)n, ",%d", c->correction_order);
    if (c->correction_order > 0) put_real(body, sizeof body, &n, digits, c->correction_c0);
    for (k = 0; k < c->correction_order; k++) {
      put_real(body, sizeof body, &n, digits, c->correction_s[k]);
      put_real(body, sizeof body, &n, digits, c->correction_c[k]);
    }
  }
  if (n < 0 || (size_t)n >= sizeof body) return nak(c->version, "LENGTH", out, cap);
  return frame(body, out, cap);
}

#define MAGCAL_FW_FIELDS_MAX (4 + 11 + 2 + 2 * MAGCAL_FW_CORRECTION_MAX)

/* Refuses a SET: counted, nothing stored. */
static size_t refuse(magcal_fw_receiver *rx, int version, const char *code, char *out, size_t cap) {
  rx->rejected++;
  return nak(version, code, out, cap);
}

/* The numbers of a SET whose fields f[0..nf) are checked for count, into c.
 * Returns NULL or the NAK code. */
static const char *read_set(const char *const *f, const char *const *fe, size_t nf, int version,
                            magcal_fw_calibration *c) {
  magcal_fw_real v[11 + 1 + 2 * MAGCAL_FW_CORRECTION_MAX];
  size_t i, count = 11;
  if (nf < 15 || !id_ok(f[3], (size_t)(fe[3] - f[3]))) return "FORMAT";
  if (version == 1 && nf != 15) return "FORMAT";
  if (version == 2) {
    if (nf < 16 || read_order(f[15], fe[15], &c->correction_order) != 0) return "FORMAT";
    if (nf != (c->correction_order > 0 ? 17 + 2 * (size_t)c->correction_order : 16)) return "FORMAT";
    if (c->correction_order > 0) count = 12 + 2 * (size_t)c->correction_order;
  }
  for (i = 0; i < count; i++) {
    const size_t at = i < 11 ? 4 + i : 5 + i; /* the order's field is not a real */
    if (read_real(f[at], fe[at], &v[i]) != 0) return "FORMAT";
  }
  if (!(fe[10] - f[10] == 1 && (f[10][0] == '0' || f[10][0] == '1'))) return "FORMAT";
  for (i = 0; i < count; i++)
    if (!real_finite(v[i])) return "VALUE";
  {
    const double det = (double)v[0] * (double)v[3] - (double)v[1] * (double)v[2];
    if (!(det != 0.0 && isfinite(det))) return "VALUE";
  }
  /* Without the offset model m and n are 0, as every host writes them. */
  if (f[10][0] == '0' && (v[7] != 0 || v[8] != 0 || v[9] != 0 || v[10] != 0)) return "VALUE";
  c->K[0][0] = v[0], c->K[0][1] = v[1], c->K[1][0] = v[2], c->K[1][1] = v[3];
  c->b[0] = v[4], c->b[1] = v[5];
  c->has_offset = f[10][0] == '1';
  c->m[0] = v[7], c->m[1] = v[8], c->n[0] = v[9], c->n[1] = v[10];
  if (c->correction_order > 0) {
    int k;
    c->correction_c0 = v[11];
    for (k = 0; k < c->correction_order; k++) {
      c->correction_s[k] = v[12 + 2 * k];
      c->correction_c[k] = v[13 + 2 * k];
    }
    if (!correction_ok(c)) return "VALUE";
  }
  c->version = version;
  memcpy(c->id, f[3], (size_t)(fe[3] - f[3]));
  return NULL;
}

/* A complete line "$...*CRC" (no '\n', NUL-terminated) -> the reply. */
static size_t handle(magcal_fw_receiver *rx, char *out, size_t cap) {
  char *s = rx->line;
  size_t len = rx->len;
  const char *f[MAGCAL_FW_FIELDS_MAX];
  const char *fe[MAGCAL_FW_FIELDS_MAX];
  size_t nf = 0;
  char *star, *p;
  char want[9];
  const char *code;
  int version;
  magcal_fw_calibration c;
  if (len > 0 && s[len - 1] == '\r') s[--len] = '\0';
  if (len < 8 || memcmp(s, "$MAGCAL,", 8) != 0) return 0; /* not for us */
  star = strrchr(s, '*');
  if (!star || (size_t)(s + len - star) != 9) return nak(1, "FORMAT", out, cap);
  hex8(magcal_fw_crc32((const unsigned char *)s + 1, (size_t)(star - s - 1)), want);
  if (memcmp(star + 1, want, 8) != 0) return nak(1, "CRC", out, cap);
  version = line_version(s, len);
  if (version == 0) return nak(1, "VERSION", out, cap);
  /* Fields between '$' and '*'. */
  p = s + 1;
  for (;;) {
    char *comma = memchr(p, ',', (size_t)(star - p));
    if (nf == MAGCAL_FW_FIELDS_MAX) return nak(version, "FORMAT", out, cap);
    f[nf] = p;
    fe[nf] = comma ? comma : star;
    nf++;
    if (!comma) break;
    p = comma + 1;
  }
  if (nf < 3) return nak(version, "FORMAT", out, cap);
#define VERB_IS(w) ((size_t)(fe[2] - f[2]) == strlen(w) && memcmp(f[2], w, strlen(w)) == 0)
  if (VERB_IS("GET")) {
    if (nf != 3) return nak(version, "FORMAT", out, cap);
    if (!rx->stored) return nak(version, "EMPTY", out, cap);
    return readback(rx, out, cap);
  }
  if (!VERB_IS("SET")) return nak(version, "VERB", out, cap);
#undef VERB_IS
  memset(&c, 0, sizeof c);
  code = read_set(f, fe, nf, version, &c);
  if (code) return refuse(rx, version, code, out, cap);
  memcpy(c.crc, star + 1, 8);
  rx->cal = c;
  rx->stored = 1;
  rx->accepted++;
  {
    char body[64];
    snprintf(body, sizeof body, "MAGCAL,%d,ACK,%s,%s", version, c.id, c.crc);
    return frame(body, out, cap);
  }
}

size_t magcal_fw_feed(magcal_fw_receiver *rx, unsigned char byte, char *out, size_t cap) {
  size_t r;
  if (cap < MAGCAL_FW_REPLY_MAX) return 0;
  if (byte == '$') {
    /* A new line; one cut short before it is dropped unanswered. */
    rx->in_line = 1;
    rx->overflow = 0;
    rx->len = 0;
    rx->line[rx->len++] = '$';
    return 0;
  }
  if (!rx->in_line) return 0;
  if (byte == '\n') {
    rx->in_line = 0;
    if (rx->overflow) {
      rx->overflow = 0;
      rx->len = 0;
      if (memcmp(rx->line, "$MAGCAL,", 8) != 0) return 0;
      rx->rejected++;
      /* A version this receiver does not speak is told as such, however long. */
      if (line_version(rx->line, MAGCAL_FW_LINE_MAX) == 0) return nak(1, "VERSION", out, cap);
      return nak(line_version(rx->line, MAGCAL_FW_LINE_MAX), "LENGTH", out, cap);
    }
    rx->line[rx->len] = '\0';
    r = handle(rx, out, cap);
    rx->len = 0;
    return r;
  }
  if (rx->len >= MAGCAL_FW_LINE_MAX) {
    rx->overflow = 1; /* the first MAGCAL_FW_LINE_MAX bytes are kept, to know whether it was ours */
    return 0;
  }
  rx->line[rx->len++] = (char)byte;
  return 0;
}

int magcal_fw_apply(const magcal_fw_calibration *cal, magcal_fw_real hx, magcal_fw_real hy,
                    int use_heading, magcal_fw_real heading_deg, magcal_fw_real out[2]) {
  magcal_fw_real bx = cal->b[0], by = cal->b[1], dx, dy;
  if (!real_finite(hx) || !real_finite(hy) || (use_heading && cal->has_offset && !real_finite(heading_deg))) {
    out[0] = out[1] = (magcal_fw_real)NAN;
    return -1;
  }
  if (use_heading && cal->has_offset) {
    const double psi = (double)heading_deg * 3.14159265358979323846 / 180.0;
    const magcal_fw_real c = (magcal_fw_real)cos(psi), s = (magcal_fw_real)sin(psi);
    bx += cal->m[0] * c + cal->n[0] * s;
    by += cal->m[1] * c + cal->n[1] * s;
  }
  dx = hx - bx;
  dy = hy - by;
  out[0] = cal->K[0][0] * dx + cal->K[0][1] * dy;
  out[1] = cal->K[1][0] * dx + cal->K[1][1] * dy;
  return 0;
}

static uint16_t crc16(const unsigned char *p, size_t n) {
  uint16_t c = 0xFFFFu;
  size_t i;
  int k;
  for (i = 0; i < n; i++) {
    c ^= p[i];
    for (k = 0; k < 8; k++) c = (c & 1u) ? (uint16_t)((c >> 1) ^ 0xA001u) : (uint16_t)(c >> 1);
  }
  return c;
}

static float le_float(const unsigned char *p) {
  uint32_t u = (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
  float f;
  memcpy(&f, &u, sizeof f);
  return f;
}

int magcal_fw_motioncal(const unsigned char pkt[68], magcal_fw_calibration *cal) {
  float v[16];
  int i;
  magcal_fw_calibration c;
  if (pkt[0] != 0x75 || pkt[1] != 0x54 || crc16(pkt, 68) != 0) return -1;
  for (i = 0; i < 16; i++) {
    v[i] = le_float(pkt + 2 + 4 * i);
    if (!isfinite(v[i])) return -1;
  }
  memset(&c, 0, sizeof c);
  c.b[0] = v[6], c.b[1] = v[7];
  c.K[0][0] = v[10], c.K[1][1] = v[11], c.K[0][1] = c.K[1][0] = v[13];
  memcpy(c.id, "motioncal", 10);
  hex8(magcal_fw_crc32(pkt, 68), c.crc);
  *cal = c;
  return 0;
}

magcal_fw_real magcal_fw_corrected_roll(const magcal_fw_calibration *cal, magcal_fw_real roll_deg) {
  const double r = (double)roll_deg * 3.14159265358979323846 / 180.0;
  double sum, out;
  int k;
  if (cal->correction_order <= 0 || !real_finite(roll_deg)) return roll_deg;
  sum = (double)cal->correction_c0;
  for (k = 1; k <= cal->correction_order; k++)
    sum += (double)cal->correction_s[k - 1] * sin(k * r) + (double)cal->correction_c[k - 1] * cos(k * r);
  out = fmod((double)roll_deg - sum, 360.0);
  if (out <= -180.0) out += 360.0;
  if (out > 180.0) out -= 360.0;
  return (magcal_fw_real)out;
}
