#include "line_format.hpp"

#include <cmath>
#include <cstring>
#include <map>

#include "decimal.hpp"

namespace magcal {

const char* line_format_name(LineFormat f) noexcept {
  switch (f) {
    case LineFormat::automatic: return "auto";
    case LineFormat::csv: return "csv";
    case LineFormat::raw: return "raw";
    case LineFormat::keyvalue: return "keyvalue";
  }
  return "unknown";
}

bool parse_line_format(const char* name, LineFormat* out) noexcept {
  if (!name || !out) return false;
  for (LineFormat f : {LineFormat::automatic, LineFormat::csv, LineFormat::raw, LineFormat::keyvalue})
    if (std::strcmp(name, line_format_name(f)) == 0) return *out = f, true;
  return false;
}

namespace detail {

const char* const kRawFieldNames[9] = {"ax", "ay", "az", "gx", "gy", "gz", "mx", "my", "mz"};

namespace {

bool is_alpha(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }
bool is_digit(char c) { return c >= '0' && c <= '9'; }
bool is_sep(char c) { return c == ',' || c == ';' || c == ' ' || c == '\t'; }
bool starts_number(char c) { return is_digit(c) || c == '-' || c == '+' || c == '.'; }

}  // namespace

// MotionCal's lines are a word, a colon and comma-separated numbers, with
// no second ':' or '=' (which would make them key-value pairs).
DeviceLine motioncal_line(const char* s, std::size_t n, std::size_t* body) {
  std::size_t i = 0;
  if (n == 0 || !is_alpha(s[0])) return DeviceLine::none;
  while (i < n && (is_alpha(s[i]) || is_digit(s[i]))) ++i;
  if (i >= n || s[i] != ':') return DeviceLine::none;
  const std::size_t word = i++;
  while (i < n && s[i] == ' ') ++i;
  if (i >= n || !starts_number(s[i])) return DeviceLine::none;
  if (std::memchr(s + i, ':', n - i) || std::memchr(s + i, '=', n - i)) return DeviceLine::none;
  if (word == 3 && std::memcmp(s, "Raw", 3) == 0) {
    if (body) *body = word + 1;
    return DeviceLine::raw_sample;
  }
  return DeviceLine::other;
}

bool split_key_values(const char* s, std::size_t n, std::vector<Span>& keys, std::vector<Span>& values) {
  keys.clear();
  values.clear();
  std::size_t i = 0;
  while (i < n && is_sep(s[i])) ++i;
  while (i < n) {
    const std::size_t k0 = i;
    if (!(is_alpha(s[i]) || s[i] == '_')) return false;
    while (i < n && (is_alpha(s[i]) || is_digit(s[i]) || s[i] == '_' || s[i] == '.')) ++i;
    const std::size_t k1 = i;
    while (i < n && s[i] == ' ') ++i;
    if (i >= n || (s[i] != ':' && s[i] != '=')) return false;
    ++i;
    while (i < n && (s[i] == ' ' || s[i] == '\t')) ++i;
    const std::size_t v0 = i;
    while (i < n && !is_sep(s[i])) ++i;
    if (i == v0) return false;
    keys.push_back({k0, k1});
    values.push_back({v0, i});
    while (i < n && is_sep(s[i])) ++i;
  }
  return !keys.empty();
}

LineFormat detect_line_format(const char* s, std::size_t n) {
  if (motioncal_line(s, n, nullptr) != DeviceLine::none) return LineFormat::raw;
  std::vector<Span> k, v;
  if (split_key_values(s, n, k, v) && k.size() >= 2) return LineFormat::keyvalue;
  return LineFormat::csv;
}

bool label_like(const char* s, std::size_t n) {
  if (n == 0 || n > limits::max_label_length) return false;
  const unsigned char c0 = static_cast<unsigned char>(s[0]);
  if (!(is_alpha(s[0]) || s[0] == '_' || c0 >= 0x80)) return false;
  // The spellings of a non-finite number are bad numbers, not labels.
  for (const char* w : {"nan", "inf", "infinity"}) {
    const std::size_t k = std::strlen(w);
    bool same = n == k;
    for (std::size_t i = 0; same && i < k; ++i) same = (s[i] | 0x20) == w[i];
    if (same) return false;
  }
  return true;
}

}  // namespace detail

namespace {

bool same_key(const std::string& a, const char* b, std::size_t n) {
  if (a.size() != n) return false;
  for (std::size_t i = 0; i < n; ++i) {
    char x = a[i], y = b[i];
    if (x >= 'A' && x <= 'Z') x = static_cast<char>(x - 'A' + 'a');
    if (y >= 'A' && y <= 'Z') y = static_cast<char>(y - 'A' + 'a');
    if (x != y) return false;
  }
  return true;
}

}  // namespace

// The value fields of a raw or key-value line into field_start_/field_end_
// (ln becomes the part the offsets refer to). With `keys`, the keys are
// collected (the first line); without, they must be the layout's. False when
// the line is rejected or is a device line without a sample (skipped).
bool StreamParser::split_named(Line& ln, LineFormat f, std::vector<std::string>* keys) {
  using detail::excerpt;
  if (f == LineFormat::raw) {
    std::size_t body = 0;
    const detail::DeviceLine k = detail::motioncal_line(ln.s, ln.n, &body);
    if (k == detail::DeviceLine::other) {
      ++counts_.skipped, ++device_lines_;
      return false;
    }
    if (k == detail::DeviceLine::none) {
      reject(Status::parse_error, "not a MotionCal 'Raw:' line (Raw: and nine comma-separated numbers): '" +
                                      excerpt(ln.s, ln.n) + "'");
      return false;
    }
    ln.s += body, ln.n -= body;
    split(ln, ',');
    if (keys) keys->assign(detail::kRawFieldNames, detail::kRawFieldNames + detail::kRawFields);
    if (field_start_.size() != detail::kRawFields) {
      reject(Status::parse_error, std::to_string(field_start_.size()) + " fields in a 'Raw:' line, which has " +
                                      std::to_string(detail::kRawFields) + ": 'Raw:" + excerpt(ln.s, ln.n) + "'");
      return false;
    }
    return true;
  }
  std::vector<detail::Span> k, v;
  if (!detail::split_key_values(ln.s, ln.n, k, v)) {
    reject(Status::parse_error, "not key-value pairs ('key: value' or 'key=value'): '" + excerpt(ln.s, ln.n) + "'");
    return false;
  }
  if (keys) {
    for (const detail::Span& sp : k) keys->emplace_back(ln.s + sp.a, sp.b - sp.a);
  } else {
    bool same = k.size() == layout_.names.size();
    for (std::size_t i = 0; same && i < k.size(); ++i) same = same_key(layout_.names[i], ln.s + k[i].a, k[i].b - k[i].a);
    if (!same) {
      std::string want;
      for (const std::string& nm : layout_.names) want += (want.empty() ? "" : " ") + nm;
      reject(Status::parse_error, "other keys than line " + std::to_string(layout_.line) + " (" +
                                      excerpt(want.data(), want.size()) + "): '" + excerpt(ln.s, ln.n) + "'");
      return false;
    }
  }
  field_start_.clear(), field_end_.clear();
  for (const detail::Span& sp : v) field_start_.push_back(sp.a), field_end_.push_back(sp.b);
  return true;
}

bool StreamParser::split_format(Line& ln) { return split_named(ln, layout_.format, nullptr); }

// The first raw or key-value data line fixes the layout: the field names
// (MotionCal's nine, or the keys) resolve by the same rules as a header.
StreamParser::Learnt StreamParser::learn_named(Line& ln, LineFormat f) {
  Layout l;
  l.format = f;
  l.delim = f == LineFormat::raw ? ',' : '=';
  l.line = counts_.lines;
  const std::uint64_t skipped = counts_.skipped;
  if (!split_named(ln, f, &l.names)) return counts_.skipped != skipped ? Learnt::skipped : Learnt::rejected;
  l.fields = l.names.size();
  if (!detail::looks_like_names(l.names) || !resolve_header(l)) return Learnt::rejected;
  for (int c : {l.x, l.y, l.az, l.t})
    if (c >= 0 && static_cast<std::size_t>(c) >= l.fields) {
      reject(Status::parse_error, "column index " + std::to_string(c) + " chosen, but the line has " +
                                      std::to_string(l.fields) + " fields: '" + detail::excerpt(ln.s, ln.n) + "'");
      return Learnt::rejected;
    }
  l.known = true;
  layout_ = std::move(l);
  return Learnt::data;
}

// A text azimuth: the column holds labels once its first value is one;
// every later value is then a label (any text, "90" included).
bool StreamParser::read_azimuth(const char* f, std::size_t len, ParsedSample& smp, Error& err) {
  using detail::excerpt;
  const std::string col = "column " + std::to_string(layout_.az) +
                          (static_cast<std::size_t>(layout_.az) < layout_.names.size() ? " '" + layout_.names[layout_.az] + "'" : "");
  if (az_kind_ == AzKind::unknown && !detail::label_like(f, len)) {
    reject(Status::parse_error, col + " (azimuth): '" + excerpt(f, len) +
                                    "' is neither a finite decimal number nor a label (a letter first, at most " +
                                    std::to_string(limits::max_label_length) + " bytes)");
    return false;
  }
  if (len == 0 || len > limits::max_label_length) {
    reject(Status::parse_error, col + " (azimuth label): '" + excerpt(f, len) + "' is " +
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

}  // namespace magcal
