// magcal calibrate: file -> parser -> sets per azimuth -> calibrate -> report.
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <limits>
#include <map>
#include <cstdio>
#include <cstring>
#include <exception>
#include <vector>

#include "args.hpp"
#include "magcal/option_table.hpp"
#include "commands.hpp"
#include "input.hpp"
#include "report_json.hpp"
#include "report_text.hpp"

namespace {

constexpr char cmd[] = "calibrate";  // the command, in its messages

bool bad(std::string* err, std::string message) {
  *err = std::move(message);
  return false;
}

// An enum option by the core's option table: its public names only (a
// hidden choice, k_form document_raw, is for the core's own tests), in the
// table's order, as the Node CLI takes them (optionNames) and as
// cli/commands.json lists them (js/test/cli-definition.test.mjs checks all three).
bool choice(const cli::Args& a, const char* flag, const char* option, const char* what, magcal::CalibrationOptions* o,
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

bool options_from(const cli::Args& a, magcal::CalibrationOptions* o, std::string* err) {
  if (a.has("document")) *o = magcal::document_options();
  if (!choice(a, "method", "method", "method", o, err) || !choice(a, "fit", "fit", "fit", o, err) ||
      !choice(a, "k-form", "k_form", "form", o, err) || !choice(a, "bias", "bias", "model", o, err))
    return false;
  if (const std::string* v = a.value("radius")) {
    if (*v == "unit") o->radius = magcal::RadiusMode::unit;
    else if (*v == "mean") o->radius = magcal::RadiusMode::mean;
    else {
      if (!cli::to_double("radius", *v, &o->reference_radius, err)) return bad(err, *err + " (or unit, mean)");
      if (o->reference_radius <= 0) return bad(err, "option --radius: " + *v + " must be > 0");
      o->radius = magcal::RadiusMode::reference;
    }
  }
  if (const std::string* v = a.value("min-coverage")) {
    if (!cli::to_double("min-coverage", *v, &o->min_coverage_deg, err)) return false;
    if (o->min_coverage_deg < 0 || o->min_coverage_deg > 360)
      return bad(err, "option --min-coverage: " + *v + " is out of range [0, 360]");
  }
  if (const std::string* v = a.value("outlier-sigma")) {
    if (!cli::to_double("outlier-sigma", *v, &o->outlier_sigma, err)) return false;
    if (o->outlier_sigma <= 0) return bad(err, "option --outlier-sigma: " + *v + " must be > 0");
  }
  if (const std::string* v = a.value("max-iterations")) {
    long long n;
    if (!cli::to_int("max-iterations", *v, 1, 10000, &n, err)) return false;
    o->max_iterations = static_cast<int>(n);
  }
  if (a.has("no-outliers")) o->reject_outliers = false;
  if (a.has("no-saturation")) o->exclude_saturated = false;
  const magcal::Error e = magcal::validate(*o);
  if (e.status != magcal::Status::ok) return bad(err, e.message);
  return true;
}

bool write_file(const std::string& path, const std::string& text) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return false;
  const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  return std::fclose(f) == 0 && ok;
}

}  // namespace

int run_calibrate(int argc, char** argv) {
  cli::Args a;
  if (const int rc = cli::begin_command(cmd, argc, argv, &a); rc >= 0) return rc;
  std::string err;
  magcal::CalibrationOptions opt;
  magcal::ParserOptions po;
  if (!options_from(a, &opt, &err) || !cli::parser_options_from(a, &po, &err)) return cli::fail(cmd, err, 2);
  const std::string* sets_by = a.value("sets");
  if (sets_by && *sets_by != "azimuth" && *sets_by != "turns")
    return cli::fail(cmd, "option --sets: unknown value '" + *sets_by + "' (azimuth, turns)", 2);
  const bool by_turns = sets_by && *sets_by == "turns";

  const std::string& input = a.positional[0];
  if (const std::string* out = a.value("out"); out && cli::same_file(input, *out))
    return cli::fail(cmd, *out + ": is the input file; refusing to write the calibration over it", 2);
  // Grouped as the batches arrive (the core's SetGrouper, with its cap on
  // sets), so the whole input never sits in memory twice.
  // --sets turns needs the whole log in order: the samples are kept instead.
  magcal::SetGrouper grouper(magcal::limits::max_sets, false);
  magcal::Error group_error;
  std::size_t n_samples = 0;
  std::vector<magcal::ParsedSample> all;
  cli::InputStats stats;
  auto sink = [&](std::vector<magcal::ParsedSample>& batch) {
    if (by_turns) all.insert(all.end(), batch.begin(), batch.end());
    else if (group_error.status == magcal::Status::ok) group_error = grouper.add(batch.data(), batch.size());
    n_samples += batch.size();
  };
  if (!cli::read_samples(cmd, input, po, sink, &stats)) return stats.exit_code;
  if (group_error.status != magcal::Status::ok)
    return cli::fail(cmd, input + ": " + group_error.message + " (" + magcal::status_name(group_error.status) + ")");
  if (n_samples == 0) return cli::fail(cmd, input + ": no samples read");
  magcal::SampleSets turns;
  if (by_turns) {
    magcal::Result<magcal::SampleSets> t = magcal::split_turns(all);
    if (!t.ok()) return cli::fail(cmd, input + ": " + t.error.message + " (" + magcal::status_name(t.error.status) + ")");
    turns = std::move(t.value);
    all = {};
  }
  grouper.name_labels(stats.labels);
  const magcal::SampleSets& sets = by_turns ? turns : grouper.sets();

  std::vector<magcal::AzimuthInput> in(sets.xy.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    in[i].azimuth_deg = sets.azimuth_deg[i];
    in[i].points.xy = sets.xy[i].data();
    in[i].points.count = sets.xy[i].size() / 2;
    in[i].label = sets.label[i];
    in[i].first_line = sets.first_line[i];
    in[i].last_line = sets.last_line[i];
  }
  const magcal::Result<magcal::CalibrationReport> r = magcal::calibrate(in, opt, stats.counts);
  if (!r.ok())
    return cli::fail(cmd, input + ": " + r.error.message + " (" + magcal::status_name(r.error.status) + ")");

  const std::string json = magcal_capi::report_to_json(r.value);
  if (const std::string* out = a.value("out"))
    if (!write_file(*out, json)) return cli::fail(cmd, *out + ": cannot write: " + std::strerror(errno));
  if (a.has("json")) std::fputs(json.c_str(), stdout);
  else cli::print_report(stdout, input, r.value);
  return 0;
}
