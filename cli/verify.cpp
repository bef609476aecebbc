// magcal verify: calibration JSON + samples with a reference angle column ->
// the calibrated roll's error against it (magcal::verify), as the core's
// text report or JSON, the same bytes as the Node CLI prints.
#include <cerrno>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "args.hpp"
#include "commands.hpp"
#include "input.hpp"
#include "magcal/verify.hpp"
#include "magcal/verify_fields.hpp"
#include "report_json.hpp"

namespace {

constexpr char kVerifyCmd[] = "verify";  // the command, in its messages

}  // namespace

int run_verify(int argc, char** argv) {
  cli::Args a;
  if (const int rc = cli::begin_command(kVerifyCmd, argc, argv, &a); rc >= 0) return rc;
  std::string err;
  const std::string* cal_path = a.value("calibration");
  if (!cal_path) return cli::fail(kVerifyCmd, "option --calibration FILE.json is required", 2);
  const std::string* reference = a.value("reference");
  if (!reference) return cli::fail(kVerifyCmd, "option --reference COL is required", 2);
  magcal::VerifyOptions o;
  if (const std::string* v = a.value("reference-scale")) {
    if (!cli::to_double("reference-scale", *v, &o.reference_scale, &err)) return cli::fail(kVerifyCmd, err, 2);
    if (o.reference_scale == 0) return cli::fail(kVerifyCmd, "option --reference-scale: must not be 0", 2);
  }
  if (const std::string* v = a.value("reference-offset"))
    if (!cli::to_double("reference-offset", *v, &o.reference_offset_deg, &err)) return cli::fail(kVerifyCmd, err, 2);
  if (const std::string* v = a.value("zero"))
    if (!magcal::parse_verify_zero(v->c_str(), &o.zero))
      return cli::fail(kVerifyCmd, "option --zero: '" + *v + "' is not overall, azimuth or none", 2);
  if (const std::string* v = a.value("bins")) {
    long long bins = 0;
    if (!cli::to_int("bins", *v, 1, magcal::verify_max_bins, &bins, &err)) return cli::fail(kVerifyCmd, err, 2);
    o.bins = static_cast<int>(bins);
  }
  if (const std::string* v = a.value("heading")) {
    if (!cli::to_double("heading", *v, &o.heading_deg, &err)) return cli::fail(kVerifyCmd, err, 2);
    if (const magcal::Error he = magcal::check_heading(o.heading_deg, "--heading"); he.status != magcal::Status::ok)
      return cli::fail(kVerifyCmd, he.message, 2);
  }
  o.fit_correction = a.has("fit-correction");
  if (const magcal::Error e = magcal::validate(o); e.status != magcal::Status::ok) return cli::fail(kVerifyCmd, e.message, 2);
  magcal::ParserOptions po;
  if (!reference->empty() && ((*reference)[0] == '-' || (*reference)[0] == '+'))
    return cli::fail(kVerifyCmd, "option --reference: '" + *reference + "' is neither a 0-based column index nor a column name", 2);
  po.reference = cli::to_column(*reference);
  if (!cli::parser_options_from(a, &po, &err)) return cli::fail(kVerifyCmd, err, 2);

  const std::string* out_path = a.value("out");
  if (out_path && !o.fit_correction)
    return cli::fail(kVerifyCmd, "--out writes the corrected calibration and needs --fit-correction", 2);
  if (out_path && cli::same_file(*out_path, *cal_path))
    return cli::fail(kVerifyCmd, *out_path + ": is the --calibration file; write the corrected one beside it", 2);
  magcal::Calibration calibration;
  if (!cli::read_calibration(kVerifyCmd, *cal_path, &calibration)) return 1;

  const std::string& input = a.positional[0];
  std::vector<double> xy, az, ref, t;
  bool any_time = false;
  auto sink = [&](std::vector<magcal::ParsedSample>& batch) {
    for (const magcal::ParsedSample& s : batch) {
      xy.push_back(s.x);
      xy.push_back(s.y);
      az.push_back(s.azimuth_deg);
      ref.push_back(s.reference);
      t.push_back(s.t);
      any_time = any_time || !std::isnan(s.t);
    }
  };
  cli::InputStats stats;
  if (!cli::read_samples(kVerifyCmd, input, po, sink, &stats)) return 1;
  if (stats.samples == 0) {
    int code = 1;
    const std::string why = cli::no_samples_error(input, stats, &code);
    return cli::fail(kVerifyCmd, why, code);
  }
  magcal::VerifySamples s;
  s.xy = xy.data();
  s.azimuth_deg = stats.has_azimuth ? az.data() : nullptr;
  s.reference = ref.data();
  s.time = any_time ? t.data() : nullptr;
  s.count = ref.size();
  const magcal::Result<magcal::Verification> r = magcal::verify(calibration, s, o);
  if (!r.ok()) return cli::fail(kVerifyCmd, input + ": " + r.error.message + " (" + magcal::status_name(r.error.status) + ")");
  const std::string out = a.has("json") ? magcal::verification_json(r.value, input, *reference)
                                        : magcal::verification_text(r.value, input == "-" ? "<stdin>" : input, *reference);
  std::fputs(out.c_str(), stdout);
  if (out_path) {
    // The report above says why when there is no correction to store.
    const magcal::Result<magcal::Calibration> corrected = magcal::corrected_calibration(calibration, r.value);
    if (!corrected.ok()) return cli::fail(kVerifyCmd, "--out " + *out_path + ": " + corrected.error.message);
    if (!cli::write_text_file(*out_path, magcal_capi::calibration_to_json(corrected.value)))
      return cli::fail(kVerifyCmd, *out_path + ": cannot write: " + std::strerror(errno));
  }
  return 0;
}
