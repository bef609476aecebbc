// Issue 18's targets where they run quickly: the prediction's ratio on the
// scenarios it missed (core/src/calibrate/prediction.cpp), the default against the
// best the data allow, and the default against an algebraic fit on short
// noisy arcs with coloured, quantised noise (simulated, and real half-turns).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "evaluation.hpp"
#include "magcal/apply.hpp"

using namespace magcal;

namespace {

double median_of(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? NAN : v.size() % 2 ? v[v.size() / 2] : (v[v.size() / 2 - 1] + v[v.size() / 2]) / 2;
}

std::vector<eval::Scenario> named(const std::vector<std::string>& names, bool no_coupling = false) {
  std::vector<eval::Scenario> v;
  for (const auto& s : eval::scenarios(false, no_coupling))
    if (std::find(names.begin(), names.end(), s.name) != names.end()) v.push_back(s);
  return v;
}

eval::MethodSpec method(const std::string& name) {
  for (const auto& m : eval::methods())
    if (m.name == name) return m;
  return {};
}

// RMS of a - b after one fixed offset (the circular mean), degrees.
double rms_after_offset(const std::vector<double>& a, const std::vector<double>& b) {
  double sx = 0, sy = 0;
  std::vector<double> d(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    d[i] = std::remainder(a[i] - b[i], 360.0);
    sx += std::cos(d[i] * M_PI / 180), sy += std::sin(d[i] * M_PI / 180);
  }
  const double off = std::atan2(sy, sx) * 180 / M_PI;
  double ss = 0;
  for (double x : d) ss += std::pow(std::remainder(x - off, 360.0), 2);
  return std::sqrt(ss / double(d.size()));
}

// One set calibrated with `o`; its roll error against `truth` on its own samples.
double arc_error(const std::vector<double>& xy, std::size_t first, std::size_t count, const std::vector<double>& truth,
                 const CalibrationOptions& o) {
  const PointSpan p{xy.data() + 2 * first, count};
  auto r = calibrate({AzimuthInput{0.0, p}}, o);
  if (!r.ok()) return NAN;
  std::vector<double> roll(count);
  apply_calibration(calibration_of(r.value), p, nullptr, roll.data());
  return rms_after_offset(roll, std::vector<double>(truth.begin() + first, truth.begin() + first + count));
}

CalibrationOptions algebraic() {
  CalibrationOptions a;
  a.method = Method::traditional;
  a.fit = FitMethod::lsq;
  return a;
}

}  // namespace

TEST_CASE("prediction: observed / predicted where it missed (radius over the azimuth, bunched azimuths, several turns)") {
  const auto sc = named({"hard iron 3x field", "bunched azimuths, drift", "3 turns per azimuth"});
  REQUIRE(sc.size() == 3);
  const auto rows = eval::run(sc, {method("joint robust (default)")}, 5);
  REQUIRE(rows.size() == 3);
  for (const auto& r : rows) {
    CAPTURE(r.scenario);
    const double fixed = median_of(r.ratio), tracker = median_of(r.ratio_tracker);
    MESSAGE(r.scenario << ": observed / predicted " << fixed << " (predicted " << r.pred_fixed << ", observed "
                       << r.obs_fixed << "), tracker " << tracker);
    CHECK(fixed >= 0.67);
    CHECK(fixed <= 1.5);
    CHECK(tracker >= 0.67);
    CHECK(tracker <= 1.5);
  }
  // The coupling's roll error at each new azimuth is on that azimuth's own
  // radius (smaller where the roll axis points north): counted, the figure
  // is within 5% where it was 7% low.
  CHECK(median_of(rows[0].ratio) == doctest::Approx(1.0).epsilon(0.05));
}

TEST_CASE("default within 5% of the best the data allow (no drift) in every scenario") {
  const auto rows = eval::run(eval::scenarios(false), {method("best the data allow"), method("joint robust (default)")}, 3);
  REQUIRE(rows.size() % 2 == 0);
  for (std::size_t i = 0; i + 1 < rows.size(); i += 2) {
    CAPTURE(rows[i].scenario);
    const double ratio = rows[i + 1].nodrift.rms / rows[i].nodrift.rms;
    MESSAGE(rows[i].scenario << ": default / best " << ratio);
    // "Best the data allow" is the Cramér-Rao bound of the joint model
    // (eval/cramer_rao.hpp). Noisy partial arcs reach it only because the
    // joint fit puts the centres on the azimuth-offset model where the
    // centres follow it (docs/method.md).
    CHECK(ratio <= 1.05);
  }
}

TEST_CASE("short noisy arcs, coloured and quantised noise: the default is no worse than an algebraic fit") {
  // 180-degree arcs of 150 samples, AR(1) noise (rho 0.9, 30 counts, 1% of
  // the radius), integer counts: what real hand-held half-turns look like.
  double sum_default = 0, sum_alg = 0;
  int n = 0;
  for (int seed = 1; seed <= 60; ++seed) {
    SimOptions o;
    o.seed = static_cast<std::uint64_t>(seed);
    o.azimuths_deg = {0};
    o.coverage_deg = 180;
    o.samples_per_turn = 150;
    o.noise = 0, o.quantisation = 0;
    o.axial_coupling = Vec2::Zero();
    auto sim = simulate(o).value;
    auto& set = sim.sets[0];
    // Coloured noise of 30 counts' marginal deviation, then integer counts.
    std::mt19937_64 rng(static_cast<std::uint64_t>(seed) + 5000);
    std::normal_distribution<double> gauss(0.0, 30.0);
    const double rho = 0.9, innov = std::sqrt(1 - rho * rho);
    double ex = gauss(rng), ey = gauss(rng);
    for (std::size_t i = 0; i < set.xy.size() / 2; ++i) {
      if (i) ex = rho * ex + innov * gauss(rng), ey = rho * ey + innov * gauss(rng);
      set.xy[2 * i] = std::round(set.xy[2 * i] + ex), set.xy[2 * i + 1] = std::round(set.xy[2 * i + 1] + ey);
    }
    const double d = arc_error(set.xy, 0, set.xy.size() / 2, set.true_roll_deg, CalibrationOptions());
    const double a = arc_error(set.xy, 0, set.xy.size() / 2, set.true_roll_deg, algebraic());
    if (std::isfinite(d) && std::isfinite(a)) sum_default += d, sum_alg += a, ++n;
  }
  REQUIRE(n >= 55);
  MESSAGE("180-degree arcs, AR(1) noise, integer counts, " << n << " seeds: default " << sum_default / n
                                                           << " deg, algebraic " << sum_alg / n << " deg");
  CHECK(sum_default <= 1.03 * sum_alg);
}

TEST_CASE("real half-turns: the default and an algebraic fit agree to within their arc-to-arc scatter") {
  // Every 180-degree window of a real two-turn recording, each calibrated on
  // its own, scored against the whole recording's calibration.
  const std::string path = std::string(MAGCAL_REAL_DATA_DIR) +
                           "/sunsided_sensor_fusion/set-2_rotate-ccw-around-y-pointing-left__hmc5883l_compass.csv";
  std::ifstream in(path);
  if (!in) {
    MESSAGE("skipped: the real recordings are absent (" << path << ")");
    return;
  }
  std::string line;
  std::getline(in, line);
  std::vector<double> xy;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string c;
    std::vector<double> v;
    while (std::getline(ss, c, ',')) v.push_back(std::atof(c.c_str()));
    if (v.size() >= 4) xy.push_back(v[1] * 1090), xy.push_back(v[3] * 1090);  // mag_x, mag_z in counts
  }
  const std::size_t n = xy.size() / 2;
  auto full = calibrate({AzimuthInput{0.0, PointSpan{xy.data(), n}}}, CalibrationOptions());
  REQUIRE(full.ok());
  std::vector<double> ref(n), unwrapped(n);
  apply_calibration(calibration_of(full.value), PointSpan{xy.data(), n}, nullptr, ref.data());
  unwrapped[0] = ref[0];
  for (std::size_t i = 1; i < n; ++i) unwrapped[i] = unwrapped[i - 1] + std::remainder(ref[i] - ref[i - 1], 360.0);
  std::vector<double> d, a;
  for (std::size_t s = 0; s < n; s += n / 40) {
    std::size_t e = s;
    while (e < n && std::abs(unwrapped[e] - unwrapped[s]) < 180) ++e;
    if (e >= n) break;
    const double ed = arc_error(xy, s, e - s, ref, CalibrationOptions()), ea = arc_error(xy, s, e - s, ref, algebraic());
    if (std::isfinite(ed) && std::isfinite(ea)) d.push_back(ed), a.push_back(ea);
  }
  REQUIRE(d.size() >= 20);
  MESSAGE(d.size() << " half-turns of the y-left recording: median default " << median_of(d) << " deg, algebraic "
                   << median_of(a) << " deg");
  CHECK(std::abs(median_of(d) - median_of(a)) < 0.15);
}
