#pragma once
// The magcal device protocol (docs/device-protocol.md), version 1: the bytes
// a host sends to store a calibration on a device (SET, GET) and the reading
// of what the device answers (ACK, NAK, CAL), plus MotionCal's 68-byte
// calibration packet. Plain functions over bytes and doubles, so that every
// host (C ABI, Python, the wasm build for the JS package) sends the same
// bytes; tests/data/device-protocol.golden pins them and
// examples/firmware/magcal_receiver.c is the reference device.
//
//     $MAGCAL,1,SET,<id>,<K00>,<K01>,<K10>,<K11>,<b0>,<b1>,<off>,<m0>,<m1>,<n0>,<n1>*<CRC>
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

#include "magcal/status.hpp"

namespace magcal::device {

// Protocol version written in every line.
constexpr int protocol_version = 1;
// Longest line (bytes, without '\n') a receiver must accept.
constexpr std::size_t max_line = 400;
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
// as 0 without it).
struct DeviceCalibration {
  std::array<double, 4> K{};
  std::array<double, 2> b{};
  bool has_offset = false;
  std::array<double, 2> m{};
  std::array<double, 2> n{};
};

// The 11 numbers of a SET line, as text, checked: every value finite, K not
// singular. invalid_argument naming the value otherwise.
Result<std::vector<std::string>> calibration_fields(const DeviceCalibration& cal);
// The calibration's default id: the CRC-32 of its 11 fields joined by ','
// as 8 hex digits, so one calibration has one id on every host.
Result<std::string> calibration_id(const DeviceCalibration& cal);
// True when `id` is 1 to 32 of [A-Za-z0-9._-].
bool valid_id(std::string_view id) noexcept;

struct SetPacket {
  std::string line;  // "$MAGCAL,1,SET,...*CRC\n"
  std::string id;    // the calibration id the line carries
  std::string crc;   // the line's CRC (8 hex digits): the one the ACK names
};
// The SET line storing `cal`; id empty: calibration_id(cal).
Result<SetPacket> encode_set(const DeviceCalibration& cal, std::string_view id = {});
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
  std::string error;                // for not_magcal and bad_message
  std::string verb;                 // "ACK", "NAK", "CAL", ...
  std::vector<std::string> fields;  // after the verb
};
// Reads one line a device sent, with or without a trailing "\r\n" / "\n".
// Checks the frame, the CRC and the version.
DeviceMessage parse_line(std::string_view line);

// What a NAK code means (CRC, FORMAT, VERSION, LENGTH, VALUE, VERB, EMPTY);
// nullptr for a code this host does not know.
const char* nak_meaning(std::string_view code) noexcept;

struct ReadBack {
  bool ok = false;
  std::vector<std::string> problems;  // each names the field and both values
  std::vector<double> values;         // the 11 numbers read back (empty unless a CAL with 13 fields)
};
// Compares a read-back (a CAL message) with what was sent: the id, the
// packet CRC and each of the 11 numbers within float precision (a device
// may store float): |got - sent| <= 2^-23 |sent| + FLT_MIN.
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
