// A small, strict command-line parser: every option is declared, unknown
// ones and bad values are errors that name the option.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "definition.hpp"
#include "errors.hpp"
#include "magcal/stream_parser.hpp"

namespace cli {

struct Args {
  std::vector<std::string> positional;
  std::map<std::string, std::string> values;
  std::vector<std::string> flags;
  bool help = false;

  bool has(const std::string& name) const;
  // The value of --name, or nullptr when absent.
  const std::string* value(const std::string& name) const;
};

// Parses argv[first..argc). "--name value" and "--name=value" both work; a
// lone "-" is positional (stdin). On error, *err names the option.
bool parse_args(int argc, char** argv, int first, const std::vector<OptionDef>& spec, Args* out,
                std::string* err);

// Strict conversions of an option's value; *err says which option and why.
bool to_double(const std::string& option, const std::string& text, double* out, std::string* err);
bool to_int(const std::string& option, const std::string& text, long long lo, long long hi, long long* out,
            std::string* err);
bool to_u64(const std::string& option, const std::string& text, std::uint64_t* out, std::string* err);
// Comma-separated numbers, at least `min_count` and at most `max_count` of them.
bool to_doubles(const std::string& option, const std::string& text, std::size_t min_count, std::size_t max_count,
                std::vector<double>* out, std::string* err);
// A column: digits = 0-based index, anything else = header name.
magcal::ColumnRef to_column(const std::string& text);
// A delimiter: one character, or the names "tab", "space", "comma", "semicolon".
bool to_delimiter(const std::string& text, char* out, std::string* err);

// Reads the column and delimiter options shared by calibrate and apply.
bool parser_options_from(const Args& a, magcal::ParserOptions* po, std::string* err);

// The start every subcommand shares: finds `cmd` in the definition
// (cli/commands.json), parses argv[2..] against its options, prints its
// usage for --help, checks the number of operands and sets the error format
// (--errors). Returns -1 to go on, otherwise the exit code (0 after --help,
// 2 for a usage error).
int begin_command(const char* cmd, int argc, char** argv, Args* a);

}  // namespace cli
