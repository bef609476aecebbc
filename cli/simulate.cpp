// magcal simulate: synthetic captures with known truth, as azimuth_deg,x,y CSV.
#include <cerrno>
#include <cstdio>
#include <cstring>

#include "args.hpp"
#include "commands.hpp"
#include "magcal/simulator.hpp"

namespace {

constexpr char kSimulateCmd[] = "simulate";  // the command, in its messages

bool options_from(const cli::Args& a, magcal::SimOptions* o, std::string* err) {
  if (const std::string* v = a.value("seed"))
    if (!cli::to_u64("seed", *v, &o->seed, err)) return false;
  if (const std::string* v = a.value("azimuths"))
    if (!cli::to_doubles("azimuths", *v, 1, 100000, &o->azimuths_deg, err)) return false;
  long long n;
  if (const std::string* v = a.value("turns")) {
    if (!cli::to_int("turns", *v, 1, 1000, &n, err)) return false;
    o->turns_per_azimuth = static_cast<int>(n);
  }
  if (const std::string* v = a.value("samples")) {
    if (!cli::to_int("samples", *v, 8, 10000000, &n, err)) return false;
    o->samples_per_turn = static_cast<int>(n);
  }
  if (const std::string* v = a.value("pauses")) {
    if (!cli::to_int("pauses", *v, 0, 100, &n, err)) return false;
    o->pauses_per_turn = static_cast<int>(n);
  }
  const struct {
    const char* name;
    double* field;
  } scalars[] = {{"noise", &o->noise},
                 {"drift", &o->drift_per_turn},
                 {"coverage", &o->coverage_deg},
                 {"outliers", &o->outlier_fraction},
                 {"saturation", &o->saturation},
                 {"soft-iron-angle", &o->soft_iron_angle_deg},
                 {"non-orthogonality", &o->non_orthogonality_deg},
                 {"quantisation", &o->quantisation},
                 {"rate-variation", &o->roll_rate_variation},
                 {"start-roll", &o->start_roll_deg},
                 {"noise-correlation", &o->noise_correlation},
                 {"wobble", &o->wobble_deg},
                 {"pause-fraction", &o->pause_fraction},
                 {"distortion", &o->distortion_deg},
                 {"temperature-drift", &o->temperature_drift_pct},
                 {"xy-skew", &o->xy_skew}};
  for (const auto& s : scalars)
    if (const std::string* v = a.value(s.name))
      if (!cli::to_double(s.name, *v, s.field, err)) return false;
  std::vector<double> pair;
  const struct {
    const char* name;
    double* x;
    double* y;
  } pairs[] = {{"hard-iron", &o->hard_iron(0), &o->hard_iron(1)},
               {"scale", &o->scale_x, &o->scale_y},
               {"field", &o->field_horizontal, &o->field_vertical},
               {"axial", &o->axial_coupling(0), &o->axial_coupling(1)}};
  for (const auto& p : pairs)
    if (const std::string* v = a.value(p.name)) {
      if (!cli::to_doubles(p.name, *v, 2, 2, &pair, err)) return false;
      *p.x = pair[0];
      *p.y = pair[1];
    }
  // The core names the field; the CLI user knows the option, so say both.
  const magcal::Error e = magcal::validate(*o);
  if (e.status != magcal::Status::ok) {
    *err = "invalid simulation options: " + e.message;
    return false;
  }
  return true;
}

}  // namespace

int run_simulate(int argc, char** argv) {
  cli::Args a;
  if (const int rc = cli::begin_command(kSimulateCmd, argc, argv, &a); rc >= 0) return rc;
  magcal::SimOptions o;
  if (std::string err; !options_from(a, &o, &err)) return cli::fail(kSimulateCmd, err, 2);
  const magcal::Result<magcal::Simulation> sim = magcal::simulate(o);
  if (!sim.ok()) return cli::fail(kSimulateCmd, sim.error.message);

  std::FILE* out = stdout;
  const std::string* path = a.value("out");
  if (path && !(out = std::fopen(path->c_str(), "wb")))
    return cli::fail(kSimulateCmd, *path + ": cannot write: " + std::strerror(errno));
  std::fputs("azimuth_deg,x,y\n", out);
  for (const magcal::SimSet& s : sim.value.sets)
    for (std::size_t i = 0; i + 1 < s.xy.size(); i += 2)
      std::fprintf(out, "%.17g,%.17g,%.17g\n", s.azimuth_deg, s.xy[i], s.xy[i + 1]);
  const bool ok = !std::ferror(out);
  if (path ? std::fclose(out) != 0 || !ok : std::fflush(out) != 0 || !ok)
    return cli::fail(kSimulateCmd, (path ? *path : std::string("stdout")) + ": write error");
  // The carrier's true roll of each sample, line for line with the capture:
  // wobble and distortion move the measured field's angle off it.
  if (const std::string* tp = a.value("truth-out")) {
    std::FILE* tf = std::fopen(tp->c_str(), "wb");
    if (!tf) return cli::fail(kSimulateCmd, *tp + ": cannot write: " + std::strerror(errno));
    std::fputs("azimuth_deg,turn,t_s,true_roll_deg\n", tf);
    for (const magcal::SimSet& s : sim.value.sets)
      for (const magcal::SimTurn& t : s.turns)
        for (std::size_t i = t.first; i < t.first + t.count; ++i)
          std::fprintf(tf, "%.17g,%d,%.17g,%.17g\n", s.azimuth_deg, t.turn, s.t_s[i], s.true_roll_deg[i]);
    const bool tok = !std::ferror(tf);
    if (std::fclose(tf) != 0 || !tok) return cli::fail(kSimulateCmd, *tp + ": write error");
  }
  if (a.has("truth")) {
    const magcal::SimTruth& t = sim.value.truth;
    std::fprintf(stderr, "true K = [[%.10g, %.10g], [%.10g, %.10g]]\ntrue b = [%.10g, %.10g]\n", t.K(0, 0), t.K(0, 1),
                 t.K(1, 0), t.K(1, 1), t.b(0), t.b(1));
  }
  return 0;
}
