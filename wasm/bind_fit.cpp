// One-ellipse fitting, coverage and turn detection, moments for live refits,
// and the name tables the JS layer validates against.
#include <emscripten/bind.h>

#include "convert.hpp"
#include "magcal/calibration.hpp"
#include "magcal/coverage.hpp"
#include "magcal/ellipse_fit.hpp"
#include "magcal/moments.hpp"
#include "magcal/option_table.hpp"

using emscripten::val;
using namespace magcal;
using namespace magcal_wasm;

namespace {

PointSpan span_of(const Doubles& xy) { return PointSpan{xy.data(), xy.size() / 2, nullptr}; }

// The fit method by the core's option table: the names and the message of
// the calibration's `fit` option, said as the JS argument options.method.
bool method_of(const std::string& name, FitMethod* m, val* err) {
  int v = 0;
  Error e = choice_from_name(*find_option(OptionFamily::calibration, "fit"), name, &v);
  if (e.status == Status::ok) {
    *m = static_cast<FitMethod>(v);
    return true;
  }
  e.message = "options.method" + e.message.substr(e.message.find(':'));
  *err = status_object(e);
  return false;
}

// A successful fit crosses as one Float64Array (kFitFields numbers, unpacked
// by js/src/core.js): building the nested result object here costs ~30
// Embind property calls, which dominated small fits. Failures cross as
// the usual {status, code, message} object.
constexpr int kFitFields = 20;
val fit_packed(const Result<EllipseFit>& r) {
  if (!r.ok()) return status_object(r.error);
  const EllipseFit& f = r.value;
  const Ellipse& e = f.ellipse;
  const double v[kFitFields] = {e.centre.x(), e.centre.y(), e.Q(0, 0), e.Q(0, 1), e.Q(1, 0), e.Q(1, 1),
                                e.semi_major, e.semi_minor, e.angle_deg, e.mean_radius(),
                                f.conic.A, f.conic.B, f.conic.C, f.conic.D, f.conic.E, f.conic.F,
                                static_cast<double>(f.used), f.rms_algebraic, f.rms_geometric,
                                static_cast<double>(f.iterations)};
  return f64(v, kFitFields);
}

val fit_ellipse_js(val xy_in, std::string method) {
  FitMethod m;
  val err = val::undefined();
  if (!method_of(method, &m, &err)) return err;
  const Doubles xy(xy_in);
  return fit_packed(fit_ellipse(span_of(xy), m));
}

// The ellipse crosses as plain numbers (no property reads) and the result
// as a Float64Array [coveredDeg, largestGapDeg, gapStartDeg, sweptDeg,
// turns]: these run on every few samples of a live capture, where
// Embind object traffic would cost several times the work itself.
val coverage_js(val xy_in, double cx, double cy, double semi_major, double semi_minor, double angle_deg) {
  const Doubles xy(xy_in);
  const Coverage c = measure_coverage(span_of(xy), make_ellipse(Vec2(cx, cy), semi_major, semi_minor, angle_deg));
  const double v[5] = {c.covered_deg, c.largest_gap_deg, c.gap_start_deg, c.swept_deg, static_cast<double>(c.turns)};
  return f64(v, 5);
}

val turn_starts_js(val xy_in, double cx, double cy, double semi_major, double semi_minor, double angle_deg) {
  const Doubles xy(xy_in);
  std::vector<std::size_t> starts =
      turn_starts(span_of(xy), make_ellipse(Vec2(cx, cy), semi_major, semi_minor, angle_deg));
  std::vector<double> out(starts.begin(), starts.end());
  return f64(out);
}

// Accumulated moments: a live capture refits in O(1) per new sample.
class MomentsFit {
 public:
  void add(val xy_in) { m_.add(span_of(Doubles(xy_in))); }
  void add_point(double x, double y) { m_.add(x, y); }
  // A live view's per-sample step for a whole block in one call: adds the
  // samples one at a time and refits after each. Returns 5 numbers per
  // sample [cx, cy, semiMajor, semiMinor, angleDeg] (NaN where that fit
  // failed, e.g. fewer than 5 samples so far), or the status object when the
  // method is unknown or geometric. Crossing Embind per sample (addPoint +
  // fit) cost more than the refit itself.
  val add_each(val xy_in, std::string method) {
    FitMethod fm;
    val err = val::undefined();
    if (!method_of(method, &fm, &err)) return err;
    if (fm == FitMethod::geometric)
      return status_object(Error{Status::invalid_argument, "the geometric fit needs the samples, not moments"});
    const Doubles xy(xy_in);
    const std::size_t n = xy.size() / 2;
    std::vector<double> out(5 * n);
    for (std::size_t i = 0; i < n; ++i) {
      m_.add(xy[2 * i], xy[2 * i + 1]);
      const Result<EllipseFit> r = fit_ellipse_moments(m_, fm);
      double* o = &out[5 * i];
      if (r.ok()) {
        const Ellipse& e = r.value.ellipse;
        o[0] = e.centre.x(), o[1] = e.centre.y(), o[2] = e.semi_major, o[3] = e.semi_minor, o[4] = e.angle_deg;
      } else {
        for (int k = 0; k < 5; ++k) o[k] = NAN;
      }
    }
    return f64(out);
  }
  void clear() { m_.clear(); }
  double count() const { return static_cast<double>(m_.count()); }
  val fit(std::string method) const {
    FitMethod fm;
    val err = val::undefined();
    if (!method_of(method, &fm, &err)) return err;
    if (fm == FitMethod::geometric)
      return status_object(Error{Status::invalid_argument, "the geometric fit needs the samples, not moments"});
    return fit_packed(fit_ellipse_moments(m_, fm));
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
  o.set("method", names(method_count, [](int i) { return method_name(static_cast<Method>(i)); }));
  o.set("fit", names(fit_method_count, [](int i) { return fit_method_name(static_cast<FitMethod>(i)); }));
  o.set("kForm", names(k_form_public_count, [](int i) { return k_form_name(static_cast<KForm>(i)); }));
  o.set("radius", names(radius_mode_count, [](int i) { return radius_mode_name(static_cast<RadiusMode>(i)); }));
  o.set("bias", names(bias_model_count, [](int i) { return bias_model_name(static_cast<BiasModel>(i)); }));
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
      .function("addEach", &MomentsFit::add_each)
      .function("clear", &MomentsFit::clear)
      .function("count", &MomentsFit::count)
      .function("fit", &MomentsFit::fit);
}
