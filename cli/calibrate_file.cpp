#include "calibrate_file.hpp"

#include <climits>
#include <utility>
#include <vector>

#include "errors.hpp"
#include "magcal/option_table.hpp"
#include "report_json.hpp"
#include "session_input.hpp"

namespace cli {
namespace {

// The core's one message form, "option NAME: ...", as the flag typed.
std::string as_flag(const OptionDef& d, const magcal::OptionSpec& spec, const std::string& message) {
  const std::string core = std::string("option ") + spec.name + ":";
  const std::string rest = message.rfind(core, 0) == 0 ? message.substr(core.size()) : " " + message;
  return "option --" + d.name + ":" + rest;
}

const magcal::OptionSpec* table_option(const std::string& name) {
  return name.empty() ? nullptr : magcal::find_option(magcal::OptionFamily::calibration, name.c_str());
}

bool store(const OptionDef& d, const magcal::OptionSpec& spec, double value, magcal::CalibrationOptions* o,
           std::string* err) {
  const magcal::Error e = magcal::set_option(*o, spec, value);
  return e.status == magcal::Status::ok || bad(err, as_flag(d, spec, e.message));
}

// A value that names none of the choice's names: a number for
// number_option, with the choice set to number_choice (--radius 1000).
bool store_number(const OptionDef& d, const magcal::OptionSpec& spec, const std::string& text,
                  magcal::CalibrationOptions* o, std::string* err) {
  const magcal::OptionSpec* number = table_option(d.number_option);
  int choice = 0;
  if (!number || magcal::choice_from_name(spec, d.number_choice, &choice).status != magcal::Status::ok)
    return bad(err, "option --" + d.name + ": the definition names no option '" + d.number_option + "' or choice '" +
                        d.number_choice + "'");
  double value = 0;
  if (!to_double(d.name, text, &value, err)) {
    std::string others;
    for (int i = static_cast<int>(spec.lowest); i <= static_cast<int>(spec.highest); ++i)
      if (i != choice) others += (others.empty() ? "" : ", ") + std::string(spec.choice_name(i));
    return bad(err, *err + " (or " + others + ")");
  }
  return store(d, spec, choice, o, err) && store(d, *number, value, o, err);
}

// One command-line option through the core's option table: a choice by
// its public name, a number checked by the table's range, a flag's value.
bool from_table(const OptionDef& d, const Args& a, magcal::CalibrationOptions* o, std::string* err) {
  const magcal::OptionSpec* spec = table_option(d.option);
  if (!spec) return bad(err, "option --" + d.name + ": the definition names no calibration option '" + d.option + "'");
  if (!a.has(d.name)) return true;
  if (d.has_set_to) return store(d, *spec, d.set_to, o, err);
  const std::string& text = *a.value(d.name);
  if (spec->kind == magcal::OptionKind::choice) {
    int value = 0;
    const magcal::Error e =
        text == d.number_choice ? magcal::Error{magcal::Status::invalid_argument, ""} : magcal::choice_from_name(*spec, text, &value);
    if (e.status == magcal::Status::ok) return store(d, *spec, value, o, err);
    if (!d.number_option.empty()) return store_number(d, *spec, text, o, err);
    return bad(err, as_flag(d, *spec, e.message));
  }
  if (spec->kind == magcal::OptionKind::integer) {
    long long n = 0;
    if (!to_int(d.name, text, LLONG_MIN, LLONG_MAX, &n, err)) return false;
    return store(d, *spec, static_cast<double>(n), o, err);
  }
  double value = 0;
  return to_double(d.name, text, &value, err) && store(d, *spec, value, o, err);
}

// Every option of `calibrate` that names a table row (batch's are a subset
// of them); --document first, the preset the others change.
bool options_from(const Args& a, magcal::CalibrationOptions* o, std::string* err) {
  if (a.has("document")) *o = magcal::document_options();
  for (const OptionDef& d : find_command("calibrate")->options)
    if (!d.option.empty() && !from_table(d, a, o, err)) return false;
  const magcal::Error e = magcal::validate(*o);
  if (e.status != magcal::Status::ok) return bad(err, e.message);
  return true;
}

}  // namespace

bool calibrate_settings_from(const Args& a, CalibrateSettings* s, std::string* err) {
  if (!options_from(a, &s->options, err) || !parser_options_from(a, &s->parser, err)) return false;
  const std::string* sets_by = a.value("sets");
  if (sets_by && *sets_by != "azimuth" && *sets_by != "turns")
    return bad(err, "option --sets: unknown value '" + *sets_by + "' (azimuth, turns)");
  s->by_turns = sets_by && *sets_by == "turns";
  return true;
}

namespace {

// A capture session (cli/session_input.hpp): its selected sets, without
// line counts, since nothing was parsed as text.
bool calibrate_session(const std::string& input, const CalibrateSettings& s, FileCalibration* out, std::string* err) {
  SessionSets sets;
  if (!read_session(input, &sets, err)) return bad(err, input + ": " + *err);
  std::vector<magcal::AzimuthInput> in(sets.xy.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    in[i].azimuth_deg = sets.azimuth_deg[i];
    in[i].points.xy = sets.xy[i].data();
    in[i].points.count = sets.xy[i].size() / 2;
    out->stats.samples += in[i].points.count;
  }
  out->stats.has_azimuth = true;
  if (out->stats.samples == 0) return bad(err, input + ": no samples read");
  magcal::Result<magcal::CalibrationReport> r = magcal::calibrate(in, s.options);
  if (!r.ok()) return bad(err, input + ": " + r.error.message + " (" + magcal::status_name(r.error.status) + ")");
  out->json = magcal_capi::report_to_json(r.value);
  out->report = std::move(r.value);
  return true;
}

}  // namespace

bool calibrate_file(const std::string& input, const CalibrateSettings& s, const ReadHooks& hooks, FileCalibration* out,
                    std::string* err) {
  if (looks_like_session(input)) return calibrate_session(input, s, out, err);
  // Grouped as the batches arrive (the core's SetGrouper, with its cap on
  // sets), so the whole input never sits in memory twice.
  // --sets turns needs the whole log in order: the samples are kept instead.
  magcal::SetGrouper grouper(magcal::limits::max_sets, false);
  magcal::Error group_error;
  std::size_t n_samples = 0;
  std::vector<magcal::ParsedSample> all;
  InputStats& stats = out->stats;
  auto sink = [&](std::vector<magcal::ParsedSample>& batch) {
    if (s.by_turns) all.insert(all.end(), batch.begin(), batch.end());
    else if (group_error.status == magcal::Status::ok) group_error = grouper.add(batch.data(), batch.size());
    n_samples += batch.size();
  };
  if (!read_samples(input, s.parser, sink, &stats, hooks, err)) return false;
  if (group_error.status != magcal::Status::ok)
    return bad(err, input + ": " + group_error.message + " (" + magcal::status_name(group_error.status) + ")");
  if (n_samples == 0) return bad(err, no_samples_error(input, stats, &stats.exit_code));
  magcal::SampleSets turns;
  if (s.by_turns) {
    magcal::Result<magcal::SampleSets> t = magcal::split_turns(all);
    if (!t.ok()) return bad(err, input + ": " + t.error.message + " (" + magcal::status_name(t.error.status) + ")");
    turns = std::move(t.value);
    all = {};
  }
  grouper.name_labels(stats.labels);
  const magcal::SampleSets& sets = s.by_turns ? turns : grouper.sets();

  std::vector<magcal::AzimuthInput> in(sets.xy.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    in[i].azimuth_deg = sets.azimuth_deg[i];
    in[i].points.xy = sets.xy[i].data();
    in[i].points.count = sets.xy[i].size() / 2;
    in[i].label = sets.label[i];
    in[i].first_line = sets.first_line[i];
    in[i].last_line = sets.last_line[i];
  }
  magcal::Result<magcal::CalibrationReport> r = magcal::calibrate(in, s.options, stats.counts);
  if (!r.ok()) return bad(err, input + ": " + r.error.message + " (" + magcal::status_name(r.error.status) + ")");
  out->json = magcal_capi::report_to_json(r.value);
  out->report = std::move(r.value);
  return true;
}

}  // namespace cli
