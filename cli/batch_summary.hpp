// The record of one unit in a `magcal batch` run, and the summary files it
// goes to: CSV (--summary) and JSON Lines (--summary-jsonl), one row per
// unit in the run's unit order, so that the bytes do not depend on --jobs.
#pragma once

#include <cstdint>
#include <cstdio>
#include <ctime>
#include <limits>
#include <string>
#include <vector>

namespace cli {

struct UnitRecord {
  std::string unit, file;
  std::string input_sha256;  // of the capture's bytes; empty when it could not be read
  std::uint64_t samples_used = 0;
  // Rejected input lines plus the samples the fit left out (outliers, clipped).
  std::uint64_t samples_rejected = 0;
  bool calibrated = false;  // the numbers below are set (ok, skipped, low_grade)
  char grade = 0;           // 'A'..'F' when calibrated
  double predicted_roll_rms_deg = std::numeric_limits<double>::quiet_NaN();
  double K[4] = {0, 0, 0, 0};  // row-major: k11, k12, k21, k22
  double b[2] = {0, 0};        // counts
  std::string status;          // ok, skipped, low_grade, failed
  std::string message;         // one line: why it failed, was skipped or graded low
  std::string library_version;
  std::string options;         // the unit's calibrate options, canonical (join_words)
  std::string created_utc;     // ISO-8601 UTC, when the calibration was made
};

// The column names, in order, shared by the CSV header, the JSONL keys and
// the database's calibrations table: the core's table (magcal/batch_summary.hpp).
const std::vector<std::string>& summary_columns();

// Shortest text that reads back as the same double; "" for NaN or infinity
// (a summary never prints a non-finite number).
std::string number_text(double v);

// Writes rows to the files it opened (either may be absent). Not thread safe:
// one writer, fed in order.
class SummaryWriter {
 public:
  SummaryWriter() = default;
  ~SummaryWriter();
  SummaryWriter(const SummaryWriter&) = delete;
  SummaryWriter& operator=(const SummaryWriter&) = delete;
  // Opens (truncates) the paths that are non-empty and writes the CSV header.
  bool open(const std::string& csv_path, const std::string& jsonl_path, std::string* err);
  bool write(const UnitRecord& r, std::string* err);
  // Flushes and closes; false with *err when a write did not reach the disk.
  bool close(std::string* err);

 private:
  std::FILE* csv_ = nullptr;
  std::FILE* jsonl_ = nullptr;
  std::string csv_path_, jsonl_path_;
};

// "2026-12-24T19:40:05Z".
std::string iso_utc(std::time_t t);
// Reads "YYYY-MM-DDTHH:MM:SSZ" (the form iso_utc writes); false on anything else.
bool parse_iso_utc(const std::string& text, std::time_t* out);

}  // namespace cli
