// The Node CLI's batch database: the CalibrationDb of cli/batch_record_sqlite.hpp
// over SQLite compiled to wasm from npm (sql.js), reached through JS
// (js/src/cli/sqlite-db.js, which js/src/cli/wasm-cli.js loads only when a
// command names --db or is history). The SQL is the native one's: the same
// schema steps (cli/batch_schema.hpp), statements and column order, so
// `magcal history` reads the same rows from either CLI's file.
//
// sql.js holds the database in memory: the file is read when opened and
// written whole, to a temporary file renamed over it, when the run finishes
// (and when the database is closed with rows not yet written). Another
// process writing the file meanwhile is detected (the file changed since it
// was read) and not overwritten; docs/usage.md ("The batch database").
#include <emscripten.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <nlohmann/json.hpp>

#include "batch_record_sqlite.hpp"
#include "batch_schema.hpp"

namespace {

using json = nlohmann::json;

// One request to the JS side ({op, ...}) and its answer: {error} on failure.
// The text crosses as UTF-8 JSON; numbers round-trip exactly (shortest form
// both ways).
EM_JS(char*, magcal_db_request, (const char* request), {
  var answer;
  try {
    var bridge = Module["magcalDb"];
    if (!bridge) throw new Error("the Node CLI's SQLite is not loaded");
    answer = bridge.call(JSON.parse(UTF8ToString(request)));
  } catch (e) {
    answer = {error : String(e && e.message ? e.message : e)};
  }
  var text = JSON.stringify(answer);
  var n = lengthBytesUTF8(text) + 1;
  var p = _malloc(n);
  stringToUTF8(text, p, n);
  return p;
});

json request(const json& req) {
  char* p = magcal_db_request(req.dump(-1, ' ', false, json::error_handler_t::replace).c_str());
  json answer = json::parse(p, nullptr, false);
  std::free(p);
  if (answer.is_discarded()) return json{{"error", "the SQLite bridge answered no JSON"}};
  return answer;
}

bool bad(std::string* err, std::string message) {
  *err = std::move(message);
  return false;
}

json text_or_null(const std::string& v) { return v.empty() ? json(nullptr) : json(v); }
json number_or_null(bool present, double v) { return present && std::isfinite(v) ? json(v) : json(nullptr); }

std::string text_at(const json& row, std::size_t i) { return row[i].is_string() ? row[i].get<std::string>() : std::string(); }
double number_at(const json& row, std::size_t i) { return row[i].is_number() ? row[i].get<double>() : std::nan(""); }
std::int64_t int_at(const json& row, std::size_t i) { return row[i].is_number() ? row[i].get<std::int64_t>() : 0; }

// A statement with parameters on database `h`: its rows, or false with the
// SQLite message in *why.
bool query(std::int64_t h, const char* sql, const json& params, json* rows, std::string* why) {
  const json a = request({{"op", "query"}, {"handle", h}, {"sql", sql}, {"params", params}});
  if (a.contains("error")) return bad(why, a["error"].get<std::string>());
  if (rows) *rows = a.value("rows", json::array());
  return true;
}

int user_version(std::int64_t h, std::string* why) {
  json rows;
  if (!query(h, "PRAGMA user_version", json::array(), &rows, why)) return -1;
  return rows.size() == 1 ? static_cast<int>(int_at(rows[0], 0)) : -1;
}

}  // namespace

namespace cli {

bool CalibrationDb::fail(const std::string& what, std::string* err) {
  // The SQLite message is already in *err (query's `why`).
  return bad(err, path_ + ": " + what + ": " + *err);
}

bool CalibrationDb::exec(const char* sql, std::string* err) {
  const json a = request({{"op", "exec"}, {"handle", handle_}, {"sql", sql}});
  if (a.contains("error")) return bad(err, path_ + ": " + a["error"].get<std::string>());
  dirty_ = true;
  return true;
}

std::unique_ptr<CalibrationDb> CalibrationDb::open_for_writing(const std::string& path, std::string* err) {
  std::unique_ptr<CalibrationDb> d(new CalibrationDb);
  d->path_ = path;
  const json a = request({{"op", "open"}, {"path", path}, {"write", true}});
  if (a.contains("error")) {
    *err = path + ": cannot open: " + a["error"].get<std::string>();
    return nullptr;
  }
  d->handle_ = a["handle"].get<std::int64_t>();
  if (!d->exec("PRAGMA foreign_keys = ON", err)) return nullptr;
  d->dirty_ = false;
  // migrate_batch_schema's steps, over the bridge.
  std::string why;
  const int v = user_version(d->handle_, &why);
  if (v < 0) {
    *err = path + ": cannot read the schema version: " + why;
    return nullptr;
  }
  if (const std::string refused = schema_refusal(v, false); !refused.empty()) {
    *err = path + ": " + refused;
    return nullptr;
  }
  for (int step = v; step < kBatchSchemaVersion; ++step) {
    const std::string sql = migration_sql(step);
    const json m = request({{"op", "exec"}, {"handle", d->handle_}, {"sql", sql}});
    if (m.contains("error")) {
      request({{"op", "exec"}, {"handle", d->handle_}, {"sql", "ROLLBACK"}});
      *err = path + ": migration to schema version " + std::to_string(step + 1) +
             " failed: " + m["error"].get<std::string>();
      return nullptr;
    }
    d->dirty_ = true;
  }
  return d;
}

std::unique_ptr<CalibrationDb> CalibrationDb::open_for_reading(const std::string& path, std::string* err) {
  std::unique_ptr<CalibrationDb> d(new CalibrationDb);
  d->path_ = path;
  const json a = request({{"op", "open"}, {"path", path}, {"write", false}});
  if (a.contains("error")) {
    *err = path + ": cannot open: " + a["error"].get<std::string>();
    return nullptr;
  }
  d->handle_ = a["handle"].get<std::int64_t>();
  std::string why;
  const int v = user_version(d->handle_, &why);
  if (v < 0) {
    *err = path + ": not a database: " + why;
    return nullptr;
  }
  if (const std::string refused = schema_refusal(v, true); !refused.empty()) {
    *err = path + ": " + refused;
    return nullptr;
  }
  return d;
}

CalibrationDb::~CalibrationDb() {
  if (handle_ == 0) return;
  if (in_transaction_) request({{"op", "exec"}, {"handle", handle_}, {"sql", "COMMIT"}});
  if (dirty_) {
    // Rows not yet in the file (a run that stopped early): written now, as
    // the native CLI's commit at close keeps them.
    const json a = request({{"op", "save"}, {"handle", handle_}});
    if (a.contains("error"))
      std::fprintf(stderr, "magcal: %s: %s\n", path_.c_str(), a["error"].get<std::string>().c_str());
  }
  request({{"op", "close"}, {"handle", handle_}});
}

bool CalibrationDb::begin_run(const RunInfo& info, std::int64_t* run_id, std::string* err) {
  json rows;
  if (!query(handle_,
             kInsertRun,
             json::array({info.started_utc, info.library_version, info.command_line, info.jobs, info.units}), nullptr,
             err))
    return fail("cannot record the run", err);
  dirty_ = true;
  if (!query(handle_, "SELECT last_insert_rowid()", json::array(), &rows, err) || rows.size() != 1)
    return fail("cannot record the run", err);
  *run_id = int_at(rows[0], 0);
  return true;
}

bool CalibrationDb::add(std::int64_t run_id, const UnitRecord& r, const std::string& calibration_json,
                        std::string* err) {
  // Transactions of 64 rows as natively; the file is written at finish_run.
  if (!in_transaction_) {
    if (!exec("BEGIN IMMEDIATE", err)) return false;
    in_transaction_ = true;
  }
  json params = json::array({run_id, r.unit, r.file, text_or_null(r.input_sha256), r.options, r.library_version,
                             r.created_utc, r.status, r.message,
                             r.calibrated ? json(std::string(1, r.grade)) : json(nullptr),
                             number_or_null(r.calibrated, r.predicted_roll_rms_deg)});
  for (int i = 0; i < 4; ++i) params.push_back(number_or_null(r.calibrated, r.K[i]));
  params.push_back(number_or_null(r.calibrated, r.b[0]));
  params.push_back(number_or_null(r.calibrated, r.b[1]));
  params.push_back(r.samples_used);
  params.push_back(r.samples_rejected);
  params.push_back(text_or_null(calibration_json));
  if (!query(handle_,
             kInsertCalibration,
             params, nullptr, err))
    return fail("cannot record unit " + r.unit, err);
  dirty_ = true;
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
  if (!query(handle_, kFinishRun,
             json::array({t.finished_utc, t.ok, t.skipped, t.low_grade, t.failed, run_id}), nullptr, err))
    return fail("cannot finish the run", err);
  in_transaction_ = false;
  pending_ = 0;
  if (!exec("COMMIT", err)) return false;
  const json a = request({{"op", "save"}, {"handle", handle_}});
  if (a.contains("error")) return bad(err, path_ + ": " + a["error"].get<std::string>());
  dirty_ = false;
  return true;
}

bool CalibrationDb::history(const std::string& unit, std::vector<HistoryRow>* out, std::string* err) {
  json rows;
  if (!query(handle_,
             kSelectHistory,
             json::array({unit}), &rows, err))
    return fail("cannot read the calibrations", err);
  for (const json& row : rows) {
    HistoryRow h;
    UnitRecord& r = h.record;
    h.id = int_at(row, 0);
    h.run_id = int_at(row, 1);
    r.unit = text_at(row, 2);
    r.file = text_at(row, 3);
    r.input_sha256 = text_at(row, 4);
    r.options = text_at(row, 5);
    r.library_version = text_at(row, 6);
    r.created_utc = text_at(row, 7);
    r.status = text_at(row, 8);
    r.message = text_at(row, 9);
    const std::string grade = text_at(row, 10);
    r.calibrated = grade.size() == 1;
    r.grade = r.calibrated ? grade[0] : 0;
    r.predicted_roll_rms_deg = number_at(row, 11);
    for (int i = 0; i < 4; ++i) r.K[i] = number_at(row, 12 + i);
    r.b[0] = number_at(row, 16);
    r.b[1] = number_at(row, 17);
    r.samples_used = static_cast<std::uint64_t>(int_at(row, 18));
    r.samples_rejected = static_cast<std::uint64_t>(int_at(row, 19));
    h.calibration_json = text_at(row, 20);
    out->push_back(std::move(h));
  }
  return true;
}

}  // namespace cli
