// Incremental parser for text sample streams (serial ports, CSV files).
// Feed byte chunks split anywhere; complete lines come out as samples.
// Accepts comma, tab, semicolon or whitespace separated columns, an optional
// header with column names, '#' comments, blank lines, CRLF or LF, a UTF-8
// BOM. Lines it cannot read are counted and reported with their line number;
// nothing is dropped silently. Memory is bounded by max_line_length and the
// caps below, whatever the input.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "magcal/status.hpp"

namespace magcal {

// A column chosen by header name (when `name` is not empty) or by 0-based index.
struct ColumnRef {
  std::string name;
  int index = -1;  // -1: not set
  bool set() const { return !name.empty() || index >= 0; }
};

struct ParserOptions {
  // Defaults when unset: with a header, columns named x/y (or mag_x/mag_y,
  // mx/my) and azimuth_deg/azimuth; without one, 2 columns = x,y and
  // 3 or more = azimuth,x,y.
  ColumnRef x, y, azimuth, time;
  char delimiter = 0;  // 0: detect from the first line (tab, ';', ',', then spaces)
  std::size_t max_line_length = 4096;        // bytes; 16..1<<24
  std::size_t max_samples = 50'000'000;      // total samples kept before limit_exceeded
  std::size_t max_rejects_kept = 1000;       // rejected lines kept in detail (all are counted)
};

struct ParsedSample {
  double x = 0, y = 0;
  double azimuth_deg = 0;  // NaN when there is no azimuth column
  double t = 0;            // NaN when there is no time column
  std::uint64_t line = 0;  // 1-based line number
};

struct RejectedLine {
  std::uint64_t line = 0;
  Status reason = Status::parse_error;
  std::string message;  // what was wrong, with a short excerpt
};

class StreamParser {
 public:
  explicit StreamParser(ParserOptions options = {});

  // Parses `n` bytes; appends samples to `out`. Returns an error only for
  // option errors or limit_exceeded; bad lines are rejected, not fatal.
  // Not thread safe (one parser per stream).
  Error feed(const char* data, std::size_t n, std::vector<ParsedSample>& out);
  // Flushes a last line without a newline.
  Error finish(std::vector<ParsedSample>& out);

  std::uint64_t lines() const { return line_; }
  std::uint64_t rejected_count() const { return rejected_total_; }
  const std::vector<RejectedLine>& rejected() const { return rejected_; }
  const std::vector<std::string>& header() const { return header_; }
  bool has_azimuth() const { return az_col_ >= 0; }
  bool has_time() const { return t_col_ >= 0; }
  std::size_t samples() const { return samples_; }
  const ParserOptions& options() const { return opt_; }
  void reset();

 private:
  void end_line(std::vector<ParsedSample>& out, Error& err);
  void parse_line(std::vector<ParsedSample>& out, Error& err);
  void reject(Status why, std::string message);
  bool resolve_columns(const std::vector<std::string>& fields, bool is_header);

  ParserOptions opt_;
  std::string buf_;
  bool overflow_ = false;
  std::uint64_t line_ = 0;
  std::uint64_t rejected_total_ = 0;
  std::vector<RejectedLine> rejected_;
  std::vector<std::string> header_;
  bool columns_known_ = false;
  bool header_provisional_ = false;  // detected, not yet confirmed by a data line
  std::uint64_t header_line_ = 0;
  std::string header_text_;
  char delim_ = 0;
  int x_col_ = -1, y_col_ = -1, az_col_ = -1, t_col_ = -1;
  std::size_t samples_ = 0;
  std::vector<std::size_t> field_start_, field_end_;
};

// Groups parsed samples into one set per azimuth value, in order of first
// appearance (rows of one azimuth need not be contiguous). Without an azimuth
// column everything is one set at azimuth 0.
struct SampleSets {
  std::vector<double> azimuth_deg;
  std::vector<std::vector<double>> xy;        // interleaved
  std::vector<std::vector<std::uint64_t>> line;  // source line of each sample
};
SampleSets group_by_azimuth(const std::vector<ParsedSample>& samples);

}  // namespace magcal
