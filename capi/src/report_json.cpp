// JSON writing and reading with nlohmann::json (a build-only dependency: no
// nlohmann type appears in any installed header).
#include "report_json.hpp"

#include "magcal/limits.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "boundary.hpp"
#include "magcal/option_table.hpp"
#include "magcal/report_fields.hpp"

// ordered_json keeps the documented key order (schema, version, K, b, ...).
using json = nlohmann::ordered_json;

namespace magcal_capi {

namespace {

json vec(const magcal::Vec2& v) { return json::array({v(0), v(1)}); }
json mat(const magcal::Mat2& m) {
  return json::array({json::array({m(0, 0), m(0, 1)}), json::array({m(1, 0), m(1, 1)})});
}

// The options the report carries, from the core's table: choices by name.
json options_json(const magcal::CalibrationOptions& o) {
  json j = json::object();
  std::size_t n = 0;
  const magcal::OptionSpec* specs = magcal::option_specs(magcal::OptionFamily::calibration, &n);
  for (std::size_t i = 0; i < n; ++i) {
    const magcal::OptionSpec& s = specs[i];
    if (!s.in_report) continue;
    const double v = magcal::get_option(o, s);
    switch (s.kind) {
      case magcal::OptionKind::choice: j[s.name] = s.choice_name(static_cast<int>(v)); break;
      case magcal::OptionKind::flag: j[s.name] = v != 0; break;
      case magcal::OptionKind::integer: j[s.name] = static_cast<long long>(v); break;
      case magcal::OptionKind::real: j[s.name] = v; break;
    }
  }
  return j;
}

json field_json(const magcal::ReportField& f, const magcal::FieldValue& v) {
  if (v.is_null) return nullptr;
  switch (f.kind) {
    case magcal::FieldKind::number: return v.v[0];
    case magcal::FieldKind::count: return static_cast<std::uint64_t>(v.v[0]);
    case magcal::FieldKind::flag: return v.v[0] != 0;
    case magcal::FieldKind::vec2: return json::array({v.v[0], v.v[1]});
    case magcal::FieldKind::mat2: return json::array({json::array({v.v[0], v.v[1]}), json::array({v.v[2], v.v[3]})});
    case magcal::FieldKind::text: return std::string(v.text);
    case magcal::FieldKind::indices: return *v.indices;
    case magcal::FieldKind::texts: return *v.texts;
    case magcal::FieldKind::rows:
      return json::array({static_cast<std::uint64_t>(v.v[0]), static_cast<std::uint64_t>(v.v[1])});
    case magcal::FieldKind::group:
    case magcal::FieldKind::sets: break;
  }
  return nullptr;
}

// Builds the "report" object as the core's table walks it.
class JsonReport final : public magcal::ReportVisitor {
 public:
  JsonReport() { stack_.push_back(json::object()); }
  json take() { return std::move(stack_.front()); }
  void leaf(const char* name, const magcal::ReportField& f, const magcal::FieldValue& v) override {
    stack_.back()[name] = field_json(f, v);
  }
  void absent_group(const char* name) override { stack_.back()[name] = nullptr; }
  void begin_group(const char* name) override {
    names_.push_back(name ? name : "");
    stack_.push_back(json::object());
  }
  void end_group() override { close(); }
  void begin_sets(const char* name) override {
    names_.push_back(name);
    stack_.push_back(json::array());
  }
  void end_sets() override { close(); }

 private:
  void close() {
    json done = std::move(stack_.back());
    stack_.pop_back();
    const std::string name = std::move(names_.back());
    names_.pop_back();
    if (stack_.back().is_array()) stack_.back().push_back(std::move(done));
    else stack_.back()[name] = std::move(done);
  }
  std::vector<json> stack_;
  std::vector<std::string> names_;
};

bool is_flat_array(const json& j) {
  if (!j.is_array()) return false;
  for (const auto& e : j)
    if (e.is_object() || e.is_string() || (e.is_array() && !is_flat_array(e))) return false;
  return true;
}

// Objects one key per line, arrays of numbers on one line: a K matrix or an
// outlier list stays readable without a 2000-line file.
void pretty(const json& j, int depth, std::string& out) {
  const auto indent = [&](int d) { out.append(static_cast<std::size_t>(2 * d), ' '); };
  if (j.is_object() && !j.empty()) {
    out += "{\n";
    bool first = true;
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (!first) out += ",\n";
      first = false;
      indent(depth + 1);
      out += json(it.key()).dump(-1, ' ', false, json::error_handler_t::replace);
      out += ": ";
      pretty(it.value(), depth + 1, out);
    }
    out += "\n";
    indent(depth);
    out += "}";
  } else if (j.is_array() && !j.empty()) {
    const bool flat = is_flat_array(j);
    out += flat ? "[" : "[\n";
    for (std::size_t i = 0; i < j.size(); ++i) {
      if (i) out += flat ? ", " : ",\n";
      if (!flat) indent(depth + 1);
      pretty(j[i], depth + 1, out);
    }
    if (!flat) {
      out += "\n";
      indent(depth);
    }
    out += "]";
  } else {
    // Non-finite numbers become null, as nlohmann writes them.
    out += j.dump(-1, ' ', false, json::error_handler_t::replace);
  }
}

std::string to_text(const json& j) {
  std::string out;
  pretty(j, 0, out);
  out += "\n";
  return out;
}

json calibration_core(const magcal::Calibration& c) {
  json j = json::object();
  j["schema"] = "magcal.calibration";
  j["version"] = c.correction.order > 0 ? 2 : 1;
  j["K"] = mat(c.K);
  j["b"] = vec(c.b);
  j["azimuth_offset"] = c.has_azimuth_offset ? json{{"m", vec(c.m)}, {"n", vec(c.n)}} : json(nullptr);
  if (c.correction.order > 0) {
    const auto& r = c.correction;
    json sin = json::array(), cos = json::array();
    for (int k = 0; k < r.order; ++k) sin.push_back(r.sin_deg[k]), cos.push_back(r.cos_deg[k]);
    j["correction"] = json{{"order", r.order}, {"constant_deg", r.constant_deg}, {"sin_deg", sin}, {"cos_deg", cos}};
  }
  return j;
}

// Deep nesting is the one input nlohmann handles with recursion we do not
// control (value destruction); a linear pre-scan bounds it first.
bool nesting_within(const char* s, std::size_t n, int limit) {
  int depth = 0;
  bool in_string = false, escape = false;
  for (std::size_t i = 0; i < n; ++i) {
    const char ch = s[i];
    if (in_string) {
      if (escape) escape = false;
      else if (ch == '\\') escape = true;
      else if (ch == '"') in_string = false;
    } else if (ch == '"') {
      in_string = true;
    } else if (ch == '[' || ch == '{') {
      if (++depth > limit) return false;
    } else if (ch == ']' || ch == '}') {
      --depth;
    }
  }
  return true;
}

using CalResult = magcal::Result<magcal::Calibration>;

CalResult schema_error(const std::string& m) { return CalResult::failure(magcal::Status::schema_error, m); }

// Reads a fixed-size array of finite numbers at j[key] (path names it in errors).
bool read_numbers(const json& j, const std::string& path, double* out, std::size_t n, std::string* err) {
  if (!j.is_array() || j.size() != n) {
    *err = "field \"" + path + "\" must be an array of " + std::to_string(n) + " numbers";
    return false;
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!j[i].is_number()) {
      *err = "field \"" + path + "[" + std::to_string(i) + "]\" is not a number";
      return false;
    }
    out[i] = j[i].get<double>();
    if (!std::isfinite(out[i])) {
      *err = "field \"" + path + "[" + std::to_string(i) + "]\" is not finite";
      return false;
    }
  }
  return true;
}

bool read_vec(const json& obj, const char* key, const std::string& prefix, magcal::Vec2* out,
              std::string* err) {
  double v[2];
  if (!read_numbers(obj.at(key), prefix + key, v, 2, err)) return false;
  *out = magcal::Vec2(v[0], v[1]);
  return true;
}

bool read_mat(const json& obj, const char* key, magcal::Mat2* out, std::string* err) {
  const json& k = obj.at(key);
  if (!k.is_array() || k.size() != 2) {
    *err = std::string("field \"") + key + "\" must be an array of 2 rows [[k11, k12], [k21, k22]]";
    return false;
  }
  for (int r = 0; r < 2; ++r) {
    double row[2];
    if (!read_numbers(k[r], std::string(key) + "[" + std::to_string(r) + "]", row, 2, err)) return false;
    (*out)(r, 0) = row[0];
    (*out)(r, 1) = row[1];
  }
  return true;
}

// "correction": {order, constant_deg, sin_deg: [order], cos_deg: [order]};
// the limits are validate()'s, checked after.
bool read_correction(const json& o, magcal::RollCorrection* out, std::string* err) {
  if (!o.is_object()) {
    *err = "field \"correction\" must be null or an object {order, constant_deg, sin_deg, cos_deg}";
    return false;
  }
  for (const char* key : {"order", "constant_deg", "sin_deg", "cos_deg"})
    if (!o.contains(key)) {
      *err = std::string("missing field \"correction.") + key + "\"";
      return false;
    }
  const json& order = o["order"];
  if (!order.is_number_integer() || order.get<long long>() < 1 ||
      order.get<long long>() > magcal::limits::max_roll_correction_order) {
    *err = "field \"correction.order\" must be an integer in [1, " +
           std::to_string(magcal::limits::max_roll_correction_order) + "], got " + order.dump();
    return false;
  }
  out->order = static_cast<int>(order.get<long long>());
  const auto n = static_cast<std::size_t>(out->order);
  const json& c0 = o["constant_deg"];
  if (!c0.is_number() || !std::isfinite(c0.get<double>())) {
    *err = "field \"correction.constant_deg\" must be a finite number, got " + c0.dump();
    return false;
  }
  out->constant_deg = c0.get<double>();
  if (!read_numbers(o["sin_deg"], "correction.sin_deg", out->sin_deg.data(), n, err) ||
      !read_numbers(o["cos_deg"], "correction.cos_deg", out->cos_deg.data(), n, err))
    return false;
  return true;
}

CalResult read_document(const json& doc) {
  if (!doc.is_object()) return schema_error("the document is not a JSON object");
  for (const char* key : {"schema", "version", "K", "b"})
    if (!doc.contains(key)) return schema_error(std::string("missing required field \"") + key + "\"");
  const json& schema = doc["schema"];
  if (!schema.is_string() || schema.get<std::string>() != "magcal.calibration")
    return schema_error("field \"schema\" must be \"magcal.calibration\", got " + schema.dump());
  const json& version = doc["version"];
  if (!version.is_number_integer())
    return schema_error("field \"version\" must be an integer, got " + version.dump());
  const long long v = version.get<long long>();
  if (v > kSchemaVersion)
    return schema_error("calibration schema version " + std::to_string(v) + " is newer than this library (" +
                        std::to_string(kSchemaVersion) + ")");
  if (v < 1) return schema_error("calibration schema version " + std::to_string(v) + " is not valid (>= 1)");
  magcal::Calibration c;
  std::string err;
  if (!read_mat(doc, "K", &c.K, &err) || !read_vec(doc, "b", "", &c.b, &err)) return schema_error(err);
  if (doc.contains("azimuth_offset") && !doc["azimuth_offset"].is_null()) {
    const json& o = doc["azimuth_offset"];
    if (!o.is_object()) return schema_error("field \"azimuth_offset\" must be null or an object {m, n}");
    for (const char* key : {"m", "n"})
      if (!o.contains(key)) return schema_error(std::string("missing field \"azimuth_offset.") + key + "\"");
    if (!read_vec(o, "m", "azimuth_offset.", &c.m, &err) || !read_vec(o, "n", "azimuth_offset.", &c.n, &err))
      return schema_error(err);
    c.has_azimuth_offset = true;
  }
  if (doc.contains("correction") && !doc["correction"].is_null()) {
    if (v < 2) return schema_error("field \"correction\" needs schema version 2 (the document says " + std::to_string(v) + ")");
    if (!read_correction(doc["correction"], &c.correction, &err)) return schema_error(err);
  }
  // The same rule as magcal_calibration_create: a document is a calibration only if it can be applied.
  const magcal::Error e = magcal::validate(c);
  if (e.status != magcal::Status::ok) return CalResult::failure(e.status, "calibration document: " + e.message);
  return CalResult::success(c);
}

}  // namespace

std::string report_to_json(const magcal::CalibrationReport& r) {
  json j = calibration_core(magcal::calibration_of(r));
  j["options"] = options_json(r.options);
  JsonReport report;
  magcal::visit_report(r, report);
  j["report"] = report.take();
  return to_text(j);
}

std::string calibration_to_json(const magcal::Calibration& c) { return to_text(calibration_core(c)); }

magcal::Result<magcal::Calibration> calibration_from_json(const char* text, std::size_t len) {
  try {
    if (len > kMaxJsonBytes)
      return CalResult::failure(magcal::Status::limit_exceeded,
                                "calibration document of " + std::to_string(len) + " bytes exceeds " +
                                    std::to_string(kMaxJsonBytes));
    if (!nesting_within(text, len, kMaxJsonDepth))
      return CalResult::failure(magcal::Status::limit_exceeded,
                                "calibration document nests deeper than " + std::to_string(kMaxJsonDepth));
    json doc = json::parse(text, text + len, nullptr, /*allow_exceptions=*/true, /*ignore_comments=*/false);
    return read_document(doc);
  } catch (const json::parse_error& e) {
    // nlohmann quotes the offending input; untrusted bytes must not reach a terminal raw.
    std::string what = e.what();
    for (char& ch : what)
      if (static_cast<unsigned char>(ch) < 0x20 || static_cast<unsigned char>(ch) > 0x7e) ch = '?';
    return CalResult::failure(magcal::Status::parse_error,
                              "calibration JSON is malformed at byte " + std::to_string(e.byte) + ": " + what);
  } catch (const json::exception& e) {
    return schema_error(std::string("calibration JSON has a mistyped field: ") + e.what());
  } catch (const std::bad_alloc&) {
    return CalResult::failure(magcal::Status::out_of_memory, "out of memory reading calibration JSON");
  } catch (...) {
    return CalResult::failure(magcal::Status::internal, "unexpected error reading calibration JSON");
  }
}

}  // namespace magcal_capi

using namespace magcal_capi;

extern "C" {

magcal_status magcal_report_json(const magcal_report* r, char* buf, size_t cap, size_t* needed) {
  static const char* fn = "magcal_report_json";
  return guard(fn, [&]() -> magcal_status {
    MAGCAL_REQUIRE(fn, r != nullptr, "report is NULL");
    return write_text(fn, report_to_json(r->report), buf, cap, needed);
  });
}

magcal_status magcal_calibration_json(const magcal_calibration* c, char* buf, size_t cap, size_t* needed) {
  static const char* fn = "magcal_calibration_json";
  return guard(fn, [&]() -> magcal_status {
    MAGCAL_REQUIRE(fn, c != nullptr, "calibration is NULL");
    return write_text(fn, calibration_to_json(c->cal), buf, cap, needed);
  });
}

magcal_status magcal_calibration_from_json(const char* text, size_t len, magcal_calibration** out) {
  static const char* fn = "magcal_calibration_from_json";
  return guard(fn, [&]() -> magcal_status {
    MAGCAL_REQUIRE(fn, out != nullptr, "out is NULL");
    *out = nullptr;
    MAGCAL_REQUIRE(fn, text != nullptr, "text is NULL");
    MAGCAL_REQUIRE(fn, len != 0, "len is 0: empty document");
    magcal::Result<magcal::Calibration> r = calibration_from_json(text, len);
    if (!r.ok()) return fail(fn, r.error);
    *out = new magcal_calibration{r.value};
    return MAGCAL_OK;
  });
}

}  // extern "C"
