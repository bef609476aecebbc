// How the CLI reports errors on stderr: as text ("magcal CMD: message") or,
// with --errors json, one JSON object per error and line:
//   {"command": "calibrate", "code": "PARSE_ERROR", "message": "...", "file": "x.csv", "line": 12}
// ("file" and "line" null when the error is not about a place in a file).
// The Node CLI writes the same objects (js/src/cli/errors.js). Not thread safe.
#pragma once

#include <cstdint>
#include <string>
#include <utility>

namespace cli {

enum class ErrorFormat { text, json };
void set_error_format(ErrorFormat f);
// Back to text and no files: the start of each command (a harness runs many in one process).
void reset_error_state();

// A path the running command reads or writes. A message that starts with it
// ("PATH: ..." or "PATH:LINE: ...") is reported with it as "file".
void note_file(const std::string& path);

// Reports a failure and returns `code` (the exit status). Messages end with
// the status name in parentheses when one applies ("... (NOT_ELLIPSE)"); the
// JSON form moves it into "code" (else USAGE_ERROR for code 2, ERROR).
// Only the first line of a message is kept in JSON (the rest is usage text).
int fail(const char* cmd, const std::string& message, int code = 1);

// Stores `message` in *err and returns false: the error out-parameter of the
// batch and file helpers ("return bad(err, ...)").
inline bool bad(std::string* err, std::string message) {
  *err = std::move(message);
  return false;
}

// A rejected input line that does not stop the command.
void report_line(const char* cmd, const std::string& file, std::uint64_t line, const std::string& message,
                 const char* status);
// The count of rejected lines not shown one by one.
void report_more(const char* cmd, const std::string& file, std::uint64_t more);
// Something the command did that is not an error but must not pass unseen
// ("DIR: note: passed over 2 folders (a, b)"; code NOTE in JSON).
void note(const char* cmd, const std::string& file, const std::string& message);

}  // namespace cli
