// The native CLI's `calibrate` and `apply` commands in process: a fuzzed
// argument vector (option names from the commands' vocabulary plus unknown
// ones, values from a list of awkward spellings or fuzzed strings) and
// fuzzed file contents (the sample file, and for apply the calibration
// JSON). cli/ is compiled into this target unchanged (all of cli/*.cpp but
// main.cpp); its run_calibrate / run_apply are called as main() would.
//
// Safety of the harness itself: every path the CLI may open is one this
// harness wrote, in its own temporary directory (--out and --calibration
// always take those paths; a fuzzed string can never be "-", start with
// "--" or contain '/'), so a run reads no stdin and writes nowhere else.
// stdout goes to /dev/null; stderr is left alone (libFuzzer's
// -close_fd_mask=2 silences it).
//
// Invariants (abort() on violation): no crash or sanitizer report; the exit
// code is 0, 1 or 2; calibrate --out naming the input file fails (it must not
// overwrite its input); with exit code 0 from calibrate --out, the file
// written reads back as a calibration.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "commands.hpp"
#include "fuzz_input.hpp"
#include "magcal.h"

namespace {

std::string g_dir;

void cleanup() {
  if (g_dir.empty()) return;
  for (const char* f : {"/input.csv", "/cal.json", "/out.json"}) std::remove((g_dir + f).c_str());
  rmdir(g_dir.c_str());
}

void init() {
  if (!g_dir.empty()) return;
  char tmpl[] = "/tmp/magcal-fuzz-cli-XXXXXX";
  if (!mkdtemp(tmpl)) fuzz::fail("mkdtemp failed");
  g_dir = tmpl;
  std::atexit(cleanup);
  if (!std::freopen("/dev/null", "w", stdout)) fuzz::fail("cannot redirect stdout");
}

void write_file(const std::string& path, const std::string& text) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) fuzz::fail("cannot write a harness file");
  std::fwrite(text.data(), 1, text.size(), f);
  std::fclose(f);
}

std::string sanitize(std::string s) {
  for (char& ch : s)
    if (ch == '/' || ch == '\0') ch = '_';
  if (s == "-" || s.compare(0, 2, "--") == 0) s.insert(s.begin(), 'v');
  return s;
}

const char* kValues[] = {"0",      "1",       "2",      "-1",    "3",       "1e308",   "-1e308", "nan",
                         "inf",    "-inf",    "1e-320", "0x10",  " 1",      "1,2",     "",       "45",
                         "360",    "361",     "10000",  "10001", "99999999999999999999", "mse", "traditional",
                         "joint",  "lsq",     "direct", "taubin", "geometric", "lsq_origin", "symmetric",
                         "document", "unit",  "mean",   "harmonic", "automatic", "kalman", "window",
                         "x",      "y",       "azimuth_deg", "tab", "space", "comma", "semicolon", ";", ",",
                         "\t",     "180",     "3600",   "3601",  "1e200",   "-0",      "0.5",    "mag_x"};

const char* kCalibrateOpts[] = {"--method", "--fit", "--k-form", "--radius", "--bias", "--document", "--x", "--y",
                                "--azimuth", "--delimiter", "--min-coverage", "--outlier-sigma",
                                "--max-iterations", "--no-outliers", "--no-saturation", "--json", "--out",
                                "--help", "--bogus", "-x", "--", "--x=", "--method=joint", "--radius=1e308"};
const char* kApplyOpts[] = {"--calibration", "--heading", "--x",      "--y",          "--azimuth",
                            "--delimiter",   "--track",   "--track-method", "--track-lag", "--help",
                            "--bogus",       "--heading=1e308", "--track-lag=1e308", "-h", "--calibration"};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  init();
  fuzz::Input in(data, size);
  const bool apply = in.boolean();
  const std::string input = g_dir + "/input.csv", cal = g_dir + "/cal.json", out = g_dir + "/out.json";
  std::remove(out.c_str());

  std::vector<std::string> args = {"magcal", apply ? "apply" : "calibrate"};
  const std::size_t n_args = in.size_in_range(0, 10);
  const std::size_t input_at = in.size_in_range(0, n_args);
  bool wrote_out = false, out_over_input = false;
  for (std::size_t i = 0; i < n_args; ++i) {
    if (i == input_at) args.push_back(input);
    const std::uint8_t sel = in.byte();
    if (sel < 160) {  // a known option, with a value when it takes one
      const std::string opt = apply ? kApplyOpts[sel % (sizeof kApplyOpts / sizeof *kApplyOpts)]
                                    : kCalibrateOpts[sel % (sizeof kCalibrateOpts / sizeof *kCalibrateOpts)];
      args.push_back(opt);
      if (opt == "--out") {
        const bool over = in.byte() < 32;  // sometimes over the input file
        args.push_back(over ? input : out);
        out_over_input = over, wrote_out = !over;  // the last --out counts
      } else if (opt == "--calibration") {
        args.push_back(cal);
      } else if (in.byte() < 200) {
        const std::uint8_t v = in.byte();
        args.push_back(v < 200 ? std::string(kValues[v % (sizeof kValues / sizeof *kValues)]) : sanitize(in.string(12)));
      }
    } else if (sel < 200) {
      args.push_back(kValues[sel % (sizeof kValues / sizeof *kValues)]);
    } else {
      args.push_back(sanitize(in.string(16)));
    }
  }
  if (input_at == n_args) args.push_back(input);
  if (apply && in.byte() < 230) {
    args.push_back("--calibration");
    args.push_back(cal);
  }

  // File contents: for apply a calibration document first (length-prefixed),
  // then the samples; capped so that a run stays fast.
  if (apply) {
    std::string doc;
    if (in.byte() < 128)
      doc = "{\"schema\":\"magcal.calibration\",\"version\":1,\"K\":[[" + std::to_string(in.uniform(-2, 2)) + "," +
            std::to_string(in.uniform(-1, 1)) + "],[" + std::to_string(in.uniform(-1, 1)) + "," +
            std::to_string(in.uniform(-2, 2)) + "]],\"b\":[" + std::to_string(in.uniform(-5000, 5000)) + "," +
            std::to_string(in.uniform(-5000, 5000)) + "]" +
            (in.boolean() ? ",\"azimuth_offset\":{\"m\":[1,2],\"n\":[3,4]}" : "") + "}";
    else
      doc = in.string(300);
    write_file(cal, doc);
  }
  std::string samples = in.rest();
  if (samples.size() > 6000) samples.resize(6000);
  write_file(input, samples);

  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(&a[0]);
  argv.push_back(nullptr);
  const int argc = static_cast<int>(args.size());
  const int rc = apply ? run_apply(argc, argv.data()) : run_calibrate(argc, argv.data());
  std::fflush(stdout);
  std::clearerr(stdout);
  FUZZ_CHECK(rc == 0 || rc == 1 || rc == 2);
  // Issue 19, item 4: writing the output over the input file is refused.
  if (!apply && out_over_input) FUZZ_CHECK(rc != 0);

  // A calibration written with success must read back.
  if (!apply && rc == 0 && wrote_out) {
    std::FILE* f = std::fopen(out.c_str(), "rb");
    if (f) {
      std::string text;
      char buf[4096];
      std::size_t k;
      while ((k = std::fread(buf, 1, sizeof buf, f)) > 0) text.append(buf, k);
      std::fclose(f);
      magcal_calibration* c = nullptr;
      FUZZ_CHECK(magcal_calibration_from_json(text.data(), text.size(), &c) == MAGCAL_OK);
      magcal_calibration_free(c);
    }
  }
  return 0;
}
