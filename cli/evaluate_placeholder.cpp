// Weak stand-in so the CLI links before cli/evaluate.cpp exists; a strong
// run_evaluate there replaces it at link time. Delete this file then.
#include <cstdio>

#include "commands.hpp"

__attribute__((weak)) int run_evaluate(int, char**) {
  std::fputs("magcal evaluate: not available in this build\n", stderr);
  return 2;
}
