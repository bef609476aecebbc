// The line formats devices print (MotionCal "Raw:", key-value), text
// azimuth labels, logs split into roll turns, and row/time selection: each
// against the same samples in plain CSV.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <utility>

#include "../../eval/evaluation.hpp"
#include "magcal/apply.hpp"
#include "magcal/calibration.hpp"
#include "magcal/report_text.hpp"
#include "magcal/simulator.hpp"
#include "magcal/stream_parser.hpp"

using namespace magcal;

namespace {

struct Parsed {
  std::vector<ParsedSample> samples;
  StreamParser parser;
};

Parsed parse(const std::string& text, ParserOptions o = {}, std::size_t chunk = 0) {
  Parsed r{{}, StreamParser(o)};
  if (chunk == 0) chunk = text.size() + 1;
  for (std::size_t i = 0; i < text.size(); i += chunk)
    REQUIRE(r.parser.feed(text.data() + i, std::min(chunk, text.size() - i), r.samples).status == Status::ok);
  REQUIRE(r.parser.finish(r.samples).status == Status::ok);
  const LineCounts& c = r.parser.counts();
  CHECK(c.samples + c.skipped + c.unselected + c.header + c.rejected == c.lines);
  return r;
}

// The rejected lines are these, in order: their line numbers, and a part of
// each message (empty: any).
void check_rejected(const StreamParser& p, std::initializer_list<std::pair<std::uint64_t, const char*>> want) {
  REQUIRE(p.rejected().size() == want.size());
  std::size_t i = 0;
  for (const auto& [line, part] : want) {
    const RejectedLine& r = p.rejected()[i++];
    CAPTURE(r.message);
    CHECK(r.line == line);
    CHECK(r.message.find(part) != std::string::npos);
  }
}

std::vector<AzimuthInput> inputs(const SampleSets& s) {
  std::vector<AzimuthInput> in;
  for (std::size_t i = 0; i < s.xy.size(); ++i)
    in.push_back({s.azimuth_deg[i], PointSpan{s.xy[i].data(), s.xy[i].size() / 2}, s.label[i], s.first_line[i],
                  s.last_line[i]});
  return in;
}

CalibrationReport calibrate_sets(const SampleSets& s, CalibrationOptions o = {}) {
  auto r = calibrate(inputs(s), o);
  REQUIRE_MESSAGE(r.ok(), r.error.message);
  return r.value;
}

CalibrationReport by_azimuth(const Parsed& p, CalibrationOptions o = {}) {
  auto g = group_by_azimuth(p.samples, limits::max_sets, &p.parser.labels());
  REQUIRE(g.ok());
  return calibrate_sets(g.value, o);
}

void same_calibration(const CalibrationReport& a, const CalibrationReport& b) {
  CHECK(a.K(0, 0) == b.K(0, 0));
  CHECK(a.K(0, 1) == b.K(0, 1));
  CHECK(a.K(1, 1) == b.K(1, 1));
  CHECK(a.b(0) == b.b(0));
  CHECK(a.b(1) == b.b(1));
}

// Eight azimuths, one turn each, integer counts (quantisation 1), each
// turn starting at roll 0 so that the concatenation rolls continuously.
Simulation eight(std::uint64_t seed = 5, int turns = 1) {
  SimOptions o;
  o.seed = seed;
  o.start_roll_deg = 0;
  o.turns_per_azimuth = turns;
  auto s = simulate(o);
  REQUIRE(s.ok());
  return s.value;
}

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

const char* const kLabels[8] = {"north", "ne", "east", "se", "south", "sw", "west", "nw"};

}  // namespace

TEST_CASE("a MotionCal Raw: log gives the same samples and calibration as CSV") {
  const Simulation sim = eight();
  std::string csv = "x,y\n", raw = "Uni:0.1,0.2,0.3,0.0,0.0,0.0,11.5,-3.5,2.0\n";
  for (const SimSet& s : sim.sets)
    for (std::size_t i = 0; i < s.xy.size() / 2; ++i) {
      csv += num(s.xy[2 * i]) + "," + num(s.xy[2 * i + 1]) + "\n";
      raw += "Raw:12,-40,8190,1,-2,3," + num(s.xy[2 * i]) + "," + num(s.xy[2 * i + 1]) + ",77\r\n";
      if (i == 100) raw += "Cal1:0,0,0,0,0,0,0,0,0,0\n";
    }
  const Parsed c = parse(csv), r = parse(raw, {}, 7);
  CHECK(r.parser.format() == LineFormat::raw);
  CHECK(c.parser.format() == LineFormat::csv);
  // The counts carry the format into the report (report.input.format).
  CHECK(r.parser.counts().format == LineFormat::raw);
  CHECK(c.parser.counts().format == LineFormat::csv);
  CHECK(StreamParser().counts().format == LineFormat::automatic);
  CHECK(r.parser.x_column() == 6);
  CHECK(r.parser.y_column() == 7);
  CHECK(r.parser.device_lines() == 9);  // one Uni:, eight Cal1:
  CHECK(r.parser.counts().skipped == 9);
  CHECK(r.parser.counts().rejected == 0);
  REQUIRE(r.samples.size() == c.samples.size());
  auto tr = split_turns(r.samples), tc = split_turns(c.samples);
  REQUIRE_MESSAGE(tr.ok(), tr.error.message);
  REQUIRE(tc.ok());
  same_calibration(calibrate_sets(tr.value), calibrate_sets(tc.value));

  // The magnetometer axes by name or index: mz as y.
  ParserOptions o;
  o.y.name = "mz";
  const Parsed z = parse("Raw:1,2,3,4,5,6,7,8,9\n", o);
  REQUIRE(z.samples.size() == 1);
  CHECK(z.samples[0].x == 7);
  CHECK(z.samples[0].y == 9);
  o = {};
  o.format = LineFormat::raw;
  o.x.index = 0, o.y.index = 1;
  const Parsed a = parse("Raw:1,2,3,4,5,6,7,8,9\n", o);
  REQUIRE(a.samples.size() == 1);
  CHECK(a.samples[0].x == 1);
  CHECK(a.samples[0].y == 2);
}

TEST_CASE("key-value logs give the same calibration as CSV") {
  const Simulation sim = eight(7);
  std::string csv = "azimuth,x,y\n", kv1 = "# rig 2\n", kv2;
  for (const SimSet& s : sim.sets)
    for (std::size_t i = 0; i < s.xy.size() / 2; ++i) {
      csv += num(s.azimuth_deg) + "," + num(s.xy[2 * i]) + "," + num(s.xy[2 * i + 1]) + "\n";
      kv1 += "az: " + num(s.azimuth_deg) + " mx: " + num(s.xy[2 * i]) + " my: " + num(s.xy[2 * i + 1]) + "\n";
      kv2 += "Heading=" + num(s.azimuth_deg) + ",X=" + num(s.xy[2 * i]) + ",Y=" + num(s.xy[2 * i + 1]) + "\n";
    }
  const Parsed c = parse(csv), k1 = parse(kv1, {}, 5), k2 = parse(kv2);
  CHECK(k1.parser.format() == LineFormat::keyvalue);
  CHECK(k2.parser.format() == LineFormat::keyvalue);
  CHECK(k1.parser.counts().rejected == 0);
  CHECK(k2.parser.counts().rejected == 0);
  CHECK(k1.parser.azimuth_column() == 0);
  CHECK(k2.parser.x_column() == 1);
  REQUIRE(k1.samples.size() == c.samples.size());
  const CalibrationReport rc = by_azimuth(c);
  CHECK(rc.azimuths.size() == 8);
  same_calibration(by_azimuth(k1), rc);
  same_calibration(by_azimuth(k2), rc);
}

TEST_CASE("text labels in the azimuth column group the sets; the bias falls back to the mean") {
  const Simulation sim = eight(9);
  std::string csv = "azimuth,x,y\n", lab = "azimuth,x,y\n", bare;
  for (std::size_t k = 0; k < sim.sets.size(); ++k) {
    const SimSet& s = sim.sets[k];
    for (std::size_t i = 0; i < s.xy.size() / 2; ++i) {
      const std::string xy = num(s.xy[2 * i]) + "," + num(s.xy[2 * i + 1]) + "\n";
      csv += num(s.azimuth_deg) + "," + xy;
      lab += std::string(kLabels[k]) + "," + xy;
      bare += std::string(kLabels[k]) + "," + xy;
    }
  }
  const Parsed c = parse(csv), l = parse(lab), b = parse(bare);
  CHECK(l.parser.labelled_azimuth());
  CHECK(b.parser.labelled_azimuth());  // no header: 3 columns are azimuth, x, y
  CHECK(l.parser.counts().rejected == 0);
  CHECK(b.parser.counts().rejected == 0);
  REQUIRE(l.parser.labels().size() == 8);
  CHECK(l.parser.labels()[2] == "east");
  CalibrationOptions mean;
  mean.bias = BiasModel::mean;
  const CalibrationReport rl = by_azimuth(l), rc = by_azimuth(c, mean);
  same_calibration(rl, rc);
  same_calibration(by_azimuth(b), rc);
  REQUIRE(rl.azimuths.size() == 8);
  CHECK(std::isnan(rl.azimuths[3].azimuth_deg));
  CHECK(rl.azimuths[3].label == "se");
  CHECK(rl.azimuths[3].first_line == 2 + 3 * 360);
  CHECK(rl.azimuths[3].last_line == 1 + 4 * 360);
  CHECK_FALSE(rl.azimuth_offset.valid);
  bool said = false;
  for (const std::string& why : rl.quality.reasons) said = said || why.find("azimuth angles unknown") != std::string::npos;
  CHECK(said);
  // harmonic needs the angles and says which set has none.
  auto g = group_by_azimuth(l.samples, limits::max_sets, &l.parser.labels());
  CalibrationOptions h;
  h.bias = BiasModel::harmonic;
  auto rh = calibrate(inputs(g.value), h);
  CHECK(rh.error.status == Status::invalid_argument);
  CHECK(rh.error.message.find("set 0 (north)") != std::string::npos);
}

TEST_CASE("an unlabelled continuous log split into turns calibrates as well as the labelled one") {
  const Simulation sim = eight(11);
  std::vector<ParsedSample> all;
  for (const SimSet& s : sim.sets)
    for (std::size_t i = 0; i < s.xy.size() / 2; ++i) {
      ParsedSample p;
      p.x = s.xy[2 * i], p.y = s.xy[2 * i + 1], p.azimuth_deg = NAN, p.line = all.size() + 2;
      all.push_back(p);
    }
  auto turns = split_turns(all);
  REQUIRE_MESSAGE(turns.ok(), turns.error.message);
  CHECK(turns.value.xy.size() >= 7);
  CHECK(turns.value.xy.size() <= 8);
  CHECK(turns.value.label[0] == "turn 1");
  CHECK(turns.value.first_line[0] == 2);
  for (std::size_t k = 1; k < turns.value.xy.size(); ++k)
    CHECK(turns.value.first_line[k] > turns.value.last_line[k - 1]);
  const CalibrationReport rt = calibrate_sets(turns.value);
  auto rl = calibrate(std::vector<AzimuthInput>([&] {
                        std::vector<AzimuthInput> in;
                        for (const SimSet& s : sim.sets) in.push_back({s.azimuth_deg, PointSpan{s.xy.data(), s.xy.size() / 2}});
                        return in;
                      }()),
                      CalibrationOptions{});
  REQUIRE(rl.ok());
  // Held out: 8 other azimuths, 3 turns each, as eval/ scores them.
  SimOptions ho;
  ho.seed = 11 + 7777;
  ho.azimuths_deg.clear();
  for (int k = 0; k < 8; ++k) ho.azimuths_deg.push_back(22.5 + 45.0 * k);
  ho.turns_per_azimuth = 3;
  const Simulation held = simulate(ho).value;
  const double e_turns = eval::held_out_error(calibration_of(rt), held, eval::Mode::fixed).rms;
  const double e_lab = eval::held_out_error(calibration_of(rl.value), held, eval::Mode::fixed).rms;
  std::printf("held-out roll error RMS: labelled %.4f deg, --sets turns %.4f deg (%zu turns)\n", e_lab, e_turns,
              turns.value.xy.size());
  CHECK(std::isfinite(e_turns));
  CHECK(e_turns <= 1.10 * e_lab);
}

TEST_CASE("a log of several rotation planes names the rows where the fit breaks down") {
  SimOptions a;
  a.seed = 21, a.start_roll_deg = 0, a.azimuths_deg = {0, 90, 180, 270};
  SimOptions b = a;
  b.seed = 22, b.scale_x = 0.5, b.scale_y = 1.0, b.soft_iron_angle_deg = -40, b.hard_iron = Vec2(-2500, 2500);
  std::string text = "x,y\n";
  for (const SimOptions& o : {a, b})
    for (const SimSet& s : simulate(o).value.sets)
      for (std::size_t i = 0; i < s.xy.size() / 2; ++i) text += num(s.xy[2 * i]) + "," + num(s.xy[2 * i + 1]) + "\n";
  const Parsed p = parse(text);
  auto t = split_turns(p.samples);
  REQUIRE(t.error.status == Status::not_ellipse);
  MESSAGE(t.error.message);
  CHECK(t.error.message.find("rows 2..") != std::string::npos);
  CHECK(t.error.message.find("the fit breaks down at rows ") != std::string::npos);
  const std::size_t at = t.error.message.find("--rows ");
  REQUIRE(at != std::string::npos);
  // The suggested selection is the first plane (rows 2..1441) or a part of it, and works.
  unsigned long long first = 0, last = 0;
  REQUIRE(std::sscanf(t.error.message.c_str() + at, "--rows %llu:%llu", &first, &last) == 2);
  CHECK(first >= 2);
  CHECK(last <= 1441);
  CHECK(last - first > 1000);
  ParserOptions o;
  o.first_line = first, o.last_line = last;
  const Parsed sel = parse(text, o);
  CHECK(sel.samples.front().line == first);
  CHECK(sel.samples.back().line == last);
  auto t2 = split_turns(sel.samples);
  CHECK_MESSAGE(t2.ok(), t2.error.message);
}

TEST_CASE("rows and time select a part of a log; every line still accounted for") {
  std::string text = "# log\nt,x,y\n";
  for (int i = 0; i < 20; ++i) text += num(0.5 * i) + "," + num(100 + i) + "," + num(-i) + "\n";
  text += "garbage\n";  // line 23
  ParserOptions o;
  o.first_line = 5, o.last_line = 10;
  const Parsed r = parse(text, o);
  REQUIRE(r.samples.size() == 6);
  CHECK(r.samples.front().line == 5);
  CHECK(r.samples.back().line == 10);
  CHECK(r.parser.counts().header == 1);
  CHECK(r.parser.counts().rejected == 0);  // the garbage line is outside the rows
  CHECK(r.parser.unselected() == 15);
  // Their own category, not 'blank or comment': lines 3-4 and 11-23 lie
  // outside the rows; line 1, the comment, is skipped.
  CHECK(r.parser.counts().unselected == 15);
  CHECK(r.parser.counts().skipped == 1);
  CalibrationReport rep;
  rep.input_known = true;
  rep.input = r.parser.counts();
  CHECK(report_text(rep).find(", 1 blank or comment, 15 outside --rows/--time, 1 header, 0 rejected") != std::string::npos);
  o = {};
  o.time_min = 2.0, o.time_max = 3.0;  // t = 0.5 (line - 3)
  const Parsed t = parse(text, o);
  REQUIRE(t.samples.size() == 3);
  CHECK(t.samples.front().t == 2.0);
  CHECK(t.samples.back().t == 3.0);
  CHECK(t.parser.counts().rejected == 1);
  CHECK(t.parser.rejected()[0].line == 23);
  // A time selection without a time column is an error, not an empty result.
  StreamParser p(o);
  std::vector<ParsedSample> out;
  const std::string no_time = "x,y\n1,2\n";
  Error e = p.feed(no_time.data(), no_time.size(), out);
  CHECK(e.status == Status::invalid_argument);
  CHECK(e.message.find("time column") != std::string::npos);
  // Ranges are checked.
  o = {};
  o.first_line = 9, o.last_line = 3;
  CHECK(validate(o).status == Status::invalid_argument);
  o = {};
  o.time_min = NAN;
  CHECK(validate(o).status == Status::invalid_argument);
}

TEST_CASE("corrupted lines in each format are rejected with their line numbers") {
  const Parsed r = parse("Raw:1,2,3,4,5,6,7,8,9\nRaw:1,2,3,4,5,6,7,8\nRaw:1,2,3,4,5,6,x7,8,9\n"
                         "mx: 1 my: 2\nRaw:1,2,3,4,5,6,7,8,9Raw:1,2\nUni:1,2\nRaw:1,2,3,4,5,6,7,8,9\n");
  CHECK(r.samples.size() == 2);
  CHECK(r.parser.counts().skipped == 1);
  check_rejected(r.parser, {{2, "8 fields in a 'Raw:' line"}, {3, "'x7' is not a finite decimal number"},
                            {4, "not a MotionCal"}, {5, ""}});

  const Parsed k = parse("mx: 1 my: 2\nmx: 1 my: 2 mz: 3\nmx: 1 my: two\nmy: 1 mx: 2\nmx 1 my 2\nMX=5, MY=6\n");
  CHECK(k.samples.size() == 2);
  CHECK(k.samples[1].x == 5);
  check_rejected(k.parser, {{2, "other keys than line 1 (mx my)"}, {3, "'two'"}, {4, ""}, {5, "not key-value pairs"}});

  const Parsed l = parse("azimuth,x,y\nnorth,1,2\n,3,4\nnorth,5\n90,6,7\n");
  CHECK(l.samples.size() == 2);  // "90" is a label in a labelled column
  CHECK(l.parser.labels().size() == 2);
  check_rejected(l.parser, {{3, "empty"}, {4, ""}});
  const Parsed nan = parse("azimuth,x,y\nNaN,1,2\n0,3,4\n");  // a bad number, not a label
  CHECK_FALSE(nan.parser.labelled_azimuth());
  CHECK(nan.parser.counts().rejected == 1);
  const Parsed n = parse("azimuth,x,y\n0,1,2\nnorth,3,4\n");
  check_rejected(n.parser, {{3, "holds numbers since line 2"}});

  // An explicit format rejects the others' lines.
  ParserOptions o;
  o.format = LineFormat::csv;
  const Parsed c = parse("Raw:1,2,3,4,5,6,7,8,9\n1,2\n", o);
  CHECK(c.samples.size() == 1);
  CHECK(c.parser.counts().rejected == 1);
  o.format = LineFormat::keyvalue;
  const Parsed kk = parse("1,2\nx=1 y=2\n", o);
  CHECK(kk.samples.size() == 1);
  CHECK(kk.parser.rejected()[0].line == 1);
}

TEST_CASE("format names round-trip") {
  for (LineFormat f : {LineFormat::automatic, LineFormat::csv, LineFormat::raw, LineFormat::keyvalue}) {
    LineFormat g;
    REQUIRE(parse_line_format(line_format_name(f), &g));
    CHECK(g == f);
  }
  LineFormat g;
  CHECK_FALSE(parse_line_format("nmea", &g));
  ParserOptions o;
  o.format = static_cast<LineFormat>(7);
  CHECK(validate(o).status == Status::invalid_argument);
}
