/* Simulate, calibrate, print: the whole C API path from an installed package. */
#include <stdio.h>
#include <string.h>

#include <magcal.h>

int main(void) {
  magcal_sim_options so = magcal_sim_default_options();
  magcal_simulation* sim = NULL;
  magcal_report* r = NULL;
  const double *xy, *az;
  const size_t* counts;
  size_t n = 0;
  double K[4], b[2];
  if (strcmp(magcal_version(), "0.0.0") == 0 || magcal_version_number() != MAGCAL_VERSION_NUMBER) {
    fprintf(stderr, "header and library versions differ: %s\n", magcal_version());
    return 1;
  }
  if (magcal_simulate(&so, &sim) != MAGCAL_OK || magcal_simulation_data(sim, &xy, &counts, &az, &n) != MAGCAL_OK ||
      magcal_calibrate(xy, counts, az, n, NULL, &r) != MAGCAL_OK) {
    fprintf(stderr, "failed: %s\n", magcal_last_error());
    return 1;
  }
  magcal_report_K(r, K);
  magcal_report_b(r, b);
  printf("magcal %s: b = [%.2f %.2f], K = [%.4f %.4f; %.4f %.4f]\n", magcal_version(), b[0], b[1], K[0], K[1], K[2],
         K[3]);
  magcal_report_free(r);
  magcal_simulation_free(sim);
  return 0;
}
