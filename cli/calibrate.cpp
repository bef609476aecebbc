// magcal calibrate: file -> parser -> sets per azimuth -> calibrate -> report
// (the work itself is cli/calibrate_file.cpp, shared with magcal batch).
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>

#include "args.hpp"
#include "calibrate_file.hpp"
#include "commands.hpp"
#include "input.hpp"
#include "report_text.hpp"

namespace {

constexpr char kCalibrateCmd[] = "calibrate";  // the command, in its messages

}  // namespace

int run_calibrate(int argc, char** argv) {
  cli::Args a;
  if (const int rc = cli::begin_command(kCalibrateCmd, argc, argv, &a); rc >= 0) return rc;
  std::string err;
  cli::CalibrateSettings settings;
  if (!cli::calibrate_settings_from(a, &settings, &err)) return cli::fail(kCalibrateCmd, err, 2);

  const std::string& input = a.positional[0];
  if (const std::string* out = a.value("out"); out && cli::same_file(input, *out))
    return cli::fail(kCalibrateCmd, *out + ": is the input file; refusing to write the calibration over it", 2);
  cli::ReadHooks hooks;
  hooks.report_rejected_as = kCalibrateCmd;
  cli::FileCalibration cal;
  if (!cli::calibrate_file(input, settings, hooks, &cal, &err)) return cli::fail(kCalibrateCmd, err, cal.stats.exit_code);

  if (const std::string* out = a.value("out"))
    if (!cli::write_text_file(*out, cal.json)) return cli::fail(kCalibrateCmd, *out + ": cannot write: " + std::strerror(errno));
  if (a.has("json")) std::fputs(cal.json.c_str(), stdout);
  else cli::print_report(stdout, input, cal.report);
  return 0;
}
