#include "magcal/simulator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "util/fast_atan2.hpp"
#include "magcal/limits.hpp"
#include "util/portable_math.hpp"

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
  const double sys[] = {o.noise_correlation, o.wobble_deg, o.pause_fraction, o.distortion_deg,
                        o.temperature_drift_pct, o.xy_skew};
  for (double v : sys)
    if (!std::isfinite(v)) return bad("values: every value must be finite");
  if (!(o.noise_correlation >= 0 && o.noise_correlation <= 0.999))
    return bad("noise_correlation: must be in [0, 0.999]");
  if (!(o.wobble_deg >= 0 && o.wobble_deg <= 20)) return bad("wobble_deg: must be in [0, 20]");
  if (o.pauses_per_turn < 0 || o.pauses_per_turn > 100) return bad("pauses_per_turn: must be in [0, 100]");
  if (!(o.pause_fraction > 0 && o.pause_fraction <= 0.9)) return bad("pause_fraction: must be in (0, 0.9]");
  if (o.pauses_per_turn > 0 && o.pause_fraction * o.samples_per_turn < o.pauses_per_turn)
    return bad("pauses_per_turn: each pause must hold at least one sample (pauses <= pause_fraction * samples_per_turn)");
  // Beyond 10 degrees the bent direction can turn back (1 + d'(r) <= 0 at 19).
  if (!(o.distortion_deg >= 0 && o.distortion_deg <= 10)) return bad("distortion_deg: must be in [0, 10]");
  if (!(std::abs(o.temperature_drift_pct) <= 20)) return bad("temperature_drift_pct: must be within +-20");
  if (!(o.xy_skew >= 0 && o.xy_skew <= 1)) return bad("xy_skew: must be in [0, 1]");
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
  if (o.xy_skew > 0) {
    // y reads the field a mean coverage * skew / samples degrees of roll
    // later: at a steady rate that is the linear map h -> (h_x, (R h)_y),
    // which every ellipse fit takes into K. The truth includes it, so that
    // only the rate's variation is left for no calibration to remove.
    sim.truth.S.row(1) = S.row(1) * rot(o.coverage_deg * o.xy_skew / double(o.samples_per_turn));
  }
  sim.truth.K = sim.truth.S.inverse();
  sim.truth.b = o.hard_iron;
  sim.truth.m = S * o.axial_coupling * o.field_horizontal;
  sim.truth.n = Vec2::Zero();
  std::size_t global = 0;
  const std::size_t per = static_cast<std::size_t>(o.samples_per_turn);
  const std::size_t total = per * std::size_t(o.turns_per_azimuth) * o.azimuths_deg.size();
  // Pauses: each holds `hold` samples; `moving` samples carry the turn's arc.
  const std::size_t pauses = static_cast<std::size_t>(o.pauses_per_turn);
  const std::size_t hold = pauses ? static_cast<std::size_t>(o.pause_fraction * double(per) / double(pauses)) : 0;
  const std::size_t moving = per - pauses * hold;
  std::vector<double> pause_at(pauses);  // sample position where pause k begins
  for (std::size_t k = 0; k < pauses; ++k)
    pause_at[k] = std::nearbyint((double(k) + 0.5) * double(moving) / double(pauses)) + double(k * hold);
  // The turn's motion up to sample position x (fractional with the xy skew),
  // as a share of the motion: the position less the pauses before it.
  auto motion = [&](double x) {
    if (!pauses) return x / double(per);
    double m = x;
    for (double p0 : pause_at) m -= std::min(std::max(x - p0, 0.0), double(hold));
    return m / double(moving);
  };
  const double ar = o.noise_correlation, ar_innov = std::sqrt(1 - ar * ar);
  for (double az : o.azimuths_deg) {
    SimSet set;
    set.azimuth_deg = az;
    const Vec2 psi = unit_deg(az);  // (cos, sin) of the azimuth
    const Vec2 h0(o.field_horizontal * psi.y(), o.field_vertical);
    const double rho = h0.norm();
    const double theta0 = detail::fast_atan2(h0.y(), h0.x()) * detail::kDegPerRad;
    set.true_radius = rho;
    const double axial_field = o.field_horizontal * psi.x();
    const Vec2 axial = o.axial_coupling * axial_field;
    const double start = o.start_roll_deg >= 0 ? o.start_roll_deg : 360.0 * rng.uniform();
    Vec2 drift = gaussian2(rng, o.drift_per_turn);
    double wobble_a = 0, wobble_c = 0;
    if (o.wobble_deg > 0) wobble_a = 360.0 * rng.uniform(), wobble_c = 360.0 * rng.uniform();
    Vec2 ar_noise(0, 0);
    set.xy.reserve(2 * per * o.turns_per_azimuth);
    for (int k = 0; k < o.turns_per_azimuth; ++k) {
      const Vec2 next = drift + gaussian2(rng, o.drift_per_turn);
      SimTurn turn;
      turn.azimuth_deg = az;
      turn.turn = k;
      turn.first = set.xy.size() / 2;
      turn.count = per;
      turn.true_centre = S * (axial + (drift + next) / 2) + o.hard_iron;
      if (o.temperature_drift_pct != 0) {
        const double mid = double(global) + 0.5 * double(per - 1);
        turn.true_centre *= 1 + o.temperature_drift_pct / 100 * (mid / double(total - 1) - 0.5);
      }
      const double turn_start = o.coverage_deg >= 360 ? start + 360.0 * k : start;
      // The measured sample, before noise, at sample position x = j + dx of
      // the turn (dx = xy_skew for the y axis); theta is the carrier's roll.
      auto clean_at = [&](std::size_t j, double dx, double* theta_out) {
        const double x = double(j) + dx;
        const double tau = x / double(per);
        const double mo = motion(x);
        const double phi =
            turn_start + o.coverage_deg * (mo + o.roll_rate_variation * unit_deg(360.0 * mo).y() / (2 * M_PI));
        const double theta = theta0 + phi;
        *theta_out = theta;
        const double bend =
            o.distortion_deg > 0 ? o.distortion_deg * (unit_deg(theta).y() + unit_deg(2 * theta + az).x()) : 0.0;
        Vec2 h, ax = axial;
        if (o.wobble_deg > 0) {
          // The field in the frame of the tilted axis (Rodrigues, rotation by
          // -eps about the in-plane axis perpendicular to the tilt u), then
          // the roll turns its in-plane part.
          const double t_turns = double(k) + tau;
          const Vec2 tilt(o.wobble_deg * unit_deg(360.0 * t_turns + wobble_a).y(),
                          o.wobble_deg * unit_deg(540.0 * t_turns + wobble_c).x());
          const double eps = tilt.norm();
          const Vec2& F = h0;
          double fx = F.x(), fy = F.y(), fz = axial_field;
          if (eps > 0) {
            const Vec2 u = tilt / eps, ce_se = unit_deg(eps);
            const double ce = ce_se.x(), se = ce_se.y();
            const double kf = -u.y() * F.x() + u.x() * F.y();
            fx = F.x() * ce - u.x() * axial_field * se - u.y() * kf * (1 - ce);
            fy = F.y() * ce - u.y() * axial_field * se + u.x() * kf * (1 - ce);
            fz = axial_field * ce + (u.x() * F.x() + u.y() * F.y()) * se;
          }
          const Vec2 r = unit_deg(phi + bend);
          h = Vec2(r.x() * fx - r.y() * fy, r.y() * fx + r.x() * fy);
          ax = o.axial_coupling * fz;
        } else {
          h = rho * unit_deg(o.distortion_deg > 0 ? theta + bend : theta);
        }
        const Vec2 dr = drift + (next - drift) * tau;
        Vec2 m = S * (h + ax + dr) + o.hard_iron;
        if (o.temperature_drift_pct != 0) {
          const double u = (double(global) + dx) / double(total - 1);
          m *= 1 + o.temperature_drift_pct / 100 * (u - 0.5);
        }
        return m;
      };
      for (std::size_t j = 0; j < per; ++j) {
        // One call site, so that the model is compiled once: pass 1 is y's
        // later reading under the skew.
        double theta = 0;
        Vec2 m(0, 0);
        for (int pass = 0; pass < (o.xy_skew > 0 ? 2 : 1); ++pass) {
          double th = 0;
          const Vec2 v = clean_at(j, pass ? o.xy_skew : 0.0, &th);
          if (pass == 0) m = v, theta = th;
          else m.y() = v.y();
        }
        if (ar > 0) {
          const Vec2 w = gaussian2(rng, o.noise);
          ar_noise = set.xy.empty() ? w : Vec2(ar * ar_noise + ar_innov * w);
          m += ar_noise;
        } else {
          m += gaussian2(rng, o.noise);
        }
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
