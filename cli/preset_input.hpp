// Inputs of magcal calibrate that another reader has already turned into
// samples grouped by azimuth: a session saved by the Node CLI's capture,
// which js/bin/magcal.js reads with the JS package (js/src/capture/) and
// hands to the wasm build of this CLI (wasm/cli_session.cpp) before main.
// calibrate_file() takes them instead of parsing the path as text; the
// report then says the samples were not read from text.
#pragma once

#include <string>
#include <vector>

namespace cli {

struct PresetInput {
  std::vector<double> azimuth_deg;
  std::vector<std::vector<double>> xy;  // interleaved x,y per azimuth
  std::string error;                    // non-empty: reading it failed, "MESSAGE (STATUS)" after "PATH: "
};

// The preset input for `path`, created empty on first use.
PresetInput& preset_input(const std::string& path);
// nullptr when `path` has none (the usual case: every native run).
const PresetInput* find_preset_input(const std::string& path);

}  // namespace cli
