/*
 * Reference receiver of the magcal device protocol (docs/device-protocol.md),
 * for firmware: C99, no heap, no global state, float or double.
 *
 *   magcal_fw_receiver rx;
 *   char reply[MAGCAL_FW_REPLY_MAX];
 *   magcal_fw_init(&rx);
 *   for each byte c read from the UART:
 *       size_t n = magcal_fw_feed(&rx, c, reply, sizeof reply);
 *       if (n) uart_write(reply, n);          // ACK, NAK or the read-back
 *   if (rx.stored) magcal_fw_apply(&rx.cal, hx, hy, 0, 0, h);  // h = K (h_m - b)
 *
 * Define MAGCAL_FW_REAL as float (default double) before including this
 * header, and compile magcal_receiver.c with the same definition.
 * MAGCAL_FW_PROTOCOL (default 2) is the highest protocol version the
 * receiver speaks: 2 stores the roll correction of a version-2 SET (and
 * still takes version 1); 1 builds a version-1 receiver (smaller buffers),
 * which answers NAK,VERSION to any line of another version.
 *
 *   if (rx.stored) roll = magcal_fw_corrected_roll(&rx.cal, roll);
 *
 * Untrusted input: every byte from the link may be anything; a line is
 * stored only when its CRC-32, its version, its field count and every number
 * (finite, fully read, K non-singular; the correction's order 0 to 8, its
 * terms within +-180 deg and its slope within 0.5, the host library's
 * limits) are right, and nothing is stored otherwise. Thread safety: one receiver per link; no shared state.
 */
#ifndef MAGCAL_RECEIVER_H
#define MAGCAL_RECEIVER_H

#include <stddef.h>
#include <stdint.h>

#ifndef MAGCAL_FW_REAL
#define MAGCAL_FW_REAL double
#endif
typedef MAGCAL_FW_REAL magcal_fw_real;

#ifdef __cplusplus
extern "C" {
#endif

#ifndef MAGCAL_FW_PROTOCOL
#define MAGCAL_FW_PROTOCOL 2
#endif
#if MAGCAL_FW_PROTOCOL != 1 && MAGCAL_FW_PROTOCOL != 2
#error "MAGCAL_FW_PROTOCOL must be 1 or 2"
#endif
/* Highest order of the roll correction (the host library's limit). */
#define MAGCAL_FW_CORRECTION_MAX 8
#if MAGCAL_FW_PROTOCOL == 2
/* Longest line accepted, without '\n' (magcal::device::max_line_v2). */
#define MAGCAL_FW_LINE_MAX 800
/* Room a reply needs, with its '\n' and a terminating NUL. */
#define MAGCAL_FW_REPLY_MAX 848
#else
/* Longest line accepted, without '\n' (magcal::device::max_line). */
#define MAGCAL_FW_LINE_MAX 400
#define MAGCAL_FW_REPLY_MAX 448
#endif

typedef struct {
  magcal_fw_real K[2][2]; /* h = K (h_m - b(psi)) */
  magcal_fw_real b[2];    /* input unit (ADC counts) */
  int has_offset;         /* 1: b(psi) = b + m cos psi + n sin psi */
  magcal_fw_real m[2], n[2];
  char id[33];            /* calibration id, NUL-terminated */
  char crc[9];            /* CRC-32 of the SET line that stored it, 8 hex digits */
  int version;            /* protocol version of that SET line (1 or 2) */
  /* Roll correction, degrees (order 0: none): the term subtracted from the
   * calibrated roll r is c0 + sum_k s[k-1] sin(k r) + c[k-1] cos(k r). */
  int correction_order;
  magcal_fw_real correction_c0;
  magcal_fw_real correction_s[MAGCAL_FW_CORRECTION_MAX], correction_c[MAGCAL_FW_CORRECTION_MAX];
} magcal_fw_calibration;

typedef struct {
  char line[MAGCAL_FW_LINE_MAX + 1];
  size_t len;
  int in_line;  /* inside a line that started with '$' */
  int overflow; /* the current line is longer than MAGCAL_FW_LINE_MAX */
  int stored;   /* cal holds a calibration */
  magcal_fw_calibration cal;
  unsigned long accepted, rejected; /* SET lines stored / refused */
} magcal_fw_receiver;

void magcal_fw_init(magcal_fw_receiver *rx);

/*
 * Feeds one received byte. When it ends a magcal line ('\n'), the reply
 * (ACK, NAK or CAL, with '\n') is written into out and its length returned;
 * otherwise 0. A '$' starts a new line (a line cut short is dropped); bytes
 * outside a '$' line (the device's own output echoed, noise) are ignored.
 * cap must be at least MAGCAL_FW_REPLY_MAX.
 */
size_t magcal_fw_feed(magcal_fw_receiver *rx, unsigned char byte, char *out, size_t cap);

/*
 * h = K (h_m - b(psi)); psi (degrees) used only when use_heading and the
 * calibration has an azimuth offset. Returns 0, or -1 when an input is not
 * finite (out is then NaN).
 */
int magcal_fw_apply(const magcal_fw_calibration *cal, magcal_fw_real hx, magcal_fw_real hy,
                    int use_heading, magcal_fw_real heading_deg, magcal_fw_real out[2]);

/*
 * The calibrated roll (degrees) with the stored correction applied, wrapped
 * to (-180, 180]; the roll itself when there is none. NaN stays NaN.
 */
magcal_fw_real magcal_fw_corrected_roll(const magcal_fw_calibration *cal, magcal_fw_real roll_deg);

/* CRC-32 (IEEE 802.3, reflected 0xEDB88320, init and xorout 0xFFFFFFFF). */
uint32_t magcal_fw_crc32(const unsigned char *p, size_t n);

/*
 * MotionCal's 68-byte packet (0x75 0x54, 16 little-endian float32, CRC-16
 * 0xA001 low byte first), as Adafruit_Sensor_Calibration reads it, into a
 * 2-D calibration: b = hard iron x, y; K = the soft iron's upper-left 2x2.
 * Returns 0, or -1 (header, CRC or a non-finite value): cal unchanged.
 */
int magcal_fw_motioncal(const unsigned char pkt[68], magcal_fw_calibration *cal);

#ifdef __cplusplus
}
#endif
#endif /* MAGCAL_RECEIVER_H */
