// The bad-input table of docs/bad-inputs.md, C++ layer: one TEST_CASE per
// row (named "bad input: <row>"), each asserting the specific status, the
// gist of the message, and that whatever object was given (a StreamParser;
// calibrate() itself is stateless) still works afterwards.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "helpers.hpp"
#include "magcal/ellipse_fit.hpp"
#include "magcal/stream_parser.hpp"

using namespace magcal;

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

std::vector<double> ring(int n, double arc = 360, Vec2 centre = Vec2(500, 300)) {
  return test::ellipse_points(make_ellipse(centre, 100, 80, 10), n, 0, arc);
}

Result<CalibrationReport> one_set(const std::vector<double>& xy, CalibrationOptions o = {}) {
  return calibrate({{45, PointSpan{xy.data(), xy.size() / 2}}}, o);
}

bool mentions(const Error& e, const char* needle) {
  const bool found = e.message.find(needle) != std::string::npos;
  if (!found) MESSAGE("message '" << e.message << "' does not mention '" << needle << "'");
  return found;
}

// A good two-azimuth calibration succeeds: what "still usable" means for the
// stateless calibrate() after an error.
void good_calibration_still_works() {
  const auto a = ring(120), b = ring(120, 360, Vec2(510, 290));
  auto r = calibrate({{0, PointSpan{a.data(), 120}}, {180, PointSpan{b.data(), 120}}}, {});
  REQUIRE(r.ok());
  CHECK(r.value.azimuths.size() == 2);
}

// The parser still reads a good line after whatever came before.
void parser_still_works(StreamParser& p) {
  std::vector<ParsedSample> out;
  const std::string good = "\n11,22\n";
  REQUIRE(p.feed(good.data(), good.size(), out).status == Status::ok);
  REQUIRE(p.finish(out).status == Status::ok);
  REQUIRE_FALSE(out.empty());
  CHECK(out.back().x == 11);
  CHECK(out.back().y == 22);
}

}  // namespace

TEST_CASE("bad input: empty input") {
  auto r = calibrate({}, {});
  CHECK(r.error.status == Status::too_few_samples);
  CHECK(mentions(r.error, "no data sets"));
  auto e = calibrate({{0, PointSpan{nullptr, 0}}}, {});
  CHECK(e.error.status == Status::too_few_samples);
  CHECK(mentions(e.error, "set 0"));
  CHECK(fit_ellipse(PointSpan{nullptr, 0}, FitMethod::geometric).error.status == Status::too_few_samples);
  StreamParser p;
  std::vector<ParsedSample> out;
  CHECK(p.feed(nullptr, 0, out).status == Status::ok);
  CHECK(p.finish(out).status == Status::ok);
  CHECK(out.empty());
  CHECK(p.rejected_count() == 0);
  good_calibration_still_works();
  parser_still_works(p);
}

TEST_CASE("bad input: fewer than 5 samples in a set") {
  const auto good = ring(100), four = ring(4);
  auto r = calibrate({{0, PointSpan{good.data(), 100}}, {90, PointSpan{four.data(), 4}}}, {});
  CHECK(r.error.status == Status::too_few_samples);
  CHECK(mentions(r.error, "set 1 (azimuth 90 deg)"));
  CHECK(mentions(r.error, "4 usable samples"));
  CHECK(fit_ellipse(PointSpan{four.data(), 4}, FitMethod::lsq).error.status == Status::too_few_samples);
  good_calibration_still_works();
}

TEST_CASE("bad input: one set") {
  // One azimuth is a valid (if weak) calibration: it succeeds and the quality
  // grade says why it is weak; the harmonic bias model cannot work with it.
  const auto xy = ring(200);
  auto r = one_set(xy);
  REQUIRE(r.ok());
  CHECK(r.value.quality.grade != 'A');
  bool said = false;
  for (const auto& reason : r.value.quality.reasons) said |= reason.find("only 1 azimuth") != std::string::npos;
  CHECK(said);
  CalibrationOptions o;
  o.bias = BiasModel::harmonic;
  auto h = one_set(xy, o);
  CHECK(h.error.status == Status::invalid_argument);
  CHECK(mentions(h.error, "bias"));
  good_calibration_still_works();
}

TEST_CASE("bad input: NaN or infinity anywhere") {
  auto xy = ring(50);
  for (double bad : {kNaN, kInf, -kInf}) {
    xy[2 * 17 + 1] = bad;
    auto r = one_set(xy);
    CHECK(r.error.status == Status::non_finite);
    CHECK(mentions(r.error, "sample 17"));
    CHECK(fit_ellipse(PointSpan{xy.data(), 50}, FitMethod::taubin).error.status == Status::non_finite);
  }
  const auto ok = ring(50);
  auto az = calibrate({{std::numeric_limits<double>::infinity(), PointSpan{ok.data(), 50}}}, {});
  CHECK(az.error.status == Status::non_finite);
  CHECK(mentions(az.error, "azimuth is infinite"));
  // NaN is an unknown azimuth (a labelled set or a turn): the mean bias, no error.
  CHECK(calibrate({{kNaN, PointSpan{ok.data(), 50}}}, {}).ok());
  // In options: every floating option rejects NaN/inf by name.
  CalibrationOptions o;
  o.outlier_sigma = kNaN;
  CHECK(mentions(one_set(ok, o).error, "outlier_sigma"));
  o = {};
  o.min_coverage_deg = kNaN;
  CHECK(mentions(one_set(ok, o).error, "min_coverage_deg"));
  o = {};
  o.saturation_low = -kInf;
  o.saturation_high = kInf;
  auto s = one_set(ok, o);
  CHECK(s.error.status == Status::invalid_argument);
  CHECK(mentions(s.error, "saturation"));
  // In text: "nan", "inf" and overflowing numbers are rejected lines, not samples.
  StreamParser p;
  std::vector<ParsedSample> out;
  const std::string text = "x,y\nnan,1\n1,inf\n1e999,2\n-Infinity,3\n";
  CHECK(p.feed(text.data(), text.size(), out).status == Status::ok);
  CHECK(out.empty());
  CHECK(p.rejected_count() == 4);
  CHECK(p.rejected()[0].reason == Status::parse_error);
  CHECK(p.rejected()[0].line == 2);
  // Applying a calibration to a NaN sample gives NaN out, not an error.
  Calibration c;
  const double in[2] = {kNaN, 1};
  double xy_out[2], roll = 0;
  apply_calibration(c, PointSpan{in, 1}, xy_out, &roll);
  CHECK(std::isnan(xy_out[0]));
  CHECK(std::isnan(roll));
  good_calibration_still_works();
  parser_still_works(p);
}

TEST_CASE("bad input: all samples equal") {
  std::vector<double> same(40, 7.0);
  for (FitMethod m : {FitMethod::lsq, FitMethod::direct, FitMethod::taubin, FitMethod::geometric, FitMethod::lsq_origin}) {
    CAPTURE(fit_method_name(m));
    auto f = fit_ellipse(PointSpan{same.data(), 20}, m);
    CHECK(f.error.status == Status::degenerate);
    CHECK(mentions(f.error, "all samples are equal"));
  }
  CalibrationOptions o;
  o.exclude_saturated = false;
  auto r = one_set(same, o);
  CHECK(r.error.status == Status::degenerate);
  CHECK(mentions(r.error, "set 0"));
  // With saturation detection on (the default) a constant set is one long
  // plateau: every sample is excluded as clipped, leaving none to fit.
  auto d = one_set(same);
  CHECK(d.error.status == Status::too_few_samples);
  CHECK(mentions(d.error, "0 usable samples"));
  good_calibration_still_works();
}

TEST_CASE("bad input: collinear samples") {
  std::vector<double> line;
  for (int i = 0; i < 30; ++i) line.push_back(i), line.push_back(2 * i + 1);
  for (FitMethod m : {FitMethod::lsq, FitMethod::direct, FitMethod::taubin, FitMethod::geometric}) {
    CAPTURE(fit_method_name(m));
    CHECK(fit_ellipse(PointSpan{line.data(), 30}, m).error.status == Status::degenerate);
  }
  auto r = one_set(line);
  CHECK(r.error.status == Status::degenerate);
  CHECK(mentions(r.error, "collinear"));
  good_calibration_still_works();
}

TEST_CASE("bad input: a tiny arc") {
  const auto arc = ring(100, 20);
  auto r = one_set(arc);  // default min_coverage_deg = 90
  CHECK(r.error.status == Status::insufficient_coverage);
  CHECK(mentions(r.error, "covers only"));
  CHECK(mentions(r.error, "minimum 90"));
  good_calibration_still_works();
}

TEST_CASE("bad input: a hyperbola or parabola fit") {
  std::vector<double> hyp, par;
  for (int i = -20; i <= 20; ++i) {
    const double t = i * 0.1;
    hyp.push_back(std::cosh(t)), hyp.push_back(std::sinh(t));
    hyp.push_back(-std::cosh(t)), hyp.push_back(std::sinh(t));
  }
  for (int i = -30; i <= 30; ++i) par.push_back(i), par.push_back(0.1 * i * i);
  for (const auto* pts : {&hyp, &par}) {
    const PointSpan s{pts->data(), pts->size() / 2};
    // The unconstrained conic fits find the non-ellipse and say so ...
    for (FitMethod m : {FitMethod::lsq, FitMethod::taubin}) {
      auto f = fit_ellipse(s, m);
      CHECK(f.error.status == Status::not_ellipse);
      CHECK(mentions(f.error, "hyperbola"));
    }
    // ... and calibrate() never turns one into a calibration.
    CHECK(calibrate({{0, s}}, {}).error.status == Status::not_ellipse);
    CHECK(calibrate({{0, s}}, document_options()).error.status == Status::not_ellipse);
  }
  good_calibration_still_works();
}

TEST_CASE("bad input: a conic through the origin") {
  // The document's literal fit (F normalised to -1, origin of the raw frame)
  // cannot represent a conic through (0, 0): SINGULAR, naming the cause. The
  // other estimators centre the data first and fit it fine.
  const auto xy = test::ellipse_points(make_ellipse(Vec2(1000, 0), 1000, 800, 0), 100);
  auto f = fit_ellipse(PointSpan{xy.data(), 100}, FitMethod::lsq_origin);
  CHECK(f.error.status == Status::singular);
  CHECK(mentions(f.error, "passes through the origin"));
  CalibrationOptions o = document_options();
  o.fit = FitMethod::lsq_origin;
  auto r = calibrate({{0, PointSpan{xy.data(), 100}}, {90, PointSpan{xy.data(), 100}}}, o);
  CHECK(r.error.status == Status::singular);
  CHECK(mentions(r.error, "set 0"));
  CHECK(fit_ellipse(PointSpan{xy.data(), 100}, FitMethod::lsq).ok());
  good_calibration_still_works();
}

TEST_CASE("bad input: values near the double range") {
  // Fourth-order moments of |x| > ~1e77 overflow: a specific NON_FINITE error
  // saying so, never inf/NaN in a result.
  // calibrate() refuses coordinates past limits::max_abs_sample at the door.
  for (double scale : {1e300, 1e150, 1e100}) {
    CAPTURE(scale);
    auto xy = ring(40);
    for (auto& v : xy) v *= scale;
    auto r = one_set(xy);
    CHECK(r.error.status == Status::invalid_argument);
    CHECK(mentions(r.error, "beyond the limit"));
    CHECK(fit_ellipse(PointSpan{xy.data(), 40}, FitMethod::geometric).error.status == Status::non_finite);
  }
  // +-DBL_MAX alternating: a plateau at both ends, excluded as saturated.
  auto mx = ring(40);
  for (auto& v : mx) v = v > 400 ? std::numeric_limits<double>::max() : -std::numeric_limits<double>::max();
  CHECK_FALSE(one_set(mx).ok());
  // Denormals: the spread underflows to zero, so the set is degenerate.
  auto tiny = ring(40);
  for (auto& v : tiny) v *= 1e-310;
  auto t = one_set(tiny);
  CHECK(t.error.status == Status::degenerate);
  // Text: a number past the double range is a rejected line.
  StreamParser p;
  std::vector<ParsedSample> out;
  const std::string text = "1e15,1\n1e308,1\n1e309,1\n";
  p.feed(text.data(), text.size(), out);
  CHECK(out.size() == 1);
  CHECK(p.rejected_count() == 2);
  REQUIRE(p.rejected().size() == 2);
  CHECK(p.rejected()[0].message.find("beyond the limit") != std::string::npos);
  CHECK(p.rejected()[1].message.find("not a finite decimal number") != std::string::npos);
  good_calibration_still_works();
  parser_still_works(p);
}

TEST_CASE("bad input: NULL pointer with a count") {
  auto r = calibrate({{0, PointSpan{nullptr, 10}}}, {});
  CHECK(r.error.status == Status::invalid_argument);
  CHECK(mentions(r.error, "null"));
  CHECK(fit_ellipse(PointSpan{nullptr, 10}, FitMethod::lsq).error.status == Status::invalid_argument);
  StreamParser p;
  std::vector<ParsedSample> out;
  CHECK(p.feed(nullptr, 5, out).status == Status::invalid_argument);
  good_calibration_still_works();
  parser_still_works(p);
}

TEST_CASE("bad input: options out of range") {
  const auto xy = ring(60);
  struct Case {
    const char* name;
    void (*set)(CalibrationOptions&);
  };
  const Case cases[] = {
      {"method", [](CalibrationOptions& o) { o.method = static_cast<Method>(9); }},
      {"fit", [](CalibrationOptions& o) { o.fit = static_cast<FitMethod>(-1); }},
      {"k_form", [](CalibrationOptions& o) { o.k_form = static_cast<KForm>(7); }},
      {"radius", [](CalibrationOptions& o) { o.radius = static_cast<RadiusMode>(7); }},
      {"bias", [](CalibrationOptions& o) { o.bias = static_cast<BiasModel>(7); }},
      {"reference_radius", [](CalibrationOptions& o) { o.radius = RadiusMode::reference, o.reference_radius = -1; }},
      {"min_coverage_deg", [](CalibrationOptions& o) { o.min_coverage_deg = 400; }},
      {"outlier_sigma", [](CalibrationOptions& o) { o.outlier_sigma = 0; }},
      {"max_iterations", [](CalibrationOptions& o) { o.max_iterations = 0; }},
      {"max_iterations", [](CalibrationOptions& o) { o.max_iterations = 10001; }},
  };
  for (const Case& c : cases) {
    CAPTURE(c.name);
    CalibrationOptions o;
    c.set(o);
    auto r = one_set(xy, o);
    CHECK(r.error.status == Status::invalid_argument);
    CHECK(mentions(r.error, c.name));
    CHECK(validate(o).status == Status::invalid_argument);
  }
  // Parser options: a line limit outside [16, 1 << 24], or a delimiter
  // that can be part of a number (it would misread every column). The
  // parser refuses to read before any line.
  std::vector<std::pair<ParserOptions, const char*>> bad_parser;
  for (std::size_t len : {std::size_t(3), std::size_t(1) << 25}) {
    bad_parser.emplace_back(ParserOptions{}, "max_line_length");
    bad_parser.back().first.max_line_length = len;
  }
  for (char d : {'7', '.', '-', 'e', '\n'}) {
    bad_parser.emplace_back(ParserOptions{}, "delimiter");
    bad_parser.back().first.delimiter = d;
  }
  for (const auto& [po, name] : bad_parser) {
    StreamParser p(po);
    std::vector<ParsedSample> out;
    const Error e = p.feed("172\n", 4, out);
    CHECK(e.status == Status::invalid_argument);
    CHECK(mentions(e, name));
    CHECK(out.empty());
  }
  good_calibration_still_works();
}

TEST_CASE("bad input: a 10 MB line without a newline") {
  StreamParser p;  // default max_line_length 4096
  std::vector<ParsedSample> out;
  const std::string big(10 * 1024 * 1024, '7');
  for (std::size_t i = 0; i < big.size(); i += 65536) CHECK(p.feed(big.data() + i, 65536, out).status == Status::ok);
  CHECK(p.finish(out).status == Status::ok);
  CHECK(out.empty());
  REQUIRE(p.rejected_count() == 1);
  CHECK(p.rejected()[0].reason == Status::line_too_long);
  CHECK(p.rejected()[0].line == 1);
  CHECK(p.rejected()[0].message.size() < 200);  // an excerpt, not the line
  // In one piece, too.
  StreamParser q;
  CHECK(q.feed(big.data(), big.size(), out).status == Status::ok);
  CHECK(q.finish(out).status == Status::ok);
  CHECK(q.rejected_count() == 1);
  parser_still_works(p);
  parser_still_works(q);
}

TEST_CASE("bad input: binary garbage") {
  std::string junk;
  std::uint32_t k = 12345;
  for (int i = 0; i < 100000; ++i) {
    k = k * 1103515245u + 12345u;
    junk.push_back(static_cast<char>(k >> 24));
  }
  StreamParser p;
  std::vector<ParsedSample> out;
  for (std::size_t i = 0; i < junk.size(); i += 777)
    CHECK(p.feed(junk.data() + i, std::min<std::size_t>(777, junk.size() - i), out).status == Status::ok);
  CHECK(p.finish(out).status == Status::ok);
  CHECK(p.rejected_count() > 0);
  CHECK(p.rejected().size() <= p.options().max_rejects_kept);
  for (const auto& r : p.rejected()) {
    CHECK((r.reason == Status::parse_error || r.reason == Status::line_too_long));
    for (unsigned char ch : r.message) CHECK((ch >= 0x20 && ch < 0x7f));  // shown escaped
  }
  // Whatever was accepted is finite.
  for (const auto& s : out) CHECK((std::isfinite(s.x) && std::isfinite(s.y)));
  parser_still_works(p);  // no reset needed: the garbage fixed no column layout
}

TEST_CASE("bad input: a stray first line does not cost the next line") {
  // A first line rejected as a header (one word) or as data (one number)
  // must not fix the delimiter it was split with; if it did, the first real
  // line after it ("1,2", split on spaces) would be rejected too.
  for (std::string first : {"g", "Starting...", "5", "-"}) {
    CAPTURE(first);
    StreamParser p;
    std::vector<ParsedSample> out;
    const std::string text = first + "\n1,2\n3,4\n";
    CHECK(p.feed(text.data(), text.size(), out).status == Status::ok);
    CHECK(p.rejected_count() == 1);
    REQUIRE(out.size() == 2);
    CHECK(out[0].x == 1);
    CHECK(out[0].line == 2);
  }
}

TEST_CASE("bad input: invalid UTF-8") {
  StreamParser p;
  std::vector<ParsedSample> out;
  // Overlong encoding, lone continuation byte, truncated sequence, UTF-16 BOM.
  const std::string text = std::string("x,y\n\xC0\xAF,1\n1,\x80\n\xE2\x82,3\n\xFF\xFE""1,2\n5,6\n");
  CHECK(p.feed(text.data(), text.size(), out).status == Status::ok);
  CHECK(p.finish(out).status == Status::ok);
  REQUIRE(out.size() == 1);
  CHECK(out[0].x == 5);
  CHECK(p.rejected_count() == 4);
  for (const auto& r : p.rejected()) {
    CHECK(r.reason == Status::parse_error);
    CHECK(r.message.find("\\x") != std::string::npos);
  }
  parser_still_works(p);
}

TEST_CASE("bad input: the sample cap") {
  ParserOptions o;
  o.max_samples = 3;
  StreamParser p(o);
  std::vector<ParsedSample> out;
  const std::string text = "1,2\n3,4\n5,6\n7,8\n";
  const Error e = p.feed(text.data(), text.size(), out);
  CHECK(e.status == Status::limit_exceeded);
  CHECK(mentions(e, "max_samples"));
  CHECK(out.size() == 3);
  // The samples parsed before the cap are kept; a reset starts over.
  p.reset();
  parser_still_works(p);
}
