// Incremental parser for text sample streams (serial ports, CSV files).
// Feed byte chunks split anywhere; complete lines come out as samples.
//
// Accepts comma, tab, semicolon or whitespace separated columns, an optional
// header with column names, '#' comments, blank lines, CRLF or LF, a UTF-8
// BOM, and an optional NMEA-style checksum "*hh" at the end of each line.
// Besides such columns (LineFormat::csv) it reads the lines sensor firmware
// prints: MotionCal / SensorLab "Raw:ax,ay,az,gx,gy,gz,mx,my,mz" (raw) and
// key-value pairs "mx: 12 my: -40", "X=1,Y=2" (keyvalue); with
// LineFormat::automatic the first data line decides, and format() says
// which. The azimuth column may hold numbers (degrees) or text labels
// ("north", "yaw1"): labels group the sets, their angle is unknown.
//
// Every line is accounted for: it is a sample, a blank, comment or device
// line, outside the row or time selection, a header, or rejected with its
// line number and a reason (LineCounts adds up to lines()). A line that does not have the shape of the data around it
// (more fields than the header or the first data line: two lines run
// together by a lost newline; fewer: a truncated line; control bytes; a
// field that is not a plain decimal number) is rejected, never trimmed to
// fit. Numbers are read locale-independently and exactly (correctly
// rounded). Memory is bounded by max_line_length and the caps below,
// whatever the input. Safe on untrusted input.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "magcal/limits.hpp"
#include "magcal/line_counts.hpp"
#include "magcal/status.hpp"

namespace magcal {

// A column chosen by header name (when `name` is not empty) or by 0-based index.
struct ColumnRef {
  std::string name;
  int index = -1;  // -1: not set
  bool set() const { return !name.empty() || index >= 0; }
};

// Whether lines carry an NMEA-style checksum: "*" and two hex digits at the
// end, the XOR of every byte before the '*' (after a leading '$', if any).
enum class Checksum : int {
  automatic = 0,  // checked where present; once a data line has one, every data line must
  required = 1,   // every data line must carry a correct one
  ignored = 2,    // no checksums: a '*' is an ordinary byte (and no number)
};

const char* checksum_name(Checksum c) noexcept;  // "auto", "required", "ignored"
bool parse_checksum(const char* name, Checksum* out) noexcept;


struct ParserOptions {
  // Defaults when unset: with a header, columns named x/y (or mag_x/mag_y,
  // mx/my, ...) and azimuth_deg/azimuth; without one, 2 columns = x,y and
  // 3 = azimuth,x,y; 4 or more columns without a header must be chosen.
  ColumnRef x, y, azimuth, time;
  // One more number carried through per sample (a reference angle for
  // magcal verify); no default name: read only when chosen.
  ColumnRef reference;
  char delimiter = 0;  // 0: detect from the first line (tab, ';', ',', then spaces)
  Checksum checksum = Checksum::automatic;
  std::size_t max_line_length = limits::default_line_length;  // bytes
  std::size_t max_samples = limits::default_max_samples;      // samples kept before limit_exceeded; > 0
  std::size_t max_rejects_kept = limits::default_max_rejects_kept;  // rejected lines kept in detail
  LineFormat format = LineFormat::automatic;
  // Selection. Rows: 1-based input line numbers, inclusive; 0 = open end.
  // Once the layout is known, a line outside the rows is counted as
  // unselected without being read (a header before `first_line` is still
  // read). Time: samples whose time column lies outside [time_min, time_max]
  // (the time column's units; seconds since the first for ISO 8601 stamps)
  // are counted as unselected; a finite bound needs a time column.
  std::uint64_t first_line = 0, last_line = 0;
  double time_min = -limits::max_time_value, time_max = limits::max_time_value;
  bool selects_time() const { return time_min > -limits::max_time_value || time_max < limits::max_time_value; }
};

// True when `d` can separate numbers: not a line break, not a byte that can
// occur inside a number or a field ('.', '-', '+', digits, letters), not '#'
// (comments), '"' (quotes) or '*' (checksums). 0 (detect) is valid.
bool valid_delimiter(char d) noexcept;
// Checks every option; invalid_argument names the option and its range.
Error validate(const ParserOptions& o);

struct ParsedSample {
  double x = 0, y = 0;
  double azimuth_deg = 0;  // NaN when there is no azimuth column
  double t = 0;            // NaN when there is no time column (or, not asked for, no time in it)
  double reference = 0;    // NaN when no reference column is chosen
  std::uint64_t line = 0;  // 1-based line number
  // When the azimuth column holds text: the label's index in
  // StreamParser::labels() (azimuth_deg is then NaN); -1 otherwise.
  std::int32_t label = -1;
};

struct RejectedLine {
  std::uint64_t line = 0;
  Status reason = Status::parse_error;
  std::string message;  // what was wrong, with a short printable excerpt
};

class StreamParser {
 public:
  explicit StreamParser(ParserOptions options = {});

  // Parses `n` bytes; appends samples to `out`. Returns an error only for
  // option errors (invalid_argument, also for header-less data lines whose x
  // and y columns cannot be told and were not chosen: the first such line is
  // rejected and the error names the columns to choose) or limit_exceeded;
  // bad lines are rejected, not fatal.
  // Not thread safe (one parser per stream).
  Error feed(const char* data, std::size_t n, std::vector<ParsedSample>& out);
  // Flushes a last line without a newline.
  Error finish(std::vector<ParsedSample>& out);

  // The counts so far and the line format in use (format(), below).
  LineCounts counts() const;
  std::uint64_t lines() const;
  std::uint64_t rejected_count() const;
  std::size_t samples() const;
  const std::vector<RejectedLine>& rejected() const;
  // The first line rejected because a column the options chose (by name or
  // by index) is not in the input; null when there is none. When no sample
  // was read, this is the error to report: the options do not fit the input.
  const RejectedLine* missing_column() const;
  // What the parser detected: the header's names (empty without one), the
  // delimiter (0 until the first data or header line), the fields per line,
  // the columns used (-1: none) and whether lines carry checksums.
  const std::vector<std::string>& header() const;
  char delimiter() const;
  std::size_t fields() const;
  int x_column() const;
  int y_column() const;
  int azimuth_column() const;
  int time_column() const;
  int reference_column() const;
  bool has_azimuth() const;
  bool has_time() const;
  bool checksummed() const;
  // The line format in use: the option, or what `automatic` detected
  // (automatic until the first data line).
  LineFormat format() const;
  // The distinct azimuth labels in order of first appearance (empty when the
  // azimuth column holds numbers); at most limits::max_sets.
  const std::vector<std::string>& labels() const;
  bool labelled_azimuth() const;
  // counts().unselected: lines outside the row/time selection; of
  // counts().skipped: device lines without a sample ("Uni:" and the like in
  // the raw format).
  std::uint64_t unselected() const;
  std::uint64_t device_lines() const;
  const ParserOptions& options() const;
  void reset();

  // A copy is an independent parser in the same state; a moved-from parser
  // may only be assigned to or destroyed.
  ~StreamParser();
  StreamParser(const StreamParser& other);
  StreamParser& operator=(const StreamParser& other);
  StreamParser(StreamParser&&) noexcept;
  StreamParser& operator=(StreamParser&&) noexcept;

 private:
  // The parser's state and its line stages (core/src/parse/stream_parser_impl.hpp):
  // kept out of this header so that changing the parser rebuilds only the parser.
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Groups samples into one set per azimuth value (or label) as they arrive,
// in order of first appearance (rows of one azimuth need not be
// contiguous); without an azimuth column everything is one set at azimuth
// 0. A labelled set's azimuth is NaN (unknown) and its label is kept. More
// than `max_sets` distinct azimuths is limit_exceeded, raised as soon as it
// happens, so a column that is not an azimuth costs neither time nor memory.
struct SampleSets {
  std::vector<double> azimuth_deg;               // NaN: unknown (a labelled set, or a turn)
  std::vector<std::vector<double>> xy;           // interleaved
  std::vector<std::vector<std::uint64_t>> line;  // source line of each sample (when kept)
  std::vector<std::string> label;                // per set: the label, "turn N", or empty
  std::vector<std::uint64_t> first_line, last_line;  // per set: its first and last source line
};

class SetGrouper {
 public:
  explicit SetGrouper(std::size_t max_sets = limits::max_sets, bool keep_lines = true);
  // `labels`: the parser's labels() (read for samples with a label; it must
  // hold every label index they carry), or null to name them by index.
  Error add(const ParsedSample* samples, std::size_t n, const std::vector<std::string>* labels = nullptr);
  // Names the labelled sets from the parser's labels() once they are known
  // (for callers that group batches before the parser's end).
  void name_labels(const std::vector<std::string>& labels);
  const SampleSets& sets() const { return sets_; }
  SampleSets take() { return std::move(sets_); }

 private:
  std::size_t max_sets_;
  bool keep_lines_;
  SampleSets sets_;
  std::map<double, std::size_t> index_;
  std::map<std::int32_t, std::size_t> label_sets_;
  std::vector<std::int32_t> label_of_set_;  // per set: its label index, -1 for a numeric azimuth
  std::size_t last_ = 0;
  double last_az_;
  std::int32_t last_label_ = -2;
};

Result<SampleSets> group_by_azimuth(const std::vector<ParsedSample>& samples,
                                    std::size_t max_sets = limits::max_sets,
                                    const std::vector<std::string>* labels = nullptr);

// Splits samples, in input order, into complete roll turns, each its own
// set (azimuth unknown, label "turn N"): for logs without azimuth labels,
// one or more turns at each of several headings. The boundaries go where
// the turn's centre moves (turn_splitter.cpp): in the frame of one ellipse
// fitted to all samples, the partition into runs of one turn of the
// unwrapped phase, and samples left out, whose circles leave the least
// residual. Every turn's own ellipse is then checked (residual, shape and
// centre against the turn before and the plane's median:
// limits::turn_residual_tolerance, turn_shape_tolerance,
// turn_centre_step_tolerance, turn_centre_tolerance): a log holding several
// rotation planes fails with not_ellipse naming the rows where the fit
// breaks down, and a row range to select only when that range splits
// cleanly on its own. Fails with too_few_samples / insufficient_coverage
// when there is no complete turn. Thread safe; safe on untrusted samples.
Result<SampleSets> split_turns(const std::vector<ParsedSample>& samples, std::size_t max_sets = limits::max_sets);

}  // namespace magcal
