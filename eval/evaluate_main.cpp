// Stand-alone evaluation runner: `magcal_evaluate [--fast | --systematic] [--seeds N] [--no-coupling]`.
// The CLI's `magcal evaluate` calls the same code.
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "evaluation.hpp"

int main(int argc, char** argv) {
  bool fast = false, no_coupling = false, systematic = false;
  int seeds = 5;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--fast") == 0) fast = true, seeds = 2;
    else if (std::strcmp(argv[i], "--no-coupling") == 0) no_coupling = true;
    else if (std::strcmp(argv[i], "--systematic") == 0) systematic = true;
    else if (std::strcmp(argv[i], "--seeds") == 0 && i + 1 < argc) seeds = std::atoi(argv[++i]);
  }
  std::fputs(magcal::eval::run_suite(fast, no_coupling, systematic && !fast, seeds).c_str(), stdout);
  return 0;
}
