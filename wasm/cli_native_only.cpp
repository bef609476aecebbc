// What the wasm CLI (wasm/cli.cmake) has not: SQLite, which Debian's
// Emscripten sysroot lacks, and flock. `magcal batch` runs in Node without
// --db, and `magcal history` (which only reads that database) says where it runs.
#include <sys/file.h>

#include "batch_record_sqlite.hpp"
#include "commands.hpp"
#include "errors.hpp"

namespace {
constexpr char kWhy[] =
    "only in the native magcal: the batch database is SQLite, which the wasm build of the CLI has not";
}

int run_history(int, char**) { return cli::fail("history", kWhy, 2); }

// The Node CLI's send is JS (js/src/cli/send.js: serialport for the port,
// the core's encoder in wasm for the bytes); it never runs this one.
int run_send(int, char**) { return cli::fail("send", "the Node CLI sends with js/src/cli/send.js", 2); }

namespace cli {

// No database can be opened here: the message names the option.
std::unique_ptr<CalibrationDb> CalibrationDb::open_for_writing(const std::string&, std::string* err) {
  *err = std::string("option --db: ") + kWhy + "; the summaries (--summary, --summary-jsonl) and --out-dir work";
  return nullptr;
}
std::unique_ptr<CalibrationDb> CalibrationDb::open_for_reading(const std::string& path, std::string* err) {
  return open_for_writing(path, err);
}
CalibrationDb::~CalibrationDb() = default;
// Never called: no CalibrationDb exists in this build.
bool CalibrationDb::begin_run(const RunInfo&, std::int64_t*, std::string*) { return false; }
bool CalibrationDb::add(std::int64_t, const UnitRecord&, const std::string&, std::string*) { return false; }
bool CalibrationDb::finish_run(std::int64_t, const RunTotals&, std::string*) { return false; }
bool CalibrationDb::history(const std::string&, std::vector<HistoryRow>*, std::string*) { return false; }

}  // namespace cli

// Emscripten's libc has no flock and Node no advisory lock: the out-dir's
// lock (cli/batch_state.cpp) is taken without effect, so two runs on one
// folder are not kept apart in Node (docs/usage.md says so); the native
// CLI's runs are.
extern "C" int flock(int, int) { return 0; }
