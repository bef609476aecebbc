// magcal.h must compile as C++ (extern "C", no C-only constructs) and link.
#include "magcal.h"

#include <cstdio>
#include <cstring>

int main() {
  magcal_calibration_options o = magcal_calibration_default_options();
  if (std::strcmp(magcal_status_string(MAGCAL_OK), "OK") != 0 || o.max_iterations <= 0) return 1;
  std::printf("magcal %s from C++\n", magcal_version());
  return 0;
}
