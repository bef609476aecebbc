// The parser's columns and delimiter and the simulator's options by name,
// for hosts that mirror no C struct (the Python package, the wasm build):
// the names are the struct fields' and the core's, and a new option is a
// new name, never a new layout.
#include <cmath>
#include <cstring>
#include <memory>
#include <string>

#include "boundary.hpp"

using namespace magcal_capi;

extern "C" {

magcal_status magcal_parser_set_column(magcal_parser* p, const char* role, const char* name, int index) {
  static const char* fn = "magcal_parser_set_column";
  return guard(fn, [&]() -> magcal_status {
    MAGCAL_REQUIRE(fn, p != nullptr, "parser is NULL");
    MAGCAL_REQUIRE(fn, role != nullptr, "role is NULL");
    MAGCAL_REQUIRE(fn, !p->fed, "columns are set before the first magcal_parser_feed");
    MAGCAL_REQUIRE(fn, index >= -1, "index " + std::to_string(index) + " is below -1 (-1: no index)");
    MAGCAL_REQUIRE(fn, name == nullptr || std::strlen(name) <= 256, "column name longer than 256 bytes");
    magcal::ParserOptions o = p->parser.options();
    const std::string r(role);
    magcal::ColumnRef* c = r == "x" ? &o.x : r == "y" ? &o.y : r == "azimuth" ? &o.azimuth : r == "time" ? &o.time
                                                                                                     : nullptr;
    MAGCAL_REQUIRE(fn, c != nullptr, "role '" + r.substr(0, 64) + "' is not one of x, y, azimuth, time");
    *c = magcal::ColumnRef();
    if (name != nullptr && name[0] != '\0') c->name = name;
    else c->index = index;
    const magcal::Error e = magcal::validate(o);
    if (e.status != magcal::Status::ok) return fail(fn, e);
    p->parser = magcal::StreamParser(std::move(o));
    return MAGCAL_OK;
  });
}

magcal_status magcal_parser_set_delimiter(magcal_parser* p, int delimiter) {
  static const char* fn = "magcal_parser_set_delimiter";
  return guard(fn, [&]() -> magcal_status {
    MAGCAL_REQUIRE(fn, p != nullptr, "parser is NULL");
    MAGCAL_REQUIRE(fn, !p->fed, "the delimiter is set before the first magcal_parser_feed");
    MAGCAL_REQUIRE(fn, delimiter >= 0 && delimiter < 128,
                   "delimiter " + std::to_string(delimiter) + " is not an ASCII byte (0: detect)");
    MAGCAL_REQUIRE(fn, magcal::valid_delimiter(static_cast<char>(delimiter)),
                   "delimiter " + std::to_string(delimiter) + " cannot separate numbers");
    magcal::ParserOptions o = p->parser.options();
    o.delimiter = static_cast<char>(delimiter);
    const magcal::Error e = magcal::validate(o);
    if (e.status != magcal::Status::ok) return fail(fn, e);
    p->parser = magcal::StreamParser(std::move(o));
    return MAGCAL_OK;
  });
}

magcal_status magcal_simulate_with(const char* const* names, const double* values, size_t n_options,
                                   const double* azimuths_deg, size_t n_azimuths, magcal_simulation** out) {
  static const char* fn = "magcal_simulate_with";
  return guard(fn, [&]() -> magcal_status {
    MAGCAL_REQUIRE(fn, out != nullptr, "out is NULL");
    *out = nullptr;
    MAGCAL_REQUIRE(fn, n_options == 0 || (names != nullptr && values != nullptr),
                   "names or values is NULL but n_options is not 0");
    MAGCAL_REQUIRE(fn, azimuths_deg != nullptr || n_azimuths == 0, "azimuths_deg is NULL but n_azimuths is not 0");
    MAGCAL_REQUIRE(fn, n_azimuths <= 100000, "n_azimuths is larger than 100000");
    magcal::SimOptions s;
    if (n_azimuths) s.azimuths_deg.assign(azimuths_deg, azimuths_deg + n_azimuths);
    struct Num {
      const char* name;
      double* d;
      int* i;
    };
    const Num table[] = {
        {"turns_per_azimuth", nullptr, &s.turns_per_azimuth}, {"samples_per_turn", nullptr, &s.samples_per_turn},
        {"sample_rate_hz", &s.sample_rate_hz, nullptr},       {"field_horizontal", &s.field_horizontal, nullptr},
        {"field_vertical", &s.field_vertical, nullptr},       {"scale_x", &s.scale_x, nullptr},
        {"scale_y", &s.scale_y, nullptr},                     {"soft_iron_angle_deg", &s.soft_iron_angle_deg, nullptr},
        {"non_orthogonality_deg", &s.non_orthogonality_deg, nullptr},
        {"hard_iron_x", &s.hard_iron(0), nullptr},           {"hard_iron_y", &s.hard_iron(1), nullptr},
        {"axial_coupling_x", &s.axial_coupling(0), nullptr}, {"axial_coupling_y", &s.axial_coupling(1), nullptr},
        {"drift_per_turn", &s.drift_per_turn, nullptr},      {"noise", &s.noise, nullptr},
        {"quantisation", &s.quantisation, nullptr},          {"roll_rate_variation", &s.roll_rate_variation, nullptr},
        {"coverage_deg", &s.coverage_deg, nullptr},          {"outlier_fraction", &s.outlier_fraction, nullptr},
        {"outlier_magnitude", &s.outlier_magnitude, nullptr}, {"saturation", &s.saturation, nullptr},
        {"start_roll_deg", &s.start_roll_deg, nullptr},      {"noise_correlation", &s.noise_correlation, nullptr},
        {"wobble_deg", &s.wobble_deg, nullptr},              {"pauses_per_turn", nullptr, &s.pauses_per_turn},
        {"pause_fraction", &s.pause_fraction, nullptr},      {"distortion_deg", &s.distortion_deg, nullptr},
        {"temperature_drift_pct", &s.temperature_drift_pct, nullptr}, {"xy_skew", &s.xy_skew, nullptr},
    };
    for (size_t k = 0; k < n_options; ++k) {
      MAGCAL_REQUIRE(fn, names[k] != nullptr, "names[" + std::to_string(k) + "] is NULL");
      const std::string name(names[k]);
      const double v = values[k];
      if (name == "seed") {
        MAGCAL_REQUIRE(fn, v >= 0 && v <= 9007199254740992.0 && v == std::floor(v),
                       "seed must be an integer in [0, 2^53]");
        s.seed = static_cast<std::uint64_t>(v);
        continue;
      }
      const Num* hit = nullptr;
      for (const Num& e : table)
        if (name == e.name) hit = &e;
      if (hit == nullptr) {
        std::string known = "seed";
        for (const Num& e : table) known += std::string(", ") + e.name;
        return fail(fn, MAGCAL_INVALID_ARGUMENT, "unknown simulator option '" + name.substr(0, 64) + "' (the options: " + known + ")");
      }
      if (hit->i) {
        MAGCAL_REQUIRE(fn, std::isfinite(v) && v == std::floor(v) && std::fabs(v) <= 1e9,
                       name + " must be an integer");
        *hit->i = static_cast<int>(v);
      } else {
        *hit->d = v;
      }
    }
    return magcal_simulation::create(fn, s, out);
  });
}

magcal_status magcal_simulation_field(const magcal_simulation* s, const char* name, double* values, size_t cap,
                                      size_t* count) {
  static const char* fn = "magcal_simulation_field";
  return guard(fn, [&]() -> magcal_status {
    MAGCAL_REQUIRE(fn, s != nullptr, "simulation is NULL");
    MAGCAL_REQUIRE(fn, name != nullptr, "name is NULL");
    MAGCAL_REQUIRE(fn, count != nullptr, "count is NULL");
    MAGCAL_REQUIRE(fn, values != nullptr || cap == 0, "values is NULL but cap is not 0");
    const std::string n(name);
    std::vector<double> v;
    const magcal::SimTruth& t = s->sim.truth;
    auto mat = [&](const magcal::Mat2& m) { v = {m(0, 0), m(0, 1), m(1, 0), m(1, 1)}; };
    if (n == "t_s" || n == "true_roll_deg") {
      for (const magcal::SimSet& set : s->sim.sets) {
        const std::vector<double>& col = n == "t_s" ? set.t_s : set.true_roll_deg;
        v.insert(v.end(), col.begin(), col.end());
      }
    } else if (n == "true_radius") {
      for (const magcal::SimSet& set : s->sim.sets) v.push_back(set.true_radius);
    } else if (n == "truth.S") {
      mat(t.S);
    } else if (n == "truth.K") {
      mat(t.K);
    } else if (n == "truth.b") {
      v = {t.b(0), t.b(1)};
    } else if (n == "truth.m") {
      v = {t.m(0), t.m(1)};
    } else if (n == "truth.n") {
      v = {t.n(0), t.n(1)};
    } else {
      return fail(fn, MAGCAL_INVALID_ARGUMENT,
                  "unknown simulation field '" + n.substr(0, 64) +
                      "' (the fields: t_s, true_roll_deg, true_radius, truth.S, truth.K, truth.b, truth.m, truth.n)");
    }
    *count = v.size();
    std::memcpy(values, v.data(), sizeof(double) * (v.size() < cap ? v.size() : cap));
    return MAGCAL_OK;
  });
}

}  // extern "C"
