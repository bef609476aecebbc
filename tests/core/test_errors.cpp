// Every error path of the core gives its specific status and a message that
// says what and where.
#include <doctest/doctest.h>

#include <limits>

#include "helpers.hpp"
#include "magcal/ellipse_fit.hpp"

using namespace magcal;

namespace {
Result<CalibrationReport> one_set(const std::vector<double>& xy, CalibrationOptions o = {}) {
  return calibrate({{45, PointSpan{xy.data(), xy.size() / 2}}}, o);
}
std::vector<double> circle(int n, double r = 100, double arc = 360) {
  return test::ellipse_points(make_ellipse(Vec2(500, 300), r, r * 0.8, 10), n, 0, arc);
}
}  // namespace

TEST_CASE("no sets") {
  auto r = calibrate({}, {});
  CHECK(r.error.status == Status::too_few_samples);
  CHECK(r.error.message.find("no data sets") != std::string::npos);
}

TEST_CASE("fewer than 5 samples names the set") {
  auto r = one_set(circle(4));
  CHECK(r.error.status == Status::too_few_samples);
  CHECK(r.error.message.find("set 0 (azimuth 45 deg)") != std::string::npos);
  CHECK(fit_ellipse(PointSpan{nullptr, 0}, FitMethod::lsq).error.status == Status::too_few_samples);
}

TEST_CASE("NaN and infinity name the sample") {
  auto xy = circle(50);
  xy[2 * 17 + 1] = std::numeric_limits<double>::quiet_NaN();
  auto r = one_set(xy);
  CHECK(r.error.status == Status::non_finite);
  CHECK(r.error.message.find("sample 17") != std::string::npos);
  xy[2 * 17 + 1] = std::numeric_limits<double>::infinity();
  CHECK(one_set(xy).error.status == Status::non_finite);
  std::vector<AzimuthInput> in{{std::numeric_limits<double>::infinity(), PointSpan{circle(50).data(), 50}}};
  auto c = circle(50);
  in[0].points.xy = c.data();
  CHECK(calibrate(in, {}).error.status == Status::non_finite);  // NaN would be an unknown azimuth
}

TEST_CASE("all samples equal, and collinear samples, are degenerate") {
  std::vector<double> same(40, 7.0);
  for (FitMethod m : {FitMethod::lsq, FitMethod::direct, FitMethod::taubin, FitMethod::geometric}) {
    CHECK(fit_ellipse(PointSpan{same.data(), 20}, m).error.status == Status::degenerate);
  }
  std::vector<double> line;
  for (int i = 0; i < 30; ++i) line.push_back(i), line.push_back(2 * i + 1);
  auto r = one_set(line);
  CHECK(r.error.status == Status::degenerate);
  CHECK(r.error.message.find("collinear") != std::string::npos);
}

TEST_CASE("a hyperbola is never returned as a calibration") {
  std::vector<double> h;
  for (int i = -20; i <= 20; ++i) {
    const double t = i * 0.1;
    h.push_back(std::cosh(t)), h.push_back(std::sinh(t));
    h.push_back(-std::cosh(t)), h.push_back(std::sinh(t));
  }
  for (FitMethod m : {FitMethod::lsq, FitMethod::taubin}) {
    auto f = fit_ellipse(PointSpan{h.data(), h.size() / 2}, m);
    CHECK(f.error.status == Status::not_ellipse);
    CHECK(f.error.message.find("hyperbola") != std::string::npos);
  }
  CalibrationOptions o = document_options();
  CHECK(one_set(h, o).error.status == Status::not_ellipse);
}

TEST_CASE("a tiny arc fails the coverage check and says where the gap is") {
  CalibrationOptions o;
  o.min_coverage_deg = 90;
  o.reject_outliers = false;
  auto r = one_set(circle(40, 100, 40), o);
  CHECK(r.error.status == Status::insufficient_coverage);
  CHECK(r.error.message.find("covers only") != std::string::npos);
  CHECK(r.error.message.find("no samples from phase") != std::string::npos);
}

TEST_CASE("values near the double range do not crash") {
  auto xy = circle(40);
  for (auto& v : xy) v *= 1e300;
  auto r = one_set(xy);
  CHECK_FALSE(r.ok());
  CHECK((r.error.status == Status::invalid_argument || r.error.status == Status::non_finite || r.error.status == Status::degenerate ||
         r.error.status == Status::singular || r.error.status == Status::not_ellipse));
  auto tiny = circle(40);
  for (auto& v : tiny) v *= 1e-310;  // denormals
  CHECK_FALSE(one_set(tiny).ok());
}

TEST_CASE("options out of range name the option") {
  const auto xy = circle(60);
  CalibrationOptions o;
  o.min_coverage_deg = 400;
  CHECK(one_set(xy, o).error.message.find("min_coverage_deg") != std::string::npos);
  o = {};
  o.radius = RadiusMode::reference;
  o.reference_radius = -1;
  CHECK(one_set(xy, o).error.status == Status::invalid_argument);
  o = {};
  o.max_iterations = 0;
  CHECK(one_set(xy, o).error.status == Status::invalid_argument);
  o = {};
  o.method = static_cast<Method>(9);
  CHECK(one_set(xy, o).error.status == Status::invalid_argument);
  o = {};
  o.bias = BiasModel::harmonic;  // one azimuth cannot separate b from the harmonic terms
  CHECK(one_set(xy, o).error.status == Status::invalid_argument);
}

TEST_CASE("a null pointer with a count is an invalid argument") {
  std::vector<AzimuthInput> in{{0, PointSpan{nullptr, 10}}};
  CHECK(calibrate(in, {}).error.status == Status::invalid_argument);
}

TEST_CASE("status names are stable") {
  CHECK(std::string(status_name(Status::too_few_samples)) == "TOO_FEW_SAMPLES");
  CHECK(std::string(status_name(Status::insufficient_coverage)) == "INSUFFICIENT_COVERAGE");
  CHECK(static_cast<int>(Status::internal) == 15);
}
