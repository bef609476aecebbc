// "Best the data allow": the calibrations an efficient estimator of the
// joint model would return on one capture. The true K and the mean of the
// true centres are an oracle no estimator reaches from noisy or short arcs;
// the Cramér-Rao bound says how close the capture's own samples allow.
#pragma once

#include <cstdint>
#include <vector>

#include "magcal/apply.hpp"
#include "magcal/simulator.hpp"

namespace magcal::eval {

// Draws of (K, b, m, n) from N(truth, J^-1), J the Fisher information of
// the joint model at the true, noise-free sample positions of `fitting`,
// for isotropic Gaussian noise of `noise` counts per axis and a uniform ADC
// step `quantisation`: one det-1 ellipse shape shared by every set, each set
// with its own squared radius, and the centres
// - without `drift`: c(psi) = b + m cos psi + n sin psi, which the capture
//   then obeys exactly (b, m and n drawn);
// - with `drift`: each turn its own centre and its own linear drift within
//   the turn (the simulator's random walk is linear inside a turn, and an
//   estimator that does not know it must estimate it), b the mean of the
//   turn centres as the oracle's, m and n the truth's.
// Samples at or past `saturation` (> 0) carry no information and are left
// out; outliers are not (so a lower bound). Empty when J is singular.
// Deterministic in `seed`.
std::vector<Calibration> cramer_rao_draws(const Simulation& fitting, double noise, double quantisation,
                                          double saturation, bool drift, int draws, std::uint64_t seed);

}  // namespace magcal::eval
