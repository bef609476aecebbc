// Reading a sample file (or stdin) in chunks through magcal::StreamParser,
// so input size is bounded only by the parser's caps, never by a slurp.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "magcal/apply.hpp"
#include "magcal/stream_parser.hpp"

namespace cli {

struct InputStats {
  // Updated before each batch reaches the sink: the input's size when it is
  // a regular file (0 otherwise) and the bytes read so far, so that a sink
  // can size its buffers once instead of growing them.
  std::uint64_t input_bytes = 0;
  std::uint64_t bytes_read = 0;
  std::uint64_t lines = 0;
  std::uint64_t rejected = 0;
  std::size_t samples = 0;
  bool has_azimuth = false;
  int exit_code = 1;  // when read_samples fails: 2 for a usage error (columns or selection to choose)
  // "PATH:LINE: message" of the first line rejected for a column the options
  // chose that the input does not have (StreamParser::missing_column); empty
  // when none. With no sample read, it is why.
  std::string missing_column;
  magcal::LineCounts counts;  // what became of every line
  std::vector<std::string> labels;  // the azimuth labels (the parser's labels()), at the end
};

// Streams `path` ("-" = stdin) through a parser; `sink` receives each batch
// of parsed samples. Rejected lines go to stderr as "PATH:LINE: message".
// Returns false (after printing why) on an unreadable file or a parser limit.
bool read_samples(const char* cmd, const std::string& path, const magcal::ParserOptions& po,
                  const std::function<void(std::vector<magcal::ParsedSample>&)>& sink, InputStats* stats);

// What a caller can ask of read_samples beyond the samples.
struct ReadHooks {
  // Every chunk of the input's bytes, in order, as read (a hash of the input
  // in the same pass); may be empty.
  std::function<void(const char*, std::size_t)> on_bytes;
  // The command that prints rejected lines to stderr (report_line); nullptr:
  // they are only counted in the stats.
  const char* report_rejected_as = nullptr;
};

// The same, printing nothing but the rejected lines the hooks ask for: on
// failure *err says why ("PATH: cannot open: reason", "PATH:LINE: message
// (STATUS)"). Thread safe when report_rejected_as is nullptr.
bool read_samples(const std::string& path, const magcal::ParserOptions& po,
                  const std::function<void(std::vector<magcal::ParsedSample>&)>& sink, InputStats* stats,
                  const ReadHooks& hooks, std::string* err);

// Why no sample was read from `path`: the column the options chose that the
// input lacks ("PATH:1: no column named 'mag_x' (x); ...; no samples read
// (PARSE_ERROR)", *exit_code 2: the options do not fit the input, whether
// the column was named or given by index), else "PATH: no samples read"
// (*exit_code 1). One rule for calibrate, batch, apply and verify.
std::string no_samples_error(const std::string& path, const InputStats& stats, int* exit_code);

// True when both paths name the same existing file (device and inode).
bool same_file(const std::string& a, const std::string& b);

// Reads a whole small text file (a calibration document), at most max_bytes.
bool read_text_file(const char* cmd, const std::string& path, std::size_t max_bytes, std::string* out);

// Reads the calibration JSON at `path` (--calibration of apply and verify),
// or the calibration inside a session saved by magcal capture --calibrate;
// false after printing "cmd: path: why (STATUS)".
bool read_calibration(const char* cmd, const std::string& path, magcal::Calibration* out);

// Writes `text` to `path` whole; false with errno set.
bool write_text_file(const std::string& path, const std::string& text);

}  // namespace cli
