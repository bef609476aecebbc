// detail::fast_atan2 (core/src/util/fast_atan2.hpp): its stated error bound
// against std::atan2 over tens of millions of points, its special values,
// and apply's vectorised loop giving the same bits as the scalar function
// and as the wasm build (js/test/apply-bits.test.mjs checks the same hash).
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <limits>
#include <random>
#include <vector>

#include "util/fast_atan2.hpp"
#include "magcal/apply.hpp"
#include "magcal/tracker.hpp"

using namespace magcal;
using detail::fast_atan2;

namespace {

constexpr double kBound = 1e-11;  // the bound fast_atan2.hpp states, radians

// FNV-1a over the little-endian bytes of each double, as the JS test does.
std::uint64_t fnv1a(const std::vector<double>& v, std::uint64_t h = 0xcbf29ce484222325ull) {
  for (double d : v) {
    std::uint64_t bits;
    std::memcpy(&bits, &d, 8);
    for (int b = 0; b < 8; ++b) {
      h ^= (bits >> (8 * b)) & 0xff;
      h *= 1099511628211ull;
    }
  }
  return h;
}

std::string hex(std::uint64_t h) {
  char b[24];
  std::snprintf(b, sizeof b, "0x%016llx", static_cast<unsigned long long>(h));
  return b;
}

// The fixed input both tests build: exact dyadic numbers from integer
// arithmetic only, so JS reproduces them bit for bit. Mixes every octant,
// the axes, the diagonals, zeros and a range of radii.
std::vector<double> fixed_input(std::size_t n) {
  std::vector<double> xy(2 * n);
  std::uint32_t s = 12345;
  for (std::size_t i = 0; i < n; ++i) {
    s = s * 1103515245u + 12345u;
    const double a = double(s >> 8) / 65536.0 - 128.0;  // [-128, 128) in steps of 2^-16
    s = s * 1103515245u + 12345u;
    const double b = double(s >> 8) / 65536.0 - 128.0;
    const std::size_t k = i % 16;
    const double scale = double(std::uint32_t(1) << (i % 20));  // radii 2^-7 .. 2^26
    xy[2 * i] = k == 0 ? 0.0 : a * scale;
    xy[2 * i + 1] = k == 1 ? 0.0 : k == 2 ? xy[2 * i] : k == 3 ? -xy[2 * i] : b * scale;
  }
  return xy;
}

Calibration fixed_calibration() {
  Calibration c;
  c.K << 1.25, 0.125, -0.0625, 0.875;
  c.b = Vec2(3.5, -7.25);
  return c;
}

}  // namespace

TEST_CASE("fast_atan2 is within its stated bound of std::atan2 over 24 million points") {
  double worst = 0, worst_y = 0, worst_x = 0;
  auto check = [&](double y, double x) {
    const double d = std::abs(fast_atan2(y, x) - std::atan2(y, x));
    if (!(d <= worst)) worst = d, worst_y = y, worst_x = x;
  };
  // Every angle, radii over 2^-40 .. 2^40 (the ratio is what matters).
  std::mt19937_64 g(2026);
  std::uniform_real_distribution<double> ang(-M_PI, M_PI), lr(-40, 40);
  for (int i = 0; i < 12'000'000; ++i) {
    const double t = ang(g), r = std::exp2(lr(g));
    check(r * std::sin(t), r * std::cos(t));
  }
  // A uniform grid of the reduced ratio min/max over [0, 1] in all eight
  // octants, which is where the polynomial and both reductions are exercised.
  for (int i = 0; i <= 1'000'000; ++i) {
    const double t = i / 1e6;
    for (int o = 0; o < 8; ++o) {
      const double a = (o & 1) ? t : 1.0, b = (o & 1) ? 1.0 : t;
      check((o & 2) ? -a : a, (o & 4) ? -b : b);
    }
  }
  // Around tan(pi/8), where the range reduction switches, and around 1.
  for (double c : {detail::kTanPi8, 1.0})
    for (int i = -2'000'000; i <= 2'000'000; ++i) check(c + i * 1e-15, 1.0);
  MESSAGE("worst " << worst << " rad at atan2(" << worst_y << ", " << worst_x << ")");
  CHECK(worst <= kBound);
  CHECK(worst > 1e-13);  // the polynomial's own error shows: the comparison is not vacuous
}

TEST_CASE("fast_atan2 gives std::atan2's special values") {
  constexpr double inf = std::numeric_limits<double>::infinity();
  const double cases[][2] = {{0.0, 0.0},   {-0.0, 0.0},  {0.0, -0.0}, {-0.0, -0.0}, {1, 0.0},   {-1, 0.0},
                             {1, -0.0},    {0.0, -1},    {-0.0, -1},  {1, inf},     {1, -inf},  {inf, 1},
                             {-inf, 1},    {inf, inf},   {-inf, inf}, {inf, -inf},  {-inf, -inf}, {1, 1},
                             {-1, -1},     {1e308, 1e308}, {5e-324, 5e-324}, {5e-324, 1}};
  for (const auto& c : cases) {
    const double f = fast_atan2(c[0], c[1]), s = std::atan2(c[0], c[1]);
    INFO("atan2(" << c[0] << ", " << c[1] << "): " << f << " vs " << s);
    CHECK(f == s);
    CHECK(std::signbit(f) == std::signbit(s));
  }
  // Huge finite pairs: no overflow in min + max, the bound holds.
  CHECK(std::abs(fast_atan2(1e308, -1.7e308) - std::atan2(1e308, -1.7e308)) <= kBound);
  CHECK(std::abs(fast_atan2(-1.7e308, 1.6e308) - std::atan2(-1.7e308, 1.6e308)) <= kBound);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK(std::isnan(fast_atan2(nan, 1)));
  CHECK(std::isnan(fast_atan2(1, nan)));
  CHECK(std::isnan(fast_atan2(nan, inf)));
}

TEST_CASE("apply's vectorised loop gives the scalar fast_atan2's bits, and the golden hash wasm gives too") {
  const std::size_t n = 100'000;
  const auto xy = fixed_input(n);
  const Calibration c = fixed_calibration();
  std::vector<double> out(2 * n), roll(n), roll_only(n);
  REQUIRE(apply_calibration(c, PointSpan{xy.data(), n}, out.data(), roll.data()).status == Status::ok);
  REQUIRE(apply_calibration(c, PointSpan{xy.data(), n}, nullptr, roll_only.data()).status == Status::ok);
  std::size_t differ = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = xy[2 * i] - c.b.x(), dy = xy[2 * i + 1] - c.b.y();
    const double hx = c.K(0, 0) * dx + c.K(0, 1) * dy, hy = c.K(1, 0) * dx + c.K(1, 1) * dy;
    const double r = fast_atan2(hy, hx) * detail::kDegPerRad;
    differ += std::memcmp(&r, &roll[i], 8) != 0 || std::memcmp(&r, &roll_only[i], 8) != 0 || hx != out[2 * i] ||
              hy != out[2 * i + 1];
    // And within the bound (in degrees) of libm's roll.
    if (std::abs(r - std::atan2(hy, hx) * 180.0 / M_PI) > kBound * 180 / M_PI) ++differ;
  }
  CHECK(differ == 0);
  // In place (outputs aliasing the input, allowed by the C API): the same numbers.
  std::vector<double> inplace = xy;
  REQUIRE(apply_calibration(c, PointSpan{inplace.data(), n}, inplace.data(), nullptr).status == Status::ok);
  CHECK(inplace == out);
  // The same constant is asserted in js/test/apply-bits.test.mjs against the wasm build.
  std::vector<double> x(n), y(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = out[2 * i], y[i] = out[2 * i + 1];
  const std::uint64_t h = fnv1a(roll, fnv1a(y, fnv1a(x)));
  INFO("apply hash " << hex(h));
  CHECK(h == 0xa4442d5814ffaa8full);
}

TEST_CASE("the tracker's rolls hash to the constants the wasm build gives") {
  // A circle of radius 1000 about a drifting centre with noise, from a
  // rotation recurrence and integer noise: IEEE operations only, no libm,
  // so js/test/apply-bits.test.mjs builds the same bits.
  const std::size_t n = 20'000;
  std::vector<double> xy(2 * n);
  const double c = 0.9996841892832999, s = 0.02513009544333748;  // cos, sin of 2 pi / 250
  double u = 1000, v = 0;
  std::uint32_t r = 777;
  for (std::size_t i = 0; i < n; ++i) {
    r = r * 1103515245u + 12345u;
    const double e1 = double(r >> 8) / 4194304.0 - 2.0;  // [-2, 2) counts
    r = r * 1103515245u + 12345u;
    const double e2 = double(r >> 8) / 4194304.0 - 2.0;
    xy[2 * i] = u + 0.01 * double(i) + e1 + (i == 5000 ? 400.0 : 0.0);  // one spike for the gate
    xy[2 * i + 1] = v - 0.02 * double(i) + e2;
    const double un = c * u - s * v;
    v = s * u + c * v;
    u = un;
  }
  Calibration cal;
  cal.K = Mat2::Identity();
  cal.b = Vec2(0, 0);
  auto run = [&](TrackerOptions o) {
    RollTracker t(cal, o);
    std::vector<double> roll(n), smooth(n);
    for (std::size_t i = 0; i < n; ++i) roll[i] = t.push(xy[2 * i], xy[2 * i + 1]);
    t.finish_smoothing();
    smooth.resize(t.pop_smoothed(smooth.data(), n));
    return fnv1a(smooth, fnv1a(roll));
  };
  TrackerOptions kalman, smoothed, window;
  smoothed.smooth_lag_deg = 180;
  window.method = TrackerMethod::window;
  const std::uint64_t hk = run(kalman), hs = run(smoothed), hw = run(window);
  INFO("tracker hashes " << hex(hk) << " " << hex(hs) << " " << hex(hw));
  CHECK(hk == 0x052040fd05433e0dull);
  CHECK(hs == 0x3ad8776608225b09ull);
  CHECK(hw == 0x5c5e24a4630eb56dull);
}
