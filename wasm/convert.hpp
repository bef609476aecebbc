// Conversions between Embind values and core types, shared by the bind_*.cpp
// files. Arrays cross in one bulk copy each way: inputs through
// convertJSArrayToNumberVector (a single TypedArray.set), outputs as owned
// typed arrays built from a momentary typed_memory_view, so nothing the JS
// side keeps aliases the wasm heap (a view would go stale on memory growth).
#pragma once

#include <emscripten/val.h>

#include <algorithm>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "magcal/apply.hpp"
#include "magcal/calibration.hpp"
#include "magcal/ellipse.hpp"
#include "magcal/geometry.hpp"
#include "magcal/limits.hpp"
#include "magcal/status.hpp"

namespace magcal_wasm {

using emscripten::val;

inline std::vector<double> to_doubles(const val& v) {
  return emscripten::convertJSArrayToNumberVector<double>(v);
}

// An input array copied into the heap once (one TypedArray.set), without
// the zero-fill of convertJSArrayToNumberVector's resize, which for a fit
// would be a second write of every sample.
class Doubles {
 public:
  explicit Doubles(const val& v) : n_(v["length"].as<std::size_t>()), p_(new double[n_ > 0 ? n_ : 1]) {
    // The view is made after the allocation, which may grow memory.
    val(emscripten::typed_memory_view(n_, p_.get())).call<void>("set", v);
  }
  const double* data() const { return p_.get(); }
  std::size_t size() const { return n_; }
  double operator[](std::size_t i) const { return p_[i]; }

 private:
  std::size_t n_;
  std::unique_ptr<double[]> p_;
};

// The constructors, looked up once: a val::global() per result decoded the
// name and searched the global object on every call of a small fit.
inline const val& f64_ctor() {
  static const val c = val::global("Float64Array");
  return c;
}
inline const val& u32_ctor() {
  static const val c = val::global("Uint32Array");
  return c;
}

template <class T>
val owned_copy(const val& ctor, const T* data, std::size_t n) {
  // The constructor copies the view's contents before anything can grow memory.
  return ctor.new_(emscripten::typed_memory_view(n, data));
}

inline val f64(const std::vector<double>& v) { return owned_copy(f64_ctor(), v.data(), v.size()); }
inline val f64(const double* p, std::size_t n) { return owned_copy(f64_ctor(), p, n); }

// Plain number[] (for small index lists that end up in JSON).
inline val number_array(const std::vector<std::uint32_t>& v) {
  return val::global("Array")["from"](owned_copy(u32_ctor(), v.data(), v.size()));
}

inline val vec2(const magcal::Vec2& p) {
  val a = val::array();
  a.call<void>("push", p.x());
  a.call<void>("push", p.y());
  return a;
}

// Row-major nested [[m00, m01], [m10, m11]], as in the JSON schema.
inline val mat2(const magcal::Mat2& m) {
  val a = val::array();
  for (int r = 0; r < 2; ++r) {
    val row = val::array();
    row.call<void>("push", m(r, 0));
    row.call<void>("push", m(r, 1));
    a.call<void>("push", row);
  }
  return a;
}

inline magcal::Vec2 read_vec2(const val& v) { return {v[0].as<double>(), v[1].as<double>()}; }

inline magcal::Mat2 read_mat2(const val& v) {
  magcal::Mat2 m;
  for (int r = 0; r < 2; ++r)
    for (int c = 0; c < 2; ++c) m(r, c) = v[r][c].as<double>();
  return m;
}


// Every binding returns {status, code, message, ...}; status 0 means ok.
// cal: {K, b, azimuthOffset: null | {m, n}, correction?: null | {order,
// constantDeg, sinDeg, cosDeg}} as calibrate() returns it (the JS layer has
// checked the shapes; an order beyond the core's limit is kept for
// validate() to name).
inline magcal::Calibration read_calibration(const val& cal_in) {
  magcal::Calibration c;
  c.K = read_mat2(cal_in["K"]);
  c.b = read_vec2(cal_in["b"]);
  val off = cal_in["azimuthOffset"];
  if (!off.isNull() && !off.isUndefined()) {
    c.has_azimuth_offset = true;
    c.m = read_vec2(off["m"]);
    c.n = read_vec2(off["n"]);
  }
  val corr = cal_in["correction"];
  if (!corr.isNull() && !corr.isUndefined()) {
    c.correction.order = corr["order"].as<int>();
    c.correction.constant_deg = corr["constantDeg"].as<double>();
    const int n = std::min(c.correction.order, magcal::limits::max_roll_correction_order);
    for (int k = 0; k < n; ++k) {
      c.correction.sin_deg[k] = corr["sinDeg"][k].as<double>();
      c.correction.cos_deg[k] = corr["cosDeg"][k].as<double>();
    }
  }
  return c;
}

inline val status_object(const magcal::Error& e) {
  val o = val::object();
  o.set("status", static_cast<int>(e.status));
  o.set("code", std::string(magcal::status_name(e.status)));
  o.set("message", e.message);
  return o;
}

inline val ok_object() { return status_object(magcal::Error{}); }

}  // namespace magcal_wasm
