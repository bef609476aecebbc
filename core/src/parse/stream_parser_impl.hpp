// StreamParser's state and the stages of a line, shared by the parse/
// files that implement them. Not installed.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "magcal/stream_parser.hpp"

namespace magcal {

struct StreamParser::Impl {
  explicit Impl(ParserOptions options);

  Error feed(const char* data, std::size_t n, std::vector<ParsedSample>& out);
  Error finish(std::vector<ParsedSample>& out);
  void reset();
  LineCounts counts() const {
    LineCounts c = counts_;
    c.format = format();
    return c;
  }
  std::uint64_t lines() const { return counts_.lines; }
  std::uint64_t rejected_count() const { return counts_.rejected; }
  std::size_t samples() const { return static_cast<std::size_t>(counts_.samples); }
  const std::vector<RejectedLine>& rejected() const { return rejected_; }
  const RejectedLine* missing_column() const { return missing_column_.line ? &missing_column_ : nullptr; }
  const std::vector<std::string>& header() const { return layout_.names; }
  char delimiter() const { return layout_.delim; }
  std::size_t fields() const { return layout_.fields; }
  int x_column() const { return layout_.x; }
  int y_column() const { return layout_.y; }
  int azimuth_column() const { return layout_.az; }
  int time_column() const { return layout_.t; }
  int reference_column() const { return layout_.ref; }
  bool has_azimuth() const { return layout_.az >= 0; }
  bool has_time() const { return layout_.t >= 0; }
  bool checksummed() const { return checksum_seen_; }
  LineFormat format() const { return layout_.known ? layout_.format : opt_.format; }
  const std::vector<std::string>& labels() const { return labels_; }
  bool labelled_azimuth() const { return az_kind_ == AzKind::labels; }
  std::uint64_t unselected() const { return counts_.unselected; }
  std::uint64_t device_lines() const { return device_lines_; }
  const ParserOptions& options() const { return opt_; }

  // Where the values are: fixed by the header, or by the first data line.
  struct Layout {
    bool known = false;
    char delim = 0;
    std::size_t fields = 0;
    int x = -1, y = -1, az = -1, t = -1, ref = -1;
    std::vector<std::string> names;  // header names (or raw/keyvalue field names); empty without a header
    std::uint64_t line = 0;          // the line that fixed it
    LineFormat format = LineFormat::csv;
  };
  enum class AzKind { unknown, numbers, labels };
  enum class TimeKind { unknown, numbers, stamps };
  struct Line {
    const char* s;
    std::size_t n;
  };

  enum class Learnt { rejected, header, data, skipped };

  // One line's stages (stream_parser.cpp).
  void end_line(const char* s, std::size_t n, std::vector<ParsedSample>& out, Error& err);
  void end_buffered_line(std::vector<ParsedSample>& out, Error& err);
  void handle_line(Line ln, std::vector<ParsedSample>& out, Error& err);
  bool learn_from(Line& ln);
  bool split_fields(Line& ln);
  // Bytes and fields (stream_parser_text.cpp).
  bool check_bytes(const Line& ln);
  void split(const Line& ln, char delim);
  // The common line in one pass (stream_parser_plain.cpp).
  bool plain_lines_possible() const;
  const char* read_plain_lines(const char* p, const char* end, std::vector<ParsedSample>& out);
  void learn_plain_layout();
  bool fields_match_layout(const Line& ln);
  // Checksums (stream_parser_checksum.cpp).
  bool strip_checksum(Line& ln, bool header_possible);
  // The layout from the first lines (stream_parser_layout.cpp).
  Learnt learn_layout(const Line& ln);
  Learnt learn_named(Line& ln, LineFormat f);
  bool is_data_line(const Line& ln) const;
  bool read_header(const Line& ln, Layout& l);
  bool unconfirmed_header_was_stray(const Line& ln);
  // Which field is x, y, azimuth, time (stream_parser_columns.cpp).
  bool resolve_header(Layout& l);
  bool resolve_positional(Layout& l);
  bool columns_fit(const Layout& l, const Line& ln, const char* line_is, const char* unit);
  // Raw and key-value lines (line_format.cpp).
  bool split_format(Line& ln);
  bool split_named(Line& ln, LineFormat f, std::vector<std::string>* keys);
  // One sample's values (stream_parser_sample.cpp).
  void read_sample(const Line& ln, std::vector<ParsedSample>& out, Error& err);
  bool read_number(const Line& ln, int col, const char* what, double limit, double* v);
  void reject_number(const char* f, std::size_t len, int col, const char* what, double limit, bool parsed);
  std::string column_name(int col) const;
  bool read_time(const Line& ln, ParsedSample& smp);
  bool time_asked() const { return opt_.time.set() || opt_.selects_time(); }
  bool read_azimuth(const Line& ln, ParsedSample& smp, Error& err);
  bool read_label(const char* f, std::size_t len, ParsedSample& smp, Error& err);
  bool selected(const ParsedSample& smp, Error& err);
  // What became of each line (stream_parser_accounting.cpp).
  bool skip_blank_or_comment(const Line& ln);
  bool skip_outside_rows();
  bool outside_rows() const;
  void count_unselected();
  void count_device_line();
  void keep(const ParsedSample& smp, std::vector<ParsedSample>& out, Error& err);
  void reject(Status why, std::string message);
  void reject_at(std::uint64_t line, Status why, std::string message);
  void reject_missing_column(std::string message);

  ParserOptions opt_;
  Error option_error_;
  Error column_error_;  // the columns of header-less data cannot be told (resolve_positional)
  std::string buf_;
  bool overflow_ = false;
  LineCounts counts_;
  std::vector<RejectedLine> rejected_;
  RejectedLine missing_column_;  // line 0: none (reject_missing_column)
  Layout layout_;
  bool header_unconfirmed_ = false;  // an auto-detected header not yet followed by a data line
  std::string header_excerpt_;
  bool checksum_seen_ = false;
  std::vector<std::size_t> field_start_, field_end_;
  // read_plain_lines' byte classes and field roles, for the layout of
  // plain_layout_line_ with plain_class_delim_ (learn_plain_layout).
  std::uint8_t plain_class_[256] = {};
  char plain_class_delim_ = 0;
  std::uint64_t plain_layout_line_ = 0;
  std::vector<std::int8_t> plain_role_;
  AzKind az_kind_ = AzKind::unknown;
  std::uint64_t az_kind_line_ = 0;
  TimeKind time_kind_ = TimeKind::unknown;
  std::uint64_t time_kind_line_ = 0;
  std::int64_t time_origin_ = 0;     // the first time stamp: whole seconds since 1970,
  double time_origin_fraction_ = 0;  // and its fraction of a second
  std::vector<std::string> labels_;
  std::map<std::string, std::int32_t> label_index_;
  std::uint64_t device_lines_ = 0;
};

}  // namespace magcal
