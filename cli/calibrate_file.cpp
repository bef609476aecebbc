#include "calibrate_file.hpp"

#include <utility>
#include <vector>

#include "magcal/option_table.hpp"
#include "preset_input.hpp"
#include "report_json.hpp"

namespace cli {
namespace {

bool bad(std::string* err, std::string message) {
  *err = std::move(message);
  return false;
}

// An enum option by the core's option table: its public names only (a
// hidden choice, k_form document_raw, is for the core's own tests), in the
// table's order, as the Node CLI takes them (optionNames) and as
// cli/commands.json lists them (js/test/cli-definition.test.mjs checks all three).
bool choice(const Args& a, const char* flag, const char* option, const char* what, magcal::CalibrationOptions* o,
            std::string* err) {
  const std::string* v = a.value(flag);
  if (!v) return true;
  const magcal::OptionSpec* spec = magcal::find_option(magcal::OptionFamily::calibration, option);
  for (int i = static_cast<int>(spec->lowest); i <= static_cast<int>(spec->highest); ++i)
    if (*v == spec->choice_name(i)) {
      const magcal::Error e = magcal::set_option(*o, *spec, i);
      return e.status == magcal::Status::ok || bad(err, e.message);
    }
  return bad(err, std::string("option --") + flag + ": unknown " + what + " '" + *v + "' (" +
                      magcal::option_range_text(*spec) + ")");
}

bool options_from(const Args& a, magcal::CalibrationOptions* o, std::string* err) {
  if (a.has("document")) *o = magcal::document_options();
  if (!choice(a, "method", "method", "method", o, err) || !choice(a, "fit", "fit", "fit", o, err) ||
      !choice(a, "k-form", "k_form", "form", o, err) || !choice(a, "bias", "bias", "model", o, err))
    return false;
  if (const std::string* v = a.value("radius")) {
    if (*v == "unit") o->radius = magcal::RadiusMode::unit;
    else if (*v == "mean") o->radius = magcal::RadiusMode::mean;
    else {
      if (!to_double("radius", *v, &o->reference_radius, err)) return bad(err, *err + " (or unit, mean)");
      if (o->reference_radius <= 0) return bad(err, "option --radius: " + *v + " must be > 0");
      o->radius = magcal::RadiusMode::reference;
    }
  }
  if (const std::string* v = a.value("min-coverage")) {
    if (!to_double("min-coverage", *v, &o->min_coverage_deg, err)) return false;
    if (o->min_coverage_deg < 0 || o->min_coverage_deg > 360)
      return bad(err, "option --min-coverage: " + *v + " is out of range [0, 360]");
  }
  if (const std::string* v = a.value("outlier-sigma")) {
    if (!to_double("outlier-sigma", *v, &o->outlier_sigma, err)) return false;
    if (o->outlier_sigma <= 0) return bad(err, "option --outlier-sigma: " + *v + " must be > 0");
  }
  if (const std::string* v = a.value("max-iterations")) {
    long long n;
    if (!to_int("max-iterations", *v, 1, 10000, &n, err)) return false;
    o->max_iterations = static_cast<int>(n);
  }
  if (a.has("no-outliers")) o->reject_outliers = false;
  if (a.has("no-offset-model")) o->offset_model = false;
  if (a.has("no-centre-drift")) o->centre_drift = false;
  if (a.has("no-saturation")) o->exclude_saturated = false;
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

// A session read by the Node CLI (cli/preset_input.hpp): its sets as given,
// without line counts, since nothing was parsed as text.
bool calibrate_preset(const std::string& input, const PresetInput& p, const CalibrateSettings& s, FileCalibration* out,
                      std::string* err) {
  if (!p.error.empty()) return bad(err, input + ": " + p.error);
  std::vector<magcal::AzimuthInput> in(p.xy.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    in[i].azimuth_deg = p.azimuth_deg[i];
    in[i].points.xy = p.xy[i].data();
    in[i].points.count = p.xy[i].size() / 2;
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
  if (const PresetInput* p = find_preset_input(input)) return calibrate_preset(input, *p, s, out, err);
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
