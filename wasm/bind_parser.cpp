// The core's incremental text parser as a class: JS feeds Uint8Array chunks
// and gets columns of samples back. The caller must delete() it; the JS
// wrapper (js/src/parser.js) does that in finish()/close().
#include <emscripten/bind.h>

#include "convert.hpp"
#include "sets.hpp"
#include "magcal/stream_parser.hpp"

using emscripten::val;
using namespace magcal;
using namespace magcal_wasm;

namespace {

// A column given as a header name (string) or a 0-based index (number).
ColumnRef column_of(const val& v) {
  ColumnRef c;
  if (v.isString()) c.name = v.as<std::string>();
  else if (v.isNumber()) c.index = v.as<int>();
  return c;
}

ParserOptions read_parser_options(const val& o) {
  ParserOptions p;
  p.x = column_of(o["x"]);
  p.y = column_of(o["y"]);
  p.azimuth = column_of(o["azimuth"]);
  p.time = column_of(o["time"]);
  p.reference = column_of(o["reference"]);
  const std::string d = o["delimiter"].as<std::string>();
  p.delimiter = d.empty() ? 0 : d[0];
  const val c = o["checksum"];
  if (c.isString() && !parse_checksum(c.as<std::string>().c_str(), &p.checksum)) p.checksum = static_cast<Checksum>(-1);
  p.max_line_length = o["maxLineLength"].as<double>();
  p.max_samples = o["maxSamples"].as<double>();
  p.max_rejects_kept = o["maxRejectsKept"].as<double>();
  const val f = o["format"];
  if (f.isString() && !parse_line_format(f.as<std::string>().c_str(), &p.format)) p.format = static_cast<LineFormat>(-1);
  // rows [first, last] and timeRange [min, max]; null or absent: open. The JS
  // wrapper checks the types; the core checks the ranges.
  const val rows = o["rows"];
  if (rows.isArray()) {
    const val a = rows[0], b = rows[1];
    if (a.isNumber()) p.first_line = static_cast<std::uint64_t>(a.as<double>());
    if (b.isNumber()) p.last_line = static_cast<std::uint64_t>(b.as<double>());
  }
  const val time = o["timeRange"];
  if (time.isArray()) {
    const val a = time[0], b = time[1];
    if (a.isNumber()) p.time_min = a.as<double>();
    if (b.isNumber()) p.time_max = b.as<double>();
  }
  return p;
}

// The core's option rule (magcal::validate), for the JS layer to report
// before constructing a parser.
val validate_parser_options_js(val options) { return status_object(validate(read_parser_options(options))); }

class Parser {
 public:
  explicit Parser(val options) : p_(read_parser_options(options)) {}

  val feed(val bytes_in) {
    const std::vector<std::uint8_t> bytes = emscripten::convertJSArrayToNumberVector<std::uint8_t>(bytes_in);
    out_.clear();
    const Error e = p_.feed(reinterpret_cast<const char*>(bytes.data()), bytes.size(), out_);
    return batch(e);
  }

  val finish() {
    out_.clear();
    return batch(p_.finish(out_));
  }

  val rejected() const {
    val a = val::array();
    for (const RejectedLine& r : p_.rejected()) {
      val o = val::object();
      o.set("line", static_cast<double>(r.line));
      o.set("code", std::string(status_name(r.reason)));
      o.set("message", r.message);
      a.call<void>("push", o);
    }
    return a;
  }

  double rejected_count() const { return static_cast<double>(p_.rejected_count()); }
  double lines() const { return static_cast<double>(p_.lines()); }
  double samples() const { return static_cast<double>(p_.samples()); }
  bool has_azimuth() const { return p_.has_azimuth(); }
  bool has_time() const { return p_.has_time(); }
  // What became of every line, and what the parser detected.
  val counts() const {
    const LineCounts& c = p_.counts();
    val o = val::object();
    o.set("lines", static_cast<double>(c.lines));
    o.set("samples", static_cast<double>(c.samples));
    o.set("skipped", static_cast<double>(c.skipped));
    o.set("unselected", static_cast<double>(c.unselected));
    o.set("header", static_cast<double>(c.header));
    o.set("rejected", static_cast<double>(c.rejected));
    if (c.format == LineFormat::automatic) o.set("format", val::null());
    else o.set("format", std::string(line_format_name(c.format)));
    return o;
  }
  val detected() const {
    val o = val::object();
    o.set("delimiter", p_.delimiter() ? std::string(1, p_.delimiter()) : std::string());
    o.set("fields", static_cast<double>(p_.fields()));
    o.set("x", p_.x_column());
    o.set("y", p_.y_column());
    o.set("azimuth", p_.azimuth_column());
    o.set("time", p_.time_column());
    o.set("reference", p_.reference_column());
    o.set("checksummed", p_.checksummed());
    o.set("format", std::string(line_format_name(p_.format())));
    o.set("labelled", p_.labelled_azimuth());
    o.set("unselected", static_cast<double>(p_.unselected()));
    o.set("deviceLines", static_cast<double>(p_.device_lines()));
    return o;
  }
  val header() const {
    val a = val::array();
    for (const std::string& h : p_.header()) a.call<void>("push", h);
    return a;
  }
  val labels() const {
    val a = val::array();
    for (const std::string& l : p_.labels()) a.call<void>("push", l);
    return a;
  }
  void reset() { p_.reset(); }

 private:
  // Columns rather than one object per sample: a 1 MB chunk holds ~40k samples.
  val batch(const Error& e) const {
    const std::size_t n = out_.size();
    std::vector<double> x(n), y(n), az(n), t(n), ref(n), line(n);
    std::vector<std::int32_t> label(n);
    for (std::size_t i = 0; i < n; ++i) {
      x[i] = out_[i].x;
      y[i] = out_[i].y;
      az[i] = out_[i].azimuth_deg;
      t[i] = out_[i].t;
      ref[i] = out_[i].reference;
      line[i] = static_cast<double>(out_[i].line);
      label[i] = out_[i].label;
    }
    val o = status_object(e);
    o.set("count", static_cast<double>(n));
    o.set("x", f64(x));
    o.set("y", f64(y));
    o.set("azimuthDeg", f64(az));
    o.set("t", f64(t));
    o.set("reference", f64(ref));
    o.set("line", f64(line));
    o.set("label", owned_copy(val::global("Int32Array"), label.data(), n));
    return o;
  }

  StreamParser p_;
  std::vector<ParsedSample> out_;
};

// The core's split_turns (one set per complete roll turn) over one batch
// of columns (sets.hpp). Grouping by azimuth (SetGrouper) is in the module
// loaded on demand (bind_sets.cpp): the page does not group.
val split_turns_js(val cols) {
  std::vector<ParsedSample> s;
  if (!samples_of(cols, &s))
    return status_object(Error{Status::size_mismatch, "the batch's columns differ in length"});
  const Result<SampleSets> r = split_turns(s);
  return sets_js(r.error, r.ok() ? &r.value : nullptr);
}

val default_parser_options_js() {
  const ParserOptions p;
  val o = val::object();
  o.set("maxLineLength", static_cast<double>(p.max_line_length));
  o.set("maxSamples", static_cast<double>(p.max_samples));
  o.set("maxRejectsKept", static_cast<double>(p.max_rejects_kept));
  o.set("checksum", std::string(checksum_name(p.checksum)));
  o.set("format", std::string(line_format_name(p.format)));
  return o;
}

// Every limit of the library (magcal/limits.hpp), so JS checks derive from it.
val limits_js() {
  val o = val::object();
  o.set("maxAbsSample", limits::max_abs_sample);
  o.set("maxAbsAngleDeg", limits::max_abs_angle_deg);
  o.set("minLineLength", static_cast<double>(limits::min_line_length));
  o.set("maxLineLength", static_cast<double>(limits::max_line_length));
  o.set("maxSets", static_cast<double>(limits::max_sets));
  o.set("maxIterations", limits::max_iterations);
  o.set("maxLabelLength", static_cast<double>(limits::max_label_length));
  // The quality grade's bands (predicted roll error, degrees): A up to the first, ... E above the last.
  val bands = val::array();
  for (double b : limits::grade_band_deg) bands.call<void>("push", b);
  o.set("gradeBandDeg", bands);
  return o;
}

}  // namespace

EMSCRIPTEN_BINDINGS(magcal_parser) {
  emscripten::function("defaultParserOptions", &default_parser_options_js);
  emscripten::function("validateParserOptions", &validate_parser_options_js);
  emscripten::function("limits", &limits_js);
  emscripten::function("splitTurns", &split_turns_js);
  emscripten::class_<Parser>("Parser")
      .constructor<val>()
      .function("feed", &Parser::feed)
      .function("finish", &Parser::finish)
      .function("rejected", &Parser::rejected)
      .function("rejectedCount", &Parser::rejected_count)
      .function("lines", &Parser::lines)
      .function("samples", &Parser::samples)
      .function("hasAzimuth", &Parser::has_azimuth)
      .function("hasTime", &Parser::has_time)
      .function("header", &Parser::header)
      .function("counts", &Parser::counts)
      .function("detected", &Parser::detected)
      .function("labels", &Parser::labels)
      .function("reset", &Parser::reset);
}
