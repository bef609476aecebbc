// Multi-azimuth calibration and applying a calibration. The report object
// mirrors the calibration JSON schema (docs/calibration-json.md) field for
// field, in camelCase, so js/src/json.js is a pure renaming.
#include <emscripten/bind.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "convert.hpp"
#include "magcal/apply.hpp"
#include "magcal/calibrate_many.hpp"
#include "magcal/calibration.hpp"
#include "magcal/option_table.hpp"
#include "magcal/report_fields.hpp"
#include "magcal/report_text.hpp"
#include "magcal/tracker.hpp"

using emscripten::val;
using namespace magcal;
using namespace magcal_wasm;

namespace {

// One option from a JS object (its camelCase key). The JS layer has already
// checked the types and merged the defaults; names and ranges are the core's.
template <class Options>
Error read_option(const val& o, const OptionSpec& spec, Options* out) {
  const std::string key = camel_case(spec.name);
  const val v = o[key];
  double x = 0;
  if (spec.kind == OptionKind::choice) {
    int found = 0;
    if (Error e = choice_from_name(spec, v.isString() ? v.as<std::string>() : std::string(), &found); e.status != Status::ok)
      return e;
    x = found;
  } else if (spec.kind == OptionKind::flag) {
    x = v.as<bool>() ? 1 : 0;
  } else {
    x = v.as<double>();
  }
  return set_option(*out, spec, x);
}

// The core names an option "option snake_name"; a JS caller passed
// "options.camelName", so messages say that.
Error in_js_terms(Error e, OptionFamily family) {
  const std::string prefix = "option ";
  if (e.status == Status::ok || e.message.compare(0, prefix.size(), prefix) != 0) return e;
  const std::size_t end = e.message.find_first_of(" :", prefix.size());
  const std::string name = e.message.substr(prefix.size(), end - prefix.size());
  if (find_option(family, name.c_str()) == nullptr) return e;
  e.message = "options." + camel_case(name.c_str()) + e.message.substr(end);
  return e;
}

template <class Options>
Error read_options(const val& o, OptionFamily family, Options* out) {
  Options c;
  std::size_t n = 0;
  const OptionSpec* specs = option_specs(family, &n);
  for (std::size_t i = 0; i < n; ++i) {
    Error e = read_option(o, specs[i], &c);
    if (e.status != Status::ok) return in_js_terms(e, family);
  }
  Error e = validate(c);
  if (e.status == Status::ok) *out = c;
  return in_js_terms(e, family);
}

// `full` adds the options a report's JSON does not carry
// (computeUncertainty), so a report's options round-trip through JSON.
template <class Options>
val options_object(const Options& c, OptionFamily family, bool full) {
  val o = val::object();
  std::size_t n = 0;
  const OptionSpec* specs = option_specs(family, &n);
  for (std::size_t i = 0; i < n; ++i) {
    const OptionSpec& s = specs[i];
    if (!s.in_report && !full) continue;
    const double v = get_option(c, s);
    const std::string key = camel_case(s.name);
    if (s.kind == OptionKind::choice) o.set(key, std::string(s.choice_name(static_cast<int>(v))));
    else if (s.kind == OptionKind::flag) o.set(key, v != 0);
    else o.set(key, v);
  }
  return o;
}

val field_object(const ReportField& f, const FieldValue& v) {
  if (v.is_null) return val::null();
  switch (f.kind) {
    case FieldKind::number:
    case FieldKind::count: return val(v.v[0]);
    case FieldKind::flag: return val(v.v[0] != 0);
    case FieldKind::vec2: return vec2(Vec2(v.v[0], v.v[1]));
    case FieldKind::mat2: {
      Mat2 m;
      m << v.v[0], v.v[1], v.v[2], v.v[3];
      return mat2(m);
    }
    case FieldKind::text: return val(std::string(v.text));
    case FieldKind::indices: return number_array(*v.indices);
    case FieldKind::texts: {
      val a = val::array();
      for (const std::string& t : *v.texts) a.call<void>("push", t);
      return a;
    }
    case FieldKind::rows: return vec2(Vec2(v.v[0], v.v[1]));
    case FieldKind::group:
    case FieldKind::sets: break;
  }
  return val::null();
}

// The report object as the core's field table walks it, camelCase keys.
class JsReport final : public ReportVisitor {
 public:
  JsReport() { stack_.push_back(val::object()); }
  val take() { return stack_.front(); }
  void leaf(const char* name, const ReportField& f, const FieldValue& v) override {
    stack_.back().set(camel_case(name), field_object(f, v));
  }
  void absent_group(const char* name) override { stack_.back().set(camel_case(name), val::null()); }
  void begin_group(const char* name) override { open(name, val::object()); }
  void end_group() override { close(); }
  void begin_sets(const char* name) override { open(name, val::array()); }
  void end_sets() override { close(); }

 private:
  void open(const char* name, val v) {
    names_.push_back(name ? camel_case(name) : std::string());
    stack_.push_back(v);
  }
  void close() {
    val done = stack_.back();
    stack_.pop_back();
    if (stack_.back().isArray()) stack_.back().call<void>("push", done);
    else stack_.back().set(names_.back(), done);
    names_.pop_back();
  }
  std::vector<val> stack_;
  std::vector<std::string> names_;
};

val calibration_object(const CalibrationReport& r) {
  val o = val::object();
  o.set("K", mat2(r.K));
  o.set("b", vec2(r.b));
  const Calibration cal = calibration_of(r);
  if (cal.has_azimuth_offset) {
    val off = val::object();
    off.set("m", vec2(cal.m));
    off.set("n", vec2(cal.n));
    o.set("azimuthOffset", off);
  } else {
    o.set("azimuthOffset", val::null());
  }
  o.set("options", options_object(r.options, OptionFamily::calibration, false));
  JsReport visitor;
  visit_report(r, visitor);
  val rep = visitor.take();
  rep.set("text", report_text(r));
  o.set("report", rep);
  return o;
}

// One unit: {xy, counts, azimuths, options, input, meta}.
// xy: all sets interleaved back to back; counts[i] samples in set i.
// input: null, or the parser's line counts {lines, samples, skipped, unselected, header, rejected}
// (checked in JS; unselected may be absent: 0).
// meta: null, or per set {label: string | null, firstLine, lastLine} (checked in JS).
// The samples are copied into `xy` (they must outlive the call); an error
// keeps the unit from the core.
Error read_capture(const val& u, std::unique_ptr<Doubles>* xy_out, Capture* c) {
  if (Error e = read_options(u["options"], OptionFamily::calibration, &c->options); e.status != Status::ok) return e;
  *xy_out = std::make_unique<Doubles>(u["xy"]);
  const Doubles& xy = **xy_out;
  const std::vector<double> counts = to_doubles(u["counts"]);
  const std::vector<double> az = to_doubles(u["azimuths"]);
  if (counts.size() != az.size()) return {Status::size_mismatch, "counts and azimuths have different lengths"};
  const val meta = u["meta"];
  std::vector<AzimuthInput>& sets = c->sets;
  sets.resize(counts.size());
  std::size_t at = 0;
  for (std::size_t i = 0; i < counts.size(); ++i) {
    const double n = counts[i];
    if (!(n >= 0) || n != std::floor(n) || n > double(xy.size() / 2 - at))
      return {Status::size_mismatch, "set " + std::to_string(i) + ": count does not fit the samples"};
    sets[i].azimuth_deg = az[i];
    sets[i].points = PointSpan{xy.data() + 2 * at, static_cast<std::size_t>(n), nullptr};
    if (meta.isArray()) {
      const val m = meta[i];
      if (m["label"].isString()) sets[i].label = m["label"].as<std::string>();
      if (m["firstLine"].isNumber()) sets[i].first_line = static_cast<std::uint64_t>(m["firstLine"].as<double>());
      if (m["lastLine"].isNumber()) sets[i].last_line = static_cast<std::uint64_t>(m["lastLine"].as<double>());
    }
    at += static_cast<std::size_t>(n);
  }
  if (2 * at != xy.size()) return {Status::size_mismatch, "the set counts do not add up to the number of samples"};
  const val input = u["input"];
  if (!input.isNull() && !input.isUndefined()) {
    LineCounts lc;
    lc.lines = static_cast<std::uint64_t>(input["lines"].as<double>());
    lc.samples = static_cast<std::uint64_t>(input["samples"].as<double>());
    lc.skipped = static_cast<std::uint64_t>(input["skipped"].as<double>());
    if (input["unselected"].isNumber()) lc.unselected = static_cast<std::uint64_t>(input["unselected"].as<double>());
    lc.header = static_cast<std::uint64_t>(input["header"].as<double>());
    lc.rejected = static_cast<std::uint64_t>(input["rejected"].as<double>());
    // The format the parser read (counts from parser.counts carry it); any
    // other value, or none, is "not known".
    const val format = input["format"];
    if (format.isString() && !parse_line_format(format.as<std::string>().c_str(), &lc.format))
      lc.format = LineFormat::automatic;
    c->input = lc;
  }
  return {};
}

// The units (an array of read_capture's objects) -> per unit, in order, the
// status object with `calibration` when it succeeded: the core's
// calibrate_many (one job: the wasm build has no threads). calibrate() is
// the batch of one.
val calibrate_many_js(val units) {
  const std::size_t n = units["length"].as<std::size_t>();
  val a = val::array();
  std::vector<char> failed(n);
  std::vector<std::unique_ptr<Doubles>> samples(n);
  // One capture per unit, read in place; a unit that cannot be read goes
  // with no set (the core refuses it at once) and its result is its error.
  std::vector<Capture> captures(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Error e = read_capture(units[i], &samples[i], &captures[i]);
    if (e.status == Status::ok) continue;
    failed[i] = 1;
    captures[i].sets.clear();
    a.set(i, status_object(e));
  }
  const std::vector<Result<CalibrationReport>> results = calibrate_many(captures, 1);
  for (std::size_t i = 0; i < n; ++i) {
    if (failed[i]) continue;
    val o = status_object(results[i].error);
    if (results[i].ok()) o.set("calibration", calibration_object(results[i].value));
    a.set(i, o);
  }
  return a;
}

val default_options_js(std::string preset) {
  if (preset == "document") return options_object(document_options(), OptionFamily::calibration, true);
  return options_object(CalibrationOptions{}, OptionFamily::calibration, true);
}

// The core's rule for a calibration from outside (magcal::validate).
val validate_calibration_js(val cal_in) { return status_object(validate(read_calibration(cal_in))); }

// x and y (same length, checked by the JS layer) -> one Float64Array
// [x..., y..., rollDeg...] (js/src/core.js splits it), or the status object.
// Separate columns in and one array out: the JS interleaving and two of the
// three result copies cost more than apply itself.
// With `out` ({x, y, rollDeg}, Float64Arrays of at least n, checked by the
// JS layer) the results are copied into those arrays instead and undefined
// is returned: a fresh result array costs a page fault per 4 KB on first
// touch, which at 100,000 samples was most of the call.
val apply_js(val cal_in, val x_in, val y_in, double heading_deg, val out_in) {
  const Calibration c = read_calibration(cal_in);
  Error e = validate(c);
  if (e.status != Status::ok) return status_object(e);
  const Doubles xs(x_in), ys(y_in);
  const std::size_t n = std::min(xs.size(), ys.size());
  // Uninitialised buffers (every element is written): a zero-fill of the
  // 7 n doubles cost about a fifth of the call.
  const std::unique_ptr<double[]> xy(new double[2 * n + 1]), out(new double[2 * n + 1]), res(new double[3 * n + 1]);
  for (std::size_t i = 0; i < n; ++i) xy[2 * i] = xs[i], xy[2 * i + 1] = ys[i];
  // A separate output: an aliased one takes the loop's scalar version.
  e = apply_calibration(c, PointSpan{xy.get(), n, nullptr}, out.get(), res.get() + 2 * n, heading_deg);
  if (e.status != Status::ok) return status_object(e);
  for (std::size_t i = 0; i < n; ++i) res[i] = out[2 * i], res[n + i] = out[2 * i + 1];
  if (!out_in.isUndefined()) {
    // Each view is made and consumed before anything can grow memory.
    out_in["x"].call<void>("set", val(emscripten::typed_memory_view(n, res.get())));
    out_in["y"].call<void>("set", val(emscripten::typed_memory_view(n, res.get() + n)));
    out_in["rollDeg"].call<void>("set", val(emscripten::typed_memory_view(n, res.get() + 2 * n)));
    return val::undefined();
  }
  return f64(res.get(), 3 * n);
}

val default_tracker_options_js() { return options_object(TrackerOptions{}, OptionFamily::tracker, true); }

// The core's rule for tracker options (magcal::validate), checked before a
// Tracker is made: its constructor cannot fail.
val validate_tracker_options_js(val o) {
  TrackerOptions t;
  return status_object(read_options(o, OptionFamily::tracker, &t));
}

// The run-time re-centring tracker. The JS layer checks the calibration and
// merges the options with defaultTrackerOptions() before constructing it.
class Tracker {
 public:
  Tracker(val cal, val o) : t_(read_calibration(cal), read(o)) {}
  // xy interleaved -> roll angles in degrees, one per sample.
  val push(val xy_in) {
    const Doubles xy(xy_in);
    std::vector<double> roll(xy.size() / 2);
    for (std::size_t i = 0; i < roll.size(); ++i) roll[i] = t_.push(xy[2 * i], xy[2 * i + 1]);
    return f64(roll);
  }
  // The same from separate x and y columns (what the JS API takes), so the
  // JS side does not interleave them first.
  // With `out` (a Float64Array of at least n, checked by the JS layer) the
  // rolls are copied into it and undefined is returned (no fresh array).
  val push_columns(val x_in, val y_in, val out) {
    const Doubles xs(x_in), ys(y_in);
    std::vector<double> roll(std::min(xs.size(), ys.size()));
    for (std::size_t i = 0; i < roll.size(); ++i) roll[i] = t_.push(xs[i], ys[i]);
    if (!out.isUndefined()) {
      out.call<void>("set", val(emscripten::typed_memory_view(roll.size(), roll.data())));
      return val::undefined();
    }
    return f64(roll);
  }
  double push_one(double x, double y) { return t_.push(x, y); }
  // Every refined roll ready, oldest first (the smoother).
  val smoothed() {
    std::vector<double> r(t_.smoothed_available());
    t_.pop_smoothed(r.data(), r.size());
    return f64(r);
  }
  val finish() {
    t_.finish_smoothing();
    return smoothed();
  }
  val offset() const { return vec2(t_.offset()); }
  double refits() const { return static_cast<double>(t_.refits()); }
  void reset() { t_.reset(); }

 private:
  static TrackerOptions read(const val& o) {
    TrackerOptions t;
    read_options(o, OptionFamily::tracker, &t);  // checked by validateTrackerOptions first
    return t;
  }
  RollTracker t_;
};

}  // namespace

EMSCRIPTEN_BINDINGS(magcal_calibrate) {
  emscripten::function("defaultTrackerOptions", &default_tracker_options_js);
  emscripten::class_<Tracker>("Tracker")
      .constructor<val, val>()
      .function("push", &Tracker::push)
      .function("pushColumns", &Tracker::push_columns)
      .function("pushOne", &Tracker::push_one)
      .function("smoothed", &Tracker::smoothed)
      .function("finish", &Tracker::finish)
      .function("offset", &Tracker::offset)
      .function("refits", &Tracker::refits)
      .function("reset", &Tracker::reset);
  emscripten::function("validateTrackerOptions", &validate_tracker_options_js);
  emscripten::function("calibrateMany", &calibrate_many_js);
  emscripten::function("defaultOptions", &default_options_js);
  emscripten::function("apply", &apply_js);
  emscripten::function("validateCalibration", &validate_calibration_js);
}
