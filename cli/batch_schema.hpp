// The batch database's schema, one SQL step per version: the native CLI's
// CalibrationDb (batch_record_sqlite.cpp, libsqlite3) and the Node CLI's
// (wasm/cli_db_node.cpp, SQLite from npm) migrate a file with the same steps
// and run the same statements, so either reads and appends to the other's
// files.
#pragma once

#include <string>

#include "batch_record_sqlite.hpp"

namespace cli {

// Version 1: the first schema. A later version adds a step here (ALTER
// TABLE ..., CREATE INDEX ...) and raises kBatchSchemaVersion; files of
// every earlier version then migrate on their next open for writing.
inline constexpr const char* kSchemaSteps[] = {
    // 0 -> 1
    "CREATE TABLE runs ("
    " id INTEGER PRIMARY KEY,"
    " started_utc TEXT NOT NULL,"
    " finished_utc TEXT,"
    " library_version TEXT NOT NULL,"
    " command_line TEXT NOT NULL,"
    " jobs INTEGER NOT NULL,"
    " units INTEGER NOT NULL,"
    " ok INTEGER, skipped INTEGER, low_grade INTEGER, failed INTEGER);"
    "CREATE TABLE calibrations ("
    " id INTEGER PRIMARY KEY,"
    " run_id INTEGER NOT NULL REFERENCES runs(id),"
    " unit TEXT NOT NULL,"
    " file TEXT NOT NULL,"
    " input_sha256 TEXT,"
    " options TEXT NOT NULL,"
    " library_version TEXT NOT NULL,"
    " created_utc TEXT NOT NULL,"
    " status TEXT NOT NULL,"
    " message TEXT NOT NULL,"
    " grade TEXT,"
    " predicted_roll_rms_deg REAL,"
    " k11 REAL, k12 REAL, k21 REAL, k22 REAL,"
    " b_x REAL, b_y REAL,"
    " samples_used INTEGER NOT NULL,"
    " samples_rejected INTEGER NOT NULL,"
    " calibration_json TEXT);"
    "CREATE INDEX calibrations_unit ON calibrations(unit, id);"
    "CREATE INDEX calibrations_run ON calibrations(run_id);",
};
static_assert(sizeof kSchemaSteps / sizeof kSchemaSteps[0] == kBatchSchemaVersion,
              "one migration step per schema version");

// The statements both CalibrationDb implementations run, with their
// parameters in this order.
inline constexpr const char* kInsertRun =
    "INSERT INTO runs (started_utc, library_version, command_line, jobs, units) VALUES (?, ?, ?, ?, ?)";
inline constexpr const char* kInsertCalibration =
    "INSERT INTO calibrations (run_id, unit, file, input_sha256, options, library_version, "
    "created_utc, status, message, grade, predicted_roll_rms_deg, k11, k12, k21, k22, b_x, b_y, "
    "samples_used, samples_rejected, calibration_json) "
    "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)";
inline constexpr const char* kFinishRun =
    "UPDATE runs SET finished_utc = ?, ok = ?, skipped = ?, low_grade = ?, failed = ? WHERE id = ?";
inline constexpr const char* kSelectHistory =
    "SELECT id, run_id, unit, file, input_sha256, options, library_version, created_utc, "
    "status, message, grade, predicted_roll_rms_deg, k11, k12, k21, k22, b_x, b_y, "
    "samples_used, samples_rejected, calibration_json "
    "FROM calibrations WHERE unit = ? ORDER BY id";
// Rows recorded per transaction: a killed run keeps all but its last ones.
inline constexpr int kRowsPerCommit = 64;

// Why a file at schema version v is refused (empty: it is not): a version
// newer than this magcal's always, and for reading (history) version 0, a
// file no batch wrote.
inline std::string schema_refusal(int v, bool reading) {
  if (reading && v == 0) return "not a magcal batch database (schema version 0)";
  if (v > kBatchSchemaVersion)
    return "schema version " + std::to_string(v) + " is newer than this magcal's (" +
           std::to_string(kBatchSchemaVersion) + ")";
  return {};
}

// Migration step `step` (to version step + 1) in its own transaction.
inline std::string migration_sql(int step) {
  return std::string("BEGIN IMMEDIATE;") + kSchemaSteps[step] + "PRAGMA user_version = " + std::to_string(step + 1) +
         ";COMMIT;";
}
}  // namespace cli
