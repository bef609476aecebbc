// magcal_device_*: the C face of the device protocol (magcal/device_protocol.hpp).
#include <cmath>
#include <cstring>
#include <string>

#include "boundary.hpp"
#include "magcal/device_protocol.hpp"

using namespace magcal_capi;
namespace dev = magcal::device;

namespace {

magcal_status make_calibration(const char* fn, const double* K, const double* b, const double* offset_mn,
                               dev::DeviceCalibration* out) {
  MAGCAL_REQUIRE(fn, K != nullptr, "K is NULL");
  MAGCAL_REQUIRE(fn, b != nullptr, "b is NULL");
  for (int i = 0; i < 4; ++i) out->K[i] = K[i];
  out->b = {b[0], b[1]};
  out->has_offset = offset_mn != nullptr;
  if (offset_mn) {
    out->m = {offset_mn[0], offset_mn[1]};
    out->n = {offset_mn[2], offset_mn[3]};
  }
  return MAGCAL_OK;
}

void copy_cstr(const std::string& s, char* out, std::size_t cap) {
  if (!out) return;
  const std::size_t n = s.size() < cap - 1 ? s.size() : cap - 1;
  std::memcpy(out, s.data(), n);
  out[n] = '\0';
}

}  // namespace

extern "C" {

uint32_t magcal_device_crc32(const unsigned char* data, size_t n) {
  return data ? dev::crc32(data, n) : dev::crc32(nullptr, 0);
}

uint16_t magcal_device_crc16(const unsigned char* data, size_t n) {
  return data ? dev::crc16(data, n) : dev::crc16(nullptr, 0);
}

magcal_status magcal_device_encode_set(const double K[4], const double b[2], const double* offset_mn, const char* id,
                                       char* line, size_t cap, size_t* needed, char* id_out, char* crc_out) {
  static const char* fn = "magcal_device_encode_set";
  return guard(fn, [&]() -> magcal_status {
    dev::DeviceCalibration cal;
    if (magcal_status s = make_calibration(fn, K, b, offset_mn, &cal)) return s;
    auto p = dev::encode_set(cal, id ? std::string_view(id) : std::string_view());
    if (!p.ok()) return fail(fn, p.error);
    copy_cstr(p.value.id, id_out, MAGCAL_DEVICE_ID_CAP);
    copy_cstr(p.value.crc, crc_out, MAGCAL_DEVICE_CRC_CAP);
    return write_text(fn, p.value.line, line, cap, needed);
  });
}

magcal_status magcal_device_encode_calibration(const magcal_calibration* c, const char* id, int version,
                                               int device_version, char* line, size_t cap, size_t* needed,
                                               char* id_out, char* crc_out, int* version_out) {
  static const char* fn = "magcal_device_encode_calibration";
  return guard(fn, [&]() -> magcal_status {
    MAGCAL_REQUIRE(fn, c != nullptr, "calibration is NULL");
    MAGCAL_REQUIRE(fn, version >= 0 && version <= 2, "version must be 0 (the core's choice), 1 or 2");
    MAGCAL_REQUIRE(fn, device_version >= 0 && device_version <= 2, "device_version must be 0 (not known), 1 or 2");
    const magcal::Calibration& k = c->cal;
    const double K[4] = {k.K(0, 0), k.K(0, 1), k.K(1, 0), k.K(1, 1)}, b[2] = {k.b(0), k.b(1)};
    const double mn[4] = {k.m(0), k.m(1), k.n(0), k.n(1)};
    dev::DeviceCalibration cal;
    if (magcal_status s = make_calibration(fn, K, b, k.has_azimuth_offset ? mn : nullptr, &cal)) return s;
    cal.correction = k.correction;
    const dev::DeviceVersion device = device_version == 0 ? dev::DeviceVersion::unknown : dev::version_of(device_version);
    const int v = version == 0 ? dev::set_version(cal, device) : version;
    auto p = dev::encode_set(cal, id ? std::string_view(id) : std::string_view(), v);
    if (!p.ok()) return fail(fn, p.error);
    copy_cstr(p.value.id, id_out, MAGCAL_DEVICE_ID_CAP);
    copy_cstr(p.value.crc, crc_out, MAGCAL_DEVICE_CRC_CAP);
    if (version_out) *version_out = v;
    return write_text(fn, p.value.line, line, cap, needed);
  });
}

magcal_status magcal_device_fallback_after_nak(int sent_version, int device_version, const char* code,
                                               int correction_order, int* retry_v1, char* note, size_t cap,
                                               size_t* needed) {
  static const char* fn = "magcal_device_fallback_after_nak";
  return guard(fn, [&]() -> magcal_status {
    MAGCAL_REQUIRE(fn, retry_v1 != nullptr, "retry_v1 is NULL");
    MAGCAL_REQUIRE(fn, code != nullptr, "code is NULL");
    const dev::DeviceVersion device = device_version == 0 ? dev::DeviceVersion::unknown : dev::version_of(device_version);
    const dev::Fallback f = dev::fallback_after_nak(sent_version, device, code, correction_order);
    *retry_v1 = f.retry_v1 ? 1 : 0;
    return write_text(fn, f.note, note, cap, needed);
  });
}

magcal_status magcal_device_encode_get(char* line, size_t cap, size_t* needed) {
  static const char* fn = "magcal_device_encode_get";
  return guard(fn, [&]() -> magcal_status { return write_text(fn, dev::encode_get(), line, cap, needed); });
}

magcal_status magcal_device_parse_line(const char* line, size_t len, size_t* starts, size_t* lengths, size_t cap,
                                       size_t* n_fields) {
  static const char* fn = "magcal_device_parse_line";
  return guard(fn, [&]() -> magcal_status {
    MAGCAL_REQUIRE(fn, n_fields != nullptr, "n_fields is NULL");
    *n_fields = 0;
    MAGCAL_REQUIRE(fn, line != nullptr || len == 0, "line is NULL but len is not 0");
    MAGCAL_REQUIRE(fn, cap == 0 || (starts != nullptr && lengths != nullptr), "starts or lengths is NULL but cap is not 0");
    const std::string_view text(line ? line : "", len);
    const dev::DeviceMessage m = dev::parse_line(text);
    if (m.kind == dev::LineKind::not_magcal) return MAGCAL_OK;
    if (m.kind == dev::LineKind::bad_message) return fail(fn, MAGCAL_PARSE_ERROR, m.error);
    // parse_line checked the frame "$MAGCAL,1,<verb>[,<field>...]*<CRC>": the
    // fields are the comma-separated runs from the verb up to the '*'.
    const std::size_t star = text.rfind('*');
    std::size_t at = text.find(',', text.find(',') + 1) + 1;  // after "$MAGCAL,1,"
    std::size_t k = 0;
    for (;;) {
      std::size_t end = text.find(',', at);
      if (end == std::string_view::npos || end > star) end = star;
      if (k < cap) {
        starts[k] = at;
        lengths[k] = end - at;
      }
      ++k;
      if (end == star) break;
      at = end + 1;
    }
    *n_fields = k;
    return MAGCAL_OK;
  });
}

const char* magcal_device_nak_meaning(const char* code) { return code ? dev::nak_meaning(code) : nullptr; }

magcal_status magcal_device_check_readback(const char* set_line, size_t set_len, const char* reply, size_t reply_len,
                                           int* matches, double* values, char* problems, size_t cap,
                                           size_t* needed) {
  static const char* fn = "magcal_device_check_readback";
  return guard(fn, [&]() -> magcal_status {
    MAGCAL_REQUIRE(fn, matches != nullptr, "matches is NULL");
    *matches = 0;
    MAGCAL_REQUIRE(fn, set_line != nullptr, "set_line is NULL");
    MAGCAL_REQUIRE(fn, reply != nullptr || reply_len == 0, "reply is NULL but reply_len is not 0");
    const std::string_view sent_text(set_line, set_len);
    const dev::DeviceMessage sent = dev::parse_line(sent_text);
    MAGCAL_REQUIRE(fn, sent.kind == dev::LineKind::message && sent.verb == "SET" &&
                       (sent.fields.size() == 12 || (sent.version == 2 && sent.fields.size() >= 13)),
                   "set_line is not a SET line (write it with magcal_device_encode_set or _encode_calibration)");
    dev::SetPacket packet;
    packet.line = std::string(sent_text);
    packet.id = sent.fields[0];
    const std::size_t star = sent_text.rfind('*');
    packet.crc = std::string(sent_text.substr(star + 1, 8));
    const dev::ReadBack rb = dev::check_readback(dev::parse_line(std::string_view(reply ? reply : "", reply_len)), packet);
    *matches = rb.ok ? 1 : 0;
    if (values)
      for (std::size_t i = 0; i < 11; ++i) values[i] = i < rb.values.size() ? rb.values[i] : std::nan("");
    std::string text;
    for (const std::string& p : rb.problems) text += p + "\n";
    return write_text(fn, text, problems, cap, needed);
  });
}

magcal_status magcal_device_encode_motioncal(const double K[4], const double b[2], const double* offset_mn,
                                             double field_strength, unsigned char out[68],
                                             double* dropped_rotation_deg) {
  static const char* fn = "magcal_device_encode_motioncal";
  return guard(fn, [&]() -> magcal_status {
    MAGCAL_REQUIRE(fn, out != nullptr, "out is NULL");
    dev::DeviceCalibration cal;
    if (magcal_status s = make_calibration(fn, K, b, offset_mn, &cal)) return s;
    auto p = dev::encode_motioncal(cal, field_strength);
    if (!p.ok()) return fail(fn, p.error);
    std::memcpy(out, p.value.bytes.data(), 68);
    if (dropped_rotation_deg) *dropped_rotation_deg = p.value.dropped_rotation_deg;
    return MAGCAL_OK;
  });
}

}  // extern "C"
