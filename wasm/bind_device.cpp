// The device protocol (magcal/device_protocol.hpp) for the JS package: the
// core's encoder, CRCs and reading of a device's answers, so that the page's
// Send to device and the Node CLI's `magcal send` write the bytes the C ABI
// and Python write. Its own module (magcal_device), loaded by
// js/src/device/core.js, so that the page's main module carries none of it.
// Bad host values come back as {ok: false, message}; device bytes never throw.
#include <emscripten/bind.h>

#include <algorithm>
#include <string>
#include <vector>

#include "magcal/device_protocol.hpp"

using emscripten::val;
namespace dev = magcal::device;

namespace {

std::vector<unsigned char> bytes_of(const val& a) {
  return emscripten::convertJSArrayToNumberVector<unsigned char>(a);
}

// K row-major [4], b [2], offset [m0, m1, n0, n1] or null, correction
// {order, constantDeg, sinDeg, cosDeg} or null (shapes checked by the JS side;
// an order beyond the core's limit is the core's to refuse).
dev::DeviceCalibration calibration_of(const val& K, const val& b, const val& offset, const val& correction) {
  dev::DeviceCalibration c;
  for (int i = 0; i < 4; ++i) c.K[i] = K[i].as<double>();
  c.b = {b[0].as<double>(), b[1].as<double>()};
  c.has_offset = !offset.isNull() && !offset.isUndefined();
  if (c.has_offset) {
    c.m = {offset[0].as<double>(), offset[1].as<double>()};
    c.n = {offset[2].as<double>(), offset[3].as<double>()};
  }
  if (!correction.isNull() && !correction.isUndefined()) {
    c.correction.order = correction["order"].as<int>();
    c.correction.constant_deg = correction["constantDeg"].as<double>();
    const int kept = std::min(std::max(c.correction.order, 0), magcal::limits::max_roll_correction_order);
    for (int k = 0; k < kept; ++k) {
      c.correction.sin_deg[k] = correction["sinDeg"][k].as<double>();
      c.correction.cos_deg[k] = correction["cosDeg"][k].as<double>();
    }
  }
  return c;
}

dev::DeviceVersion device_of(int v) {
  return v == 0 ? dev::DeviceVersion::unknown : dev::version_of(v);
}

val failure(const std::string& message) {
  val o = val::object();
  o.set("ok", false);
  o.set("message", message);
  return o;
}

val strings(const std::vector<std::string>& v) {
  val a = val::array();
  for (const auto& s : v) a.call<void>("push", s);
  return a;
}

val crc32_of(const val& bytes) {
  const auto b = bytes_of(bytes);
  return val(dev::crc32(b.data(), b.size()));
}

val crc16_of(const val& bytes) {
  const auto b = bytes_of(bytes);
  return val(static_cast<unsigned>(dev::crc16(b.data(), b.size())));
}

val calibration_fields(const val& K, const val& b, const val& offset) {
  const auto f = dev::calibration_fields(calibration_of(K, b, offset, val::null()));
  if (!f.ok()) return failure(f.error.message);
  val o = val::object();
  o.set("ok", true);
  o.set("fields", strings(f.value));
  return o;
}

// version 0: set_version()'s choice for `device` (0 unknown, 1, 2).
val encode_set(const val& K, const val& b, const val& offset, const val& correction, const std::string& id,
               int version, int device) {
  const dev::DeviceCalibration cal = calibration_of(K, b, offset, correction);
  if (version == 0) version = dev::set_version(cal, device_of(device));
  const auto p = dev::encode_set(cal, id, version);
  if (!p.ok()) return failure(p.error.message);
  val o = val::object();
  o.set("ok", true);
  o.set("line", p.value.line);
  o.set("id", p.value.id);
  o.set("crc", p.value.crc);
  o.set("version", version);
  return o;
}

val parse_line(const std::string& line) {
  const dev::DeviceMessage m = dev::parse_line(line);
  val o = val::object();
  o.set("ok", m.kind == dev::LineKind::message);
  if (m.kind != dev::LineKind::message) {
    o.set("error", m.error);
    return o;
  }
  o.set("version", m.version);
  o.set("verb", m.verb);
  o.set("fields", strings(m.fields));
  return o;
}

// reply: {verb, fields}; sent: {line, id, crc}, as encodeSet gave them.
val check_readback(const val& reply, const val& sent) {
  dev::DeviceMessage m;
  m.kind = dev::LineKind::message;
  m.verb = reply["verb"].as<std::string>();
  const unsigned n = reply["fields"]["length"].as<unsigned>();
  for (unsigned i = 0; i < n; ++i) m.fields.push_back(reply["fields"][i].as<std::string>());
  dev::SetPacket p;
  p.line = sent["line"].as<std::string>();
  p.id = sent["id"].as<std::string>();
  p.crc = sent["crc"].as<std::string>();
  const dev::ReadBack rb = dev::check_readback(m, p);
  val o = val::object();
  o.set("ok", rb.ok);
  o.set("problems", strings(rb.problems));
  val values = val::array();
  for (double v : rb.values) values.call<void>("push", v);
  o.set("values", values);
  return o;
}

val encode_motioncal(const val& K, const val& b, const val& offset, double field_strength) {
  const auto p = dev::encode_motioncal(calibration_of(K, b, offset, val::null()), field_strength);
  if (!p.ok()) return failure(p.error.message);
  val o = val::object();
  o.set("ok", true);
  val bytes = val::array();
  for (unsigned char c : p.value.bytes) bytes.call<void>("push", static_cast<unsigned>(c));
  o.set("bytes", bytes);
  o.set("droppedRotationDeg", p.value.dropped_rotation_deg);
  val s = val::array();
  for (double v : p.value.soft_iron) s.call<void>("push", v);
  o.set("softIron", s);
  return o;
}

// device: 0 unknown, 1, 2 (the version its messages carried).
val fallback_after_nak(int sent_version, int device, const std::string& code, int order) {
  const dev::Fallback f = dev::fallback_after_nak(sent_version, device_of(device), code, order);
  val o = val::object();
  o.set("retryV1", f.retry_v1);
  o.set("note", f.note);
  return o;
}

val nak_codes() {
  val o = val::object();
  for (const char* const* c = dev::nak_codes(); *c; ++c) o.set(*c, std::string(dev::nak_meaning(*c)));
  return o;
}

val limits() {
  val o = val::object();
  o.set("protocolVersion", dev::protocol_version);
  o.set("protocolVersionCorrection", dev::protocol_version_correction);
  o.set("maxLine", static_cast<unsigned>(dev::max_line));
  o.set("maxLineV2", static_cast<unsigned>(dev::max_line_v2));
  o.set("maxId", static_cast<unsigned>(dev::max_id));
  o.set("maxCorrectionOrder", magcal::limits::max_roll_correction_order);
  return o;
}

}  // namespace

EMSCRIPTEN_BINDINGS(magcal_device) {
  emscripten::function("crc32", &crc32_of);
  emscripten::function("crc16", &crc16_of);
  emscripten::function("calibrationFields", &calibration_fields);
  emscripten::function("encodeSet", &encode_set);
  emscripten::function("encodeGet", &dev::encode_get);
  emscripten::function("frame", emscripten::optional_override([](const std::string& body) { return dev::frame(body); }));
  emscripten::function("parseLine", &parse_line);
  emscripten::function("checkReadBack", &check_readback);
  emscripten::function("encodeMotionCal", &encode_motioncal);
  emscripten::function("validId", emscripten::optional_override([](const std::string& id) { return dev::valid_id(id); }));
  emscripten::function("formatNumber", &dev::format_number);
  emscripten::function("nakCodes", &nak_codes);
  emscripten::function("fallbackAfterNak", &fallback_after_nak);
  emscripten::function("limits", &limits);
}
