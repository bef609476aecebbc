// The incremental text parser handle. Samples queue inside the handle so a
// caller can feed and drain at its own pace without a callback across the ABI.
#include <cctype>
#include <cmath>
#include <limits>
#include <cstring>
#include <memory>

#include "boundary.hpp"

using namespace magcal_capi;

namespace {

magcal::ColumnRef column(const char* name, int index) {
  magcal::ColumnRef c;
  if (name != nullptr && name[0] != '\0') c.name = name;
  else if (index >= 0) c.index = index;
  return c;
}

// Drops the taken prefix once it dominates, keeping take() amortised O(1)
// without letting a long stream grow the queue forever.
void compact(magcal_parser* p) {
  if (p->head == p->queue.size()) {
    p->queue.clear();
    p->head = 0;
  } else if (p->head > 4096 && p->head * 2 > p->queue.size()) {
    p->queue.erase(p->queue.begin(), p->queue.begin() + static_cast<std::ptrdiff_t>(p->head));
    p->head = 0;
  }
}

}  // namespace

extern "C" {

magcal_parser_options magcal_parser_default_options(void) {
  const magcal::ParserOptions d;
  magcal_parser_options o;
  std::memset(&o, 0, sizeof o);
  o.x_index = o.y_index = o.azimuth_index = o.time_index = -1;
  o.delimiter = d.delimiter;
  o.max_line_length = d.max_line_length;
  o.max_samples = d.max_samples;
  o.max_rejects_kept = d.max_rejects_kept;
  return o;
}

magcal_status magcal_parser_create(const magcal_parser_options* options, magcal_parser** out) {
  static const char* fn = "magcal_parser_create";
  return guard(fn, [&]() -> magcal_status {
    MAGCAL_REQUIRE(fn, out != nullptr, "out is NULL");
    *out = nullptr;
    const magcal_parser_options o = options ? *options : magcal_parser_default_options();
    magcal::ParserOptions po;
    po.x = column(o.x_name, o.x_index);
    po.y = column(o.y_name, o.y_index);
    po.azimuth = column(o.azimuth_name, o.azimuth_index);
    po.time = column(o.time_name, o.time_index);
    po.delimiter = o.delimiter;
    po.max_line_length = o.max_line_length;
    po.max_samples = o.max_samples;
    po.max_rejects_kept = o.max_rejects_kept;
    const magcal::Error e = magcal::validate(po);
    if (e.status != magcal::Status::ok) return fail(fn, e);
    *out = new magcal_parser(std::move(po));
    return MAGCAL_OK;
  });
}

void magcal_parser_free(magcal_parser* p) { delete p; }

magcal_status magcal_parser_feed(magcal_parser* p, const char* bytes, size_t n) {
  static const char* fn = "magcal_parser_feed";
  return guard(fn, [&]() -> magcal_status {
    MAGCAL_REQUIRE(fn, p != nullptr, "parser is NULL");
    if (n == 0) return MAGCAL_OK;  // a zero-length read is normal in a stream loop
    MAGCAL_REQUIRE(fn, bytes != nullptr, "bytes is NULL");
    compact(p);
    p->fed = true;
    magcal::Error e = p->parser.feed(bytes, n, p->queue);
    if (e.status != magcal::Status::ok) return fail(fn, e);
    return MAGCAL_OK;
  });
}

magcal_status magcal_parser_finish(magcal_parser* p) {
  static const char* fn = "magcal_parser_finish";
  return guard(fn, [&]() -> magcal_status {
    MAGCAL_REQUIRE(fn, p != nullptr, "parser is NULL");
    magcal::Error e = p->parser.finish(p->queue);
    if (e.status != magcal::Status::ok) return fail(fn, e);
    return MAGCAL_OK;
  });
}

magcal_status magcal_parser_take_samples(magcal_parser* p, magcal_sample* out, size_t cap, size_t* n_out) {
  return magcal_parser_take_labelled(p, out, nullptr, cap, n_out);
}

magcal_status magcal_parser_take_labelled(magcal_parser* p, magcal_sample* out, int32_t* label_out, size_t cap,
                                          size_t* n_out) {
  static const char* fn = "magcal_parser_take_samples";
  return guard(fn, [&]() -> magcal_status {
    MAGCAL_REQUIRE(fn, p != nullptr, "parser is NULL");
    MAGCAL_REQUIRE(fn, n_out != nullptr, "n_out is NULL");
    MAGCAL_REQUIRE(fn, out != nullptr, "out is NULL");
    MAGCAL_REQUIRE(fn, cap != 0, "cap is 0");
    const std::size_t avail = p->queue.size() - p->head;
    const std::size_t n = avail < cap ? avail : cap;
    for (std::size_t i = 0; i < n; ++i) {
      const magcal::ParsedSample& s = p->queue[p->head + i];
      out[i] = magcal_sample{s.x, s.y, s.azimuth_deg, s.t, s.line};
      if (label_out) label_out[i] = s.label;
    }
    p->head += n;
    compact(p);
    *n_out = n;
    return MAGCAL_OK;
  });
}

size_t magcal_parser_pending(const magcal_parser* p) { return p ? p->queue.size() - p->head : 0; }
uint64_t magcal_parser_lines(const magcal_parser* p) { return p ? p->parser.lines() : 0; }
uint64_t magcal_parser_rejected_count(const magcal_parser* p) { return p ? p->parser.rejected_count() : 0; }
size_t magcal_parser_rejected_kept(const magcal_parser* p) { return p ? p->parser.rejected().size() : 0; }
int magcal_parser_has_azimuth(const magcal_parser* p) { return p && p->parser.has_azimuth() ? 1 : 0; }

magcal_status magcal_parser_rejected(const magcal_parser* p, size_t index, uint64_t* line, magcal_status* reason,
                                     const char** message) {
  static const char* fn = "magcal_parser_rejected";
  return guard(fn, [&]() -> magcal_status {
    MAGCAL_REQUIRE(fn, p != nullptr, "parser is NULL");
    const auto& rej = p->parser.rejected();
    MAGCAL_REQUIRE(fn, index < rej.size(),
                   "index " + std::to_string(index) + " >= rejected lines kept " + std::to_string(rej.size()));
    if (line) *line = rej[index].line;
    if (reason) *reason = to_c(rej[index].reason);
    if (message) *message = rej[index].message.c_str();
    return MAGCAL_OK;
  });
}

magcal_status magcal_parser_reset(magcal_parser* p) {
  static const char* fn = "magcal_parser_reset";
  return guard(fn, [&]() -> magcal_status {
    MAGCAL_REQUIRE(fn, p != nullptr, "parser is NULL");
    p->parser.reset();
    p->queue.clear();
    p->queue.shrink_to_fit();
    p->head = 0;
    p->fed = false;
    return MAGCAL_OK;
  });
}

int64_t magcal_parser_info(const magcal_parser* p, int id) {
  static const char* fn = "magcal_parser_info";
  if (p == nullptr) return fail(fn, MAGCAL_INVALID_ARGUMENT, "parser is NULL"), -1;
  const magcal::StreamParser& q = p->parser;
  const magcal::LineCounts& c = q.counts();
  switch (id) {
    case MAGCAL_PARSER_LINES: return static_cast<int64_t>(c.lines);
    case MAGCAL_PARSER_SAMPLES: return static_cast<int64_t>(c.samples);
    case MAGCAL_PARSER_SKIPPED: return static_cast<int64_t>(c.skipped);
    case MAGCAL_PARSER_HEADER: return static_cast<int64_t>(c.header);
    case MAGCAL_PARSER_REJECTED: return static_cast<int64_t>(c.rejected);
    case MAGCAL_PARSER_DELIMITER: return static_cast<unsigned char>(q.delimiter());
    case MAGCAL_PARSER_FIELDS: return static_cast<int64_t>(q.fields());
    case MAGCAL_PARSER_X_COLUMN: return q.x_column();
    case MAGCAL_PARSER_Y_COLUMN: return q.y_column();
    case MAGCAL_PARSER_AZIMUTH_COLUMN: return q.azimuth_column();
    case MAGCAL_PARSER_TIME_COLUMN: return q.time_column();
    case MAGCAL_PARSER_CHECKSUMMED: return q.checksummed() ? 1 : 0;
    case MAGCAL_PARSER_FORMAT_IN_USE: return static_cast<int64_t>(q.format());
    case MAGCAL_PARSER_LABELS: return static_cast<int64_t>(q.labels().size());
    case MAGCAL_PARSER_UNSELECTED: return static_cast<int64_t>(q.unselected());
    case MAGCAL_PARSER_DEVICE_LINES: return static_cast<int64_t>(q.device_lines());
  }
  return fail(fn, MAGCAL_INVALID_ARGUMENT, "unknown parser info id " + std::to_string(id)), -1;
}

magcal_status magcal_parser_param_bounds(int param, int* lowest, int* highest) {
  static const char* fn = "magcal_parser_param_bounds";
  // The bounds are the core's enums and line numbers (an int holds a row number).
  int lo = 0, hi = 0;
  switch (param) {
    case MAGCAL_PARSER_CHECKSUM: lo = MAGCAL_CHECKSUM_AUTO, hi = MAGCAL_CHECKSUM_IGNORED; break;
    case MAGCAL_PARSER_FORMAT: lo = static_cast<int>(magcal::LineFormat::automatic), hi = static_cast<int>(magcal::LineFormat::keyvalue); break;
    case MAGCAL_PARSER_FIRST_LINE:
    case MAGCAL_PARSER_LAST_LINE: lo = 0, hi = std::numeric_limits<int>::max(); break;
    default: return fail(fn, MAGCAL_INVALID_ARGUMENT, "unknown parser parameter " + std::to_string(param));
  }
  if (lowest) *lowest = lo;
  if (highest) *highest = hi;
  clear_last_error();
  return MAGCAL_OK;
}

magcal_status magcal_parser_set(magcal_parser* p, int param, int value) {
  static const char* fn = "magcal_parser_set";
  return guard(fn, [&]() -> magcal_status {
    MAGCAL_REQUIRE(fn, p != nullptr, "parser is NULL");
    int lo = 0, hi = 0;
    const magcal_status b = magcal_parser_param_bounds(param, &lo, &hi);
    if (b != MAGCAL_OK) return b;
    MAGCAL_REQUIRE(fn, value >= lo && value <= hi,
                   "value " + std::to_string(value) + " of parameter " + std::to_string(param) + " is outside [" +
                       std::to_string(lo) + ", " + std::to_string(hi) + "]");
    MAGCAL_REQUIRE(fn, !p->fed, "parameters are set before the first magcal_parser_feed");
    magcal::ParserOptions o = p->parser.options();
    switch (param) {
      case MAGCAL_PARSER_CHECKSUM: o.checksum = static_cast<magcal::Checksum>(value); break;
      case MAGCAL_PARSER_FORMAT: o.format = static_cast<magcal::LineFormat>(value); break;
      case MAGCAL_PARSER_FIRST_LINE: o.first_line = static_cast<std::uint64_t>(value); break;
      case MAGCAL_PARSER_LAST_LINE: o.last_line = static_cast<std::uint64_t>(value); break;
    }
    const magcal::Error e = magcal::validate(o);
    if (e.status != magcal::Status::ok) return fail(fn, e);
    p->parser = magcal::StreamParser(std::move(o));
    return MAGCAL_OK;
  });
}

magcal_status magcal_parser_select_time(magcal_parser* p, double t_min, double t_max) {
  static const char* fn = "magcal_parser_select_time";
  return guard(fn, [&]() -> magcal_status {
    MAGCAL_REQUIRE(fn, p != nullptr, "parser is NULL");
    MAGCAL_REQUIRE(fn, !p->fed, "the time selection is set before the first magcal_parser_feed");
    magcal::ParserOptions o = p->parser.options();
    // An infinite bound is the open end the core spells as its largest time.
    o.time_min = std::isinf(t_min) && t_min < 0 ? -magcal::limits::max_time_value : t_min;
    o.time_max = std::isinf(t_max) && t_max > 0 ? magcal::limits::max_time_value : t_max;
    const magcal::Error e = magcal::validate(o);
    if (e.status != magcal::Status::ok) return fail(fn, e);
    p->parser = magcal::StreamParser(std::move(o));
    return MAGCAL_OK;
  });
}

const char* magcal_parser_label(const magcal_parser* p, size_t index) {
  if (p == nullptr || index >= p->parser.labels().size()) return nullptr;
  return p->parser.labels()[index].c_str();
}

}  // extern "C"
