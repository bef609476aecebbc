// The magcal device protocol (magcal/device_protocol.hpp): the one encoder
// and reader of the host side, so the bytes do not depend on the host.
#include "magcal/device_protocol.hpp"

#include "util/shortest_decimal.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

namespace magcal::device {

namespace {

constexpr std::array<std::uint32_t, 256> make_crc32_table() {
  std::array<std::uint32_t, 256> t{};
  for (std::uint32_t n = 0; n < 256; ++n) {
    std::uint32_t c = n;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    t[n] = c;
  }
  return t;
}
constexpr std::array<std::uint32_t, 256> crc32_table = make_crc32_table();

std::string hex8(std::uint32_t v) {
  char buf[9];
  std::snprintf(buf, sizeof buf, "%08X", static_cast<unsigned>(v));
  return std::string(buf, 8);
}

bool is_hex8(std::string_view s) {
  if (s.size() != 8) return false;
  for (char c : s)
    if (!((c >= '0' && c <= '9') || (c >= 'A' && c <= 'F'))) return false;
  return true;
}

std::vector<std::string> split(std::string_view s, char sep) {
  std::vector<std::string> out;
  std::size_t at = 0;
  for (;;) {
    const std::size_t k = s.find(sep, at);
    if (k == std::string_view::npos) {
      out.emplace_back(s.substr(at));
      return out;
    }
    out.emplace_back(s.substr(at, k - at));
    at = k + 1;
  }
}

template <class T>
Result<T> invalid(std::string message) {
  return Result<T>::failure(Status::invalid_argument, std::move(message));
}

}  // namespace

std::uint32_t crc32(const unsigned char* data, std::size_t n) noexcept {
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < n; ++i) c = crc32_table[(c ^ data[i]) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

std::uint32_t crc32(std::string_view text) noexcept {
  return crc32(reinterpret_cast<const unsigned char*>(text.data()), text.size());
}

std::uint16_t crc16(const unsigned char* data, std::size_t n) noexcept {
  std::uint32_t c = 0xFFFFu;
  for (std::size_t i = 0; i < n; ++i) {
    c ^= data[i];
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? (c >> 1) ^ 0xA001u : c >> 1;
  }
  return static_cast<std::uint16_t>(c & 0xFFFFu);
}

std::string format_number(double v) {
  if (std::isnan(v)) return "NaN";
  if (std::isinf(v)) return v > 0 ? "Infinity" : "-Infinity";
  if (v == 0) return "0";
  // Shortest round-trip digits, the closest of the shortest (as ECMAScript's
  // Number::toString picks them), then ECMAScript's layout.
  const detail::ShortestDecimal d = detail::shortest_decimal(std::fabs(v));
  const std::string digits(d.digits, static_cast<std::size_t>(d.count));
  const int k = static_cast<int>(digits.size());
  const int n = d.exponent + 1;  // value = 0.digits * 10^n
  std::string out = v < 0 ? "-" : "";
  if (k <= n && n <= 21) {
    out += digits;
    out.append(static_cast<std::size_t>(n - k), '0');
  } else if (0 < n && n <= 21) {
    out += digits.substr(0, static_cast<std::size_t>(n));
    out += '.';
    out += digits.substr(static_cast<std::size_t>(n));
  } else if (-6 < n && n <= 0) {
    out += "0.";
    out.append(static_cast<std::size_t>(-n), '0');
    out += digits;
  } else {
    const int e = n - 1;
    out += digits[0];
    if (k > 1) {
      out += '.';
      out += digits.substr(1);
    }
    out += e >= 0 ? "e+" : "e-";
    out += std::to_string(e >= 0 ? e : -e);
  }
  return out;
}

Result<std::vector<std::string>> calibration_fields(const DeviceCalibration& cal) {
  using R = Result<std::vector<std::string>>;
  // Names as the JS encoder reports them (js/src/device/protocol.js).
  static const char* const names[11] = {"K[0][0]", "K[0][1]", "K[1][0]", "K[1][1]", "b[0]", "b[1]", "",
                                        "azimuthOffset.m[0]", "azimuthOffset.m[1]", "azimuthOffset.n[0]",
                                        "azimuthOffset.n[1]"};
  const double off = cal.has_offset ? 1.0 : 0.0;
  const double v[11] = {cal.K[0], cal.K[1], cal.K[2], cal.K[3], cal.b[0], cal.b[1], off,
                        cal.m[0], cal.m[1], cal.n[0], cal.n[1]};
  std::vector<std::string> f;
  f.reserve(11);
  for (int i = 0; i < 11; ++i) {
    // Without an offset model m and n are sent as 0 whatever the struct holds.
    const double x = (i >= 7 && !cal.has_offset) ? 0.0 : v[i];
    if (!std::isfinite(x)) return R::failure(Status::invalid_argument, std::string(names[i]) + " must be a finite number, got " + format_number(x));
    f.push_back(format_number(x));
  }
  const double det = cal.K[0] * cal.K[3] - cal.K[1] * cal.K[2];
  if (!(std::isfinite(det) && det != 0))
    return R::failure(Status::invalid_argument, "calibration.K is singular (det K = 0): it cannot be stored");
  return R::success(std::move(f));
}

static std::string join(const std::vector<std::string>& f) {
  std::string s;
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (i) s += ',';
    s += f[i];
  }
  return s;
}

Result<std::vector<std::string>> correction_fields(const RollCorrection& c) {
  using R = Result<std::vector<std::string>>;
  const Error e = validate_correction(c);
  if (e.status != Status::ok) return R::failure(e);
  std::vector<std::string> f{std::to_string(c.order)};
  if (c.order == 0) return R::success(std::move(f));
  f.push_back(format_number(c.constant_deg));
  for (int k = 0; k < c.order; ++k) {
    f.push_back(format_number(c.sin_deg[k]));
    f.push_back(format_number(c.cos_deg[k]));
  }
  return R::success(std::move(f));
}

namespace {

// The numbers a SET line of `version` carries, and the id's text: the 11,
// then (version 2) the correction's; the id covers the correction whenever
// there is one, so it is the same in either version.
struct SetFields {
  std::string line;  // the numbers of the line, joined by ','
  std::string id;    // the default id's text
};
Result<SetFields> set_fields(const DeviceCalibration& cal, int version) {
  auto f = calibration_fields(cal);
  if (!f.ok()) return Result<SetFields>::failure(f.error);
  auto c = correction_fields(cal.correction);
  if (!c.ok()) return Result<SetFields>::failure(c.error);
  SetFields out;
  out.line = join(f.value);
  out.id = out.line;
  if (cal.correction.order > 0) out.id += "," + join(c.value);
  if (version >= protocol_version_correction) out.line += "," + join(c.value);
  return Result<SetFields>::success(std::move(out));
}

}  // namespace

Result<std::string> calibration_id(const DeviceCalibration& cal) {
  auto f = set_fields(cal, protocol_version);
  if (!f.ok()) return Result<std::string>::failure(f.error);
  return Result<std::string>::success(hex8(crc32(f.value.id)));
}

DeviceVersion version_of(int message_version) noexcept {
  return message_version >= protocol_version_correction ? DeviceVersion::v2 : DeviceVersion::v1;
}

int set_version(const DeviceCalibration& cal, DeviceVersion device) noexcept {
  return cal.correction.order > 0 && device != DeviceVersion::v1 ? protocol_version_correction : protocol_version;
}

Fallback fallback_after_nak(int sent_version, DeviceVersion device, std::string_view code, int correction_order) {
  Fallback f;
  if (sent_version < protocol_version_correction || device == DeviceVersion::v2) return f;
  f.retry_v1 = code == "VERSION" || code == "FORMAT" || code == "LENGTH";
  if (f.retry_v1)
    f.note = "the device speaks protocol version 1 only (NAK " + std::string(code) +
             " to version 2): sent in version 1 without the roll correction (order " +
             std::to_string(correction_order) +
             "), which stays on the host: apply it there (magcal apply, or the corrected roll of the library)";
  return f;
}

bool valid_id(std::string_view id) noexcept {
  if (id.empty() || id.size() > max_id) return false;
  for (char c : id)
    if (!((c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '.' || c == '_' ||
          c == '-'))
      return false;
  return true;
}

std::string frame(std::string_view body) {
  std::string s = "$";
  s += body;
  s += '*';
  s += hex8(crc32(body));
  s += '\n';
  return s;
}

Result<SetPacket> encode_set(const DeviceCalibration& cal, std::string_view id, int version) {
  if (version != protocol_version && version != protocol_version_correction)
    return invalid<SetPacket>("protocol version " + std::to_string(version) + " is not 1 or 2");
  auto f = set_fields(cal, version);
  if (!f.ok()) return Result<SetPacket>::failure(f.error);
  SetPacket p;
  p.id = id.empty() ? hex8(crc32(f.value.id)) : std::string(id);
  if (!valid_id(p.id)) {
    std::string shown;
    for (char c : p.id.substr(0, 40)) shown += (c >= 0x20 && c < 0x7f) ? c : '?';
    return invalid<SetPacket>("calibration id must be 1 to 32 of A-Z a-z 0-9 . _ -, got '" + shown + "'");
  }
  const std::string body = "MAGCAL," + std::to_string(version) + ",SET," + p.id + "," + f.value.line;
  p.line = frame(body);
  p.crc = hex8(crc32(body));
  const std::size_t limit = version == protocol_version ? max_line : max_line_v2;
  if (p.line.size() - 1 > limit)
    return invalid<SetPacket>("the SET line is " + std::to_string(p.line.size() - 1) + " bytes, more than " +
                              std::to_string(limit));
  return Result<SetPacket>::success(std::move(p));
}

std::string encode_get() { return frame("MAGCAL," + std::to_string(protocol_version) + ",GET"); }

DeviceMessage parse_line(std::string_view s) {
  DeviceMessage m;
  if (!s.empty() && s.back() == '\n') s.remove_suffix(1);
  if (!s.empty() && s.back() == '\r') s.remove_suffix(1);
  auto bad = [&](std::string e) {
    m.kind = LineKind::bad_message;
    m.error = std::move(e);
    return m;
  };
  if (s.substr(0, 8) != "$MAGCAL,") {
    m.error = "not a magcal message";
    return m;
  }
  if (s.size() > max_line_v2) return bad("line longer than " + std::to_string(max_line_v2) + " bytes");
  const std::size_t star = s.rfind('*');
  if (star == std::string_view::npos || s.size() - star != 9 || !is_hex8(s.substr(star + 1)))
    return bad("no *CRC (8 hex digits) at the end");
  const std::string_view body = s.substr(1, star - 1);
  const std::string want = hex8(crc32(body));
  if (want != s.substr(star + 1))
    return bad("checksum mismatch (got " + std::string(s.substr(star + 1)) + ", the line gives " + want + ")");
  std::vector<std::string> parts = split(body, ',');
  if (parts.size() < 2 || (parts[1] != "1" && parts[1] != "2"))
    return bad("protocol version " + (parts.size() > 1 ? parts[1] : std::string()) + ", expected 1 or 2");
  m.kind = LineKind::message;
  m.version = parts[1][0] - '0';
  m.verb = parts.size() > 2 ? parts[2] : std::string();
  if (parts.size() > 3) m.fields.assign(parts.begin() + 3, parts.end());
  return m;
}

namespace {
struct NakCode {
  const char* code;
  const char* meaning;
};
constexpr NakCode nak_table[] = {
    {"CRC", "the checksum does not match the line (bytes lost or changed on the way)"},
    {"FORMAT", "the line is not a well-formed magcal message (fields missing, extra or unreadable)"},
    {"VERSION", "the protocol version is not one the device speaks"},
    {"LENGTH", "the line is longer than the device accepts"},
    {"VALUE", "a value is not finite, or K is singular"},
    {"VERB", "the device does not know this message"},
    {"EMPTY", "the device holds no calibration"},
};
constexpr std::size_t nak_count = sizeof nak_table / sizeof nak_table[0];
}  // namespace

const char* nak_meaning(std::string_view code) noexcept {
  for (const auto& e : nak_table)
    if (code == e.code) return e.meaning;
  return nullptr;
}

const char* const* nak_codes() noexcept {
  static const std::array<const char*, nak_count + 1> codes = [] {
    std::array<const char*, nak_count + 1> c{};
    for (std::size_t i = 0; i < nak_count; ++i) c[i] = nak_table[i].code;
    return c;
  }();
  return codes.data();
}

ReadBack check_readback(const DeviceMessage& reply, const SetPacket& sent) {
  ReadBack rb;
  const auto& f = reply.fields;
  const std::size_t star = sent.line.rfind('*');
  const std::vector<std::string> sent_parts =
      split(std::string_view(sent.line).substr(1, star == std::string::npos ? 0 : star - 1), ',');
  // The sent numbers start after "MAGCAL,<version>,SET,<id>".
  const std::size_t numbers = sent_parts.size() > 4 ? sent_parts.size() - 4 : 0;
  if (reply.kind != LineKind::message || reply.verb != "CAL" || f.size() != numbers + 2) {
    rb.problems.push_back("expected CAL with " + std::to_string(numbers + 2) + " fields, got " +
                          (reply.kind == LineKind::message ? reply.verb : std::string("no message")) + " with " +
                          std::to_string(f.size()));
    return rb;
  }
  if (f[0] != sent.id) rb.problems.push_back("id " + f[0] + ", sent " + sent.id);
  if (f[1] != sent.crc) rb.problems.push_back("packet CRC " + f[1] + ", sent " + sent.crc);
  static const char* const names[11] = {"K00", "K01", "K10", "K11", "b0", "b1", "off", "m0", "m1", "n0", "n1"};
  for (std::size_t i = 0; i < numbers; ++i) {
    const double v = detail::read_number(f[i + 2].data(), f[i + 2].size());
    const double w = detail::read_number(sent_parts[i + 4].data(), sent_parts[i + 4].size());
    rb.values.push_back(v);
    const std::size_t t = i - 11;  // the correction's: order, C0, s1, c1, ...
    const std::string name = i < 11 ? names[i]
                             : t == 0 ? std::string("order")
                             : t == 1 ? std::string("C0")
                                      : (t % 2 == 0 ? "s" : "c") + std::to_string(t / 2);
    if (!(std::fabs(v - w) <= std::ldexp(1.0, -23) * std::fabs(w) + 1.1754944e-38))
      rb.problems.push_back(name + " read back " + f[i + 2] + ", sent " + format_number(w));
  }
  rb.ok = rb.problems.empty();
  return rb;
}

Result<MotionCalPacket> encode_motioncal(const DeviceCalibration& cal, double field_strength) {
  auto f = calibration_fields(cal);
  if (!f.ok()) return Result<MotionCalPacket>::failure(f.error);
  if (cal.has_offset)
    return invalid<MotionCalPacket>(
        "MotionCal's packet has no field for the azimuth offset model (m, n): use the magcal encoding, or calibrate "
        "without an azimuth offset");
  if (!(std::isfinite(field_strength) && field_strength > 0))
    return invalid<MotionCalPacket>("fieldStrength must be a finite positive number, got " +
                                    format_number(field_strength));
  const double a = cal.K[0], b2 = cal.K[1], c = cal.K[2], d = cal.K[3];
  // Polar decomposition of a 2x2: R is the rotation by atan2(c - b, a + d).
  const double t = std::atan2(c - b2, a + d);
  const double ct = std::cos(t), st = std::sin(t);
  // S = R^T K (symmetric by the choice of t).
  const double s00 = ct * a + st * c, s01 = ct * b2 + st * d, s11 = -st * b2 + ct * d;
  const double vals[16] = {0, 0, 0, 0, 0, 0, cal.b[0], cal.b[1], 0, field_strength, s00, s11, 1, s01, 0, 0};
  MotionCalPacket p;
  p.bytes[0] = 0x75;
  p.bytes[1] = 0x54;
  for (int i = 0; i < 16; ++i) {
    if (std::fabs(vals[i]) > 3.4028234e38)
      return invalid<MotionCalPacket>("a MotionCal value (" + format_number(vals[i]) + ") does not fit a float32");
    const float fv = static_cast<float>(vals[i]);
    std::uint32_t u;
    std::memcpy(&u, &fv, 4);
    for (int k = 0; k < 4; ++k) p.bytes[2 + 4 * i + k] = static_cast<unsigned char>((u >> (8 * k)) & 0xFFu);
  }
  const std::uint16_t crc = crc16(p.bytes.data(), 66);
  p.bytes[66] = static_cast<unsigned char>(crc & 0xFFu);
  p.bytes[67] = static_cast<unsigned char>(crc >> 8);
  p.dropped_rotation_deg = t * 180.0 / 3.14159265358979323846;
  p.soft_iron = {s00, s01, s11};
  return Result<MotionCalPacket>::success(p);
}

}  // namespace magcal::device
