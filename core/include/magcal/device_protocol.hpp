#pragma once
// The magcal device protocol (docs/device-protocol.md), versions 1 and 2: the bytes
// a host sends to store a calibration on a device (SET, GET) and the reading
// of what the device answers (ACK, NAK, CAL), plus MotionCal's 68-byte
// calibration packet. Plain functions over bytes and doubles, so that every
// host (C ABI, Python, the wasm build for the JS package) sends the same
// bytes; tests/data/device-protocol.golden pins them and
// examples/firmware/magcal_receiver.c is the reference device.
//
//     $MAGCAL,1,SET,<id>,<K00>,<K01>,<K10>,<K11>,<b0>,<b1>,<off>,<m0>,<m1>,<n0>,<n1>*<CRC>
//     $MAGCAL,2,SET,<id>,<the 11 numbers>,<order>,<C0>,<s1>,<c1>,...,<s_order>,<c_order>*<CRC>
//         version 2 adds the roll correction (magcal::RollCorrection, in
//         degrees: corrected = roll - (C0 + sum s_k sin k roll + c_k cos k roll))
//     $MAGCAL,1,GET*<CRC>
//     $MAGCAL,1,ACK,<id>,<packet CRC>*<CRC>          device: stored
//     $MAGCAL,1,NAK,<code>*<CRC>                     device: refused (nothing stored)
//     $MAGCAL,1,CAL,<id>,<packet CRC>,<K00>,...,<n1>*<CRC>   device: read-back
//
// <CRC> is CRC-32 (IEEE 802.3) of the bytes between '$' and '*' as 8
// upper-case hex digits. Numbers are written as ECMAScript's
// Number.prototype.toString writes them (the shortest decimal that reads
// back as the same double), so the JS encoder and this one agree byte for
// byte.
//
// Thread safety: every function is a pure function of its arguments.
// Untrusted input: parse_line() and check_readback() accept any bytes (a
// device's output) and report what is wrong instead of throwing; the
// encoders take host values and return an Error naming the bad one.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "magcal/apply.hpp"
#include "magcal/status.hpp"

namespace magcal::device {

// Protocol versions: 1 (K, b, the azimuth offset) and 2 (and the roll
// correction). A SET goes out in 2 only when it carries a correction
// (set_version()); every other line in 1, which every receiver reads.
constexpr int protocol_version = 1;
constexpr int protocol_version_correction = 2;
// Longest line (bytes, without '\n') a version-1 receiver must accept, and a
// version-2 one (28 numbers of up to 24 characters fit).
constexpr std::size_t max_line = 400;
constexpr std::size_t max_line_v2 = 800;
// Longest calibration id (1 to 32 of [A-Za-z0-9._-]).
constexpr std::size_t max_id = 32;

// CRC-32, IEEE 802.3: reflected polynomial 0xEDB88320, initial value and
// final xor 0xFFFFFFFF.
std::uint32_t crc32(const unsigned char* data, std::size_t n) noexcept;
std::uint32_t crc32(std::string_view text) noexcept;
// CRC-16 as Adafruit_Sensor_Calibration computes it (CRC-16/MODBUS:
// reflected 0xA001, initial 0xFFFF, no final xor).
std::uint16_t crc16(const unsigned char* data, std::size_t n) noexcept;

// `v` as ECMAScript's String(v): shortest round-trip digits, plain notation
// for 1e-7 < |v| < 1e21, otherwise "1.5e+21" / "1e-7"; -0 as "0". Only for
// finite v (NaN gives "NaN", infinities "Infinity" / "-Infinity").
std::string format_number(double v);

// What a device stores: h = K (h_m - b(psi)), K row-major, b in the input
// unit; with has_offset, b(psi) = b + m cos psi + n sin psi (m, n are sent
// as 0 without it); the roll correction (order 0: none), sent by version 2
// only, and checked by magcal::validate_correction().
struct DeviceCalibration {
  std::array<double, 4> K{};
  std::array<double, 2> b{};
  bool has_offset = false;
  std::array<double, 2> m{};
  std::array<double, 2> n{};
  RollCorrection correction;
};

// The 11 numbers of a SET line, as text, checked: every value finite, K not
// singular. invalid_argument naming the value otherwise.
Result<std::vector<std::string>> calibration_fields(const DeviceCalibration& cal);
// The correction's fields of a version-2 SET: order, C0, then s_k, c_k for
// k = 1..order (1 + 1 + 2 order texts; just "0" for no correction).
// invalid_argument or non_finite naming the term (validate_correction()).
Result<std::vector<std::string>> correction_fields(const RollCorrection& c);
// The calibration's default id: the CRC-32 of its 11 fields joined by ','
// (and, with a correction, its correction fields after them) as 8 hex
// digits, so one calibration has one id on every host and in either version.
Result<std::string> calibration_id(const DeviceCalibration& cal);
// True when `id` is 1 to 32 of [A-Za-z0-9._-].
bool valid_id(std::string_view id) noexcept;

struct SetPacket {
  std::string line;  // "$MAGCAL,1,SET,...*CRC\n"
  std::string id;    // the calibration id the line carries
  std::string crc;   // the line's CRC (8 hex digits): the one the ACK names
};
// The SET line storing `cal` in `version` (1: without the correction; 2:
// with it); id empty: calibration_id(cal).
Result<SetPacket> encode_set(const DeviceCalibration& cal, std::string_view id = {}, int version = protocol_version);

// Which version a host speaks to a device, and when it falls back. A host
// sends the version set_version() names; when that is 2 and the device
// answers NAK, fallback_after_nak() says whether to send the same
// calibration again in version 1 (the correction then stays on the host,
// and `note` says so for the user). Every host (C ABI, Python, the CLIs,
// the page) decides through these two, so they fall back alike.
enum class DeviceVersion {
  unknown,  // nothing heard from the device yet
  v1,       // it answered in version 1 only, or refused version 2
  v2,       // it answered in version 2 (announced it)
};
// The version the device speaks, from a message it sent (its version field).
DeviceVersion version_of(int message_version) noexcept;
// 1 without a correction or to a version-1 device, 2 otherwise.
int set_version(const DeviceCalibration& cal, DeviceVersion device) noexcept;
struct Fallback {
  bool retry_v1 = false;
  std::string note;  // for the user when retry_v1
};
// After a NAK `code` to a SET sent in `sent_version`: retry in version 1
// when version 2 was sent to a device not known to speak it and the code is
// one a version-1 receiver gives to a version-2 line: VERSION, and FORMAT
// (more fields than version 1 has) or LENGTH (longer than max_line) from a
// receiver older than version 2.
Fallback fallback_after_nak(int sent_version, DeviceVersion device, std::string_view code, int correction_order);
// The GET line (read-back request), with its '\n'.
std::string encode_get();
// `body` framed as "$body*CRC\n".
std::string frame(std::string_view body);

enum class LineKind {
  message,      // a well-formed magcal line: verb and fields are set
  not_magcal,   // not a magcal message at all (a device's sample output)
  bad_message,  // starts like one but is broken: error says how
};
struct DeviceMessage {
  LineKind kind = LineKind::not_magcal;
  int version = 0;                  // 1 or 2 for a message
  std::string error;                // for not_magcal and bad_message
  std::string verb;                 // "ACK", "NAK", "CAL", ...
  std::vector<std::string> fields;  // after the verb
};
// Reads one line a device sent, with or without a trailing "\r\n" / "\n".
// Checks the frame, the CRC and the version (1 or 2).
DeviceMessage parse_line(std::string_view line);

// What a NAK code means (CRC, FORMAT, VERSION, LENGTH, VALUE, VERB, EMPTY);
// nullptr for a code this host does not know.
const char* nak_meaning(std::string_view code) noexcept;
// The NAK codes nak_meaning() knows, in the table's order, ending with nullptr.
const char* const* nak_codes() noexcept;

struct ReadBack {
  bool ok = false;
  std::vector<std::string> problems;  // each names the field and both values
  std::vector<double> values;         // the numbers read back (11, and the correction's in version 2)
};
// Compares a read-back (a CAL message) with what was sent: the id, the
// packet CRC and each number (the 11, and in version 2 the correction's)
// within float precision (a device may store float):
// |got - sent| <= 2^-23 |sent| + FLT_MIN.
ReadBack check_readback(const DeviceMessage& reply, const SetPacket& sent);

struct MotionCalPacket {
  std::array<unsigned char, 68> bytes{};
  double dropped_rotation_deg = 0;  // the rotation R of K = R S left out
  std::array<double, 3> soft_iron{};  // S00, S01, S11 (S symmetric)
};
// A calibration without azimuth offset as MotionCal's 68-byte packet, as
// Adafruit_Sensor_Calibration stores it: 0x75 0x54, 16 float32 little
// endian (accel zero-g [3], gyro zero-rate [3], hard iron [3], field
// strength, soft iron 00, 11, 22, 01, 02, 12), CRC-16 of the first 66 bytes
// low byte first. K = R S (polar decomposition): S is sent, R only turns the
// roll by a constant. field_strength finite and > 0. invalid_argument for a
// calibration with an azimuth offset, a singular K or a value no float holds.
Result<MotionCalPacket> encode_motioncal(const DeviceCalibration& cal, double field_strength);

}  // namespace magcal::device
