#include "input.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <sys/stat.h>

#include <nlohmann/json.hpp>

#include "args.hpp"
#include "owned_file.hpp"
#include "report_json.hpp"

namespace cli {
namespace {

File open_input(const std::string& path) {
  if (path == "-") return File(stdin);
  return File(std::fopen(path.c_str(), "rb"));
}

const char* display_path(const std::string& path) { return path == "-" ? "<stdin>" : path.c_str(); }

// Rejected-line messages quote the input; keep raw bytes off the terminal.
std::string printable(std::string s) {
  for (char& ch : s)
    if (static_cast<unsigned char>(ch) < 0x20 || static_cast<unsigned char>(ch) > 0x7e) ch = '?';
  return s;
}

bool bad(const char* cmd, const std::string& message) {
  fail(cmd, message);
  return false;
}

bool bad_to(std::string* err, const std::string& message) {
  *err = message;
  return false;
}

}  // namespace

bool read_samples(const char* cmd, const std::string& path, const magcal::ParserOptions& po,
                  const std::function<void(std::vector<magcal::ParsedSample>&)>& sink, InputStats* stats) {
  ReadHooks hooks;
  hooks.report_rejected_as = cmd;
  std::string err;
  if (!read_samples(path, po, sink, stats, hooks, &err)) {
    fail(cmd, err, stats->exit_code);
    return false;
  }
  return true;
}

namespace {
std::string missing_column_text(const std::string& path, const magcal::RejectedLine& r) {
  return std::string(display_path(path)) + ":" + std::to_string(r.line) + ": " + printable(r.message);
}
}  // namespace

bool read_samples(const std::string& path, const magcal::ParserOptions& po,
                  const std::function<void(std::vector<magcal::ParsedSample>&)>& sink, InputStats* stats,
                  const ReadHooks& hooks, std::string* error) {
  File f = open_input(path);
  if (!f) return bad_to(error, std::string(display_path(path)) + ": cannot open: " + std::strerror(errno));
  magcal::StreamParser parser(po);
  std::vector<magcal::ParsedSample> batch;
  // 64 KB reads keep the chunk and its batch (about 4,000 samples) in cache;
  // 1 MB reads were slower: a batch of 70,000 samples is 2.8 MB of fresh
  // pages, and first-touch page faults are expensive on virtual machines.
  std::vector<char> chunk(1 << 16);
  stats->input_bytes = 0;
  stats->bytes_read = 0;
  if (f.get() != stdin && std::fseek(f.get(), 0, SEEK_END) == 0) {
    const long size = std::ftell(f.get());
    if (size > 0) stats->input_bytes = static_cast<std::uint64_t>(size);
    std::rewind(f.get());
  }
  errno = 0;
  magcal::Error err;
  while (err.status == magcal::Status::ok) {
    const std::size_t n = std::fread(chunk.data(), 1, chunk.size(), f.get());
    stats->bytes_read += n;
    if (n > 0 && hooks.on_bytes) hooks.on_bytes(chunk.data(), n);
    if (n > 0) err = parser.feed(chunk.data(), n, batch);
    if (err.status == magcal::Status::ok && !batch.empty()) {
      sink(batch);
      batch.clear();
    }
    if (n < chunk.size()) break;
  }
  if (std::ferror(f.get()))
    return bad_to(error, std::string(display_path(path)) + ": cannot read: " + std::strerror(errno ? errno : EIO));
  if (err.status == magcal::Status::ok) err = parser.finish(batch);
  if (!batch.empty()) sink(batch);

  // Header-less data whose x and y columns cannot be told: a choice the
  // command line must make, so a usage error at its line, which stands for
  // that line's rejection (rather than one rejection per line).
  const bool usage = err.status == magcal::Status::invalid_argument && parser.x_column() < 0;
  const magcal::RejectedLine* missing = parser.missing_column();
  if (missing) stats->missing_column = missing_column_text(path, *missing);
  // Every rejected line is counted; the first ones are shown with their numbers.
  if (const char* cmd = hooks.report_rejected_as) {
    const std::size_t show = 20;
    const auto& rejected = parser.rejected();
    for (std::size_t i = 0; i < rejected.size() && i < show; ++i)
      if (!usage || rejected[i].line != parser.lines())
        report_line(cmd, path, rejected[i].line, printable(rejected[i].message), magcal::status_name(rejected[i].reason));
    if (parser.rejected_count() > show) report_more(cmd, path, parser.rejected_count() - show);
  }
  if (err.status != magcal::Status::ok) {
    // The core's message starts with the line this one names already.
    std::string message = err.message;
    const std::string at = "line " + std::to_string(parser.lines()) + ": ";
    if (message.compare(0, at.size(), at) == 0) message.erase(0, at.size());
    const std::string where = std::string(display_path(path)) + ":" + std::to_string(parser.lines()) + ": ";
    // Header-less lines after a header that lacked the chosen column: that
    // column is the error, not the columns of the lines after it.
    if (usage && missing) {
      stats->missing_column = missing_column_text(path, *missing);
      return bad_to(error, no_samples_error(path, *stats, &stats->exit_code));
    }
    if (usage) {
      stats->exit_code = 2;
      return bad_to(error, where + message + ": --x N --y N [--azimuth N]");
    }
    return bad_to(error, where + message + " (" + magcal::status_name(err.status) + ")");
  }
  stats->lines = parser.lines();
  stats->rejected = parser.rejected_count();
  stats->samples = parser.samples();
  stats->has_azimuth = parser.has_azimuth();
  stats->counts = parser.counts();
  stats->labels = parser.labels();
  return true;
}

std::string no_samples_error(const std::string& path, const InputStats& stats, int* exit_code) {
  *exit_code = stats.missing_column.empty() ? 1 : 2;
  if (!stats.missing_column.empty()) return stats.missing_column + "; no samples read (PARSE_ERROR)";
  return path + ": no samples read";
}

bool same_file(const std::string& a, const std::string& b) {
  struct stat sa, sb;
  if (a == "-" || b == "-" || ::stat(a.c_str(), &sa) != 0 || ::stat(b.c_str(), &sb) != 0) return false;
  return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

bool read_text_file(const char* cmd, const std::string& path, std::size_t max_bytes, std::string* out) {
  File f = open_input(path);
  if (!f) return bad(cmd, path + ": cannot open: " + std::strerror(errno));
  out->clear();
  char buf[1 << 14];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f.get())) > 0) {
    if (out->size() + n > max_bytes)
      return bad(cmd, path + ": larger than " + std::to_string(max_bytes) + " bytes");
    out->append(buf, n);
  }
  if (std::ferror(f.get())) return bad(cmd, path + ": cannot read: " + std::strerror(errno ? errno : EIO));
  return true;
}

bool read_calibration(const char* cmd, const std::string& path, magcal::Calibration* out) {
  std::string text;
  if (!read_text_file(cmd, path, magcal_capi::kMaxJsonBytes, &text)) return false;
  // A session ("schema": "magcal.session", js/src/capture/serialise.js)
  // carries the calibration made at the end of the capture, if any.
  const nlohmann::json doc = nlohmann::json::parse(text, nullptr, false);
  if (doc.is_object() && doc.value("schema", nlohmann::json()) == "magcal.session") {
    const auto c = doc.find("calibration");
    if (c == doc.end() || c->is_null())
      return bad(cmd, path + ": the session holds no calibration (run magcal capture with --calibrate, or magcal calibrate " +
                          path + " --out FILE.json)");
    text = c->dump();
  }
  const magcal::Result<magcal::Calibration> cal = magcal_capi::calibration_from_json(text.data(), text.size());
  if (!cal.ok()) return bad(cmd, path + ": " + cal.error.message + " (" + magcal::status_name(cal.error.status) + ")");
  *out = cal.value;
  return true;
}

bool write_text_file(const std::string& path, const std::string& text) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return false;
  const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  return std::fclose(f) == 0 && ok;
}

}  // namespace cli
