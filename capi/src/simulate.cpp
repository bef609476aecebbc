// The simulator handle: data with ground truth, for examples and tests.
#include <cstring>
#include <memory>

#include "boundary.hpp"

using namespace magcal_capi;

extern "C" {

magcal_sim_options magcal_sim_default_options(void) {
  magcal_sim_options o;
  std::memset(&o, 0, sizeof o);
  try {
    const magcal::SimOptions d;
    o.seed = d.seed;
    o.azimuths_deg = nullptr;
    o.n_azimuths = 0;
    o.turns_per_azimuth = d.turns_per_azimuth;
    o.samples_per_turn = d.samples_per_turn;
    o.sample_rate_hz = d.sample_rate_hz;
    o.field_horizontal = d.field_horizontal;
    o.field_vertical = d.field_vertical;
    o.scale_x = d.scale_x;
    o.scale_y = d.scale_y;
    o.soft_iron_angle_deg = d.soft_iron_angle_deg;
    o.non_orthogonality_deg = d.non_orthogonality_deg;
    o.hard_iron[0] = d.hard_iron(0);
    o.hard_iron[1] = d.hard_iron(1);
    o.axial_coupling[0] = d.axial_coupling(0);
    o.axial_coupling[1] = d.axial_coupling(1);
    o.drift_per_turn = d.drift_per_turn;
    o.noise = d.noise;
    o.quantisation = d.quantisation;
    o.roll_rate_variation = d.roll_rate_variation;
    o.coverage_deg = d.coverage_deg;
    o.outlier_fraction = d.outlier_fraction;
    o.outlier_magnitude = d.outlier_magnitude;
    o.saturation = d.saturation;
    o.start_roll_deg = d.start_roll_deg;
  } catch (...) {
    // SimOptions allocates its azimuth list; without memory the zeros stay
    // and magcal_simulate will reject them by name.
  }
  return o;
}

magcal_status magcal_simulate(const magcal_sim_options* options, magcal_simulation** out) {
  static const char* fn = "magcal_simulate";
  return guard(fn, [&]() -> magcal_status {
    MAGCAL_REQUIRE(fn, out != nullptr, "out is NULL");
    *out = nullptr;
    MAGCAL_REQUIRE(fn, options != nullptr, "options is NULL");
    const magcal_sim_options& o = *options;
    MAGCAL_REQUIRE(fn, o.azimuths_deg != nullptr || o.n_azimuths == 0, "azimuths_deg is NULL but n_azimuths is not 0");
    MAGCAL_REQUIRE(fn, o.n_azimuths <= 100000, "n_azimuths is larger than 100000");
    magcal::SimOptions s;
    s.seed = o.seed;
    if (o.n_azimuths) s.azimuths_deg.assign(o.azimuths_deg, o.azimuths_deg + o.n_azimuths);
    s.turns_per_azimuth = o.turns_per_azimuth;
    s.samples_per_turn = o.samples_per_turn;
    s.sample_rate_hz = o.sample_rate_hz;
    s.field_horizontal = o.field_horizontal;
    s.field_vertical = o.field_vertical;
    s.scale_x = o.scale_x;
    s.scale_y = o.scale_y;
    s.soft_iron_angle_deg = o.soft_iron_angle_deg;
    s.non_orthogonality_deg = o.non_orthogonality_deg;
    s.hard_iron = magcal::Vec2(o.hard_iron[0], o.hard_iron[1]);
    s.axial_coupling = magcal::Vec2(o.axial_coupling[0], o.axial_coupling[1]);
    s.drift_per_turn = o.drift_per_turn;
    s.noise = o.noise;
    s.quantisation = o.quantisation;
    s.roll_rate_variation = o.roll_rate_variation;
    s.coverage_deg = o.coverage_deg;
    s.outlier_fraction = o.outlier_fraction;
    s.outlier_magnitude = o.outlier_magnitude;
    s.saturation = o.saturation;
    s.start_roll_deg = o.start_roll_deg;
    return magcal_simulation::create(fn, s, out);
  });
}

void magcal_simulation_free(magcal_simulation* s) { delete s; }

size_t magcal_simulation_set_count(const magcal_simulation* s) { return s ? s->sim.sets.size() : 0; }

magcal_status magcal_simulation_set(const magcal_simulation* s, size_t index, magcal_sim_set* out) {
  static const char* fn = "magcal_simulation_set";
  return guard(fn, [&]() -> magcal_status {
    MAGCAL_REQUIRE(fn, s != nullptr, "simulation is NULL");
    MAGCAL_REQUIRE(fn, out != nullptr, "out is NULL");
    MAGCAL_REQUIRE(fn, index < s->sim.sets.size(),
                   "index " + std::to_string(index) + " >= set count " + std::to_string(s->sim.sets.size()));
    const magcal::SimSet& set = s->sim.sets[index];
    out->azimuth_deg = set.azimuth_deg;
    out->count = set.xy.size() / 2;
    out->xy = set.xy.data();
    out->t_s = set.t_s.data();
    out->true_roll_deg = set.true_roll_deg.data();
    out->true_radius = set.true_radius;
    return MAGCAL_OK;
  });
}

magcal_status magcal_simulation_data(const magcal_simulation* s, const double** xy, const size_t** set_counts,
                                     const double** azimuths_deg, size_t* n_sets) {
  MAGCAL_REQUIRE("magcal_simulation_data", s != nullptr, "simulation is NULL");
  if (xy) *xy = s->xy.data();
  if (set_counts) *set_counts = s->counts.data();
  if (azimuths_deg) *azimuths_deg = s->azimuths.data();
  if (n_sets) *n_sets = s->counts.size();
  clear_last_error();
  return MAGCAL_OK;
}

magcal_status magcal_simulation_truth(const magcal_simulation* s, magcal_sim_truth* out) {
  static const char* fn = "magcal_simulation_truth";
  MAGCAL_REQUIRE(fn, s != nullptr, "simulation is NULL");
  MAGCAL_REQUIRE(fn, out != nullptr, "out is NULL");
  const magcal::SimTruth& t = s->sim.truth;
  put4(t.S, out->S);
  put4(t.K, out->K);
  out->b[0] = t.b(0);
  out->b[1] = t.b(1);
  out->m[0] = t.m(0);
  out->m[1] = t.m(1);
  out->n[0] = t.n(0);
  out->n[1] = t.n(1);
  clear_last_error();
  return MAGCAL_OK;
}

}  // extern "C"

magcal_status magcal_simulation::create(const char* fn, const magcal::SimOptions& options, magcal_simulation** out) {
  magcal::Result<magcal::Simulation> r = magcal::simulate(options);
  if (!r.ok()) return magcal_capi::fail(fn, r.error);
  auto h = std::make_unique<magcal_simulation>();
  h->sim = std::move(r.value);
  for (const magcal::SimSet& set : h->sim.sets) {
    h->xy.insert(h->xy.end(), set.xy.begin(), set.xy.end());
    h->counts.push_back(set.xy.size() / 2);
    h->azimuths.push_back(set.azimuth_deg);
  }
  *out = h.release();
  return MAGCAL_OK;
}
