// magcal history UNIT --db FILE: every calibration of one unit recorded by
// magcal batch --db, oldest first, as text or JSON.
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "args.hpp"
#include "batch_record_sqlite.hpp"
#include "batch_summary.hpp"
#include "commands.hpp"

namespace {

constexpr char kHistoryCmd[] = "history";
using json = nlohmann::ordered_json;

json json_number(bool present, double v) { return present && std::isfinite(v) ? json(v) : json(nullptr); }

json row_json(const cli::HistoryRow& h) {
  const cli::UnitRecord& r = h.record;
  json o;
  o["id"] = h.id;
  o["run_id"] = h.run_id;
  o["unit"] = r.unit;
  o["file"] = r.file;
  o["input_sha256"] = r.input_sha256.empty() ? json(nullptr) : json(r.input_sha256);
  o["options"] = r.options;
  o["library_version"] = r.library_version;
  o["created_utc"] = r.created_utc;
  o["status"] = r.status;
  o["message"] = r.message;
  o["grade"] = r.calibrated ? json(std::string(1, r.grade)) : json(nullptr);
  o["predicted_roll_rms_deg"] = json_number(r.calibrated, r.predicted_roll_rms_deg);
  o["K"] = r.calibrated ? json::array({json_number(true, r.K[0]), json_number(true, r.K[1]), json_number(true, r.K[2]),
                                       json_number(true, r.K[3])})
                        : json(nullptr);
  o["b"] = r.calibrated ? json::array({json_number(true, r.b[0]), json_number(true, r.b[1])}) : json(nullptr);
  o["samples_used"] = r.samples_used;
  o["samples_rejected"] = r.samples_rejected;
  // The document as it was stored, parsed back so the output is one JSON value.
  json doc = h.calibration_json.empty() ? json(nullptr) : json::parse(h.calibration_json, nullptr, false);
  o["calibration"] = doc.is_discarded() ? json(h.calibration_json) : doc;
  return o;
}

}  // namespace

int run_history(int argc, char** argv) {
  cli::Args a;
  if (const int rc = cli::begin_command(kHistoryCmd, argc, argv, &a); rc >= 0) return rc;
  const std::string* path = a.value("db");
  if (!path) return cli::fail(kHistoryCmd, "option --db FILE.sqlite is required", 2);
  const std::string& unit = a.positional[0];
  std::string err;
  std::unique_ptr<cli::CalibrationDb> db = cli::CalibrationDb::open_for_reading(*path, &err);
  std::vector<cli::HistoryRow> rows;
  if (!db || !db->history(unit, &rows, &err)) return cli::fail(kHistoryCmd, err);
  if (a.has("json")) {
    json out = json::array();
    for (const cli::HistoryRow& h : rows) out.push_back(row_json(h));
    std::printf("%s\n", out.dump(2, ' ', false, json::error_handler_t::replace).c_str());
  } else if (!rows.empty()) {
    std::printf("unit %s: %zu calibration record%s in %s\n", unit.c_str(), rows.size(), rows.size() == 1 ? "" : "s",
                path->c_str());
    std::printf("%-5s %-20s %-9s %-5s %-9s %-12s %-8s %s\n", "run", "created_utc", "status", "grade", "roll_deg",
                "input_sha256", "version", "file / options / message");
    for (const cli::HistoryRow& h : rows) {
      const cli::UnitRecord& r = h.record;
      const std::string roll = r.calibrated ? cli::number_text(r.predicted_roll_rms_deg) : "-";
      std::printf("%-5lld %-20s %-9s %-5s %-9.9s %-12.12s %-8s %s\n", static_cast<long long>(h.run_id),
                  r.created_utc.c_str(), r.status.c_str(), r.calibrated ? std::string(1, r.grade).c_str() : "-",
                  roll.c_str(), r.input_sha256.empty() ? "-" : r.input_sha256.c_str(), r.library_version.c_str(),
                  r.file.c_str());
      if (!r.options.empty()) std::printf("%58s options: %s\n", "", r.options.c_str());
      if (!r.message.empty()) std::printf("%58s %s\n", "", r.message.c_str());
    }
  }
  if (rows.empty()) return cli::fail(kHistoryCmd, "unit " + unit + ": no calibration recorded in " + *path);
  return 0;
}
