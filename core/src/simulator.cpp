#include "magcal/simulator.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include "fast_atan2.hpp"
#include "magcal/limits.hpp"
#include "portable_math.hpp"

namespace magcal {
namespace {

std::uint64_t splitmix(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}
std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

// Every sin, cos and log below is portable_math.hpp's, so that a capture is
// the same bits natively and in wasm.
Vec2 unit_deg(double deg) {
  double s = 0, c = 0;
  detail::sincos_deg(deg, &s, &c);
  return Vec2(c, s);
}

Mat2 rot(double deg) {
  const Vec2 u = unit_deg(deg);
  Mat2 R;
  R << u.x(), -u.y(), u.y(), u.x();
  return R;
}

// Two draws in a fixed order: as two arguments of one call their order would
// be unspecified, and GCC and clang (wasm) pick opposite orders.
Vec2 gaussian2(Rng& rng, double sigma) {
  const double gx = rng.gaussian();
  const double gy = rng.gaussian();
  return Vec2(sigma * gx, sigma * gy);
}

double wrap180(double d) {
  d = std::fmod(d, 360.0);
  if (d <= -180) d += 360;
  if (d > 180) d -= 360;
  return d;
}

}  // namespace

Rng::Rng(std::uint64_t seed) {
  for (auto& s : s_) s = splitmix(seed);
}

std::uint64_t Rng::next() {
  const std::uint64_t r = rotl(s_[1] * 5, 7) * 9;
  const std::uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0], s_[3] ^= s_[1], s_[1] ^= s_[2], s_[0] ^= s_[3], s_[2] ^= t;
  s_[3] = rotl(s_[3], 45);
  return r;
}

double Rng::uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

double Rng::gaussian() {
  // Marsaglia's polar method: sqrt (correctly rounded everywhere) and a
  // portable log (s >= 2^-104 here: normal).
  for (;;) {
    const double u = 2 * uniform() - 1, v = 2 * uniform() - 1;
    const double s = u * u + v * v;
    if (s > 0 && s < 1) return u * std::sqrt(-2 * detail::portable_log(s) / s);
  }
}

Error validate(const SimOptions& o) {
  auto bad = [](const std::string& w) { return Error{Status::invalid_argument, "simulator option " + w}; };
  if (o.azimuths_deg.empty() || o.azimuths_deg.size() > 10000) return bad("azimuths: 1 to 10000 azimuths");
  for (double a : o.azimuths_deg)
    if (!(std::abs(a) <= limits::max_abs_angle_deg)) return bad("azimuths: each must be finite and within +-1e6 deg");
  if (!(std::abs(o.soft_iron_angle_deg) <= limits::max_abs_angle_deg) ||
      !(std::abs(o.start_roll_deg) <= limits::max_abs_angle_deg))
    return bad("soft_iron_angle_deg/start_roll_deg: must be within +-1e6 deg");
  if (o.turns_per_azimuth < 1 || o.turns_per_azimuth > 1000) return bad("turns_per_azimuth: must be in [1, 1000]");
  if (o.samples_per_turn < 8 || o.samples_per_turn > 10000000) return bad("samples_per_turn: must be in [8, 1e7]");
  if (double(o.samples_per_turn) * o.turns_per_azimuth * o.azimuths_deg.size() > 1e8)
    return bad("size: more than 1e8 samples in total");
  const double vals[] = {o.sample_rate_hz, o.field_horizontal, o.field_vertical, o.scale_x, o.scale_y,
                         o.soft_iron_angle_deg, o.non_orthogonality_deg, o.hard_iron.x(), o.hard_iron.y(),
                         o.axial_coupling.x(), o.axial_coupling.y(), o.drift_per_turn, o.noise, o.quantisation,
                         o.roll_rate_variation, o.coverage_deg, o.outlier_fraction, o.outlier_magnitude,
                         o.saturation, o.start_roll_deg};
  for (double v : vals)
    if (!std::isfinite(v)) return bad("values: every value must be finite");
  if (!(o.sample_rate_hz > 0)) return bad("sample_rate_hz: must be > 0");
  if (!(o.scale_x > 0 && o.scale_y > 0)) return bad("scale_x/scale_y: must be > 0");
  if (!(std::abs(o.non_orthogonality_deg) < 45)) return bad("non_orthogonality_deg: must be within +-45");
  if (!(o.field_horizontal * o.field_horizontal + o.field_vertical * o.field_vertical > 0))
    return bad("field: the field must not be zero");
  if (o.drift_per_turn < 0 || o.noise < 0 || o.quantisation < 0 || o.saturation < 0)
    return bad("drift/noise/quantisation/saturation: must be >= 0");
  if (!(o.roll_rate_variation >= 0 && o.roll_rate_variation < 1)) return bad("roll_rate_variation: must be in [0, 1)");
  if (!(o.coverage_deg > 0 && o.coverage_deg <= 360)) return bad("coverage_deg: must be in (0, 360]");
  if (!(o.outlier_fraction >= 0 && o.outlier_fraction <= 0.5)) return bad("outlier_fraction: must be in [0, 0.5]");
  return {};
}

Result<Simulation> simulate(const SimOptions& o) {
  Error e = validate(o);
  if (e.status != Status::ok) return Result<Simulation>::failure(e);
  Rng rng(o.seed);
  Simulation sim;
  Mat2 N;
  const Vec2 nd = unit_deg(o.non_orthogonality_deg);
  N << 1, 0, nd.y(), nd.x();
  const Mat2 S = rot(o.soft_iron_angle_deg) * Vec2(o.scale_x, o.scale_y).asDiagonal() *
                 rot(-o.soft_iron_angle_deg) * N;
  sim.truth.S = S;
  sim.truth.K = S.inverse();
  sim.truth.b = o.hard_iron;
  sim.truth.m = S * o.axial_coupling * o.field_horizontal;
  sim.truth.n = Vec2::Zero();
  std::size_t global = 0;
  for (double az : o.azimuths_deg) {
    SimSet set;
    set.azimuth_deg = az;
    const Vec2 psi = unit_deg(az);  // (cos, sin) of the azimuth
    const Vec2 h0(o.field_horizontal * psi.y(), o.field_vertical);
    const double rho = h0.norm();
    const double theta0 = detail::fast_atan2(h0.y(), h0.x()) * detail::kDegPerRad;
    set.true_radius = rho;
    const Vec2 axial = o.axial_coupling * (o.field_horizontal * psi.x());
    const double start = o.start_roll_deg >= 0 ? o.start_roll_deg : 360.0 * rng.uniform();
    Vec2 drift = gaussian2(rng, o.drift_per_turn);
    const std::size_t per = static_cast<std::size_t>(o.samples_per_turn);
    set.xy.reserve(2 * per * o.turns_per_azimuth);
    for (int k = 0; k < o.turns_per_azimuth; ++k) {
      const Vec2 next = drift + gaussian2(rng, o.drift_per_turn);
      SimTurn turn;
      turn.azimuth_deg = az;
      turn.turn = k;
      turn.first = set.xy.size() / 2;
      turn.count = per;
      turn.true_centre = S * (axial + (drift + next) / 2) + o.hard_iron;
      const double turn_start = o.coverage_deg >= 360 ? start + 360.0 * k : start;
      for (std::size_t j = 0; j < per; ++j) {
        const double tau = double(j) / double(per);
        const double phi =
            turn_start + o.coverage_deg * (tau + o.roll_rate_variation * unit_deg(360.0 * tau).y() / (2 * M_PI));
        const double theta = theta0 + phi;
        const Vec2 h = rho * unit_deg(theta);
        const Vec2 dr = drift + (next - drift) * tau;
        Vec2 m = S * (h + axial + dr) + o.hard_iron;
        m += gaussian2(rng, o.noise);
        if (o.outlier_fraction > 0 && rng.uniform() < o.outlier_fraction) {
          const Vec2 a = unit_deg(360.0 * rng.uniform());
          m += o.outlier_magnitude * (0.5 + rng.uniform()) * a;
        }
        if (o.quantisation > 0) m = (m / o.quantisation).array().round().matrix() * o.quantisation;
        if (o.saturation > 0) m = m.cwiseMax(-o.saturation).cwiseMin(o.saturation);
        set.xy.push_back(m.x());
        set.xy.push_back(m.y());
        set.t_s.push_back(double(global++) / o.sample_rate_hz);
        set.true_roll_deg.push_back(wrap180(theta));
      }
      set.turns.push_back(turn);
      drift = next;
    }
    sim.sets.push_back(std::move(set));
  }
  // Options that are each in range can still combine into samples past the
  // library's own limit (a field of 1e308 overflows): an error, never output.
  for (const SimSet& set : sim.sets)
    for (double v : set.xy)
      if (!(std::abs(v) <= limits::max_abs_sample)) {
        char b[200];
        char val[40] = "a non-finite sample";
        if (std::isfinite(v)) std::snprintf(val, sizeof val, "a sample of %g", v);
        std::snprintf(b, sizeof b,
                      "simulator options give %s, beyond the sample limit +-%g (field, hard iron, outliers or "
                      "scale too large)",
                      val, limits::max_abs_sample);
        return Result<Simulation>::failure(Status::invalid_argument, b);
      }
  return Result<Simulation>::success(std::move(sim));
}

}  // namespace magcal
