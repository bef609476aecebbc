#include "batch_record_sqlite.hpp"

#include <cmath>

#include <sqlite3.h>

#include "batch_schema.hpp"
#include "errors.hpp"

namespace cli {
namespace {

struct Stmt {
  sqlite3_stmt* s = nullptr;
  ~Stmt() { sqlite3_finalize(s); }
};

int user_version(sqlite3* db) {
  Stmt st;
  if (sqlite3_prepare_v2(db, "PRAGMA user_version", -1, &st.s, nullptr) != SQLITE_OK) return -1;
  return sqlite3_step(st.s) == SQLITE_ROW ? sqlite3_column_int(st.s, 0) : -1;
}

void bind_text_or_null(sqlite3_stmt* s, int i, const std::string& v) {
  if (v.empty()) sqlite3_bind_null(s, i);
  else sqlite3_bind_text(s, i, v.c_str(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
}

void bind_number(sqlite3_stmt* s, int i, bool present, double v) {
  if (present && std::isfinite(v)) sqlite3_bind_double(s, i, v);
  else sqlite3_bind_null(s, i);
}

std::string column_text(sqlite3_stmt* s, int i) {
  const unsigned char* t = sqlite3_column_text(s, i);
  return t ? std::string(reinterpret_cast<const char*>(t), static_cast<std::size_t>(sqlite3_column_bytes(s, i)))
           : std::string();
}

double column_number(sqlite3_stmt* s, int i) {
  return sqlite3_column_type(s, i) == SQLITE_NULL ? std::nan("") : sqlite3_column_double(s, i);
}

}  // namespace

bool migrate_batch_schema(sqlite3* db, std::string* err) {
  const int v = user_version(db);
  if (v < 0) return bad(err, std::string("cannot read the schema version: ") + sqlite3_errmsg(db));
  if (const std::string why = schema_refusal(v, false); !why.empty()) return bad(err, why);
  for (int step = v; step < kBatchSchemaVersion; ++step) {
    const std::string sql = migration_sql(step);
    char* msg = nullptr;
    if (sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &msg) != SQLITE_OK) {
      const std::string why = msg ? msg : sqlite3_errmsg(db);
      sqlite3_free(msg);
      sqlite3_exec(db, "ROLLBACK", nullptr, nullptr, nullptr);
      return bad(err, "migration to schema version " + std::to_string(step + 1) + " failed: " + why);
    }
  }
  return true;
}

CalibrationDb::~CalibrationDb() {
  if (in_transaction_) sqlite3_exec(db_, "COMMIT", nullptr, nullptr, nullptr);
  sqlite3_close(db_);
}

bool CalibrationDb::fail(const std::string& what, std::string* err) {
  return bad(err, path_ + ": " + what + ": " + sqlite3_errmsg(db_));
}

bool CalibrationDb::exec(const char* sql, std::string* err) {
  char* msg = nullptr;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, &msg) != SQLITE_OK) {
    const std::string why = msg ? msg : sqlite3_errmsg(db_);
    sqlite3_free(msg);
    return bad(err, path_ + ": " + why);
  }
  return true;
}

std::unique_ptr<CalibrationDb> CalibrationDb::open_for_writing(const std::string& path, std::string* err) {
  std::unique_ptr<CalibrationDb> d(new CalibrationDb);
  d->path_ = path;
  if (sqlite3_open_v2(path.c_str(), &d->db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) != SQLITE_OK) {
    d->fail("cannot open", err);
    return nullptr;
  }
  // Another process (a second rig, a reader) may hold the file for a moment.
  sqlite3_busy_timeout(d->db_, 10000);
  std::string why;
  if (!d->exec("PRAGMA foreign_keys = ON", err)) return nullptr;
  if (!migrate_batch_schema(d->db_, &why)) {
    *err = path + ": " + why;
    return nullptr;
  }
  return d;
}

std::unique_ptr<CalibrationDb> CalibrationDb::open_for_reading(const std::string& path, std::string* err) {
  std::unique_ptr<CalibrationDb> d(new CalibrationDb);
  d->path_ = path;
  if (sqlite3_open_v2(path.c_str(), &d->db_, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    d->fail("cannot open", err);
    return nullptr;
  }
  sqlite3_busy_timeout(d->db_, 10000);
  const int v = user_version(d->db_);
  if (v < 0) {
    d->fail("not a database", err);
    return nullptr;
  }
  if (const std::string why = schema_refusal(v, true); !why.empty()) {
    *err = path + ": " + why;
    return nullptr;
  }
  return d;
}

bool CalibrationDb::begin_run(const RunInfo& info, std::int64_t* run_id, std::string* err) {
  Stmt st;
  if (sqlite3_prepare_v2(db_,
                         kInsertRun,
                         -1, &st.s, nullptr) != SQLITE_OK)
    return fail("cannot record the run", err);
  sqlite3_bind_text(st.s, 1, info.started_utc.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(st.s, 2, info.library_version.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(st.s, 3, info.command_line.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_int(st.s, 4, info.jobs);
  sqlite3_bind_int64(st.s, 5, static_cast<sqlite3_int64>(info.units));
  if (sqlite3_step(st.s) != SQLITE_DONE) return fail("cannot record the run", err);
  *run_id = sqlite3_last_insert_rowid(db_);
  return true;
}

bool CalibrationDb::add(std::int64_t run_id, const UnitRecord& r, const std::string& calibration_json,
                        std::string* err) {
  // Rows go in groups of 64 per transaction: one fsync per row would cost
  // more than the calibration of a small unit.
  if (!in_transaction_) {
    if (!exec("BEGIN IMMEDIATE", err)) return false;
    in_transaction_ = true;
  }
  Stmt st;
  if (sqlite3_prepare_v2(db_,
                         kInsertCalibration,
                         -1, &st.s, nullptr) != SQLITE_OK)
    return fail("cannot record unit " + r.unit, err);
  sqlite3_bind_int64(st.s, 1, run_id);
  sqlite3_bind_text(st.s, 2, r.unit.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(st.s, 3, r.file.c_str(), -1, SQLITE_TRANSIENT);
  bind_text_or_null(st.s, 4, r.input_sha256);
  sqlite3_bind_text(st.s, 5, r.options.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(st.s, 6, r.library_version.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(st.s, 7, r.created_utc.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(st.s, 8, r.status.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(st.s, 9, r.message.c_str(), -1, SQLITE_TRANSIENT);
  bind_text_or_null(st.s, 10, r.calibrated ? std::string(1, r.grade) : std::string());
  bind_number(st.s, 11, r.calibrated, r.predicted_roll_rms_deg);
  for (int i = 0; i < 4; ++i) bind_number(st.s, 12 + i, r.calibrated, r.K[i]);
  bind_number(st.s, 16, r.calibrated, r.b[0]);
  bind_number(st.s, 17, r.calibrated, r.b[1]);
  sqlite3_bind_int64(st.s, 18, static_cast<sqlite3_int64>(r.samples_used));
  sqlite3_bind_int64(st.s, 19, static_cast<sqlite3_int64>(r.samples_rejected));
  bind_text_or_null(st.s, 20, calibration_json);
  if (sqlite3_step(st.s) != SQLITE_DONE) return fail("cannot record unit " + r.unit, err);
  if (++pending_ >= kRowsPerCommit) {
    pending_ = 0;
    in_transaction_ = false;
    if (!exec("COMMIT", err)) return false;
  }
  return true;
}

bool CalibrationDb::finish_run(std::int64_t run_id, const RunTotals& t, std::string* err) {
  if (!in_transaction_) {
    if (!exec("BEGIN IMMEDIATE", err)) return false;
    in_transaction_ = true;
  }
  Stmt st;
  if (sqlite3_prepare_v2(db_,
                         kFinishRun,
                         -1, &st.s, nullptr) != SQLITE_OK)
    return fail("cannot finish the run", err);
  sqlite3_bind_text(st.s, 1, t.finished_utc.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_int64(st.s, 2, static_cast<sqlite3_int64>(t.ok));
  sqlite3_bind_int64(st.s, 3, static_cast<sqlite3_int64>(t.skipped));
  sqlite3_bind_int64(st.s, 4, static_cast<sqlite3_int64>(t.low_grade));
  sqlite3_bind_int64(st.s, 5, static_cast<sqlite3_int64>(t.failed));
  sqlite3_bind_int64(st.s, 6, run_id);
  if (sqlite3_step(st.s) != SQLITE_DONE) return fail("cannot finish the run", err);
  in_transaction_ = false;
  pending_ = 0;
  return exec("COMMIT", err);
}

bool CalibrationDb::history(const std::string& unit, std::vector<HistoryRow>* rows, std::string* err) {
  Stmt st;
  if (sqlite3_prepare_v2(db_,
                         kSelectHistory,
                         -1, &st.s, nullptr) != SQLITE_OK)
    return fail("cannot read the calibrations", err);
  sqlite3_bind_text(st.s, 1, unit.c_str(), -1, SQLITE_TRANSIENT);
  int rc;
  while ((rc = sqlite3_step(st.s)) == SQLITE_ROW) {
    HistoryRow h;
    UnitRecord& r = h.record;
    h.id = sqlite3_column_int64(st.s, 0);
    h.run_id = sqlite3_column_int64(st.s, 1);
    r.unit = column_text(st.s, 2);
    r.file = column_text(st.s, 3);
    r.input_sha256 = column_text(st.s, 4);
    r.options = column_text(st.s, 5);
    r.library_version = column_text(st.s, 6);
    r.created_utc = column_text(st.s, 7);
    r.status = column_text(st.s, 8);
    r.message = column_text(st.s, 9);
    const std::string grade = column_text(st.s, 10);
    r.calibrated = grade.size() == 1;
    r.grade = r.calibrated ? grade[0] : 0;
    r.predicted_roll_rms_deg = column_number(st.s, 11);
    for (int i = 0; i < 4; ++i) r.K[i] = column_number(st.s, 12 + i);
    r.b[0] = column_number(st.s, 16);
    r.b[1] = column_number(st.s, 17);
    r.samples_used = static_cast<std::uint64_t>(sqlite3_column_int64(st.s, 18));
    r.samples_rejected = static_cast<std::uint64_t>(sqlite3_column_int64(st.s, 19));
    h.calibration_json = column_text(st.s, 20);
    rows->push_back(std::move(h));
  }
  if (rc != SQLITE_DONE) return fail("cannot read the calibrations", err);
  return true;
}

}  // namespace cli
