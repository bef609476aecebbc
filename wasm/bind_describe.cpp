// describe(): the core's option and report tables as plain data, for the
// build (js/scripts/describe.mjs). It lives in the simulator's module, which
// the build loads anyway and a page loads only on demand, so the main module
// carries none of it.
#include <emscripten/bind.h>

#include <string>

#include "magcal/batch_summary.hpp"
#include "magcal/limits.hpp"
#include "magcal/option_table.hpp"
#include "magcal/report_fields.hpp"
#include "magcal/stream_parser.hpp"

using emscripten::val;
using namespace magcal;

namespace {

val option_description(const OptionSpec& s) {
  val o = val::object();
  o.set("id", s.id);
  o.set("name", std::string(s.name));
  o.set("js", camel_case(s.name));
  o.set("kind", std::string(option_kind_name(s.kind)));
  o.set("lowest", s.lowest);
  o.set("highest", s.highest);
  o.set("lowestOpen", s.lowest_open);
  o.set("unit", std::string(s.unit));
  val choices = val::array();
  if (s.kind == OptionKind::choice)
    for (int i = static_cast<int>(s.lowest); i <= static_cast<int>(s.highest) + s.hidden_choices; ++i)
      choices.call<void>("push", std::string(s.choice_name(i)));
  o.set("choices", choices);
  o.set("hiddenChoices", s.hidden_choices);
  o.set("inReport", s.in_report);
  o.set("summary", std::string(s.summary));
  return o;
}

val field_description(const ReportField& f) {
  val o = val::object();
  o.set("name", std::string(f.name));
  o.set("js", camel_case(f.name));
  o.set("kind", std::string(field_kind_name(f.kind)));
  o.set("optional", f.optional);
  o.set("unit", std::string(f.unit));
  o.set("summary", std::string(f.summary));
  return o;
}

// The core's option and report tables and the delimiter rule as plain
// data: the build writes them to js/src/generated/description.js, from which
// the JS package's JSON reader and writer and its CLI's delimiter check are
// derived.
val describe_js() {
  val d = val::object();
  val options = val::object();
  for (OptionFamily f : {OptionFamily::calibration, OptionFamily::tracker}) {
    std::size_t n = 0;
    const OptionSpec* specs = option_specs(f, &n);
    val list = val::array();
    for (std::size_t i = 0; i < n; ++i) list.call<void>("push", option_description(specs[i]));
    options.set(f == OptionFamily::tracker ? "tracker" : "calibration", list);
  }
  d.set("options", options);
  for (const bool per_azimuth : {false, true}) {
    std::size_t n = 0;
    const ReportField* fields = per_azimuth ? azimuth_fields(&n) : report_fields(&n);
    val list = val::array();
    for (std::size_t i = 0; i < n; ++i) list.call<void>("push", field_description(fields[i]));
    d.set(per_azimuth ? "azimuth" : "report", list);
  }
  // The parser's delimiter rule as the characters it accepts, for the CLI's
  // --delimiter check (the same rule as the native CLI's).
  std::string delimiters;
  for (int c = 1; c < 256; ++c)
    if (valid_delimiter(static_cast<char>(c))) delimiters += static_cast<char>(c);
  d.set("delimiters", delimiters);
  // The status names by number (magcal/status.hpp), dense from 0, for the
  // package's error codes.
  val statuses = val::array();
  for (int i = 0; i < 256 && std::string(status_name(static_cast<Status>(i))) != "UNKNOWN"; ++i)
    statuses.call<void>("push", std::string(status_name(static_cast<Status>(i))));
  d.set("statuses", statuses);
  // The batch summary's columns (magcal/batch_summary.hpp), for the
  // package's summary rows: one "name js kind documentField element" line
  // each ("-": a column of the run). A string, not objects, appended in
  // place: this module's size is budgeted (js/test/size.test.mjs), and
  // objects or string temporaries here cost 1.4 KB gzip.
  std::size_t n_columns = 0;
  const SummaryColumn* columns = summary_columns(&n_columns);
  std::string summary;
  for (std::size_t i = 0; i < n_columns; ++i) {
    const SummaryColumn& c = columns[i];
    summary.append(c.name).append(" ").append(camel_case(c.name)).append(" ").append(field_kind_name(c.kind));
    summary.append(" ").append(*c.document_field ? c.document_field : "-").append(" ");
    summary.push_back(static_cast<char>('0' + c.element));
    summary.push_back('\n');
  }
  d.set("summaryColumns", summary);
  std::size_t n_status = 0;
  const char* const* unit_statuses = summary_statuses(&n_status);
  summary.clear();
  for (std::size_t i = 0; i < n_status; ++i) summary.append(i ? " " : "").append(unit_statuses[i]);
  d.set("summaryStatuses", summary);
  // The library_version column's value: the version of the core that
  // calibrates (the native CLI's magcal_version()).
  d.set("libraryVersion", MAGCAL_LIBRARY_VERSION);
  // A capture session's caps (magcal/limits.hpp), the capture session's
  // defaults, which the CLIs' session reader enforces.
  val session = val::object();
  session.set("maxSamplesPerAzimuth", static_cast<double>(limits::session_max_samples_per_azimuth));
  session.set("maxTotalSamples", static_cast<double>(limits::session_max_total_samples));
  d.set("session", session);
  return d;
}

}  // namespace

EMSCRIPTEN_BINDINGS(magcal_describe) { emscripten::function("describe", &describe_js); }
