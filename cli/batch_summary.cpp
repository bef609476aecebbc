#include "batch_summary.hpp"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <cstdint>
#include <cstring>

#include <nlohmann/json.hpp>

#include "errors.hpp"
#include "magcal/batch_summary.hpp"
#include "magcal/number_text.hpp"

namespace cli {
namespace {

using json = nlohmann::ordered_json;

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::vector<std::string> fields_of(const UnitRecord& r) {
  auto num = [&](double v) { return r.calibrated ? number_text(v) : std::string(); };
  return {r.unit,
          r.file,
          r.input_sha256,
          std::to_string(r.samples_used),
          std::to_string(r.samples_rejected),
          r.calibrated ? std::string(1, r.grade) : std::string(),
          num(r.predicted_roll_rms_deg),
          num(r.K[0]),
          num(r.K[1]),
          num(r.K[2]),
          num(r.K[3]),
          num(r.b[0]),
          num(r.b[1]),
          r.status,
          r.message,
          r.library_version,
          r.options,
          r.created_utc};
}

json json_of(const UnitRecord& r) {
  const std::vector<std::string>& cols = summary_columns();
  json o;
  auto num = [&](double v) { return r.calibrated && std::isfinite(v) ? json(v) : json(nullptr); };
  o[cols[0]] = r.unit;
  o[cols[1]] = r.file;
  o[cols[2]] = r.input_sha256.empty() ? json(nullptr) : json(r.input_sha256);
  o[cols[3]] = r.samples_used;
  o[cols[4]] = r.samples_rejected;
  o[cols[5]] = r.calibrated ? json(std::string(1, r.grade)) : json(nullptr);
  o[cols[6]] = num(r.predicted_roll_rms_deg);
  for (int i = 0; i < 4; ++i) o[cols[7 + i]] = num(r.K[i]);
  o[cols[11]] = num(r.b[0]);
  o[cols[12]] = num(r.b[1]);
  o[cols[13]] = r.status;
  o[cols[14]] = r.message;
  o[cols[15]] = r.library_version;
  o[cols[16]] = r.options;
  o[cols[17]] = r.created_utc;
  return o;
}

}  // namespace

const std::vector<std::string>& summary_columns() {
  static const std::vector<std::string> cols = [] {
    std::size_t n = 0;
    const magcal::SummaryColumn* c = magcal::summary_columns(&n);
    std::vector<std::string> names;
    for (std::size_t i = 0; i < n; ++i) names.emplace_back(c[i].name);
    return names;
  }();
  return cols;
}

// The core's shortest text (magcal/number_text.hpp); an empty field for
// NaN and the infinities.
std::string number_text(double v) { return std::isfinite(v) ? magcal::number_text(v) : std::string(); }

SummaryWriter::~SummaryWriter() {
  std::string ignored;
  close(&ignored);
}

bool SummaryWriter::open(const std::string& csv_path, const std::string& jsonl_path, std::string* err) {
  csv_path_ = csv_path;
  jsonl_path_ = jsonl_path;
  if (!csv_path.empty()) {
    csv_ = std::fopen(csv_path.c_str(), "wb");
    if (!csv_) return bad(err, csv_path + ": cannot write: " + std::strerror(errno));
    std::string header;
    for (const std::string& c : summary_columns()) header += (header.empty() ? "" : ",") + c;
    header += '\n';
    if (std::fputs(header.c_str(), csv_) < 0) return bad(err, csv_path + ": cannot write: " + std::strerror(errno));
  }
  if (!jsonl_path.empty()) {
    jsonl_ = std::fopen(jsonl_path.c_str(), "wb");
    if (!jsonl_) return bad(err, jsonl_path + ": cannot write: " + std::strerror(errno));
  }
  return true;
}

bool SummaryWriter::write(const UnitRecord& r, std::string* err) {
  if (csv_) {
    std::string line;
    for (const std::string& f : fields_of(r)) line += (line.empty() ? "" : ",") + csv_field(f);
    line += '\n';
    if (std::fwrite(line.data(), 1, line.size(), csv_) != line.size())
      return bad(err, csv_path_ + ": cannot write: " + std::strerror(errno));
  }
  if (jsonl_) {
    const std::string line = json_of(r).dump(-1, ' ', false, json::error_handler_t::replace) + "\n";
    if (std::fwrite(line.data(), 1, line.size(), jsonl_) != line.size())
      return bad(err, jsonl_path_ + ": cannot write: " + std::strerror(errno));
  }
  return true;
}

bool SummaryWriter::close(std::string* err) {
  bool ok = true;
  for (auto [f, path] : {std::pair{&csv_, &csv_path_}, std::pair{&jsonl_, &jsonl_path_}}) {
    if (!*f) continue;
    errno = 0;
    const bool failed = std::ferror(*f) != 0;
    if (std::fclose(*f) != 0 || failed) {
      if (ok) *err = *path + ": cannot write: " + std::strerror(errno ? errno : EIO);
      ok = false;
    }
    *f = nullptr;
  }
  return ok;
}

std::string iso_utc(std::time_t t) {
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

bool parse_iso_utc(const std::string& s, std::time_t* out) {
  // YYYY-MM-DDTHH:MM:SSZ, digits where digits belong.
  if (s.size() != 20 || s[4] != '-' || s[7] != '-' || s[10] != 'T' || s[13] != ':' || s[16] != ':' || s[19] != 'Z')
    return false;
  for (int i : {0, 1, 2, 3, 5, 6, 8, 9, 11, 12, 14, 15, 17, 18})
    if (s[i] < '0' || s[i] > '9') return false;
  std::tm tm{};
  tm.tm_year = std::stoi(s.substr(0, 4)) - 1900;
  tm.tm_mon = std::stoi(s.substr(5, 2)) - 1;
  tm.tm_mday = std::stoi(s.substr(8, 2));
  tm.tm_hour = std::stoi(s.substr(11, 2));
  tm.tm_min = std::stoi(s.substr(14, 2));
  tm.tm_sec = std::stoi(s.substr(17, 2));
  if (tm.tm_mon > 11 || tm.tm_mday < 1 || tm.tm_hour > 23 || tm.tm_min > 59 || tm.tm_sec > 60) return false;
  const std::time_t t = timegm(&tm);
  // timegm normalises out-of-range days (Feb 30): a real date writes back the same.
  if (t == static_cast<std::time_t>(-1) || iso_utc(t) != s) return false;
  *out = t;
  return true;
}

}  // namespace cli
