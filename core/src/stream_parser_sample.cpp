// One sample from a data line whose fields are split: x, y and the time as
// finite decimal numbers within their limits, the azimuth as a number or a
// label (the column's first value decides), then the row and time selection.
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

#include "decimal.hpp"
#include "magcal/stream_parser.hpp"
#include "stream_parser_text.hpp"

namespace magcal {

void StreamParser::read_sample(const Line& ln, std::vector<ParsedSample>& out, Error& err) {
  header_unconfirmed_ = false;  // a line with the header's fields confirms it
  ParsedSample smp;
  smp.line = counts_.lines;
  smp.azimuth_deg = NAN;
  smp.t = NAN;
  smp.reference = NAN;
  using detail::kValueLimit;
  if (!read_number(ln, layout_.x, "x", kValueLimit[detail::kValueX], &smp.x) ||
      !read_number(ln, layout_.y, "y", kValueLimit[detail::kValueY], &smp.y) ||
      !read_number(ln, layout_.t, "time", kValueLimit[detail::kValueTime], &smp.t) || !read_azimuth(ln, smp, err) ||
      !read_number(ln, layout_.ref, "reference", kValueLimit[detail::kValueReference], &smp.reference))
    return;
  if (selected(smp, err)) keep(smp, out, err);
}

// The number in column `col` (none: nothing to read), or the line rejected
// naming the column and why.
bool StreamParser::read_number(const Line& ln, int col, const char* what, double limit, double* v) {
  if (col < 0) return true;
  const char* f = ln.s + field_start_[col];
  const std::size_t len = field_end_[col] - field_start_[col];
  const bool parsed = detail::parse_decimal(f, len, v);
  if (parsed && std::abs(*v) <= limit) return true;
  reject_number(f, len, col, what, limit, parsed);
  return false;
}

// Out of the per-sample path: the messages are built only for a bad value.
void StreamParser::reject_number(const char* f, std::size_t len, int col, const char* what, double limit, bool parsed) {
  const std::string column = column_name(col) + " (" + what + "): ";
  if (!parsed) {
    const std::string since =
        col == layout_.az ? " (the azimuth column holds numbers since line " + std::to_string(az_kind_line_) + ")" : "";
    reject(Status::parse_error, column + "'" + detail::excerpt(f, len) + "' is not a finite decimal number" + since);
    return;
  }
  char b[64];
  std::snprintf(b, sizeof b, "%g", limit);
  reject(Status::parse_error, column + detail::excerpt(f, len) + " is beyond the limit +-" + b);
}

// "column 2 'y'" (the header's name when there is one).
std::string StreamParser::column_name(int col) const {
  const bool named = static_cast<std::size_t>(col) < layout_.names.size();
  return "column " + std::to_string(col) + (named ? " '" + layout_.names[col] + "'" : "");
}

// The azimuth column holds numbers once its first value is one, labels
// once its first value is a label.
bool StreamParser::read_azimuth(const Line& ln, ParsedSample& smp, Error& err) {
  if (layout_.az < 0) return true;
  const char* f = ln.s + field_start_[layout_.az];
  const std::size_t len = field_end_[layout_.az] - field_start_[layout_.az];
  if (az_kind_ == AzKind::labels || (az_kind_ == AzKind::unknown && !detail::parse_decimal(f, len, &smp.azimuth_deg)))
    return read_label(f, len, smp, err);
  if (!read_number(ln, layout_.az, "azimuth", detail::kValueLimit[detail::kValueAzimuth], &smp.azimuth_deg))
    return false;
  if (az_kind_ == AzKind::unknown) az_kind_ = AzKind::numbers, az_kind_line_ = counts_.lines;
  return true;
}

// A text azimuth: every value of a label column is a label (any text, "90"
// included); the distinct labels are capped by limits::max_sets.
bool StreamParser::read_label(const char* f, std::size_t len, ParsedSample& smp, Error& err) {
  if (az_kind_ == AzKind::unknown && !detail::label_like(f, len)) {
    reject(Status::parse_error, column_name(layout_.az) + " (azimuth): '" + detail::excerpt(f, len) +
                                    "' is neither a finite decimal number nor a label (a letter first, at most " +
                                    std::to_string(limits::max_label_length) + " bytes)");
    return false;
  }
  if (len == 0 || len > limits::max_label_length) {
    reject(Status::parse_error, column_name(layout_.az) + " (azimuth label): '" + detail::excerpt(f, len) + "' is " +
                                    (len == 0 ? "empty" : "longer than " + std::to_string(limits::max_label_length) + " bytes") +
                                    " (the column holds labels since line " + std::to_string(az_kind_line_) + ")");
    return false;
  }
  if (az_kind_ == AzKind::unknown) az_kind_ = AzKind::labels, az_kind_line_ = counts_.lines;
  std::string key(f, len);
  auto it = label_index_.find(key);
  if (it == label_index_.end()) {
    if (labels_.size() >= limits::max_sets) {
      reject(Status::limit_exceeded, "more distinct azimuth labels than the cap on sets");
      err = {Status::limit_exceeded, "line " + std::to_string(counts_.lines) + ": more than " +
                                         std::to_string(limits::max_sets) +
                                         " distinct azimuth labels (the cap on sets); is the azimuth column really an azimuth?"};
      return false;
    }
    it = label_index_.emplace(key, static_cast<std::int32_t>(labels_.size())).first;
    labels_.push_back(std::move(key));
  }
  smp.label = it->second;
  smp.azimuth_deg = NAN;
  return true;
}

// Whether the sample lies in the rows and the time range; one outside is
// counted as skipped. A time range without a time column is an error of
// the options, raised at the first sample.
bool StreamParser::selected(const ParsedSample& smp, Error& err) {
  if (opt_.selects_time() && layout_.t < 0) {
    err = {Status::invalid_argument, "line " + std::to_string(counts_.lines) +
                                         ": a time selection needs a time column (choose it by name or index)"};
    return false;
  }
  if (outside_rows() || (opt_.selects_time() && !(smp.t >= opt_.time_min && smp.t <= opt_.time_max))) {
    count_unselected();
    return false;
  }
  return true;
}

}  // namespace magcal
