// What js/bin/magcal.js calls in the wasm build of the CLI before main: the
// sets of a session it read (cli/preset_input.hpp), copied in, or why the
// session could not give them.
#include <emscripten/emscripten.h>

#include <cstddef>

#include "preset_input.hpp"

extern "C" {

// One azimuth's samples of the session at `path`, x,y interleaved (n points).
EMSCRIPTEN_KEEPALIVE void magcal_cli_preset_set(const char* path, double azimuth_deg, const double* xy, std::size_t n) {
  cli::PresetInput& p = cli::preset_input(path);
  p.azimuth_deg.push_back(azimuth_deg);
  p.xy.emplace_back(xy, xy + 2 * n);
}

// The session at `path` gives no sets: `message` says why ("... (STATUS)").
EMSCRIPTEN_KEEPALIVE void magcal_cli_preset_error(const char* path, const char* message) {
  cli::preset_input(path).error = message;
}

}
