// Sample sets between Embind and the core, for the bindings of split_turns
// (main module, bind_parser.cpp) and of SetGrouper (the module loaded on
// demand, bind_sets.cpp).
#pragma once

#include <emscripten/val.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "convert.hpp"
#include "magcal/stream_parser.hpp"

namespace magcal_wasm {

using emscripten::val;
using magcal::Error;
using magcal::ParsedSample;
using magcal::SampleSets;
using magcal::Status;

// Sets as JS: {status, code, message, sets: [{label (null: a numeric
// azimuth), azimuthDeg, x, y, line, firstLine, lastLine}]}.
inline val sets_js(const Error& error, const SampleSets* g) {
  val o = status_object(error);
  val sets = val::array();
  for (std::size_t k = 0; g && k < g->xy.size(); ++k) {
    const std::size_t n = g->xy[k].size() / 2;
    std::vector<double> sx(n), sy(n), sl(n);
    for (std::size_t i = 0; i < n; ++i)
      sx[i] = g->xy[k][2 * i], sy[i] = g->xy[k][2 * i + 1], sl[i] = static_cast<double>(g->line[k][i]);
    val e = val::object();
    e.set("label", g->label[k].empty() ? val::null() : val(g->label[k]));
    e.set("azimuthDeg", g->azimuth_deg[k]);
    e.set("x", f64(sx));
    e.set("y", f64(sy));
    e.set("line", f64(sl));
    e.set("firstLine", static_cast<double>(g->first_line[k]));
    e.set("lastLine", static_cast<double>(g->last_line[k]));
    sets.call<void>("push", e);
  }
  o.set("sets", sets);
  return o;
}

// Columns x, y, azimuthDeg, line (Float64Array) and label (Int32Array, or
// empty: none) as the core's samples; false when their lengths differ.
inline bool samples_of(const val& cols, std::vector<ParsedSample>* out) {
  const std::vector<double> x = emscripten::convertJSArrayToNumberVector<double>(cols["x"]);
  const std::vector<double> y = emscripten::convertJSArrayToNumberVector<double>(cols["y"]);
  const std::vector<double> az = emscripten::convertJSArrayToNumberVector<double>(cols["azimuthDeg"]);
  const std::vector<double> line = emscripten::convertJSArrayToNumberVector<double>(cols["line"]);
  // Labels cross as doubles too: one conversion instantiation, not two.
  const std::vector<double> label = emscripten::convertJSArrayToNumberVector<double>(cols["label"]);
  const std::size_t n = x.size();
  if (y.size() != n || line.size() != n || (!az.empty() && az.size() != n) || (!label.empty() && label.size() != n))
    return false;
  out->resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    ParsedSample& s = (*out)[i];
    s.x = x[i], s.y = y[i], s.azimuth_deg = az.empty() ? NAN : az[i], s.label = label.empty() ? -1 : static_cast<std::int32_t>(label[i]);
    s.line = line[i] >= 0 && line[i] < 9007199254740992.0 ? static_cast<std::uint64_t>(line[i]) : 0;
  }
  return true;
}

}  // namespace magcal_wasm
