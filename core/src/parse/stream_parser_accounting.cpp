// What became of every line: each ends as a sample, a skipped line (blank,
// comment, a device line without a sample), a line outside the selection,
// the header, or rejected with its reason, so LineCounts adds up to lines().
// The samples are capped by max_samples; the rejected lines kept in detail
// by max_rejects_kept (all of them are counted).
#include <string>
#include <utility>

#include "parse/stream_parser_impl.hpp"

namespace magcal {

bool StreamParser::Impl::skip_blank_or_comment(const Line& ln) {
  if (ln.n != 0 && *ln.s != '#') return false;
  ++counts_.skipped;
  return true;
}

bool StreamParser::Impl::outside_rows() const {
  return counts_.lines < opt_.first_line || (opt_.last_line != 0 && counts_.lines > opt_.last_line);
}

// Once the layout is known, a line outside the rows is not read at all
// (before that, a header may lie before the first row).
bool StreamParser::Impl::skip_outside_rows() {
  if (!layout_.known || !outside_rows()) return false;
  count_unselected();
  return true;
}

void StreamParser::Impl::count_unselected() { ++counts_.unselected; }

void StreamParser::Impl::count_device_line() { ++counts_.skipped, ++device_lines_; }

void StreamParser::Impl::keep(const ParsedSample& smp, std::vector<ParsedSample>& out, Error& err) {
  if (counts_.samples >= opt_.max_samples) {
    reject(Status::limit_exceeded, "the parser's max_samples cap");
    err = {Status::limit_exceeded, "line " + std::to_string(counts_.lines) + ": more than " +
                                       std::to_string(opt_.max_samples) + " samples (the parser's max_samples cap)"};
    return;
  }
  ++counts_.samples;
  out.push_back(smp);
}

void StreamParser::Impl::reject_at(std::uint64_t line, Status why, std::string message) {
  ++counts_.rejected;
  if (rejected_.size() < opt_.max_rejects_kept) rejected_.push_back({line, why, std::move(message)});
}

void StreamParser::Impl::reject(Status why, std::string message) { reject_at(counts_.lines, why, std::move(message)); }

// Kept apart from the other rejections (which may be dropped past
// max_rejects_kept): a line may be rejected for a chosen column that a later
// header has (a banner before it), so this is an error only at the end, when
// nothing was read.
void StreamParser::Impl::reject_missing_column(std::string message) {
  if (!missing_column_.line) missing_column_ = {counts_.lines, Status::parse_error, message};
  reject(Status::parse_error, std::move(message));
}

}  // namespace magcal
