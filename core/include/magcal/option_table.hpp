// Every calibration and tracker option, described once: its pinned
// parameter number, its name, its kind, its valid range, its unit and a
// one-line summary. validate(), the C API's parameters (magcal_options_set
// and magcal_param_bounds), the JSON writer, the Embind layer and the JS
// package (through the description the wasm build writes) all read this
// table, so an option added here reaches every layer with its checks.
//
// Thread safety: the table is immutable static data. Untrusted input: every
// value goes through check_option() before it is stored.
#pragma once

#include <cstddef>
#include <string>

#include "magcal/calibration.hpp"
#include "magcal/status.hpp"
#include "magcal/tracker.hpp"

namespace magcal {

// Which options struct a parameter belongs to.
enum class OptionFamily : int { calibration = 0, tracker = 1 };

enum class OptionKind : int {
  choice = 0,   // an enum: integer values lowest..highest, each with a name
  flag = 1,     // 0 or 1
  integer = 2,  // whole numbers in [lowest, highest]
  real = 3,     // finite numbers in [lowest, highest] (or (lowest, highest] when lowest_open)
};
const char* option_kind_name(OptionKind k) noexcept;  // "choice", "flag", "integer", "real"

struct OptionSpec {
  // The C API's parameter number: pinned (calibration 100.., tracker 200..),
  // never renumbered or reused, so a program built against an older header
  // sets the same option on a newer library.
  int id;
  OptionFamily family;
  const char* name;  // snake_case: the JSON key and the C name; JS uses its camelCase
  OptionKind kind;
  double lowest, highest;  // the valid range (choice: of the values users may pick)
  bool lowest_open;        // the range excludes lowest (e.g. outlier_sigma > 0)
  // Choice values past `highest` that only the core's own tests and the
  // evaluation use (KForm::document_raw); validate() accepts them, the
  // public layers do not offer them.
  int hidden_choices;
  const char* unit;  // "deg", "sigma", "counts", "samples", "" (a ratio or a count)
  const char* (*choice_name)(int value);  // choice: the name of each value; else nullptr
  bool in_report;    // written into a report's "options" (compute_uncertainty is not)
  // The option is checked only when this holds (reference_radius: only with
  // radius = reference); nullptr: always.
  bool (*applies)(const void* options);
  const char* summary;
  // Access to the field in the family's options struct.
  double (*get)(const void* options);
  void (*set)(void* options, double value);
};

// The family's options in their documented order; *count gets their number.
const OptionSpec* option_specs(OptionFamily family, std::size_t* count) noexcept;
// nullptr when no option has this id (or, for the name form, this snake_case
// or camelCase name in the family).
const OptionSpec* find_option(int id) noexcept;
const OptionSpec* find_option(OptionFamily family, const char* name) noexcept;

// The option's name in the JS layer: snake_case to camelCase ("k_form" ->
// "kForm", "K_stderr" -> "KStderr").
std::string camel_case(const char* snake_name);

// The one range rule: ok, or invalid_argument "option NAME: must be ...".
// hidden_ok: also accept a choice's hidden values (validate() does; the
// public setters do not).
Error check_option(const OptionSpec& spec, double value, bool hidden_ok = false);
// The range as text, for messages and help: "[0, 360]", "> 0", "mean, unit, reference".
std::string option_range_text(const OptionSpec& spec);
// A choice option's value from its public name (hidden choices refused):
// ok, or invalid_argument "option NAME: unknown value 'TEXT' (a, b, c)", the
// one check and message behind every surface that takes names (JS, Python,
// C's magcal_param_choice).
Error choice_from_name(const OptionSpec& spec, const std::string& name, int* value);

// Reads and writes one option of a struct of the spec's family (the caller
// passes the matching struct; set_option checks the value first, hidden
// choices refused).
double get_option(const CalibrationOptions& o, const OptionSpec& spec);
double get_option(const TrackerOptions& o, const OptionSpec& spec);
Error set_option(CalibrationOptions& o, const OptionSpec& spec, double value);
Error set_option(TrackerOptions& o, const OptionSpec& spec, double value);

}  // namespace magcal
