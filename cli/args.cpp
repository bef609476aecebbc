#include "args.hpp"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "errors.hpp"

namespace cli {

bool Args::has(const std::string& name) const {
  for (const auto& f : flags)
    if (f == name) return true;
  return values.count(name) != 0;
}

const std::string* Args::value(const std::string& name) const {
  auto it = values.find(name);
  return it == values.end() ? nullptr : &it->second;
}

bool parse_args(int argc, char** argv, int first, const std::vector<OptionDef>& spec, Args* out,
                std::string* err) {
  for (int i = first; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg == "--") {  // the rest are operands, even when they start with '-'
      for (++i; i < argc; ++i) out->positional.push_back(argv[i]);
      break;
    }
    if (arg == "--help" || arg == "-h") {
      out->help = true;
      continue;
    }
    if (arg.size() < 3 || arg.compare(0, 2, "--") != 0) {
      if (arg.size() > 1 && arg[0] == '-' && !(std::isdigit(static_cast<unsigned char>(arg[1])) || arg[1] == '.')) {
        *err = "unknown option " + arg + " (options are spelled --name)";
        return false;
      }
      out->positional.push_back(arg);
      continue;
    }
    std::string name = arg.substr(2), value;
    bool inline_value = false;
    const auto eq = name.find('=');
    if (eq != std::string::npos) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
      inline_value = true;
    }
    const OptionDef* found = nullptr;
    for (const auto& s : spec)
      if (name == s.name) found = &s;
    if (!found) {
      *err = "unknown option --" + name;
      return false;
    }
    if (!found->takes_value) {
      if (inline_value) {
        *err = "option --" + name + " takes no value";
        return false;
      }
      out->flags.push_back(name);
      continue;
    }
    if (!inline_value) {
      if (i + 1 >= argc) {
        *err = "option --" + name + " needs a value";
        return false;
      }
      value = argv[++i];
    }
    // A second value would silently replace the first (a second --manifest
    // dropping the first's units): every option is given once.
    if (const auto it = out->values.find(name); it != out->values.end()) {
      *err = "option --" + name + " given twice ('" + it->second + "', then '" + value + "')";
      return false;
    }
    out->values[name] = value;
  }
  return true;
}

bool to_double(const std::string& option, const std::string& text, double* out, std::string* err) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(v)) {
    *err = "option --" + option + ": '" + text + "' is not a finite number";
    return false;
  }
  *out = v;
  return true;
}

bool to_int(const std::string& option, const std::string& text, long long lo, long long hi, long long* out,
            std::string* err) {
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE) {
    *err = "option --" + option + ": '" + text + "' is not an integer";
    return false;
  }
  if (v < lo || v > hi) {
    *err = "option --" + option + ": " + text + " is out of range [" + std::to_string(lo) + ", " +
           std::to_string(hi) + "]";
    return false;
  }
  *out = v;
  return true;
}

bool to_u64(const std::string& option, const std::string& text, std::uint64_t* out, std::string* err) {
  errno = 0;
  char* end = nullptr;
  const unsigned long long v = std::strtoull(text.c_str(), &end, 10);
  if (text.empty() || text[0] == '-' || end != text.c_str() + text.size() || errno == ERANGE) {
    *err = "option --" + option + ": '" + text + "' is not a non-negative integer";
    return false;
  }
  *out = v;
  return true;
}

bool to_doubles(const std::string& option, const std::string& text, std::size_t min_count, std::size_t max_count,
                std::vector<double>* out, std::string* err) {
  out->clear();
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    double v;
    if (!to_double(option, item, &v, err)) return false;
    out->push_back(v);
    if (out->size() > max_count) {
      *err = "option --" + option + ": more than " + std::to_string(max_count) + " values";
      return false;
    }
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (out->size() < min_count) {
    *err = "option --" + option + ": needs " + std::to_string(min_count) + " comma-separated values";
    return false;
  }
  return true;
}

magcal::ColumnRef to_column(const std::string& text) {
  magcal::ColumnRef c;
  bool digits = !text.empty() && text.size() < 9;
  for (char ch : text) digits = digits && std::isdigit(static_cast<unsigned char>(ch));
  if (digits) c.index = std::atoi(text.c_str());
  else c.name = text;
  return c;
}

bool to_delimiter(const std::string& text, char* out, std::string* err) {
  if (text == "tab" || text == "\\t") *out = '\t';
  else if (text == "space") *out = ' ';
  else if (text == "comma") *out = ',';
  else if (text == "semicolon") *out = ';';
  else if (text.size() == 1 && text[0] != 0 && magcal::valid_delimiter(text[0]))
    *out = text[0];
  else {
    *err = "option --delimiter: '" + text + "' is not a single separator character (or tab, space, comma, semicolon)";
    return false;
  }
  return true;
}

// "FIRST:LAST" with either side empty (open). Rows are 1-based line numbers
// (at most 2^31 - 1, the C API's bound), times finite numbers.
bool to_range(const std::string& option, const std::string& text, bool rows, double* lo, double* hi, std::string* err) {
  const std::size_t colon = text.find(':');
  if (colon == std::string::npos || text.find(':', colon + 1) != std::string::npos) {
    *err = "option --" + option + ": '" + text + "' is not " + (rows ? "FIRST:LAST" : "T0:T1") + " (either may be empty)";
    return false;
  }
  const std::string side[2] = {text.substr(0, colon), text.substr(colon + 1)};
  double* out[2] = {lo, hi};
  for (int k = 0; k < 2; ++k) {
    if (side[k].empty()) continue;
    if (rows) {
      long long v;
      if (!to_int(option, side[k], 1, 2147483647, &v, err)) return false;
      *out[k] = static_cast<double>(v);
    } else if (!to_double(option, side[k], out[k], err)) {
      return false;
    }
  }
  if (*lo > *hi) {
    *err = "option --" + option + ": " + side[0] + " is after " + side[1];
    return false;
  }
  return true;
}

bool parser_options_from(const Args& a, magcal::ParserOptions* po, std::string* err) {
  for (const auto& [key, ref] : {std::pair{"x", &po->x}, std::pair{"y", &po->y}, std::pair{"azimuth", &po->azimuth}})
    if (const std::string* v = a.value(key)) {
      // "-1" is a mistyped index, not a column name (names start with a letter).
      if (!v->empty() && ((*v)[0] == '-' || (*v)[0] == '+')) {
        *err = std::string("option --") + key + ": '" + *v + "' is neither a 0-based column index nor a column name";
        return false;
      }
      *ref = to_column(*v);
    }
  if (const std::string* v = a.value("delimiter"))
    if (!to_delimiter(*v, &po->delimiter, err)) return false;
  if (const std::string* v = a.value("format"))
    if (!magcal::parse_line_format(v->c_str(), &po->format))
      return *err = "option --format: unknown format '" + *v + "' (" + joined(line_format_names(), ", ") + ")", false;
  if (const std::string* v = a.value("rows")) {
    double lo = 0, hi = 2147483647;
    if (!to_range("rows", *v, true, &lo, &hi, err)) return false;
    po->first_line = static_cast<std::uint64_t>(lo);
    po->last_line = static_cast<std::uint64_t>(hi);
  }
  if (const std::string* v = a.value("time"))
    if (!to_range("time", *v, false, &po->time_min, &po->time_max, err)) return false;
  if (const std::string* v = a.value("time-column")) {
    if (!v->empty() && ((*v)[0] == '-' || (*v)[0] == '+'))
      return *err = "option --time-column: '" + *v + "' is neither a 0-based column index nor a column name", false;
    po->time = to_column(*v);
  }
  const magcal::Error e = magcal::validate(*po);
  if (e.status != magcal::Status::ok) return *err = e.message, false;
  return true;
}

int begin_command(const char* cmd, int argc, char** argv, Args* a) {
  const CommandDef* def = find_command(cmd);
  if (!def) return fail(cmd, "not a command of this CLI", 2);  // a dispatch table out of step with the definition
  reset_error_state();
  // --errors first, so that a usage error is reported in the form asked for.
  for (int i = 2; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--") break;
    if (arg == "--errors=json" || (arg == "--errors" && i + 1 < argc && std::string(argv[i + 1]) == "json"))
      set_error_format(ErrorFormat::json);
  }
  std::string err;
  if (!parse_args(argc, argv, 2, def->options, a, &err)) return fail(cmd, err + "\n" + def->usage, 2);
  if (const std::string* v = a->value("errors"); v && *v != "text" && *v != "json")
    return fail(cmd, "option --errors: '" + *v + "' is not text or json", 2);
  // Paths the command reads or writes: an error message that starts with
  // one is about that file (--errors json puts it in "file").
  for (const OptionDef& o : def->options)
    if (const std::string* v = a->value(o.name); v && o.file) note_file(*v);
  if (def->operand_file)
    for (const std::string& p : a->positional) note_file(p);
  if (a->help) {
    std::fputs(def->usage.c_str(), stdout);
    return 0;
  }
  const std::size_t operands = static_cast<std::size_t>(def->operands);
  if (def->operands_variadic) {
    if (a->positional.size() < operands)
      return fail(cmd, "expected at least " + std::to_string(operands) + " operands\n" + def->usage, 2);
  } else if (a->positional.size() != operands) {
    if (operands == 0) return fail(cmd, "unexpected argument '" + a->positional[0] + "'", 2);
    return fail(cmd, "expected one " + def->operand_name + "\n" + def->usage, 2);
  }
  return -1;
}

}  // namespace cli
