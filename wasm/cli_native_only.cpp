// The commands of the native CLI that its wasm build (wasm/cli.cmake) has
// not: they need libraries Debian's Emscripten sysroot lacks.
#include "commands.hpp"
#include "errors.hpp"

namespace {
constexpr char kWhy[] =
    "only in the native magcal: it needs OpenSSL's libcrypto (SHA-256 of each input) and SQLite, which the wasm "
    "build of the CLI has not";
}

int run_batch(int, char**) { return cli::fail("batch", kWhy, 2); }
int run_history(int, char**) { return cli::fail("history", kWhy, 2); }

// The Node CLI's send is JS (js/src/cli/send.js: serialport for the port,
// the core's encoder in wasm for the bytes); it never runs this one.
int run_send(int, char**) { return cli::fail("send", "the Node CLI sends with js/src/cli/send.js", 2); }
