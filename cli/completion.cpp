#include "completion.hpp"

#include <vector>

#include "definition.hpp"

namespace cli {
namespace {

// What the first word completes to: the commands, "help" first (help
// completes a command name too).
std::string command_names() {
  std::vector<std::string> names{"help"};
  for (const CommandDef& c : commands()) names.push_back(c.name);
  return joined(names, " ");
}

// What "-..." completes to: --help and every option the command takes (its
// own, then the global ones).
std::string option_names(const CommandDef& c) {
  std::vector<std::string> names{"--help"};
  for (const OptionDef& o : c.options) names.push_back("--" + o.name);
  return joined(names, " ");
}

// The case arm for the word after an option that takes a value: a path,
// one of its choices, or nothing to offer (a free value).
std::string value_arm(const OptionDef& o) {
  const std::string arm = "        --" + o.name + ") ";
  if (o.file) return arm + "COMPREPLY=($(compgen -f -- \"$cur\")); return ;;\n";
  if (!o.choices.empty())
    return arm + "COMPREPLY=($(compgen -W \"" + joined(o.choices, " ") + "\" -- \"$cur\")); return ;;\n";
  return arm + "return ;;  # a free value\n";
}

// What an operand completes to: its words (completion bash), paths, or
// nothing; as shell assignments ahead of the command's opts.
std::string operand_setting(const CommandDef& c) {
  if (!c.operand_choices.empty()) return "words=\"" + joined(c.operand_choices, " ") + "\"; ";
  if (c.operand_file) return "files=1; ";
  return "";
}

// The command's arm of the case on COMP_WORDS[1]. A command that parses its
// own arguments (evaluate) lists only --help: the definition has no more.
std::string command_arm(const CommandDef& c) {
  if (c.own_options) return "    " + c.name + ") opts=\"--help\" ;;\n";
  std::string values;
  for (const OptionDef& o : c.options)
    if (o.takes_value) values += value_arm(o);
  return "    " + c.name + ")\n      " + operand_setting(c) + "opts=\"" + option_names(c) + "\"\n" +
         "      case \"$prev\" in\n" + values + "      esac ;;\n";
}

}  // namespace

std::string bash_completion() {
  const std::string names = command_names();
  std::string arms;
  for (const CommandDef& c : commands()) arms += command_arm(c);
  return std::string("# bash completion for magcal (the ") + this_cli() +
         " CLI), generated from cli/commands.json\n"
         "# by cli/completion.cpp. Source it, or install it as\n"
         "# /usr/share/bash-completion/completions/magcal.\n"
         "_magcal() {\n"
         "  local cur=${COMP_WORDS[COMP_CWORD]} prev=${COMP_WORDS[COMP_CWORD-1]}\n"
         "  local opts='' words='' files=0\n"
         "  COMPREPLY=()\n"
         "  if [ \"$COMP_CWORD\" -eq 1 ]; then\n"
         "    COMPREPLY=($(compgen -W \"" + names + "\" -- \"$cur\"))\n"
         "    return\n"
         "  fi\n"
         "  case \"${COMP_WORDS[1]}\" in\n"
         "    help) COMPREPLY=($(compgen -W \"" + names + "\" -- \"$cur\")); return ;;\n" +
         arms +
         "    *) return ;;\n"
         "  esac\n"
         "  if [[ $cur == -* ]]; then\n"
         "    COMPREPLY=($(compgen -W \"$opts\" -- \"$cur\"))\n"
         "  elif [ -n \"$words\" ]; then\n"
         "    COMPREPLY=($(compgen -W \"$words\" -- \"$cur\"))\n"
         "  elif [ \"$files\" = 1 ]; then\n"
         "    COMPREPLY=($(compgen -f -- \"$cur\"))\n"
         "  fi\n"
         "}\n"
         "complete -o filenames -F _magcal magcal\n";
}

}  // namespace cli
