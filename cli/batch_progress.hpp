// `magcal batch --progress text|jsonl`: units done, failed and the rate, on
// stderr, so that stdout and the summary files stay the run's own.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace cli {

class BatchProgress {
 public:
  enum class Format { none, text, jsonl };
  BatchProgress(Format f, std::uint64_t total);
  // One unit written: its id and status. Text is printed at most once a
  // second (and for the last unit); jsonl is one object per unit.
  void unit_done(const std::string& unit, const std::string& status);
  // The last line: totals and the elapsed time.
  void finish();

 private:
  double elapsed() const;
  void print_text() const;
  Format format_;
  std::uint64_t total_, done_ = 0, failed_ = 0, skipped_ = 0, low_grade_ = 0;
  std::chrono::steady_clock::time_point start_, last_text_;
};

}  // namespace cli
