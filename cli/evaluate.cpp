// `magcal evaluate`: the seeded accuracy suite of eval/ (every method on every
// simulated scenario), printed as the Markdown table the README shows.
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "commands.hpp"
#include "evaluation.hpp"

int run_evaluate(int argc, char** argv) {
  bool fast = false, no_coupling = false, sweep = false, systematic = false;
  int seeds = 5;
  for (int i = 2; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--help") || !std::strcmp(argv[i], "-h")) {
      std::puts(
          "usage: magcal evaluate [--fast | --systematic] [--seeds N] [--no-coupling | --partial-noise-sweep]\n\n"
          "Runs a fixed, seeded suite of simulated scenarios (clean, typical, strong drift,\n"
          "large hard iron, partial turns, outliers, saturation, few or uneven azimuths,\n"
          "high noise, several turns, near-circular, major axis near y; then captures that\n"
          "break the calibration's assumptions: coloured noise, a wobbling roll axis,\n"
          "pauses, a field distortion, a temperature drift, x/y read skew) through every\n"
          "method and prints one table per scenario. Roll errors are in degrees on held-out\n"
          "turns at azimuths not used for fitting, after one fixed reference offset.\n\n"
          "  --fast     8 scenarios, 2 seeds (the reduced run of the test suite)\n"
          "  --systematic  only the scenarios that break the calibration's assumptions\n"
          "  --seeds N  seeds per scenario (default 5), figures are means over seeds\n"
          "  --no-coupling  every scenario without the axial field coupling, whose\n"
          "             azimuth-dependent offset otherwise sets the no-drift floor\n"
          "  --partial-noise-sweep  instead: the partial-turn arcs (120-270 degrees)\n"
          "             without the coupling at noise 4, 8, 12, 16, 24 and 30 counts");
      return 0;
    }
    if (!std::strcmp(argv[i], "--no-coupling")) {
      no_coupling = true;
    } else if (!std::strcmp(argv[i], "--systematic")) {
      systematic = true;
    } else if (!std::strcmp(argv[i], "--partial-noise-sweep")) {
      sweep = true;
    } else if (!std::strcmp(argv[i], "--fast")) {
      fast = true;
      seeds = 2;
    } else if (!std::strcmp(argv[i], "--seeds") && i + 1 < argc) {
      char* end = nullptr;
      const long v = std::strtol(argv[++i], &end, 10);
      if (*end != '\0' || v < 1 || v > 1000) {
        std::fprintf(stderr, "magcal evaluate: --seeds: '%s' is not a count in [1, 1000]\n", argv[i]);
        return 2;
      }
      seeds = static_cast<int>(v);
    } else {
      std::fprintf(stderr, "magcal evaluate: unknown option '%s' (see --help)\n", argv[i]);
      return 2;
    }
  }
  if (sweep && (fast || no_coupling || systematic)) {
    std::fputs("magcal evaluate: --partial-noise-sweep cannot be combined with --fast, --systematic or --no-coupling\n",
               stderr);
    return 2;
  }
  if (fast && systematic) {
    std::fputs("magcal evaluate: --fast and --systematic cannot be combined\n", stderr);
    return 2;
  }
  if (sweep) {
    const auto rows = magcal::eval::run(magcal::eval::partial_noise_sweep(), magcal::eval::methods(), seeds);
    std::fputs(magcal::eval::format_table(rows).c_str(), stdout);
    std::fputs(magcal::eval::format_prediction_summary(rows).c_str(), stdout);
    return 0;
  }
  std::fputs(magcal::eval::run_suite(fast, no_coupling, systematic, seeds).c_str(), stdout);
  return 0;
}
