// One sample from a data line whose fields are split: x, y and the time as
// finite decimal numbers within their limits, the azimuth as a number or a
// label (the column's first value decides), then the row and time selection.
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

#include "parse/decimal.hpp"
#include "parse/time_stamp.hpp"
#include "parse/stream_parser_impl.hpp"
#include "parse/stream_parser_text.hpp"

namespace magcal {

void StreamParser::Impl::read_sample(const Line& ln, std::vector<ParsedSample>& out, Error& err) {
  header_unconfirmed_ = false;  // a line with the header's fields confirms it
  ParsedSample smp;
  smp.line = counts_.lines;
  smp.azimuth_deg = NAN;
  smp.t = NAN;
  smp.reference = NAN;
  using detail::kValueLimit;
  if (!read_number(ln, layout_.x, "x", kValueLimit[detail::kValueX], &smp.x) ||
      !read_number(ln, layout_.y, "y", kValueLimit[detail::kValueY], &smp.y) ||
      !read_time(ln, smp) || !read_azimuth(ln, smp, err) ||
      !read_number(ln, layout_.ref, "reference", kValueLimit[detail::kValueReference], &smp.reference))
    return;
  if (selected(smp, err)) keep(smp, out, err);
}

// The number in column `col` (none: nothing to read), or the line rejected
// naming the column and why.
bool StreamParser::Impl::read_number(const Line& ln, int col, const char* what, double limit, double* v) {
  if (col < 0) return true;
  const char* f = ln.s + field_start_[col];
  const std::size_t len = field_end_[col] - field_start_[col];
  const bool parsed = detail::parse_decimal(f, len, v);
  if (parsed && std::abs(*v) <= limit) return true;
  reject_number(f, len, col, what, limit, parsed);
  return false;
}

// Out of the per-sample path: the messages are built only for a bad value.
void StreamParser::Impl::reject_number(const char* f, std::size_t len, int col, const char* what, double limit, bool parsed) {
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
std::string StreamParser::Impl::column_name(int col) const {
  const bool named = static_cast<std::size_t>(col) < layout_.names.size();
  return "column " + std::to_string(col) + (named ? " '" + layout_.names[col] + "'" : "");
}

// The time column holds numbers, or ISO 8601 time stamps read as seconds
// since the first stamp; its first time decides which. It is checked only
// when asked for (chosen by name or index, or a time selection): a column
// that merely has a default time name ("time" in an R export) is read when
// it holds times and otherwise ignored, so it never rejects a line: a first
// value that is no time drops the column (time_column() -1), a later one
// leaves that sample's time NaN.
bool StreamParser::Impl::read_time(const Line& ln, ParsedSample& smp) {
  if (layout_.t < 0) return true;
  const char* f = ln.s + field_start_[layout_.t];
  const std::size_t len = field_end_[layout_.t] - field_start_[layout_.t];
  const double limit = detail::kValueLimit[detail::kValueTime];
  double v;
  if (time_kind_ != TimeKind::stamps && detail::parse_decimal(f, len, &v) && std::abs(v) <= limit) {
    if (time_kind_ == TimeKind::unknown) time_kind_ = TimeKind::numbers, time_kind_line_ = counts_.lines;
    smp.t = v;
    return true;
  }
  std::int64_t whole;
  if (time_kind_ != TimeKind::numbers && detail::parse_time_stamp(f, len, &whole, &v)) {
    if (time_kind_ == TimeKind::unknown)
      time_kind_ = TimeKind::stamps, time_kind_line_ = counts_.lines, time_origin_ = whole, time_origin_fraction_ = v;
    smp.t = static_cast<double>(whole - time_origin_) + (v - time_origin_fraction_);
    return true;
  }
  if (!time_asked()) {
    if (time_kind_ == TimeKind::unknown) layout_.t = -1;
    return true;
  }
  const std::string since = time_kind_ == TimeKind::unknown ? ""
                            : std::string(" (the time column holds ") +
                                  (time_kind_ == TimeKind::numbers ? "numbers" : "ISO 8601 time stamps") + " since line " +
                                  std::to_string(time_kind_line_) + ")";
  reject(Status::parse_error, column_name(layout_.t) + " (time): '" + detail::excerpt(f, len) +
                                  "' is neither a finite decimal number nor an ISO 8601 time stamp" + since);
  return false;
}

// The azimuth column holds numbers once its first value is one, labels
// once its first value is a label.
bool StreamParser::Impl::read_azimuth(const Line& ln, ParsedSample& smp, Error& err) {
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
bool StreamParser::Impl::read_label(const char* f, std::size_t len, ParsedSample& smp, Error& err) {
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
// counted as unselected. A time range without a time column is an error of
// the options, raised at the first sample.
bool StreamParser::Impl::selected(const ParsedSample& smp, Error& err) {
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
