// The command line as cli/commands.json defines it (embedded at build time):
// the commands this CLI has, their options, operands and usage text. The
// Node CLI reads the same file (js/src/cli/definition.js), so both accept the
// same command lines and print the same usage.
#pragma once

#include <string>
#include <vector>

namespace cli {

struct OptionDef {
  std::string name;                  // without the leading "--"
  bool takes_value = false;
  // The values it takes, for the usage line and the completion: the entry's
  // "choices", else the public names of the core's choice option it sets
  // (`option`); empty: a free value.
  std::vector<std::string> choices;
  bool file = false;                 // the value is a path
  // The core's calibration option this sets (its name in the option table,
  // core/src/tables/option_table.cpp), "" for none: its kind, choices, range
  // and message come from the table.
  std::string option;
  bool has_set_to = false;           // a flag: sets `option` to set_to
  double set_to = 0;
  // A value that is not one of `option`'s choices is a number for
  // number_option, and `option` becomes number_choice (--radius 1000:
  // radius reference, reference_radius 1000); "" for none.
  std::string number_option, number_choice;
};

struct CommandDef {
  std::string name;
  std::string summary_synopsis, summary;
  int operands = 0;                  // positional arguments required (the least, when variadic)
  bool operands_variadic = false;    // any number of operands from `operands` up
  bool operand_file = false;         // the operands are paths
  std::vector<std::string> operand_choices;  // the words an operand may be ("bash"); empty: any
  std::string operand_name;          // in "expected one NAME": "INPUT file" unless the definition names it
  bool own_options = false;          // the command parses its own arguments
  std::vector<OptionDef> options;    // the command's, then the global ones
  std::string usage;                 // the --help text
};

// The commands of this CLI (the native one), in the definition's order.
const std::vector<CommandDef>& commands();
// nullptr when this CLI has no such command.
const CommandDef* find_command(const std::string& name);
// The top-level usage: the program line and one line per command.
const std::string& program_usage();
// Which CLI's view of the definition this build takes: "native", or "node"
// (the wasm build of this CLI that js/bin/magcal.js runs).
const char* this_cli();
// The parser's input formats by the core's names (magcal::kLineFormats), in
// order: --format's choices and the list its refusal names.
std::vector<std::string> line_format_names();
// The words with `separator` between them ("a|b|c", "a, b, c").
std::string joined(const std::vector<std::string>& words, const char* separator);

}  // namespace cli
