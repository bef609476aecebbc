// StreamParser's public face: each call goes to its Impl (parse/stream_parser_impl.hpp).
#include "parse/stream_parser_impl.hpp"

#include <utility>

namespace magcal {

StreamParser::StreamParser(ParserOptions options) : impl_(std::make_unique<Impl>(std::move(options))) {}
StreamParser::~StreamParser() = default;
StreamParser::StreamParser(const StreamParser& other) : impl_(std::make_unique<Impl>(*other.impl_)) {}
StreamParser& StreamParser::operator=(const StreamParser& other) {
  if (this != &other) impl_ = std::make_unique<Impl>(*other.impl_);
  return *this;
}
StreamParser::StreamParser(StreamParser&&) noexcept = default;
StreamParser& StreamParser::operator=(StreamParser&&) noexcept = default;
Error StreamParser::feed(const char* data, std::size_t n, std::vector<ParsedSample>& out) { return impl_->feed(data, n, out); }
Error StreamParser::finish(std::vector<ParsedSample>& out) { return impl_->finish(out); }
void StreamParser::reset() { impl_->reset(); }
LineCounts StreamParser::counts() const { return impl_->counts(); }
std::uint64_t StreamParser::lines() const { return impl_->lines(); }
std::uint64_t StreamParser::rejected_count() const { return impl_->rejected_count(); }
std::size_t StreamParser::samples() const { return impl_->samples(); }
const std::vector<RejectedLine>& StreamParser::rejected() const { return impl_->rejected(); }
const RejectedLine* StreamParser::missing_column() const { return impl_->missing_column(); }
const std::vector<std::string>& StreamParser::header() const { return impl_->header(); }
char StreamParser::delimiter() const { return impl_->delimiter(); }
std::size_t StreamParser::fields() const { return impl_->fields(); }
int StreamParser::x_column() const { return impl_->x_column(); }
int StreamParser::y_column() const { return impl_->y_column(); }
int StreamParser::azimuth_column() const { return impl_->azimuth_column(); }
int StreamParser::time_column() const { return impl_->time_column(); }
int StreamParser::reference_column() const { return impl_->reference_column(); }
bool StreamParser::has_azimuth() const { return impl_->has_azimuth(); }
bool StreamParser::has_time() const { return impl_->has_time(); }
bool StreamParser::checksummed() const { return impl_->checksummed(); }
LineFormat StreamParser::format() const { return impl_->format(); }
const std::vector<std::string>& StreamParser::labels() const { return impl_->labels(); }
bool StreamParser::labelled_azimuth() const { return impl_->labelled_azimuth(); }
std::uint64_t StreamParser::unselected() const { return impl_->unselected(); }
std::uint64_t StreamParser::device_lines() const { return impl_->device_lines(); }
const ParserOptions& StreamParser::options() const { return impl_->options(); }

}  // namespace magcal
