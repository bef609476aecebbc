// magcal::verify for JS: the calibrated roll against a reference angle, the
// result built from the core's field table (magcal/verify_fields.hpp) in
// camelCase, and on request the core's text report or JSON (the Node CLI
// prints those, so both CLIs print the same bytes). The JS wrapper
// (js/src/verify.js) checks the types and lengths first.
#include <emscripten/bind.h>

#include <cmath>
#include <cstring>
#include <string>

#include "convert.hpp"
#include "magcal/verify.hpp"
#include "magcal/verify_fields.hpp"

using emscripten::val;
using namespace magcal;
using namespace magcal_wasm;

namespace {

// The members of the rows after `first` that start with `prefix`, into `o`.
void members(const Verification& v, const VerifyField* f, std::size_t count, std::size_t first,
             const std::string& prefix, std::size_t entry, val& o) {
  std::size_t j = first;
  while (j < count && std::strncmp(f[j].name, prefix.c_str(), prefix.size()) == 0) {
    const std::string child = std::string(f[j].name) + ".";
    std::size_t next = j + 1;
    while (next < count && std::strncmp(f[next].name, child.c_str(), child.size()) == 0) ++next;
    const VerifyValue x = f[j].get(v, entry);
    const std::string key = verify_field_key(f[j].name);
    if (f[j].kind == VerifyFieldKind::group) {
      if (x.is_null) {
        o.set(key, val::null());
      } else {
        val g = val::object();
        members(v, f, count, j + 1, child, entry, g);
        o.set(key, g);
      }
    } else if (f[j].kind == VerifyFieldKind::list) {
      val a = val::array();
      for (std::size_t e = 0; e < static_cast<std::size_t>(x.number); ++e) {
        val g = val::object();
        members(v, f, count, j + 1, child, e, g);
        a.call<void>("push", g);
      }
      o.set(key, a);
    } else if (x.is_null) {
      o.set(key, val::null());
    } else if (f[j].kind == VerifyFieldKind::text) {
      o.set(key, std::string(x.text));
    } else if (f[j].kind == VerifyFieldKind::flag) {
      o.set(key, x.number != 0);
    } else {
      o.set(key, x.number);
    }
    j = next;
  }
}

// cal as apply()'s; x, y, reference: Float64Arrays of one length; azimuth
// and time: the same or null; o: {referenceScale, referenceOffsetDeg, zero,
// bins, headingDeg, fitCorrection}; format '' (the object only), 'text' or 'json', with
// the input's and the reference's names for them.
val verify_js(val cal_in, val x_in, val y_in, val az_in, val ref_in, val time_in, val o, std::string format,
              std::string input, std::string reference) {
  const Calibration c = read_calibration(cal_in);
  const Doubles xs(x_in), ys(y_in), ref(ref_in);
  const std::size_t n = std::min(xs.size(), std::min(ys.size(), ref.size()));
  std::vector<double> xy(2 * n);
  for (std::size_t i = 0; i < n; ++i) xy[2 * i] = xs[i], xy[2 * i + 1] = ys[i];
  std::unique_ptr<Doubles> az, t;
  if (!az_in.isNull()) az = std::make_unique<Doubles>(az_in);
  if (!time_in.isNull()) t = std::make_unique<Doubles>(time_in);
  VerifyOptions opt;
  opt.reference_scale = o["referenceScale"].as<double>();
  opt.reference_offset_deg = o["referenceOffsetDeg"].as<double>();
  if (!parse_verify_zero(o["zero"].as<std::string>().c_str(), &opt.zero))
    return status_object(Error{Status::invalid_argument, "options.zero must be 'overall', 'azimuth' or 'none'"});
  const double bins = o["bins"].as<double>();
  opt.bins = bins >= 1 && bins <= verify_max_bins ? static_cast<int>(bins) : 0;
  opt.heading_deg = o["headingDeg"].as<double>();
  opt.fit_correction = o["fitCorrection"].as<bool>();
  VerifySamples s;
  s.xy = xy.data();
  s.azimuth_deg = az ? az->data() : nullptr;
  s.reference = ref.data();
  s.time = t ? t->data() : nullptr;
  s.count = n;
  const Result<Verification> r = verify(c, s, opt);
  if (!r.ok()) return status_object(r.error);
  val out = ok_object();
  std::size_t count = 0;
  const VerifyField* fields = verify_fields(&count);
  val v = val::object();
  members(r.value, fields, count, 0, "", 0, v);
  v.set("rollDeg", f64(r.value.roll_deg));
  v.set("errorDeg", f64(r.value.error_deg));
  out.set("verification", v);
  if (format == "text") out.set("text", verification_text(r.value, input, reference));
  else if (format == "json") out.set("text", verification_json(r.value, input, reference));
  return out;
}

}  // namespace

EMSCRIPTEN_BINDINGS(magcal_verify) { emscripten::function("verify", &verify_js); }
