// The core's simulator, so that demos and tests run with no device.
#include <emscripten/bind.h>

#include <cstdlib>

#include "convert.hpp"
#include "magcal/simulator.hpp"

using emscripten::val;
using namespace magcal;
using namespace magcal_wasm;

namespace {

// Every field is a number except the seed (a decimal string: a 64-bit seed
// does not fit a JS number, and BigInt would need -sWASM_BIGINT) and the
// 2-vectors / the azimuth list.
SimOptions read_sim_options(const val& o) {
  SimOptions s;
  s.seed = std::strtoull(o["seed"].as<std::string>().c_str(), nullptr, 10);
  s.azimuths_deg = to_doubles(o["azimuthsDeg"]);
  s.turns_per_azimuth = o["turnsPerAzimuth"].as<int>();
  s.samples_per_turn = o["samplesPerTurn"].as<int>();
  s.sample_rate_hz = o["sampleRateHz"].as<double>();
  s.field_horizontal = o["fieldHorizontal"].as<double>();
  s.field_vertical = o["fieldVertical"].as<double>();
  s.scale_x = o["scaleX"].as<double>();
  s.scale_y = o["scaleY"].as<double>();
  s.soft_iron_angle_deg = o["softIronAngleDeg"].as<double>();
  s.non_orthogonality_deg = o["nonOrthogonalityDeg"].as<double>();
  s.hard_iron = read_vec2(o["hardIron"]);
  s.axial_coupling = read_vec2(o["axialCoupling"]);
  s.drift_per_turn = o["driftPerTurn"].as<double>();
  s.noise = o["noise"].as<double>();
  s.quantisation = o["quantisation"].as<double>();
  s.roll_rate_variation = o["rollRateVariation"].as<double>();
  s.coverage_deg = o["coverageDeg"].as<double>();
  s.outlier_fraction = o["outlierFraction"].as<double>();
  s.outlier_magnitude = o["outlierMagnitude"].as<double>();
  s.saturation = o["saturation"].as<double>();
  s.start_roll_deg = o["startRollDeg"].as<double>();
  s.noise_correlation = o["noiseCorrelation"].as<double>();
  s.wobble_deg = o["wobbleDeg"].as<double>();
  s.pauses_per_turn = o["pausesPerTurn"].as<int>();
  s.pause_fraction = o["pauseFraction"].as<double>();
  s.distortion_deg = o["distortionDeg"].as<double>();
  s.temperature_drift_pct = o["temperatureDriftPct"].as<double>();
  s.xy_skew = o["xySkew"].as<double>();
  return s;
}

val default_sim_options_js() {
  const SimOptions s;
  val o = val::object();
  o.set("seed", static_cast<double>(s.seed));
  o.set("azimuthsDeg", val::array(s.azimuths_deg));
  o.set("turnsPerAzimuth", s.turns_per_azimuth);
  o.set("samplesPerTurn", s.samples_per_turn);
  o.set("sampleRateHz", s.sample_rate_hz);
  o.set("fieldHorizontal", s.field_horizontal);
  o.set("fieldVertical", s.field_vertical);
  o.set("scaleX", s.scale_x);
  o.set("scaleY", s.scale_y);
  o.set("softIronAngleDeg", s.soft_iron_angle_deg);
  o.set("nonOrthogonalityDeg", s.non_orthogonality_deg);
  o.set("hardIron", vec2(s.hard_iron));
  o.set("axialCoupling", vec2(s.axial_coupling));
  o.set("driftPerTurn", s.drift_per_turn);
  o.set("noise", s.noise);
  o.set("quantisation", s.quantisation);
  o.set("rollRateVariation", s.roll_rate_variation);
  o.set("coverageDeg", s.coverage_deg);
  o.set("outlierFraction", s.outlier_fraction);
  o.set("outlierMagnitude", s.outlier_magnitude);
  o.set("saturation", s.saturation);
  o.set("startRollDeg", s.start_roll_deg);
  o.set("noiseCorrelation", s.noise_correlation);
  o.set("wobbleDeg", s.wobble_deg);
  o.set("pausesPerTurn", s.pauses_per_turn);
  o.set("pauseFraction", s.pause_fraction);
  o.set("distortionDeg", s.distortion_deg);
  o.set("temperatureDriftPct", s.temperature_drift_pct);
  o.set("xySkew", s.xy_skew);
  return o;
}

val turn_object(const SimTurn& t) {
  val o = val::object();
  o.set("turn", t.turn);
  o.set("first", static_cast<double>(t.first));
  o.set("count", static_cast<double>(t.count));
  o.set("trueCentre", vec2(t.true_centre));
  return o;
}

val simulate_js(val options) {
  const SimOptions s = read_sim_options(options);
  Result<Simulation> r = simulate(s);
  val o = status_object(r.error);
  if (!r.ok()) return o;
  const SimTruth& t = r.value.truth;
  val truth = val::object();
  truth.set("S", mat2(t.S));
  truth.set("K", mat2(t.K));
  truth.set("b", vec2(t.b));
  truth.set("m", vec2(t.m));
  truth.set("n", vec2(t.n));
  val sets = val::array();
  for (const SimSet& set : r.value.sets) {
    val so = val::object();
    so.set("azimuthDeg", set.azimuth_deg);
    so.set("xy", f64(set.xy));
    so.set("t", f64(set.t_s));
    so.set("trueRollDeg", f64(set.true_roll_deg));
    val turns = val::array();
    for (const SimTurn& st : set.turns) turns.call<void>("push", turn_object(st));
    so.set("turns", turns);
    so.set("trueRadius", set.true_radius);
    sets.call<void>("push", so);
  }
  val sim = val::object();
  sim.set("truth", truth);
  sim.set("sets", sets);
  o.set("simulation", sim);
  return o;
}

}  // namespace

EMSCRIPTEN_BINDINGS(magcal_simulate) {
  emscripten::function("simulate", &simulate_js);
  emscripten::function("defaultSimOptions", &default_sim_options_js);
}
