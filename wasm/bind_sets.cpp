// The core's SetGrouper for JS (m.groupByAzimuth): in the main module,
// since reading a capture and calibrating it needs it, and the module
// loaded on demand (the simulator's) is not loaded by createMagcal().
#include <emscripten/bind.h>

#include <string>

#include "sets.hpp"

using emscripten::val;
using namespace magcal;
using namespace magcal_wasm;

namespace {

// One set per azimuth or label, in order of first appearance (the CLI's
// grouping) over one batch of columns; `labels` names label indices.
val group_by_azimuth_js(val cols, val labels_in) {
  std::vector<ParsedSample> s;
  if (!samples_of(cols, &s))
    return status_object(Error{Status::size_mismatch, "the batch's columns differ in length"});
  std::vector<std::string> labels(labels_in["length"].as<std::size_t>());
  for (std::size_t i = 0; i < labels.size(); ++i) labels[i] = labels_in[i].as<std::string>();
  SetGrouper g;
  const Error e = g.add(s.data(), s.size(), &labels);
  return sets_js(e, e.status == Status::ok ? &g.sets() : nullptr);
}

}  // namespace

EMSCRIPTEN_BINDINGS(magcal_sets) { emscripten::function("groupByAzimuth", &group_by_azimuth_js); }
