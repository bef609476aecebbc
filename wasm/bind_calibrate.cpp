// Multi-azimuth calibration and applying a calibration. The report object
// mirrors the calibration JSON schema (docs/calibration-json.md) field for
// field, in camelCase, so js/src/json.js is a pure renaming.
#include <emscripten/bind.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "convert.hpp"
#include "magcal/apply.hpp"
#include "magcal/calibration.hpp"
#include "magcal/report_text.hpp"
#include "magcal/tracker.hpp"

using emscripten::val;
using namespace magcal;
using namespace magcal_wasm;

namespace {

template <class E, class F>
bool parse_by_name(const std::string& s, int n, F name_of, E* out) {
  for (int i = 0; i < n; ++i)
    if (s == name_of(static_cast<E>(i))) {
      *out = static_cast<E>(i);
      return true;
    }
  return false;
}

// The JS layer has already checked types and merged defaults; names are
// checked here against the core's own tables.
Error read_options(const val& o, CalibrationOptions* out) {
  CalibrationOptions c;
  auto bad = [](const char* field, const std::string& v) {
    return Error{Status::invalid_argument, std::string("options.") + field + ": unknown value '" + v + "'"};
  };
  std::string s = o["method"].as<std::string>();
  if (!parse_method(s.c_str(), &c.method)) return bad("method", s);
  s = o["fit"].as<std::string>();
  if (!parse_fit_method(s.c_str(), &c.fit)) return bad("fit", s);
  s = o["kForm"].as<std::string>();
  if (!parse_k_form(s.c_str(), &c.k_form)) return bad("kForm", s);
  s = o["radius"].as<std::string>();
  if (!parse_by_name<RadiusMode>(s, 3, radius_mode_name, &c.radius)) return bad("radius", s);
  s = o["bias"].as<std::string>();
  if (!parse_by_name<BiasModel>(s, bias_model_count, bias_model_name, &c.bias)) return bad("bias", s);
  c.reference_radius = o["referenceRadius"].as<double>();
  c.min_coverage_deg = o["minCoverageDeg"].as<double>();
  c.reject_outliers = o["rejectOutliers"].as<bool>();
  c.outlier_sigma = o["outlierSigma"].as<double>();
  c.exclude_saturated = o["excludeSaturated"].as<bool>();
  c.saturation_low = o["saturationLow"].as<double>();
  c.saturation_high = o["saturationHigh"].as<double>();
  c.max_iterations = o["maxIterations"].as<int>();
  c.compute_uncertainty = o["computeUncertainty"].as<bool>();
  *out = c;
  return validate(c);
}

// `full` adds computeUncertainty, which the JSON schema does not carry: a
// report's options hold exactly the schema's fields so JSON round-trips.
val options_object(const CalibrationOptions& c, bool full) {
  val o = val::object();
  o.set("method", std::string(method_name(c.method)));
  o.set("fit", std::string(fit_method_name(c.fit)));
  o.set("kForm", std::string(k_form_name(c.k_form)));
  o.set("radius", std::string(radius_mode_name(c.radius)));
  o.set("referenceRadius", c.reference_radius);
  o.set("bias", std::string(bias_model_name(c.bias)));
  o.set("minCoverageDeg", c.min_coverage_deg);
  o.set("rejectOutliers", c.reject_outliers);
  o.set("outlierSigma", c.outlier_sigma);
  o.set("excludeSaturated", c.exclude_saturated);
  o.set("saturationLow", c.saturation_low);
  o.set("saturationHigh", c.saturation_high);
  o.set("maxIterations", c.max_iterations);
  if (full) o.set("computeUncertainty", c.compute_uncertainty);
  return o;
}

val azimuth_object(const AzimuthReport& a) {
  val o = val::object();
  o.set("azimuthDeg", a.azimuth_deg);
  o.set("samples", static_cast<double>(a.samples));
  o.set("used", static_cast<double>(a.used));
  o.set("outliers", number_array(a.outliers));
  o.set("saturated", number_array(a.saturated));
  o.set("rawCentre", vec2(a.raw_centre));
  o.set("translation", vec2(a.translation));
  o.set("K", mat2(a.K));
  o.set("b", vec2(a.b));
  o.set("semiAxes", vec2(Vec2(a.ellipse.semi_major, a.ellipse.semi_minor)));
  o.set("angleDeg", a.ellipse.angle_deg);
  o.set("radius", a.radius);
  o.set("rmsAlgebraic", a.rms_algebraic);
  o.set("rmsGeometric", a.rms_geometric);
  o.set("coverageDeg", a.coverage.covered_deg);
  o.set("largestGapDeg", a.coverage.largest_gap_deg);
  o.set("gapStartDeg", a.coverage.gap_start_deg);
  o.set("turns", static_cast<double>(a.coverage.turns));
  o.set("turnCentreSpread", a.turn_centre_spread);
  o.set("centreStderr", vec2(a.centre_stderr));
  o.set("predictedRollRmsDeg", a.predicted_roll_rms_deg);
  o.set("label", a.label.empty() ? val::null() : val(a.label));
  if (a.first_line > 0) {
    val rows = val::array();
    rows.call<void>("push", static_cast<double>(a.first_line));
    rows.call<void>("push", static_cast<double>(a.last_line));
    o.set("rows", rows);
  } else {
    o.set("rows", val::null());
  }
  return o;
}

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
  o.set("options", options_object(r.options, false));
  val rep = val::object();
  rep.set("optimalCentre", vec2(r.optimal_centre));
  rep.set("centreSpreadRaw", r.centre_spread_raw);
  rep.set("centreSpreadTranslated", r.centre_spread_translated);
  rep.set("bStderr", vec2(r.b_stderr));
  rep.set("KStderr", mat2(r.K_stderr));
  rep.set("predictedRollRmsDeg", r.predicted_roll_rms_deg);
  rep.set("predictedRollSigmaDeg", r.predicted_roll_sigma_deg);
  rep.set("predictedHeadingRmsDeg", r.predicted_heading_rms_deg);
  rep.set("predictedTrackerRmsDeg", r.predicted_tracker_rms_deg);
  {
    val budget = val::object();
    budget.set("noiseDeg", r.roll_error_noise_deg);
    budget.set("KDeg", r.roll_error_k_deg);
    budget.set("bDeg", r.roll_error_b_deg);
    budget.set("scatterDeg", r.roll_error_scatter_deg);
    rep.set("rollErrorBudget", budget);
  }
  rep.set("frameRotationDeg", r.frame_rotation_deg);
  rep.set("bFromOffsetModel", r.azimuth_offset.used_for_b);
  rep.set("outputRadius", r.output_radius);
  rep.set("jointIterations", r.joint_iterations);
  val q = val::object();
  q.set("grade", std::string(1, r.quality.grade));
  val reasons = val::array();
  for (const std::string& s : r.quality.reasons) reasons.call<void>("push", s);
  q.set("reasons", reasons);
  rep.set("quality", q);
  if (r.input_known) {
    val in = val::object();
    in.set("lines", static_cast<double>(r.input.lines));
    in.set("samples", static_cast<double>(r.input.samples));
    in.set("skipped", static_cast<double>(r.input.skipped));
    in.set("header", static_cast<double>(r.input.header));
    in.set("rejected", static_cast<double>(r.input.rejected));
    if (r.input.format == LineFormat::automatic) in.set("format", val::null());
    else in.set("format", std::string(line_format_name(r.input.format)));
    rep.set("input", in);
  } else {
    rep.set("input", val::null());
  }
  val az = val::array();
  for (const AzimuthReport& a : r.azimuths) az.call<void>("push", azimuth_object(a));
  rep.set("azimuths", az);
  rep.set("text", report_text(r));
  o.set("report", rep);
  return o;
}

// xy: all sets interleaved back to back; counts[i] samples in set i.
// input: null, or the parser's line counts {lines, samples, skipped, header, rejected}.
// meta: null, or per set {label: string | null, firstLine, lastLine} (checked in JS).
val calibrate_js(val xy_in, val counts_in, val azimuths_in, val options, val input, val meta) {
  CalibrationOptions opt;
  Error e = read_options(options, &opt);
  if (e.status != Status::ok) return status_object(e);
  const Doubles xy(xy_in);
  const std::vector<double> counts = to_doubles(counts_in);
  const std::vector<double> az = to_doubles(azimuths_in);
  if (counts.size() != az.size())
    return status_object({Status::size_mismatch, "counts and azimuths have different lengths"});
  std::vector<AzimuthInput> sets(counts.size());
  std::size_t at = 0;
  for (std::size_t i = 0; i < counts.size(); ++i) {
    const double n = counts[i];
    if (!(n >= 0) || n != std::floor(n) || n > double(xy.size() / 2 - at))
      return status_object({Status::size_mismatch, "set " + std::to_string(i) + ": count does not fit the samples"});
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
  if (2 * at != xy.size())
    return status_object({Status::size_mismatch, "the set counts do not add up to the number of samples"});
  Result<CalibrationReport> r;
  if (input.isNull() || input.isUndefined()) {
    r = calibrate(sets, opt);
  } else {
    LineCounts c;
    c.lines = static_cast<std::uint64_t>(input["lines"].as<double>());
    c.samples = static_cast<std::uint64_t>(input["samples"].as<double>());
    c.skipped = static_cast<std::uint64_t>(input["skipped"].as<double>());
    c.header = static_cast<std::uint64_t>(input["header"].as<double>());
    c.rejected = static_cast<std::uint64_t>(input["rejected"].as<double>());
    // The format the parser read (counts from parser.counts carry it); any
    // other value, or none, is "not known".
    const val format = input["format"];
    if (format.isString() && !parse_line_format(format.as<std::string>().c_str(), &c.format))
      c.format = LineFormat::automatic;
    r = calibrate(sets, opt, c);
  }
  val o = status_object(r.error);
  if (r.ok()) o.set("calibration", calibration_object(r.value));
  return o;
}

val default_options_js(std::string preset) {
  if (preset == "document") return options_object(document_options(), true);
  return options_object(CalibrationOptions{}, true);
}

// cal: {K, b, azimuthOffset: null | {m, n}} as calibrate() returns it.
Calibration read_calibration(const val& cal_in) {
  Calibration c;
  c.K = read_mat2(cal_in["K"]);
  c.b = read_vec2(cal_in["b"]);
  val off = cal_in["azimuthOffset"];
  if (!off.isNull() && !off.isUndefined()) {
    c.has_azimuth_offset = true;
    c.m = read_vec2(off["m"]);
    c.n = read_vec2(off["n"]);
  }
  return c;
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

val tracker_options_object(const TrackerOptions& t) {
  val o = val::object();
  o.set("maxWindow", static_cast<double>(t.max_window));
  o.set("refitSweepDeg", t.refit_sweep_deg);
  o.set("minArcDeg", t.min_arc_deg);
  o.set("smoothing", t.smoothing);
  o.set("windowDeg", t.window_deg);
  o.set("predictDrift", t.predict_drift);
  o.set("method", std::string(t.method == TrackerMethod::window ? "window" : "kalman"));
  o.set("driftPerTurn", t.drift_per_turn);
  o.set("noise", t.noise);
  o.set("gateSigma", t.gate_sigma);
  o.set("smoothLagDeg", t.smooth_lag_deg);
  o.set("smoothMaxSamples", static_cast<double>(t.smooth_max_samples));
  return o;
}

val default_tracker_options_js() { return tracker_options_object(TrackerOptions{}); }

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
    t.max_window = static_cast<std::size_t>(o["maxWindow"].as<double>());
    t.refit_sweep_deg = o["refitSweepDeg"].as<double>();
    t.min_arc_deg = o["minArcDeg"].as<double>();
    t.smoothing = o["smoothing"].as<double>();
    t.window_deg = o["windowDeg"].as<double>();
    t.predict_drift = o["predictDrift"].as<bool>();
    t.method = o["method"].as<std::string>() == "window" ? TrackerMethod::window : TrackerMethod::kalman;
    t.drift_per_turn = o["driftPerTurn"].as<double>();
    t.noise = o["noise"].as<double>();
    t.gate_sigma = o["gateSigma"].as<double>();
    t.smooth_lag_deg = o["smoothLagDeg"].as<double>();
    t.smooth_max_samples = static_cast<std::size_t>(o["smoothMaxSamples"].as<double>());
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
  emscripten::function("calibrate", &calibrate_js);
  emscripten::function("defaultOptions", &default_options_js);
  emscripten::function("apply", &apply_js);
  emscripten::function("validateCalibration", &validate_calibration_js);
}
