#include "errors.hpp"

#include <cctype>
#include <cstdio>
#include <vector>

#include <nlohmann/json.hpp>

namespace cli {
namespace {

ErrorFormat g_format = ErrorFormat::text;
std::vector<std::string> g_files;

using json = nlohmann::ordered_json;

std::string display(const std::string& path) { return path == "-" ? "<stdin>" : path; }

void emit(const char* cmd, const std::string& code, const std::string& message, const std::string* file,
          const std::uint64_t* line) {
  json o;
  o["command"] = cmd;
  o["code"] = code;
  o["message"] = message;
  o["file"] = file ? json(*file) : json(nullptr);
  o["line"] = line ? json(*line) : json(nullptr);
  // Invalid UTF-8 from a file name or an excerpt becomes U+FFFD, never a throw.
  std::fprintf(stderr, "%s\n", o.dump(-1, ' ', false, json::error_handler_t::replace).c_str());
}

// "... (NAME)" at the end: the status name and the message without it.
bool split_status(const std::string& m, std::string* text, std::string* code) {
  if (m.size() < 4 || m.back() != ')') return false;
  const std::size_t open = m.rfind(" (");
  if (open == std::string::npos) return false;
  const std::string name = m.substr(open + 2, m.size() - open - 3);
  if (name.empty()) return false;
  for (char c : name)
    if (!(std::isupper(static_cast<unsigned char>(c)) || c == '_')) return false;
  *text = m.substr(0, open);
  *code = name;
  return true;
}

}  // namespace

void set_error_format(ErrorFormat f) { g_format = f; }

void reset_error_state() {
  g_format = ErrorFormat::text;
  g_files.clear();
}

void note_file(const std::string& path) { g_files.push_back(display(path)); }

int fail(const char* cmd, const std::string& message, int code) {
  if (g_format == ErrorFormat::text) {
    std::fprintf(stderr, "magcal %s: %s\n", cmd, message.c_str());
    return code;
  }
  std::string text = message.substr(0, message.find('\n')), status;
  if (!split_status(text, &text, &status)) status = code == 2 ? "USAGE_ERROR" : "ERROR";
  for (const std::string& f : g_files) {
    if (text.size() <= f.size() + 1 || text.compare(0, f.size(), f) != 0 || text[f.size()] != ':') continue;
    std::size_t k = f.size() + 1;
    std::uint64_t line = 0;
    bool has_line = false;
    while (k < text.size() && std::isdigit(static_cast<unsigned char>(text[k])))
      line = line * 10 + static_cast<std::uint64_t>(text[k++] - '0'), has_line = true;
    if (has_line && k < text.size() && text[k] == ':') {
      emit(cmd, status, text.substr(k + 1 + (k + 1 < text.size() && text[k + 1] == ' ')), &f, &line);
      return code;
    }
    if (text[f.size() + 1] == ' ') {
      emit(cmd, status, text.substr(f.size() + 2), &f, nullptr);
      return code;
    }
  }
  emit(cmd, status, text, nullptr, nullptr);
  return code;
}

void report_line(const char* cmd, const std::string& file, std::uint64_t line, const std::string& message,
                 const char* status) {
  const std::string f = display(file);
  if (g_format == ErrorFormat::text)
    std::fprintf(stderr, "magcal %s: %s:%llu: %s (%s)\n", cmd, f.c_str(), static_cast<unsigned long long>(line),
                 message.c_str(), status);
  else
    emit(cmd, status, message, &f, &line);
}

void report_more(const char* cmd, const std::string& file, std::uint64_t more) {
  const std::string f = display(file);
  const std::string text = std::to_string(more) + " more rejected lines not shown";
  if (g_format == ErrorFormat::text) std::fprintf(stderr, "magcal %s: %s: %s\n", cmd, f.c_str(), text.c_str());
  else emit(cmd, "PARSE_ERROR", text, &f, nullptr);
}

void note(const char* cmd, const std::string& file, const std::string& message) {
  const std::string f = display(file);
  if (g_format == ErrorFormat::text) std::fprintf(stderr, "magcal %s: %s: note: %s\n", cmd, f.c_str(), message.c_str());
  else emit(cmd, "NOTE", message, &f, nullptr);
}

}  // namespace cli
