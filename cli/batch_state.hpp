// What `magcal batch --out-dir DIR` remembers between runs, so that a rerun
// skips the units whose calibration would come out the same: DIR/.magcal-batch.jsonl,
// one JSON object per line and calibrated unit, appended (and flushed) as
// each unit is written, so a run that is killed keeps what it finished; the
// last line of a unit wins, and the file is rewritten with one line per
// unit at the end of a run.
#pragma once

#include <cstdio>
#include <map>
#include <string>

#include "batch_summary.hpp"

namespace cli {

struct UnitState {
  UnitRecord record;               // as written when it was calibrated (status ok or low_grade)
  std::string calibration_sha256;  // of DIR/<unit>.json as written
};

class BatchState {
 public:
  ~BatchState();
  // Takes DIR/.magcal-batch.lock (flock, held until destruction: one run
  // per folder at a time), reads DIR/.magcal-batch.jsonl when it exists and
  // opens it for appending.
  // Lines that are not a complete record (a write cut short) are ignored
  // with a warning on stderr. False with *err when it cannot be written.
  bool open(const std::string& dir, std::string* err);
  // The unit's record as the file held it when opened; nullptr when none.
  // Records put() during the run are not seen here, so find() may be called
  // from worker threads while one thread puts.
  const UnitState* find(const std::string& unit) const;
  // Records a calibrated unit (appends one line). One thread at a time.
  bool put(const UnitState& s, std::string* err);
  // Rewrites the file with the last record of each unit (via a temporary
  // file and rename, so a crash leaves the old file or the new one).
  bool compact(std::string* err);
  static const char* file_name();

 private:
  std::string path_;
  std::FILE* append_ = nullptr;
  int lock_fd_ = -1;
  std::map<std::string, UnitState> units_;    // as read by open()
  std::map<std::string, UnitState> updated_;  // put() in this run
};

}  // namespace cli
