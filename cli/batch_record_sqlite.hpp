// The audit record of `magcal batch --db FILE.sqlite`: one row per unit and
// run in the table calibrations, one row per run in runs; read back by
// `magcal history`. The schema (docs/usage.md, "The batch database") has a
// version in PRAGMA user_version, and migrate() brings an older file up to
// this program's version before anything is written.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "batch_summary.hpp"

struct sqlite3;

namespace cli {

// The schema version this program writes.
constexpr int kBatchSchemaVersion = 1;

struct RunInfo {
  std::string started_utc, library_version, command_line;
  int jobs = 1;
  std::uint64_t units = 0;
};

struct RunTotals {
  std::string finished_utc;
  std::uint64_t ok = 0, skipped = 0, low_grade = 0, failed = 0;
};

// One row of calibrations, as history reads it.
struct HistoryRow {
  std::int64_t id = 0, run_id = 0;
  UnitRecord record;
  std::string calibration_json;  // empty when the unit failed
};

// One open database. Not thread safe: the batch writes from one thread.
// Natively libsqlite3 (batch_record_sqlite.cpp); in the Node CLI SQLite from
// npm through JS (wasm/cli_db_node.cpp, js/src/cli/sqlite-db.js): the same
// schema and rows, so either CLI reads and appends to the other's files.
class CalibrationDb {
 public:
  ~CalibrationDb();
  CalibrationDb(const CalibrationDb&) = delete;
  CalibrationDb& operator=(const CalibrationDb&) = delete;

  // Opens or creates `path` and migrates it to kBatchSchemaVersion; false
  // with *err ("PATH: ...") when it cannot, or when its version is newer.
  static std::unique_ptr<CalibrationDb> open_for_writing(const std::string& path, std::string* err);
  // Opens an existing file read-only (history); its version must be known.
  static std::unique_ptr<CalibrationDb> open_for_reading(const std::string& path, std::string* err);

  bool begin_run(const RunInfo& info, std::int64_t* run_id, std::string* err);
  // Adds a unit's row to the run; rows are committed in groups and at finish_run.
  bool add(std::int64_t run_id, const UnitRecord& r, const std::string& calibration_json, std::string* err);
  bool finish_run(std::int64_t run_id, const RunTotals& totals, std::string* err);
  // The unit's rows, oldest first.
  bool history(const std::string& unit, std::vector<HistoryRow>* rows, std::string* err);

 private:
  CalibrationDb() = default;
  bool exec(const char* sql, std::string* err);
  bool fail(const std::string& what, std::string* err);
  [[maybe_unused]] sqlite3* db_ = nullptr;  // natively; the Node CLI's is handle_ (wasm/cli_db_node.cpp)
  [[maybe_unused]] std::int64_t handle_ = 0;  // the Node CLI's only
  [[maybe_unused]] bool dirty_ = false;  // Node: written since the file was last saved
  std::string path_;
  bool in_transaction_ = false;
  int pending_ = 0;
};

// Brings an open database from its PRAGMA user_version up to
// kBatchSchemaVersion, one step per version, each in its own transaction.
// False with *err when the file's version is newer than this program's.
bool migrate_batch_schema(sqlite3* db, std::string* err);

}  // namespace cli
