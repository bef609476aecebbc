#include "batch_state.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include "errors.hpp"

namespace cli {
namespace {

using json = nlohmann::ordered_json;

json to_json(const UnitState& s) {
  const UnitRecord& r = s.record;
  json o;
  o["unit"] = r.unit;
  o["file"] = r.file;
  o["input_sha256"] = r.input_sha256;
  o["options"] = r.options;
  o["library_version"] = r.library_version;
  o["calibration_sha256"] = s.calibration_sha256;
  o["samples_used"] = r.samples_used;
  o["samples_rejected"] = r.samples_rejected;
  o["grade"] = std::string(1, r.grade);
  o["predicted_roll_rms_deg"] = r.predicted_roll_rms_deg;
  o["K"] = {r.K[0], r.K[1], r.K[2], r.K[3]};
  o["b"] = {r.b[0], r.b[1]};
  o["created_utc"] = r.created_utc;
  return o;
}

bool from_json(const json& o, UnitState* s) {
  if (!o.is_object()) return false;
  UnitRecord& r = s->record;
  for (const char* k : {"unit", "file", "input_sha256", "options", "library_version", "calibration_sha256", "grade",
                        "created_utc"})
    if (!o.contains(k) || !o[k].is_string()) return false;
  for (const char* k : {"samples_used", "samples_rejected"})
    if (!o.contains(k) || !o[k].is_number_unsigned()) return false;
  if (!o.contains("predicted_roll_rms_deg") || !o["predicted_roll_rms_deg"].is_number()) return false;
  if (!o.contains("K") || !o["K"].is_array() || o["K"].size() != 4 || !o.contains("b") || !o["b"].is_array() ||
      o["b"].size() != 2)
    return false;
  for (const json& v : o["K"])
    if (!v.is_number()) return false;
  for (const json& v : o["b"])
    if (!v.is_number()) return false;
  const std::string grade = o["grade"].get<std::string>();
  if (grade.size() != 1 || grade[0] < 'A' || grade[0] > 'F') return false;
  r.unit = o["unit"].get<std::string>();
  r.file = o["file"].get<std::string>();
  r.input_sha256 = o["input_sha256"].get<std::string>();
  r.options = o["options"].get<std::string>();
  r.library_version = o["library_version"].get<std::string>();
  s->calibration_sha256 = o["calibration_sha256"].get<std::string>();
  r.samples_used = o["samples_used"].get<std::uint64_t>();
  r.samples_rejected = o["samples_rejected"].get<std::uint64_t>();
  r.grade = grade[0];
  r.predicted_roll_rms_deg = o["predicted_roll_rms_deg"].get<double>();
  for (int i = 0; i < 4; ++i) r.K[i] = o["K"][i].get<double>();
  for (int i = 0; i < 2; ++i) r.b[i] = o["b"][i].get<double>();
  r.created_utc = o["created_utc"].get<std::string>();
  r.calibrated = true;
  return true;
}

std::string line_of(const UnitState& s) { return to_json(s).dump(-1, ' ', false, json::error_handler_t::replace) + "\n"; }

}  // namespace

const char* BatchState::file_name() { return ".magcal-batch.jsonl"; }

BatchState::~BatchState() {
  if (append_) std::fclose(append_);
  if (lock_fd_ >= 0) ::close(lock_fd_);  // releases the lock
}

bool BatchState::open(const std::string& dir, std::string* err) {
  // Two runs on one folder would write the same documents and interleave
  // their records: the second is refused while the first holds the lock.
  const std::string lock = dir + "/.magcal-batch.lock";
  lock_fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
  if (lock_fd_ < 0) return bad(err, lock + ": cannot open: " + std::strerror(errno));
  if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0)
    return bad(err, dir + ": another magcal batch is writing to this folder (" + lock + " is locked)");
  path_ = dir + "/" + file_name();
  std::ifstream in(path_, std::ios::binary);
  std::string line;
  std::size_t n = 0;
  while (in && std::getline(in, line)) {
    ++n;
    if (line.empty()) continue;
    UnitState s;
    const json o = json::parse(line, nullptr, false);
    if (o.is_discarded() || !from_json(o, &s)) {
      std::fprintf(stderr, "magcal batch: %s:%zu: not a complete unit record; ignored (that unit is recalibrated)\n",
                   path_.c_str(), n);
      continue;
    }
    units_[s.record.unit] = std::move(s);
  }
  append_ = std::fopen(path_.c_str(), "ab");
  if (!append_) return bad(err, path_ + ": cannot write: " + std::strerror(errno));
  return true;
}

const UnitState* BatchState::find(const std::string& unit) const {
  auto it = units_.find(unit);
  return it == units_.end() ? nullptr : &it->second;
}

bool BatchState::put(const UnitState& s, std::string* err) {
  const std::string line = line_of(s);
  if (std::fwrite(line.data(), 1, line.size(), append_) != line.size() || std::fflush(append_) != 0)
    return bad(err, path_ + ": cannot write: " + std::strerror(errno));
  updated_[s.record.unit] = s;
  return true;
}

bool BatchState::compact(std::string* err) {
  if (append_) {
    std::fclose(append_);
    append_ = nullptr;
  }
  const std::string tmp = path_ + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) return bad(err, tmp + ": cannot write: " + std::strerror(errno));
  for (auto& [unit, s] : updated_) units_[unit] = std::move(s);
  updated_.clear();
  bool ok = true;
  for (const auto& [unit, s] : units_) {
    const std::string line = line_of(s);
    ok = ok && std::fwrite(line.data(), 1, line.size(), f) == line.size();
  }
  ok = std::fclose(f) == 0 && ok;
  if (!ok || std::rename(tmp.c_str(), path_.c_str()) != 0) {
    const int e = errno;
    std::remove(tmp.c_str());
    return bad(err, path_ + ": cannot write: " + std::strerror(e ? e : EIO));
  }
  return true;
}

}  // namespace cli
