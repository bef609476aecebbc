#include "session_input.hpp"

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <set>

#include <nlohmann/json.hpp>

#include "magcal/device_protocol.hpp"
#include "magcal/ellipse_fit.hpp"
#include "magcal/limits.hpp"
#include "magcal/turn_selection.hpp"
#include "owned_file.hpp"
#include "report_json.hpp"

namespace cli {
namespace {

using nlohmann::json;

constexpr int kSessionVersion = 1;
constexpr const char* kNotSession = "not a magcal.session document: ";
// The largest integer every double holds exactly (JS Number.isSafeInteger).
constexpr double kMaxSafeInteger = 9007199254740991.0;

// A refusal: the message and its status name, as the C++ CLI prints them.
struct Refusal {
  std::string message;
  const char* status;
};

Refusal schema(const std::string& m) { return {kNotSession + m, "SCHEMA_ERROR"}; }

// A number as the JS capture writes it in its messages (String(n)).
std::string js_number(double v) { return magcal::device::format_number(v); }

// A value as the message shows it: its JSON, shortened (the document is
// untrusted and a field may hold megabytes).
std::string shown(const json* v) {
  if (v == nullptr) return "undefined";
  std::string s = v->dump(-1, ' ', false, json::error_handler_t::replace);
  if (s.size() > 40) s = s.substr(0, 37) + "...";
  return s;
}

const json* member(const json& o, const char* key) {
  const auto it = o.find(key);
  return it == o.end() ? nullptr : &*it;
}

bool safe_integer(const json* v, double* out) {
  if (v == nullptr || !v->is_number()) return false;
  const double d = v->get<double>();
  if (!(d >= 0 && d <= kMaxSafeInteger) || d != std::floor(d)) return false;
  *out = d;
  return true;
}

bool finite_number(const json* v, double* out) {
  if (v == nullptr || !v->is_number()) return false;
  *out = v->get<double>();
  return std::isfinite(*out);
}

// Base64 of `count` little-endian doubles (js/src/capture/encoding.js):
// exactly 4 ceil(8 count / 3) characters, '=' only as the last quad's padding.
bool decode_doubles(const json* v, std::size_t count, std::vector<double>* out, std::string* why) {
  if (v == nullptr || !v->is_string()) {
    *why = std::string("must be a base64 string, got ") + (v == nullptr ? "undefined" : v->is_null() ? "null" : v->type_name());
    return false;
  }
  const std::string& text = v->get_ref<const std::string&>();
  const std::size_t bytes = 8 * count;
  const std::size_t expected = 4 * ((bytes + 2) / 3);
  if (text.size() != expected) {
    *why = "holds " + std::to_string(text.size()) + " base64 characters, expected " + std::to_string(expected) + " for " +
           std::to_string(count) + " samples";
    return false;
  }
  std::vector<unsigned char> raw(bytes);
  std::size_t o = 0;
  for (std::size_t i = 0; i < text.size(); i += 4) {
    std::uint32_t n = 0;
    for (std::size_t k = 0; k < 4; ++k) {
      const unsigned char c = static_cast<unsigned char>(text[i + k]);
      int d = -1;
      if (c >= 'A' && c <= 'Z') d = c - 'A';
      else if (c >= 'a' && c <= 'z') d = c - 'a' + 26;
      else if (c >= '0' && c <= '9') d = c - '0' + 52;
      else if (c == '+') d = 62;
      else if (c == '/') d = 63;
      else if (c == '=' && i + 4 == text.size() && k >= 2) d = 0;
      if (d < 0) {
        *why = "is not valid base64 at character " + std::to_string(i + k);
        return false;
      }
      n = (n << 6) | static_cast<std::uint32_t>(d);
    }
    for (int shift = 16; shift >= 0 && o < bytes; shift -= 8) raw[o++] = static_cast<unsigned char>((n >> shift) & 255);
  }
  out->resize(count);
  for (std::size_t j = 0; j < count; ++j) {
    std::uint64_t u = 0;
    for (int b = 7; b >= 0; --b) u = (u << 8) | raw[8 * j + static_cast<std::size_t>(b)];
    std::memcpy(&(*out)[j], &u, sizeof u);
  }
  return true;
}

// The session options the reading uses, checked; the others are the
// capture's own (refit and coverage pacing, calibrate options) and only
// named: an unknown one is refused, as the JS reader refuses it.
struct SessionOptions {
  double max_per_azimuth = static_cast<double>(magcal::limits::session_max_samples_per_azimuth);
  double max_total = static_cast<double>(magcal::limits::session_max_total_samples);
  magcal::FitMethod live_fit = magcal::FitMethod::taubin;
};

bool read_options(const json& o, SessionOptions* out, Refusal* r) {
  static const char* const kKnown[] = {"azimuthsDeg", "maxSamplesPerAzimuth", "maxTotalSamples", "refitEvery", "coverageEvery",
                                       "coverageIntervalMs", "liveFitMethod", "turnSelection", "calibrateOptions"};
  for (auto it = o.begin(); it != o.end(); ++it) {
    bool known = false;
    for (const char* k : kKnown) known = known || it.key() == k;
    if (!known) {
      std::string list;
      for (const char* k : kKnown) list += (list.empty() ? "" : ", ") + std::string(k);
      *r = schema("field \"options\": unknown session option '" + it.key() + "'; known: " + list);
      return false;
    }
  }
  for (const char* k : {"maxSamplesPerAzimuth", "maxTotalSamples", "refitEvery", "coverageEvery"}) {
    const json* v = member(o, k);
    double d = 0;
    if (v != nullptr && (!safe_integer(v, &d) || d < 1)) {
      *r = schema(std::string("field \"options.") + k + "\" must be a positive integer, got " + shown(v));
      return false;
    }
    if (v != nullptr && std::strcmp(k, "maxSamplesPerAzimuth") == 0) out->max_per_azimuth = d;
    if (v != nullptr && std::strcmp(k, "maxTotalSamples") == 0) out->max_total = d;
  }
  if (const json* v = member(o, "turnSelection"); v != nullptr && *v != "all" && *v != "one") {
    *r = schema("field \"options.turnSelection\" must be \"all\" or \"one\", got " + shown(v));
    return false;
  }
  if (const json* v = member(o, "liveFitMethod")) {
    magcal::FitMethod m{};
    if (!v->is_string() || !magcal::parse_fit_method(v->get_ref<const std::string&>().c_str(), &m) ||
        m == magcal::FitMethod::geometric) {
      *r = schema("field \"options.liveFitMethod\" must be a fit from moments (lsq, direct, taubin, lsq_origin), got " +
                  shown(v));
      return false;
    }
    out->live_fit = m;
  }
  return true;
}

// The document's top level: schema, version and the fields every reader needs.
bool read_head(const json& d, SessionOptions* opts, Refusal* r) {
  if (!d.is_object()) return *r = schema("field \"(document)\" must be an object, got " + shown(&d)), false;
  const json* s = member(d, "schema");
  if (s == nullptr || *s != "magcal.session")
    return *r = schema("field \"schema\" must be \"magcal.session\", got " + shown(s)), false;
  const json* v = member(d, "version");
  double version = 0;
  if (!safe_integer(v, &version) || version < 1)
    return *r = schema("field \"version\" must be an integer >= 1, got " + shown(v)), false;
  if (version > kSessionVersion)
    return *r = schema("version " + shown(v) + " is newer than this magcal reads (" + std::to_string(kSessionVersion) + ")"),
           false;
  const json* o = member(d, "options");
  if (o == nullptr || !o->is_object()) return *r = schema("field \"options\" must be an object, got " + shown(o)), false;
  const json* a = member(d, "azimuths");
  if (a == nullptr || !a->is_array()) return *r = schema("field \"azimuths\" must be an array, got " + shown(a)), false;
  if (a->empty()) return *r = schema("field \"azimuths\" holds no azimuth"), false;
  double current = 0;
  if (!finite_number(member(d, "currentAzimuthDeg"), &current))
    return *r = schema("field \"currentAzimuthDeg\" must be a number, got " + shown(member(d, "currentAzimuthDeg"))), false;
  return read_options(*o, opts, r);
}

// The fields of a session no calibration uses, checked all the same: a
// document with a bad one is not one the capture wrote.
bool read_tail(const json& d, const std::set<double>& azimuths, Refusal* r) {
  const double current = d.at("currentAzimuthDeg").get<double>();
  if (azimuths.count(current) == 0)
    return *r = schema("field \"currentAzimuthDeg\" " + js_number(current) + " is not one of the azimuths"), false;
  if (const json* f = member(d, "sourceFormat"); f != nullptr && !f->is_null()) {
    const json* h = f->is_object() ? member(*f, "header") : nullptr;
    const json* del = f->is_object() ? member(*f, "delimiter") : nullptr;
    bool ok = h != nullptr && h->is_array() && del != nullptr && del->is_string();
    for (std::size_t i = 0; ok && i < h->size(); ++i) ok = (*h)[i].is_string();
    if (!ok) return *r = schema("field \"sourceFormat\" must be {header: [strings], delimiter: string}, got " + shown(f)), false;
  }
  if (const json* c = member(d, "calibration"); c != nullptr && !c->is_null()) {
    const std::string text = c->dump();
    const magcal::Result<magcal::Calibration> cal = magcal_capi::calibration_from_json(text.data(), text.size());
    if (!cal.ok()) return *r = schema("field \"calibration\": " + cal.error.message), false;
  }
  return true;
}

// ECMAScript's n.toFixed(0) for 0 <= n < 1e21: the nearer integer, the
// larger on a tie (the exact value's, so 0.5 rounds to 1, 2.5 to 3).
std::string to_fixed0(double v) {
  double n = std::floor(v);
  if (v - n >= 0.5) n += 1;
  return js_number(n);
}

std::string count_of(std::size_t n, const char* name) {
  return std::to_string(n) + " " + name + (n == 1 ? "" : "s");
}

struct ReadSet {
  double azimuth_deg = 0;
  std::vector<double> x, y;
  magcal::TurnSelection selection;
};

// One entry of "azimuths": its samples decoded and checked, within the caps.
bool read_set(const json& a, std::size_t i, const SessionOptions& opts, std::size_t* total, ReadSet* out, Refusal* r) {
  const std::string p = "azimuths[" + std::to_string(i) + "]";
  if (!a.is_object()) return *r = schema("field \"" + p + "\" must be an object, got " + shown(&a)), false;
  if (!finite_number(member(a, "azimuthDeg"), &out->azimuth_deg))
    return *r = schema("field \"" + p + ".azimuthDeg\" must be a number, got " + shown(member(a, "azimuthDeg"))), false;
  double count_d = 0;
  if (!safe_integer(member(a, "count"), &count_d))
    return *r = schema("field \"" + p + ".count\" must be a non-negative integer, got " + shown(member(a, "count"))), false;
  if (count_d > opts.max_per_azimuth)
    return *r = {kNotSession + std::string("field \"") + p + ".count\" " + js_number(count_d) +
                     " exceeds options.maxSamplesPerAzimuth (" + js_number(opts.max_per_azimuth) + ")",
                 "LIMIT_EXCEEDED"},
           false;
  const std::size_t count = static_cast<std::size_t>(count_d);
  *total += count;
  if (static_cast<double>(*total) > opts.max_total)
    return *r = {kNotSession + std::string("the samples up to ") + p + " (" + std::to_string(*total) +
                     ") exceed options.maxTotalSamples (" + js_number(opts.max_total) + ")",
                 "LIMIT_EXCEEDED"},
           false;
  std::vector<double> t;
  std::string why;
  for (const char* k : {"x", "y", "t"}) {
    std::vector<double>* col = k[0] == 'x' ? &out->x : k[0] == 'y' ? &out->y : &t;
    if (!decode_doubles(member(a, k), count, col, &why)) return *r = schema("field \"" + p + "." + k + "\" " + why), false;
  }
  for (std::size_t j = 0; j < count; ++j)
    if (!std::isfinite(out->x[j]) || !std::isfinite(out->y[j]))
      return *r = {kNotSession + std::string("field \"") + p + "\" sample " + std::to_string(j) + " is not finite (x = " +
                       js_number(out->x[j]) + ", y = " + js_number(out->y[j]) + ")",
                   "NON_FINITE"},
             false;
  const json* sel = member(a, "selection");
  double turn = 0;
  if (sel != nullptr && *sel == "all") out->selection = magcal::TurnSelection{};
  else if (safe_integer(sel, &turn)) out->selection = magcal::TurnSelection{false, static_cast<std::size_t>(turn)};
  else return *r = schema("field \"" + p + ".selection\" must be \"all\" or a turn index, got " + shown(sel)), false;
  return true;
}

// The selected samples of every set, or the azimuths without them.
bool select_sets(std::vector<ReadSet>& sets, const SessionOptions& opts, SessionSets* out, Refusal* r) {
  std::string missing;
  std::size_t n_missing = 0;
  for (ReadSet& s : sets) {
    std::vector<double> xy(2 * s.x.size());
    for (std::size_t j = 0; j < s.x.size(); ++j) xy[2 * j] = s.x[j], xy[2 * j + 1] = s.y[j];
    const magcal::PointSpan points{xy.data(), s.x.size(), nullptr};
    const magcal::SessionSetSelection sel = magcal::select_session_samples(points, s.selection, opts.live_fit);
    out->total_samples += s.x.size();
    if (!sel.usable()) {
      missing += (n_missing++ ? ", " : "") + js_number(s.azimuth_deg) + "° (" + count_of(s.x.size(), "sample") +
                 ", " + to_fixed0(sel.coverage.covered_deg) + "° covered)";
      continue;
    }
    out->azimuth_deg.push_back(s.azimuth_deg);
    out->xy.emplace_back(xy.begin() + static_cast<std::ptrdiff_t>(2 * sel.range->first),
                         xy.begin() + static_cast<std::ptrdiff_t>(2 * sel.range->end));
    s = ReadSet{};
  }
  if (n_missing == 0) return true;
  *r = {std::string("no complete turn yet at ") + (n_missing == 1 ? "azimuth " : "azimuths ") + missing +
            "; roll the carrier a full turn there first",
        "INSUFFICIENT_COVERAGE"};
  return false;
}

bool read_text(const std::string& path, std::string* text, Refusal* r) {
  File f(std::fopen(path.c_str(), "rb"));
  if (!f) return *r = {std::string("cannot open: ") + std::strerror(errno), "IO_ERROR"}, false;
  char buf[1 << 16];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f.get())) > 0) {
    if (text->size() + n > magcal::limits::session_max_text_bytes)
      return *r = {"the session is larger than " + std::to_string(magcal::limits::session_max_text_bytes) + " bytes",
                   "LIMIT_EXCEEDED"},
             false;
    text->append(buf, n);
  }
  if (std::ferror(f.get())) return *r = {std::string("cannot read: ") + std::strerror(errno ? errno : EIO), "IO_ERROR"}, false;
  return true;
}

bool read_session(const std::string& path, SessionSets* out, Refusal* r) {
  std::string text;
  if (!read_text(path, &text, r)) return false;
  json d;
  try {
    d = json::parse(text);
  } catch (const json::parse_error& e) {
    return *r = {kNotSession + std::string("the JSON is malformed at byte ") + std::to_string(e.byte), "PARSE_ERROR"}, false;
  } catch (const json::exception& e) {  // a number out of range
    return *r = {kNotSession + std::string("the JSON is malformed: ") + e.what(), "PARSE_ERROR"}, false;
  }
  text = std::string();
  SessionOptions opts;
  if (!read_head(d, &opts, r)) return false;
  json& azimuths = d["azimuths"];
  std::vector<ReadSet> sets(azimuths.size());
  std::set<double> seen;
  std::size_t total = 0;
  for (std::size_t i = 0; i < azimuths.size(); ++i) {
    if (!read_set(azimuths[i], i, opts, &total, &sets[i], r)) return false;
    if (!seen.insert(sets[i].azimuth_deg).second)
      return *r = schema("field \"azimuths[" + std::to_string(i) + "].azimuthDeg\" " + js_number(sets[i].azimuth_deg) +
                         " repeats an earlier azimuth"),
             false;
    azimuths[i] = nullptr;  // its base64 text is no longer needed
  }
  return read_tail(d, seen, r) && select_sets(sets, opts, out, r);
}

}  // namespace

bool looks_like_session(const std::string& path) {
  if (path == "-") return false;
  File f(std::fopen(path.c_str(), "rb"));
  if (!f) return false;
  unsigned char buf[256];
  const std::size_t n = std::fread(buf, 1, sizeof buf, f.get());
  std::size_t i = n >= 3 && buf[0] == 0xEF && buf[1] == 0xBB && buf[2] == 0xBF ? 3 : 0;
  while (i < n && (buf[i] == ' ' || buf[i] == '\t' || buf[i] == '\n' || buf[i] == '\r')) ++i;
  return i < n && buf[i] == '{';
}

bool read_session(const std::string& path, SessionSets* out, std::string* err) {
  Refusal r;
  if (read_session(path, out, &r)) return true;
  *err = r.message + " (" + r.status + ")";
  return false;
}

}  // namespace cli
