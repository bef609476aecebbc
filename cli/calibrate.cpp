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
#include "commands.hpp"
#include "input.hpp"
#include "report_json.hpp"
#include "report_text.hpp"

namespace {

const char* kUsage =
    "usage: magcal calibrate INPUT [options]\n"
    "Calibrates from samples grouped by azimuth (INPUT '-' reads stdin).\n"
    "  --method mse|traditional|joint     multi-azimuth method (default joint)\n"
    "  --fit lsq|direct|taubin|geometric|lsq_origin   per-azimuth ellipse fit (default geometric)\n"
    "  --k-form document|symmetric        form of K (default symmetric)\n"
    "  --radius unit|mean|VALUE           calibrated circle radius (default mean)\n"
    "  --bias mean|harmonic|automatic     how b is formed from the centres (default automatic)\n"
    "  --document                         start from the source document's settings\n"
    "  --x COL --y COL --azimuth COL      columns by header name or 0-based index\n"
    "  --delimiter C                      separator (or tab, space, comma, semicolon); default: detect\n"
    "  --min-coverage DEG                 minimum arc per set (default 90)\n"
    "  --outlier-sigma S                  outlier threshold in robust sigmas (default 5)\n"
    "  --max-iterations N                 geometric/joint refinement limit (default 100)\n"
    "  --no-outliers                      keep outliers\n"
    "  --no-saturation                    keep clipped samples\n"
    "  --out FILE.json                    write the calibration JSON\n"
    "  --json                             print the JSON to stdout instead of the text report\n";

const std::vector<cli::OptionSpec> kSpec = {
    {"method", true},        {"fit", true},         {"k-form", true},        {"radius", true},
    {"bias", true},          {"document", false},   {"x", true},             {"y", true},
    {"azimuth", true},       {"delimiter", true},   {"min-coverage", true},  {"outlier-sigma", true},
    {"max-iterations", true}, {"no-outliers", false}, {"no-saturation", false}, {"out", true},
    {"json", false}};

bool bad(std::string* err, std::string message) {
  *err = std::move(message);
  return false;
}

bool options_from(const cli::Args& a, magcal::CalibrationOptions* o, std::string* err) {
  if (a.has("document")) *o = magcal::document_options();
  if (const std::string* v = a.value("method"))
    if (!magcal::parse_method(v->c_str(), &o->method)) return bad(err, "option --method: unknown method '" + *v + "'");
  if (const std::string* v = a.value("fit"))
    if (!magcal::parse_fit_method(v->c_str(), &o->fit)) return bad(err, "option --fit: unknown fit '" + *v + "'");
  if (const std::string* v = a.value("k-form"))
    if (!magcal::parse_k_form(v->c_str(), &o->k_form)) return bad(err, "option --k-form: unknown form '" + *v + "'");
  if (const std::string* v = a.value("radius")) {
    if (*v == "unit") o->radius = magcal::RadiusMode::unit;
    else if (*v == "mean") o->radius = magcal::RadiusMode::mean;
    else {
      if (!cli::to_double("radius", *v, &o->reference_radius, err)) return bad(err, *err + " (or unit, mean)");
      if (o->reference_radius <= 0) return bad(err, "option --radius: " + *v + " must be > 0");
      o->radius = magcal::RadiusMode::reference;
    }
  }
  if (const std::string* v = a.value("bias")) {
    if (!magcal_capi::parse_bias(*v, &o->bias))
      return bad(err, "option --bias: unknown model '" + *v + "' (mean, harmonic, automatic)");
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

// Any set may hold every sample of the file, so each new set reserves room
// for the whole file's samples, estimated from the bytes read so far.
// Reserved pages are never touched unless filled, so this costs address
// space, not memory, and the samples are written once instead of copied at
// each doubling (on an 11 MB capture the copies and their page faults cost
// more than the parsing). Best effort: a refused reservation just grows.
static void reserve_for_input(const cli::InputStats& stats, std::size_t samples_so_far, std::vector<double>* xy) {
  if (stats.input_bytes == 0 || stats.bytes_read == 0 || samples_so_far == 0) return;
  const double estimate = double(stats.input_bytes) / double(stats.bytes_read) * double(samples_so_far) * 1.05 + 1024;
  const double cap = double(std::size_t(1) << 28);  // 268 M samples, 4 GiB of address space
  try {
    xy->reserve(2 * static_cast<std::size_t>(std::min(estimate, cap)));
  } catch (const std::exception&) {
  }
}

int run_calibrate(int argc, char** argv) {
  const char* cmd = "calibrate";
  cli::Args a;
  std::string err;
  if (const int rc = cli::begin_command(cmd, argc, argv, kSpec, kUsage, 1, &a); rc >= 0) return rc;
  magcal::CalibrationOptions opt;
  magcal::ParserOptions po;
  if (!options_from(a, &opt, &err) || !cli::parser_options_from(a, &po, &err)) return cli::fail(cmd, err, 2);

  const std::string& input = a.positional[0];
  // Grouped as the batches arrive, exactly as magcal::group_by_azimuth does
  // (sets in order of first appearance, a missing azimuth counts as 0), so
  // the whole input never sits in memory twice: on an 11 MB capture the
  // intermediate ParsedSample copy cost more than the parsing.
  magcal::SampleSets sets;
  std::map<double, std::size_t> index;
  std::size_t n_samples = 0, last_set = 0;
  double last_az = std::numeric_limits<double>::quiet_NaN();
  cli::InputStats stats;
  auto sink = [&](std::vector<magcal::ParsedSample>& batch) {
    for (const magcal::ParsedSample& s : batch) {
      const double az = std::isnan(s.azimuth_deg) ? 0.0 : s.azimuth_deg;
      if (!(az == last_az)) {  // std::map's key equality, as in group_by_azimuth
        auto it = index.find(az);
        if (it == index.end()) {
          it = index.emplace(az, sets.azimuth_deg.size()).first;
          sets.azimuth_deg.push_back(az);
          sets.xy.emplace_back();
          reserve_for_input(stats, n_samples + batch.size(), &sets.xy.back());
        }
        last_set = it->second;
        last_az = az;
      }
      sets.xy[last_set].push_back(s.x);
      sets.xy[last_set].push_back(s.y);
    }
    n_samples += batch.size();
  };
  if (!cli::read_samples(cmd, input, po, sink, &stats)) return 1;
  if (n_samples == 0) return cli::fail(cmd, input + ": no samples read");

  std::vector<magcal::AzimuthInput> in(sets.xy.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    in[i].azimuth_deg = sets.azimuth_deg[i];
    in[i].points.xy = sets.xy[i].data();
    in[i].points.count = sets.xy[i].size() / 2;
  }
  const magcal::Result<magcal::CalibrationReport> r = magcal::calibrate(in, opt);
  if (!r.ok())
    return cli::fail(cmd, input + ": " + r.error.message + " (" + magcal::status_name(r.error.status) + ")");

  const std::string json = magcal_capi::report_to_json(r.value);
  if (const std::string* out = a.value("out"))
    if (!write_file(*out, json)) return cli::fail(cmd, *out + ": cannot write: " + std::strerror(errno));
  if (a.has("json")) std::fputs(json.c_str(), stdout);
  else cli::print_report(stdout, input, stats, r.value);
  return 0;
}
