#include "magcal/stream_parser.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>

namespace magcal {
namespace {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

// The delimiter a line suggests: tab, then semicolon, then comma, else spaces.
char detect_delimiter(const char* s, std::size_t n) {
  if (std::memchr(s, '\t', n)) return '\t';
  if (std::memchr(s, ';', n)) return ';';
  if (std::memchr(s, ',', n)) return ',';
  return ' ';
}

// Fields of a line split by `d` (runs of spaces count as one for ' ').
std::size_t count_fields(const char* s, std::size_t n, char d) {
  std::size_t k = 0;
  if (d != ' ') {
    for (std::size_t i = 0; i < n; ++i) k += s[i] == d;
    return k + 1;
  }
  for (std::size_t i = 0; i < n;) {
    while (i < n && is_space(s[i])) ++i;
    if (i < n) ++k;
    while (i < n && !is_space(s[i])) ++i;
  }
  return k;
}

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// A short, printable excerpt of a line: safe to show whatever bytes it holds.
std::string excerpt(const char* p, std::size_t n) {
  std::string out;
  const std::size_t lim = n < 40 ? n : 40;
  for (std::size_t i = 0; i < lim; ++i) {
    const unsigned char c = static_cast<unsigned char>(p[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      char b[8];
      std::snprintf(b, sizeof b, "\\x%02X", c);
      out += b;
    }
  }
  if (n > lim) out += "...";
  return out;
}

// Parses a whole field as a finite double; strtod needs the NUL we place.
bool parse_number(char* s, double* out) {
  if (*s == '\0') return false;
  // Fast path for plain [+-]digits[.digits] with at most 15 digits (Clinger):
  // the digits form an integer m < 10^15 < 2^53 and 10^frac (frac <= 15) is
  // a double exactly, so m / 10^frac is one correctly rounded division: the
  // same double as strtod's correctly rounded result, without the call.
  {
    static const double kPow10[16] = {1e0, 1e1, 1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                      1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15};
    const char* q = s;
    const bool neg = *q == '-';
    if (*q == '-' || *q == '+') ++q;
    std::uint64_t m = 0;
    int digits = 0, frac = 0;
    bool dot = false;
    for (;; ++q) {
      const char c = *q;
      if (c >= '0' && c <= '9') {
        if (++digits > 15) break;
        m = m * 10 + static_cast<std::uint64_t>(c - '0');
        frac += dot ? 1 : 0;
      } else if (c == '.' && !dot) {
        dot = true;
      } else {
        break;
      }
    }
    if (*q == '\0' && digits > 0 && digits <= 15) {
      double v = static_cast<double>(m);
      if (frac > 0) v /= kPow10[frac];
      *out = neg ? -v : v;
      return true;
    }
  }
  // strtod also takes "inf", "nan" and hex floats: a sample is plain decimal.
  for (const char* q = s; *q; ++q) {
    const char c = *q;
    if (!(std::isdigit(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '+' || c == 'e' || c == 'E'))
      return false;
  }
  char* end = nullptr;
  const double v = std::strtod(s, &end);
  if (end == s || *end != '\0' || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

int find_name(const std::vector<std::string>& names, std::initializer_list<const char*> wanted) {
  for (const char* w : wanted)
    for (std::size_t i = 0; i < names.size(); ++i)
      if (lower(names[i]) == w) return static_cast<int>(i);
  return -1;
}

}  // namespace

StreamParser::StreamParser(ParserOptions options) : opt_(std::move(options)) { buf_.reserve(256); }

void StreamParser::reset() {
  ParserOptions o = opt_;
  *this = StreamParser(o);
}

void StreamParser::reject(Status why, std::string message) {
  ++rejected_total_;
  if (rejected_.size() < opt_.max_rejects_kept) rejected_.push_back({line_, why, std::move(message)});
}

Error StreamParser::feed(const char* data, std::size_t n, std::vector<ParsedSample>& out) {
  if (opt_.max_line_length < 16 || opt_.max_line_length > (1u << 24))
    return {Status::invalid_argument, "parser option max_line_length: must be in [16, 16777216]"};
  // Same rule as magcal_parser_create: a delimiter that can occur inside a
  // number (or a line break) would silently misread the columns.
  const unsigned char d = static_cast<unsigned char>(opt_.delimiter);
  if (d != 0 && (d == '\n' || d == '\r' || d == '#' || d == '"' || d == '.' || d == '-' || d == '+' || std::isalnum(d)))
    return {Status::invalid_argument, "parser option delimiter (byte " + std::to_string(d) + "): cannot separate numbers"};
  if (n > 0 && data == nullptr) return {Status::invalid_argument, "null data pointer with a non-zero length"};
  Error err;
  const char* p = data;
  const char* end = data + n;
  while (p < end) {
    const char* nl = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
    const char* seg_end = nl ? nl : end;
    const std::size_t len = static_cast<std::size_t>(seg_end - p);
    if (!overflow_) {
      const std::size_t room = opt_.max_line_length - buf_.size();
      if (len > room) {
        overflow_ = true;  // keep nothing more of this line: memory stays bounded
      } else {
        buf_.append(p, len);
      }
    }
    p = seg_end;
    if (nl) {
      ++p;
      end_line(out, err);
      if (err.status != Status::ok) return err;
    }
  }
  return err;
}

Error StreamParser::finish(std::vector<ParsedSample>& out) {
  Error err;
  if (!buf_.empty() || overflow_) end_line(out, err);
  return err;
}

void StreamParser::end_line(std::vector<ParsedSample>& out, Error& err) {
  ++line_;
  if (overflow_) {
    reject(Status::line_too_long, "line longer than " + std::to_string(opt_.max_line_length) + " bytes");
    overflow_ = false;
  } else {
    parse_line(out, err);
  }
  buf_.clear();
}

bool StreamParser::resolve_columns(const std::vector<std::string>& names, bool is_header) {
  auto pick = [&](const ColumnRef& ref, std::initializer_list<const char*> defaults, int* col, const char* what,
                  bool required) -> bool {
    if (!ref.name.empty()) {
      if (!is_header) {
        reject(Status::parse_error, std::string("column '") + ref.name + "' (" + what +
                                        ") chosen by name, but the input has no header line");
        return false;
      }
      *col = find_name(names, {lower(ref.name).c_str()});
      if (*col < 0) {
        std::string all;
        for (auto& s : names) all += (all.empty() ? "" : ", ") + s;
        reject(Status::parse_error, std::string("no column named '") + ref.name + "' (" + what + "); columns: " + all);
        return false;
      }
      return true;
    }
    if (ref.index >= 0) return *col = ref.index, true;
    if (is_header) *col = find_name(names, defaults);
    (void)required;
    return true;
  };
  if (!pick(opt_.x, {"x", "mag_x", "mx", "magx", "hx"}, &x_col_, "x", true)) return false;
  if (!pick(opt_.y, {"y", "mag_y", "my", "magy", "hy"}, &y_col_, "y", true)) return false;
  if (!pick(opt_.azimuth, {"azimuth_deg", "azimuth", "az", "heading_deg", "heading"}, &az_col_, "azimuth", false))
    return false;
  if (!pick(opt_.time, {"t_s", "t", "time", "timestamp", "time_s"}, &t_col_, "time", false)) return false;
  if (x_col_ < 0 && y_col_ < 0 && !opt_.x.set() && !opt_.y.set()) {
    const int n = static_cast<int>(names.size());
    if (!opt_.azimuth.set() && az_col_ < 0 && n >= 3) az_col_ = 0;
    if (az_col_ == 0 || (az_col_ < 0 && n == 2)) {
      x_col_ = az_col_ == 0 ? 1 : 0;
      y_col_ = x_col_ + 1;
    }
  }
  if (x_col_ < 0 || y_col_ < 0) {
    reject(Status::parse_error, "cannot tell which columns hold x and y; choose them by name or index");
    return false;
  }
  return true;
}

void StreamParser::parse_line(std::vector<ParsedSample>& out, Error& err) {
  char* s = buf_.data();
  std::size_t n = buf_.size();
  if (line_ == 1 && n >= 3 && std::memcmp(s, "\xEF\xBB\xBF", 3) == 0) s += 3, n -= 3;
  while (n > 0 && is_space(s[n - 1])) --n;
  while (n > 0 && is_space(*s)) ++s, --n;
  if (n == 0 || *s == '#') return;
  s[n] = '\0';
  if (!columns_known_) {
    // Binary noise before the first real line (a serial port opened mid-
    // stream) must not fix the delimiter or pass for a header.
    for (std::size_t k = 0; k < n; ++k) {
      const unsigned char c = static_cast<unsigned char>(s[k]);
      if ((c < 0x20 && c != '\t') || c >= 0x7f) {
        reject(Status::parse_error, "binary data before the first line: '" + excerpt(s, n) + "'");
        return;
      }
    }
  }
  if (header_provisional_) {
    // An auto-detected header is confirmed by the next line. A device's
    // banner ("boot ok", "magcal v1 ready") passes for a header and would fix
    // the wrong delimiter: when this line cannot be read with the header's
    // delimiter but suggests another one, the "header" was a stray line. It
    // is rejected under its own line number, and this line starts over.
    header_provisional_ = false;
    const int need = std::max(std::max(x_col_, y_col_), std::max(az_col_, t_col_)) + 1;
    const char alt = detect_delimiter(s, n);
    if (count_fields(s, n, delim_) < static_cast<std::size_t>(need) && alt != delim_ &&
        count_fields(s, n, alt) >= 2) {
      ++rejected_total_;
      if (rejected_.size() < opt_.max_rejects_kept)
        rejected_.push_back({header_line_, Status::parse_error,
                             "a stray line before the data, not a header: '" + header_text_ + "'"});
      header_.clear();
      columns_known_ = false;
      delim_ = 0;
    }
  }
  const std::string first_text = columns_known_ ? std::string() : excerpt(s, n);
  if (delim_ == 0) {
    delim_ = opt_.delimiter;
    if (delim_ == 0) delim_ = detect_delimiter(s, n);
  }
  field_start_.clear();
  field_end_.clear();
  const bool ws = delim_ == ' ';
  std::size_t i = 0;
  while (i <= n) {
    if (ws) {
      while (i < n && is_space(s[i])) ++i;
      if (i >= n) break;
    }
    std::size_t a = i;
    while (i < n && (ws ? !is_space(s[i]) : s[i] != delim_)) ++i;
    std::size_t b = i;
    while (a < b && is_space(s[a])) ++a;
    while (b > a && is_space(s[b - 1])) --b;
    if (b > a + 1 && s[a] == '"' && s[b - 1] == '"') ++a, --b;
    field_start_.push_back(static_cast<std::size_t>(a));
    field_end_.push_back(static_cast<std::size_t>(b));
    ++i;  // past the delimiter
    if (ws && i > n) break;
  }
  const std::size_t nf = field_start_.size();
  for (std::size_t k = 0; k < nf; ++k) s[field_end_[k]] = '\0';
  auto field = [&](std::size_t k) { return s + field_start_[k]; };

  if (!columns_known_) {
    bool numeric = true;
    double tmp;
    for (std::size_t k = 0; k < nf && numeric; ++k) numeric = parse_number(field(k), &tmp);
    std::vector<std::string> names;
    for (std::size_t k = 0; k < nf; ++k) names.emplace_back(field(k));
    if (!numeric) {
      // A header names its columns: words, not arbitrary punctuation.
      bool words = true;
      for (const auto& nm : names) {
        if (nm.empty() || !(std::isalpha(static_cast<unsigned char>(nm[0])) || nm[0] == '_')) words = false;
        for (char c : nm)
          if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == ' ' || c == '.' || c == '-' ||
                c == '(' || c == ')' || c == '/' || c == '[' || c == ']'))
            words = false;
      }
      if (!words) {
        reject(Status::parse_error, "neither a header nor numbers: '" + excerpt(s, std::strlen(s)) + "'");
        delim_ = opt_.delimiter;  // detect again on the next line
        return;
      }
      header_ = names;
      if (resolve_columns(names, true)) {
        columns_known_ = true;
        if (opt_.delimiter == 0) header_provisional_ = true, header_line_ = line_, header_text_ = first_text;
      } else {
        delim_ = opt_.delimiter;  // a rejected first line must not fix the delimiter
      }
      return;
    }
    if (!resolve_columns(names, false)) {
      delim_ = opt_.delimiter;
      return;
    }
    columns_known_ = true;
  }
  auto read = [&](int col, const char* what, double* v) -> bool {
    if (col < 0) return true;
    if (static_cast<std::size_t>(col) >= nf) {
      reject(Status::parse_error, "expected at least " + std::to_string(col + 1) + " columns, found " +
                                      std::to_string(nf) + ": '" + excerpt(s, std::strlen(s)) + "'");
      return false;
    }
    char* f = field(static_cast<std::size_t>(col));
    if (!parse_number(f, v)) {
      std::string name = static_cast<std::size_t>(col) < header_.size() ? " '" + header_[col] + "'" : "";
      reject(Status::parse_error, std::string("column ") + std::to_string(col) + name + " (" + what + "): '" +
                                      excerpt(f, std::strlen(f)) + "' is not a finite number");
      return false;
    }
    return true;
  };
  ParsedSample smp;
  smp.line = line_;
  smp.azimuth_deg = NAN;
  smp.t = NAN;
  if (!read(x_col_, "x", &smp.x) || !read(y_col_, "y", &smp.y) || !read(az_col_, "azimuth", &smp.azimuth_deg) ||
      !read(t_col_, "time", &smp.t))
    return;
  if (samples_ >= opt_.max_samples) {
    err = {Status::limit_exceeded, "line " + std::to_string(line_) + ": more than " +
                                       std::to_string(opt_.max_samples) + " samples (the parser's max_samples cap)"};
    return;
  }
  ++samples_;
  out.push_back(smp);
}

SampleSets group_by_azimuth(const std::vector<ParsedSample>& samples) {
  SampleSets sets;
  std::map<double, std::size_t> index;
  for (const auto& s : samples) {
    const double az = std::isnan(s.azimuth_deg) ? 0.0 : s.azimuth_deg;
    auto it = index.find(az);
    std::size_t k;
    if (it == index.end()) {
      k = sets.azimuth_deg.size();
      index.emplace(az, k);
      sets.azimuth_deg.push_back(az);
      sets.xy.emplace_back();
      sets.line.emplace_back();
    } else {
      k = it->second;
    }
    sets.xy[k].push_back(s.x);
    sets.xy[k].push_back(s.y);
    sets.line[k].push_back(s.line);
  }
  return sets;
}

}  // namespace magcal
