// One-ellipse fitting, coverage and turn detection, moments for live refits,
// and the name tables the JS layer validates against.
#include <emscripten/bind.h>

#include "convert.hpp"
#include "magcal/calibration.hpp"
#include "magcal/coverage.hpp"
#include "magcal/ellipse_fit.hpp"
#include "magcal/moments.hpp"

using emscripten::val;
using namespace magcal;
using namespace magcal_wasm;

namespace {

PointSpan span_of(const std::vector<double>& xy) { return PointSpan{xy.data(), xy.size() / 2, nullptr}; }

val fit_object(const Result<EllipseFit>& r) {
  val o = status_object(r.error);
  if (!r.ok()) return o;
  const EllipseFit& f = r.value;
  val conic = val::object();
  conic.set("A", f.conic.A);
  conic.set("B", f.conic.B);
  conic.set("C", f.conic.C);
  conic.set("D", f.conic.D);
  conic.set("E", f.conic.E);
  conic.set("F", f.conic.F);
  val fit = ellipse_object(f.ellipse);
  fit.set("conic", conic);
  fit.set("used", static_cast<double>(f.used));
  fit.set("rmsAlgebraic", f.rms_algebraic);
  fit.set("rmsGeometric", f.rms_geometric);
  fit.set("iterations", f.iterations);
  o.set("fit", fit);
  return o;
}

bool method_of(const std::string& name, FitMethod* m, val* err) {
  if (parse_fit_method(name.c_str(), m)) return true;
  *err = status_object(Error{Status::invalid_argument, "unknown fit method '" + name + "'"});
  return false;
}

val fit_ellipse_js(val xy_in, std::string method) {
  FitMethod m;
  val err = val::undefined();
  if (!method_of(method, &m, &err)) return err;
  std::vector<double> xy = to_doubles(xy_in);
  return fit_object(fit_ellipse(span_of(xy), m));
}

val coverage_object(const Coverage& c) {
  val o = val::object();
  o.set("coveredDeg", c.covered_deg);
  o.set("largestGapDeg", c.largest_gap_deg);
  o.set("gapStartDeg", c.gap_start_deg);
  o.set("sweptDeg", c.swept_deg);
  o.set("turns", static_cast<double>(c.turns));
  return o;
}

val coverage_js(val xy_in, val ellipse) {
  std::vector<double> xy = to_doubles(xy_in);
  val o = ok_object();
  o.set("coverage", coverage_object(measure_coverage(span_of(xy), read_ellipse(ellipse))));
  return o;
}

val turn_starts_js(val xy_in, val ellipse) {
  std::vector<double> xy = to_doubles(xy_in);
  std::vector<std::size_t> starts = turn_starts(span_of(xy), read_ellipse(ellipse));
  std::vector<double> out(starts.begin(), starts.end());
  val o = ok_object();
  o.set("starts", f64(out));
  return o;
}

// Accumulated moments: a live capture refits in O(1) per new sample.
class MomentsFit {
 public:
  void add(val xy_in) { m_.add(span_of(to_doubles(xy_in))); }
  void add_point(double x, double y) { m_.add(x, y); }
  void clear() { m_.clear(); }
  double count() const { return static_cast<double>(m_.count()); }
  val fit(std::string method) const {
    FitMethod fm;
    val err = val::undefined();
    if (!method_of(method, &fm, &err)) return err;
    if (fm == FitMethod::geometric)
      return status_object(Error{Status::invalid_argument, "the geometric fit needs the samples, not moments"});
    return fit_object(fit_ellipse_moments(m_, fm));
  }

 private:
  Moments m_;
};

val status_names_js() {
  val a = val::array();
  for (int s = 0; s <= static_cast<int>(Status::internal); ++s)
    a.call<void>("push", std::string(status_name(static_cast<Status>(s))));
  return a;
}

template <class F>
val names(int n, F name_of) {
  val a = val::array();
  for (int i = 0; i < n; ++i) a.call<void>("push", std::string(name_of(i)));
  return a;
}

// Index in each list = the core's enum value.
val enum_names_js() {
  val o = val::object();
  o.set("method", names(3, [](int i) { return method_name(static_cast<Method>(i)); }));
  o.set("fit", names(5, [](int i) { return fit_method_name(static_cast<FitMethod>(i)); }));
  o.set("kForm", names(2, [](int i) { return k_form_name(static_cast<KForm>(i)); }));
  o.set("radius", names(3, [](int i) { return radius_mode_name(static_cast<RadiusMode>(i)); }));
  o.set("bias", names(kBiasModels, [](int i) { return bias_name(static_cast<BiasModel>(i)); }));
  return o;
}

}  // namespace

EMSCRIPTEN_BINDINGS(magcal_fit) {
  emscripten::function("fitEllipse", &fit_ellipse_js);
  emscripten::function("coverage", &coverage_js);
  emscripten::function("turnStarts", &turn_starts_js);
  emscripten::function("statusNames", &status_names_js);
  emscripten::function("enumNames", &enum_names_js);
  emscripten::class_<MomentsFit>("MomentsFit")
      .constructor<>()
      .function("add", &MomentsFit::add)
      .function("addPoint", &MomentsFit::add_point)
      .function("clear", &MomentsFit::clear)
      .function("count", &MomentsFit::count)
      .function("fit", &MomentsFit::fit);
}
