// What the wasm CLI (wasm/cli.cmake) has not: flock, and the native send.
// (The batch database is wasm/cli_db_node.cpp: SQLite from npm through JS.)
#include <sys/file.h>

#include "commands.hpp"
#include "errors.hpp"

// The Node CLI's send is JS (js/src/cli/send.js: serialport for the port,
// the core's encoder in wasm for the bytes); it never runs this one.
int run_send(int, char**) { return cli::fail("send", "the Node CLI sends with js/src/cli/send.js", 2); }

// Emscripten's libc has no flock and Node no advisory lock: the out-dir's
// lock (cli/batch_state.cpp) is taken without effect, so two runs on one
// folder are not kept apart in Node (docs/usage.md says so); the native
// CLI's runs are.
extern "C" int flock(int, int) { return 0; }
