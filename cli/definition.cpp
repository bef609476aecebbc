#include "definition.hpp"

#include <nlohmann/json.hpp>

#include "magcal/line_counts.hpp"
#include "magcal/number_text.hpp"
#include "magcal/option_table.hpp"

#include "generated/definition_text.hpp"

namespace cli {
namespace {

using plain_json = nlohmann::json;
// Which CLI's view of the definition this build takes: the native one, or
// the Node one (the wasm build of this CLI that js/bin/magcal.js runs).
#ifdef MAGCAL_CLI_VIEW
constexpr const char* kThisCli = MAGCAL_CLI_VIEW;
#else
constexpr const char* kThisCli = "native";
#endif

bool for_this_cli(const plain_json& entry) { return !entry.is_object() || entry.value("only", kThisCli) == kThisCli; }

// "  LEFT" padded to `column`, or followed by three spaces when it is longer.
std::string usage_line(const std::string& left, std::size_t column) {
  std::string s = "  " + left;
  s += s.size() + 2 <= column ? std::string(column - s.size(), ' ') : std::string(3, ' ');
  return s;
}

// "usage: magcal SYNOPSIS", one line per alternative of a synopsis list.
std::string synopsis_lines(const plain_json& synopsis) {
  const std::vector<std::string> lines =
      synopsis.is_array() ? synopsis.get<std::vector<std::string>>() : std::vector<std::string>{synopsis.get<std::string>()};
  std::string out;
  for (const std::string& line : lines) out += (out.empty() ? "usage: magcal " : "       magcal ") + line + "\n";
  return out;
}

// The public names of a core choice option, in the table's order
// (lowest..highest: the hidden values past highest, which validate() keeps
// for the core's own tests, are refused by the CLI and so never offered).
std::vector<std::string> core_choices(const std::string& option) {
  const magcal::OptionSpec* spec =
      option.empty() ? nullptr : magcal::find_option(magcal::OptionFamily::calibration, option.c_str());
  std::vector<std::string> names;
  if (spec && spec->kind == magcal::OptionKind::choice)
    for (int i = static_cast<int>(spec->lowest); i <= static_cast<int>(spec->highest); ++i)
      names.push_back(spec->choice_name(i));
  return names;
}

// An entry's own "choices" (the values of an option that is no core option,
// or the core names an option offers beside a number, --radius
// unit|mean|VALUE), else the core's names of the option it sets, so that
// the definition restates none of them.
std::vector<std::string> choices_of(const plain_json& o) {
  if (o.contains("choices")) return o.at("choices").get<std::vector<std::string>>();
  if (o.value("names", "") == "line_format") return line_format_names();
  return o.contains("value") ? core_choices(o.value("option", "")) : std::vector<std::string>{};
}

OptionDef option_of(const plain_json& o) {
  OptionDef d;
  d.name = o.at("name").get<std::string>();
  d.takes_value = o.contains("value");
  d.choices = choices_of(o);
  d.file = o.value("complete", "") == "file";
  d.option = o.value("option", "");
  d.has_set_to = o.contains("set_to");
  if (d.has_set_to) d.set_to = o.at("set_to").get<double>();
  d.number_option = o.value("number_option", "");
  d.number_choice = o.value("number_choice", "");
  return d;
}

// The core's default of a calibration option, as the help states it: the
// choice's name or the number (the option table's, so that no help text
// restates a default the core may change).
std::string default_text(const std::string& option) {
  const magcal::OptionSpec* spec = magcal::find_option(magcal::OptionFamily::calibration, option.c_str());
  if (!spec) return "?";
  const double v = magcal::get_option(magcal::CalibrationOptions{}, *spec);
  return spec->choice_name ? spec->choice_name(static_cast<int>(v)) : magcal::number_text(v);
}

// A help line with "{default}" replaced by the option's default.
std::string help_line(std::string line, const plain_json& o) {
  static const std::string kDefault = "{default}";
  const std::size_t at = line.find(kDefault);
  if (at != std::string::npos) line.replace(at, kDefault.size(), default_text(o.value("option", "")));
  return line;
}

void add_option_usage(std::string& usage, const plain_json& o, const OptionDef& d, std::size_t column) {
  if (o.contains("usage") && o.at("usage").is_null()) return;  // listed on another option's line
  std::string left = o.value("usage", "");
  if (left.empty()) {
    // --name a|b|c for a closed set of values, else --name VALUE.
    const std::string value = d.choices.empty() ? o.value("value", "") : joined(d.choices, "|");
    left = "--" + d.name + (d.takes_value ? " " + value : "");
  }
  const std::vector<std::string> help = o.value("help", std::vector<std::string>{});
  for (std::size_t i = 0; i < help.size(); ++i)
    usage += (i == 0 ? usage_line(left, column) : std::string(column, ' ')) + help_line(help[i], o) + "\n";
  if (help.empty()) usage += "  " + left + "\n";
}

CommandDef command_of(const plain_json& c, const plain_json& globals) {
  CommandDef d;
  d.name = c.at("name").get<std::string>();
  d.summary_synopsis = c.value("summary_synopsis", d.name);
  d.summary = c.value("summary", "");
  d.operands = c.value("operands", 0);
  d.operands_variadic = c.value("operands_variadic", false);
  d.operand_name = c.value("operand_name", "INPUT file");
  d.operand_file = c.value("operand_complete", "") == "file";
  d.operand_choices = c.value("operand_choices", std::vector<std::string>{});
  d.own_options = c.value("own_options", false);
  if (d.own_options) return d;
  const std::size_t column = c.value("column", 28);
  d.usage = synopsis_lines(c.at("synopsis"));
  for (const plain_json& line : c.value("description", plain_json::array()))
    if (for_this_cli(line)) d.usage += (line.is_string() ? line.get<std::string>() : line.at("text").get<std::string>()) + "\n";
  for (const plain_json* list : {&c.at("options"), &globals})
    for (const plain_json& o : *list)
      if (for_this_cli(o)) {
        d.options.push_back(option_of(o));
        add_option_usage(d.usage, o, d.options.back(), column);
      }
  for (const plain_json& line : c.value("epilogue", plain_json::array())) d.usage += line.get<std::string>() + "\n";
  return d;
}

struct Definition {
  std::vector<CommandDef> commands;
  std::string usage;
};

const Definition& definition() {
  // Parsed once; the text is this program's own, checked by the tests.
  static const Definition def = [] {
    Definition d;
    const plain_json doc = plain_json::parse(kDefinitionJson);
    const std::size_t column = doc.value("summary_column", 22);
    d.usage = doc.at("usage").get<std::string>() + "\ncommands:\n";
    for (const plain_json& c : doc.at("commands"))
      if (for_this_cli(c)) {
        d.commands.push_back(command_of(c, doc.value("global_options", plain_json::array())));
        d.usage += usage_line(d.commands.back().summary_synopsis, column) + d.commands.back().summary + "\n";
      }
    return d;
  }();
  return def;
}

}  // namespace

const std::vector<CommandDef>& commands() { return definition().commands; }

const CommandDef* find_command(const std::string& name) {
  for (const CommandDef& c : definition().commands)
    if (c.name == name) return &c;
  return nullptr;
}

const std::string& program_usage() { return definition().usage; }

const char* this_cli() { return kThisCli; }

std::vector<std::string> line_format_names() {
  std::vector<std::string> names;
  for (magcal::LineFormat f : magcal::kLineFormats) names.push_back(magcal::line_format_name(f));
  return names;
}

std::string joined(const std::vector<std::string>& words, const char* separator) {
  std::string s;
  for (const std::string& w : words) s += (s.empty() ? "" : separator) + w;
  return s;
}

}  // namespace cli
