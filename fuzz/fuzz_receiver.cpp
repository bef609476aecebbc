// The firmware's reference receiver (examples/firmware/magcal_receiver.c,
// the double build of version 2) fed arbitrary bytes: whole lines, lines
// cut or run together, noise between them. The input is split at 0xFF
// bytes into chunks; each chunk is fed as it is, and every other one is
// first turned into a well-framed line (its CRC fixed) so that the fuzzer
// reaches the field checks behind the CRC.
//
// Invariants (abort() on violation), checked after every byte:
// - a reply is one framed line ("$MAGCAL,<1|2>,<ACK|NAK|CAL>,...*CRC\n")
//   whose CRC the core's parse_line() accepts, within MAGCAL_FW_REPLY_MAX;
// - whenever the receiver stores a calibration, the core's encoder accepts
//   it (encode_set with its id and version succeeds: finite, K not
//   singular, a valid id, a correction within the core's limits, the line
//   within the version's length): it never stores what no host would send;
// - the core's line for the stored values, fed to a fresh receiver, is
//   stored with the same values, id and version (the stored calibration
//   survives a round trip through the one encoder).
// ASan and UBSan (scripts/fuzz.sh) catch any read or write past a buffer.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "magcal/device_protocol.hpp"

extern "C" {
#include "magcal_receiver.h"
}

namespace dev = magcal::device;

namespace {

[[noreturn]] void violated(const char* what, const std::string& detail) {
  std::fprintf(stderr, "invariant violated: %s: %s\n", what, detail.c_str());
  std::abort();
}

dev::DeviceCalibration core_calibration(const magcal_fw_calibration& c) {
  dev::DeviceCalibration d;
  d.K = {c.K[0][0], c.K[0][1], c.K[1][0], c.K[1][1]};
  d.b = {c.b[0], c.b[1]};
  d.has_offset = c.has_offset != 0;
  d.m = {c.m[0], c.m[1]};
  d.n = {c.n[0], c.n[1]};
  d.correction.order = c.correction_order;
  d.correction.constant_deg = c.correction_c0;
  for (int k = 0; k < c.correction_order; ++k) {
    d.correction.sin_deg[k] = c.correction_s[k];
    d.correction.cos_deg[k] = c.correction_c[k];
  }
  return d;
}

// Equal values (== , so -0 and 0 are one value: the core writes both as "0").
bool same(const magcal_fw_calibration& a, const magcal_fw_calibration& b) {
  bool eq = a.has_offset == b.has_offset && a.version == b.version && a.correction_order == b.correction_order &&
            std::strcmp(a.id, b.id) == 0 && a.correction_c0 == b.correction_c0;
  for (int i = 0; i < 4; ++i) eq = eq && (&a.K[0][0])[i] == (&b.K[0][0])[i];
  for (int i = 0; i < 2; ++i) eq = eq && a.b[i] == b.b[i] && a.m[i] == b.m[i] && a.n[i] == b.n[i];
  for (int k = 0; k < a.correction_order; ++k)
    eq = eq && a.correction_s[k] == b.correction_s[k] && a.correction_c[k] == b.correction_c[k];
  return eq;
}

void check_reply(const char* r, std::size_t n) {
  if (n >= MAGCAL_FW_REPLY_MAX) violated("reply length", std::to_string(n));
  const std::string line(r, n);
  if (line.back() != '\n') violated("reply without newline", line);
  const dev::DeviceMessage m = dev::parse_line(line);
  if (m.kind != dev::LineKind::message) violated("reply the core cannot read", line + " (" + m.error + ")");
  if (m.verb != "ACK" && m.verb != "NAK" && m.verb != "CAL") violated("reply verb", line);
}

void check_stored(const magcal_fw_calibration& c) {
  const dev::DeviceCalibration d = core_calibration(c);
  const auto p = dev::encode_set(d, c.id, c.version);
  if (!p.ok()) violated("stored a calibration the core would not send", p.error.message);
  magcal_fw_receiver fresh;
  magcal_fw_init(&fresh);
  char r[MAGCAL_FW_REPLY_MAX];
  for (char ch : p.value.line) magcal_fw_feed(&fresh, static_cast<unsigned char>(ch), r, sizeof r);
  if (!fresh.stored) violated("the core's line for the stored values is refused", p.value.line);
  if (!same(fresh.cal, c)) violated("the stored values change through the core's encoder", p.value.line);
}

// `chunk` as a framed line: "$" + body + "*" + the body's CRC + "\n".
std::string framed(const std::string& chunk) {
  std::string body = chunk;
  for (char& ch : body)
    if (ch == '\n' || ch == '$' || ch == '*') ch = ',';
  if (body.compare(0, 7, "MAGCAL,") != 0) body = "MAGCAL," + body;
  return dev::frame(body);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  magcal_fw_receiver rx;
  magcal_fw_init(&rx);
  char reply[MAGCAL_FW_REPLY_MAX];
  std::vector<std::string> chunks(1);
  for (std::size_t i = 0; i < size; ++i) {
    if (data[i] == 0xFF) chunks.emplace_back();
    else chunks.back() += static_cast<char>(data[i]);
  }
  for (std::size_t k = 0; k < chunks.size(); ++k) {
    const std::string bytes = k % 2 == 1 ? framed(chunks[k]) : chunks[k];
    for (char ch : bytes) {
      const unsigned long before = rx.accepted;
      const std::size_t n = magcal_fw_feed(&rx, static_cast<unsigned char>(ch), reply, sizeof reply);
      if (n) check_reply(reply, n);
      if (rx.accepted != before) check_stored(rx.cal);
    }
  }
  return 0;
}
