// Real recordings by other people (real_recordings.hpp). No ground truth:
// the checks are that the fit succeeds, the calibrated data lie on a
// circle, and the roll angle tracks the gyro.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>

#include "helpers.hpp"
#include "real_recordings.hpp"

using namespace magcal;
using test::read_file;
using test::real_data_path;

namespace {

// Every line of these recordings is a sample or the header.
std::vector<ParsedSample> parse(const std::string& text, const ParserOptions& o) {
  std::uint64_t rejected = 0;
  auto s = test::parse_text(text, o, &rejected);
  CHECK(rejected == 0);
  return s;
}

double spread_pct(const std::vector<double>& r) {
  double m = 0, v = 0;
  for (double x : r) m += x;
  m /= r.size();
  for (double x : r) v += (x - m) * (x - m);
  return 100 * std::sqrt(v / r.size()) / m;
}

// Sample noise as a percentage of the calibrated radius, from second
// differences (white noise of std s gives std sqrt(6) s; the smooth roll
// contributes only its curvature), made robust with the median.
double noise_pct(const std::vector<Vec2>& h) {
  std::vector<double> d;
  double r = 0;
  for (std::size_t i = 1; i + 1 < h.size(); ++i) {
    const Vec2 e = h[i + 1] - 2 * h[i] + h[i - 1];
    d.push_back(std::abs(e.x())), d.push_back(std::abs(e.y()));
  }
  for (const Vec2& p : h) r += p.norm();
  r /= double(h.size());
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  return 100 * d[d.size() / 2] / 0.6745 / std::sqrt(6.0) / r;
}

struct Outcome {
  double before = 0, after = 0, noise = 0;
  CalibrationReport rep;
};

Outcome calibrate_file(const std::vector<ParsedSample>& s) {
  const std::vector<double> xy = test::xy_of(s);
  auto r = calibrate({{0, PointSpan{xy.data(), s.size()}}}, CalibrationOptions());
  REQUIRE_MESSAGE(r.ok(), r.error.message);
  Outcome o;
  o.rep = r.value;
  std::vector<double> rb, ra;
  std::vector<Vec2> h;
  Vec2 mean = Vec2::Zero();
  for (std::size_t i = 0; i < s.size(); ++i) mean += Vec2(xy[2 * i], xy[2 * i + 1]);
  mean /= double(s.size());
  const Calibration c = calibration_of(r.value);
  for (std::size_t i = 0; i < s.size(); ++i) {
    const Vec2 p(xy[2 * i], xy[2 * i + 1]);
    rb.push_back((p - mean).norm());
    h.push_back(c.K * (p - c.b));
    ra.push_back(h.back().norm());
  }
  o.before = spread_pct(rb), o.after = spread_pct(ra);
  o.noise = noise_pct(h);
  return o;
}

}  // namespace

TEST_CASE("real data: calibrated radius spread shrinks on every file") {
  for (const test::RealRecording& f : test::kRealRecordings) {
    std::string text;
    if (!test::read_recording(f, &text)) continue;
    const auto s = parse(text, f.parser_options());
    REQUIRE(s.size() > 100);
    const Outcome r = calibrate_file(s);
    MESSAGE(std::string(f.path) << ": radius spread " << r.before << "% -> " << r.after << "%, turns "
                   << r.rep.azimuths[0].coverage.turns << ", outliers " << r.rep.azimuths[0].outliers.size()
                   << ", sample noise " << r.noise << "% of the radius (the simulator's default, 4 counts on its "
                   << "2500-3200-count calibrated radius, is 0.13-0.16%)");
    CHECK(r.after < 0.5 * r.before);
    CHECK(r.noise > 0.01);
    CHECK(r.noise < 20);
    CHECK(r.rep.azimuths[0].coverage.turns >= 1);
  }
}

TEST_CASE("real data: heading after calibration tracks the integrated gyro") {
  std::string mag, gyro;
  const std::string base = real_data_path("sunsided_sensor_fusion/set-2_rotate-ccw-around-z-pointing-up__");
  if (!read_file(base + "hmc5883l_compass.csv", &mag) || !read_file(base + "mpu6050_gyroscope.csv", &gyro)) {
    MESSAGE("skipped: the sunsided gyro recording is absent");
    return;
  }
  ParserOptions om;
  om.x.name = "mag_x", om.y.name = "mag_y";
  const auto m = parse(mag, om);
  ParserOptions og;
  og.x.name = "gyro_z", og.y.name = "gyro_y";
  const auto g = parse(gyro, og);
  REQUIRE(g.size() > 100);
  // Gyro bias from the first and last second, when the sensor rests.
  double bias = 0;
  int nb = 0;
  const double t_end = g.back().t;
  for (auto& s : g)
    if (s.t < g.front().t + 1 || s.t > t_end - 1) bias += s.x, ++nb;
  bias /= nb;
  std::vector<double> gt, ga;  // integrated angle, degrees
  double ang = 0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (i > 0) ang += (g[i].x - bias) * (g[i].t - g[i - 1].t);
    gt.push_back(g[i].t), ga.push_back(ang);
  }
  const Outcome r = calibrate_file(m);
  const Calibration c = calibration_of(r.rep);
  // Unwrapped magnetic heading at the compass times; compare with the gyro
  // angle interpolated there, after one fixed offset, in the better of the
  // two senses (the axes' handedness is not documented).
  std::vector<double> head;
  double prev = 0, unwrapped = 0;
  for (std::size_t i = 0; i < m.size(); ++i) {
    const Vec2 h = c.K * (Vec2(m[i].x, m[i].y) - c.b);
    const double a = std::atan2(h.y(), h.x()) * 180 / M_PI;
    if (i > 0) unwrapped += angle_diff_deg(a, prev);
    prev = a;
    head.push_back(unwrapped);
  }
  double best = 1e9, span = 0;
  for (double sign : {1.0, -1.0}) {
    std::vector<double> d;
    std::size_t k = 0;
    for (std::size_t i = 0; i < m.size(); ++i) {
      while (k + 1 < gt.size() && gt[k + 1] < m[i].t) ++k;
      if (k + 1 >= gt.size() || m[i].t < gt[0]) continue;
      const double w = (m[i].t - gt[k]) / (gt[k + 1] - gt[k]);
      d.push_back(sign * head[i] - (ga[k] + w * (ga[k + 1] - ga[k])));
    }
    double mean = 0;
    for (double x : d) mean += x;
    mean /= d.size();
    double ss = 0;
    for (double x : d) ss += (x - mean) * (x - mean);
    best = std::min(best, std::sqrt(ss / d.size()));
  }
  span = std::abs(ga.back());
  MESSAGE("gyro integrated " << span << " deg; calibrated heading vs gyro: " << best << " deg RMS");
  CHECK(span > 600);
  // Hand-held about a vertical axis: tilt mixes the large vertical field into
  // the plane, which no 2-D calibration removes (the radius spread stays near
  // 10%). The bound is what that allows, not what a rig would give.
  CHECK(best < 25);
  // The report's prediction against this reference (docs/evaluation.md,
  // "Real recordings"): 6.3 deg predicted, 18.2 observed. The residual about
  // the ellipse is systematic here (tilt), and the gyro integral has its own
  // error; the prediction is low by about 3x, and this holds it to that.
  MESSAGE("predicted roll error " << r.rep.predicted_roll_rms_deg << " deg RMS, grade " << std::string(1, r.rep.quality.grade)
                                  << "; observed against the gyro " << best << " deg");
  CHECK(r.rep.predicted_roll_rms_deg > best / 4);
  CHECK(r.rep.predicted_roll_rms_deg < best * 1.5);
  CHECK(r.rep.quality.grade == 'E');
}

// The 3-D tumbles (negative cases): --sets turns must refuse them, and a
// --rows selection it suggests must split cleanly when taken (before, it
// suggested stretches that failed again).
TEST_CASE("real data: --sets turns refuses the tumbles, and any --rows it suggests works") {
  struct Tumble {
    const char* path;
    const char* x;
    const char* y;
  };
  const Tumble tumbles[] = {
      {"CK-Explorer_Mag-Acc-Calibration/acc_mag_log.csv", "mx", "my"},
      {"CK-Explorer_Mag-Acc-Calibration/acc_mag_log.csv", "my", "mz"},
      {"tomisuarez2_MagnetometerCalibration/noisy_raw_data.csv", "mx", "my"},
      {"tomisuarez2_MagnetometerCalibration/filtered_raw_data.csv", "my", "mz"},
      {"sebkm_sensor_fusion/sphere.csv", "8", "9"},
      {"sebkm_sensor_fusion/sphere.csv", "9", "10"},
      {"sebkm_sensor_fusion/sphere.csv", "8", "10"},
  };
  auto column = [](const char* c) {
    ColumnRef r;
    if (c[0] >= '0' && c[0] <= '9') r.index = std::stoi(c);
    else r.name = c;
    return r;
  };
  for (const Tumble& t : tumbles) {
    std::string text;
    const std::string path = test::real_data_path(t.path);
    if (!test::read_file(path, &text)) {
      MESSAGE("skipped: " << path << " is absent (real data live outside the project)");
      continue;
    }
    CAPTURE(path);
    ParserOptions o;
    o.x = column(t.x), o.y = column(t.y);
    const auto samples = test::parse_text(text, o);
    REQUIRE(samples.size() > 100);
    const auto r = split_turns(samples);
    CHECK(r.error.status == Status::not_ellipse);
    const std::size_t at = r.error.message.find("--rows ");
    unsigned long long first = 0, last = 0;
    if (at != std::string::npos && std::sscanf(r.error.message.c_str() + at, "--rows %llu:%llu", &first, &last) == 2) {
      o.first_line = first, o.last_line = last;
      const auto taken = split_turns(test::parse_text(text, o));
      CHECK_MESSAGE(taken.ok(), taken.error.message);
    }
  }
}

// The recordings of one rotation plane split into their turns: two turns
// each in the hand-held sunsided files, five in sebkm's (136 samples, 25 to
// 27 a turn, each counted as one).
TEST_CASE("real data: --sets turns splits the one-plane recordings into their turns") {
  struct OnePlane {
    const char* path;
    const char* x;
    const char* y;
    std::size_t turns;
  };
  const OnePlane files[] = {
      {"sunsided_sensor_fusion/set-2_rotate-ccw-around-z-pointing-up__hmc5883l_compass.csv", "mag_x", "mag_y", 2},
      {"sunsided_sensor_fusion/set-2_rotate-ccw-around-x-pointing-forward__hmc5883l_compass.csv", "mag_y", "mag_z", 2},
      {"sunsided_sensor_fusion/set-2_rotate-ccw-around-y-pointing-left__hmc5883l_compass.csv", "mag_x", "mag_z", 2},
      {"sebkm_sensor_fusion/mag_bug_fixed.csv", "2", "3", 5},
  };
  for (const OnePlane& f : files) {
    std::string text;
    const std::string path = test::real_data_path(f.path);
    if (!test::read_file(path, &text)) {
      MESSAGE("skipped: " << path << " is absent (real data live outside the project)");
      continue;
    }
    CAPTURE(path);
    ParserOptions o;
    if (f.x[0] >= '0' && f.x[0] <= '9') o.x.index = std::stoi(f.x), o.y.index = std::stoi(f.y);
    else o.x.name = f.x, o.y.name = f.y;
    const auto t = split_turns(test::parse_text(text, o));
    REQUIRE_MESSAGE(t.ok(), t.error.message);
    CHECK(t.value.xy.size() == f.turns);
    std::vector<AzimuthInput> in;
    for (std::size_t k = 0; k < t.value.xy.size(); ++k) in.push_back({NAN, PointSpan{t.value.xy[k].data(), t.value.xy[k].size() / 2}});
    const auto r = calibrate(in, CalibrationOptions{});
    REQUIRE_MESSAGE(r.ok(), r.error.message);
    for (const AzimuthReport& a : r.value.azimuths) CHECK(a.coverage.turns == 1);
  }
}
