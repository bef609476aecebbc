// --sets turns on logs over several headings: the turn splitter against the
// labelled calibration of the same samples, scored on held-out turns against
// the simulator's truth (as eval/ scores the methods).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "../../eval/evaluation.hpp"
#include "magcal/calibration.hpp"
#include "magcal/ellipse.hpp"
#include "magcal/moments.hpp"
#include "magcal/simulator.hpp"
#include "magcal/stream_parser.hpp"
#include "magcal/turn_selection.hpp"

using namespace magcal;

namespace {

// The capture as `magcal simulate --seed N | cut -d, -f2-` leaves it: x,y in
// input order under a header (line 1), no azimuths.
std::vector<ParsedSample> unlabelled(const Simulation& sim) {
  std::vector<ParsedSample> all;
  for (const SimSet& s : sim.sets)
    for (std::size_t i = 0; i < s.xy.size() / 2; ++i) {
      ParsedSample p;
      p.x = s.xy[2 * i], p.y = s.xy[2 * i + 1], p.azimuth_deg = NAN, p.line = all.size() + 2;
      all.push_back(p);
    }
  return all;
}

struct Scores {
  double labelled_fixed, turns_fixed;  // held-out roll error, the calibration applied as it is
  double labelled_centre, turns_centre;  // the same about each held-out turn's true centre: K alone
  double largest_step;                   // the largest centre move between headings, over the radius
  SampleSets turns;
  CalibrationReport turns_report;
};

Scores score(const SimOptions& o) {
  Scores sc{};
  const Simulation sim = simulate(o).value;
  std::vector<AzimuthInput> lab;
  for (const SimSet& s : sim.sets) lab.push_back({s.azimuth_deg, PointSpan{s.xy.data(), s.xy.size() / 2}});
  const auto rl = calibrate(lab, CalibrationOptions{});
  REQUIRE(rl.ok());
  auto t = split_turns(unlabelled(sim));
  REQUIRE_MESSAGE(t.ok(), t.error.message);
  sc.turns = t.value;
  std::vector<AzimuthInput> in;
  for (std::size_t k = 0; k < sc.turns.xy.size(); ++k)
    in.push_back({NAN, PointSpan{sc.turns.xy[k].data(), sc.turns.xy[k].size() / 2}});
  const auto rt = calibrate(in, CalibrationOptions{});
  REQUIRE_MESSAGE(rt.ok(), rt.error.message);
  sc.turns_report = rt.value;
  const auto& az = rl.value.azimuths;
  for (std::size_t k = 0; k < az.size(); ++k)
    sc.largest_step = std::max(sc.largest_step, (az[k].raw_centre - az[(k + 1) % az.size()].raw_centre).norm() / az[k].radius);
  // Held out: 8 other headings, 3 turns each.
  SimOptions ho = o;
  ho.seed = o.seed + 7777;
  ho.azimuths_deg.clear();
  for (int k = 0; k < 8; ++k) ho.azimuths_deg.push_back(22.5 + 45.0 * k);
  ho.turns_per_azimuth = 3;
  const Simulation held = simulate(ho).value;
  const Calibration cl = calibration_of(rl.value), ct = calibration_of(rt.value);
  sc.labelled_fixed = eval::held_out_error(cl, held, eval::Mode::fixed).rms;
  sc.turns_fixed = eval::held_out_error(ct, held, eval::Mode::fixed).rms;
  sc.labelled_centre = eval::held_out_error(cl, held, eval::Mode::true_centre).rms;
  sc.turns_centre = eval::held_out_error(ct, held, eval::Mode::true_centre).rms;
  return sc;
}

}  // namespace

// Each heading's turn starts at a random roll (as `magcal simulate` writes
// it), so turns cut at whole turns of the phase from the first sample mix
// two headings' centres: before the splitter placed the boundaries where
// the centre moves, seed 4 was refused as "several rotation planes" and the
// other seeds' K was 1.5 to 5 times worse about the true centres.
TEST_CASE("--sets turns on one turn per heading: split at the headings, as good as the labels") {
  struct Scenario {
    const char* name;
    Vec2 hard_iron, axial;
    double noise;
  };
  const Scenario scenarios[] = {
      {"default", {1500, -900}, {0.06, -0.04}, 4},
      {"clean", {1500, -900}, {0.06, -0.04}, 0},
      {"large hard iron", {12000, -9000}, {0.06, -0.04}, 4},
      {"strong coupling", {1500, -900}, {0.24, -0.16}, 4},
  };
  for (const Scenario& sc : scenarios)
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      const std::string name = sc.name;
      CAPTURE(name);
      CAPTURE(seed);
      SimOptions o;  // magcal simulate: 8 headings, one turn of 360 samples each, random start roll
      o.seed = seed;
      o.hard_iron = sc.hard_iron;
      o.axial_coupling = sc.axial;
      if (sc.noise == 0) o.noise = 0, o.quantisation = 0;
      const Scores s = score(o);
      std::printf("%-16s seed %llu: held-out roll error labelled %.4f, turns %.4f deg; about the true centres "
                  "labelled %.4f, turns %.4f deg; %zu turns; centre steps up to %.1f%% of the radius\n",
                  sc.name, static_cast<unsigned long long>(seed), s.labelled_fixed, s.turns_fixed, s.labelled_centre,
                  s.turns_centre, s.turns.xy.size(), 100 * s.largest_step);
      // One set per heading, within its rows (lines 2 + 360 k .. 361 + 360 k):
      // a sample at either end may be left out where the noise puts it off.
      REQUIRE(s.turns.xy.size() == 8);
      for (std::size_t k = 0; k < 8; ++k) {
        CHECK(s.turns.first_line[k] >= 2 + 360 * k);
        CHECK(s.turns.first_line[k] <= 2 + 360 * k + 3);
        CHECK(s.turns.last_line[k] <= 361 + 360 * k);
        CHECK(s.turns.last_line[k] >= 361 + 360 * k - 10);
        // A set of one complete turn counts as one (the report's turns column).
        CHECK(s.turns_report.azimuths[k].coverage.turns == 1);
      }
      CHECK(s.turns_fixed <= 1.10 * s.labelled_fixed);
      CHECK(s.turns_centre <= 1.10 * s.labelled_centre + 0.002);
      if (sc.axial.x() > 0.1) CHECK(s.largest_step > 0.12);  // the strong coupling moves centres ~15% per heading
    }
}

TEST_CASE("a sparse turn (25 samples) counts as a complete turn") {
  SimOptions o;
  o.seed = 3;
  o.samples_per_turn = 25;
  o.azimuths_deg = {0, 90, 180, 270};
  auto t = split_turns(unlabelled(simulate(o).value));
  REQUIRE_MESSAGE(t.ok(), t.error.message);
  REQUIRE(t.value.xy.size() == 4);
  std::vector<AzimuthInput> in;
  for (std::size_t k = 0; k < 4; ++k) in.push_back({NAN, PointSpan{t.value.xy[k].data(), t.value.xy[k].size() / 2}});
  const auto r = calibrate(in, CalibrationOptions{});
  REQUIRE(r.ok());
  // 25 samples 14.4 deg apart sweep 345.6 deg: one turn, not 0.
  for (const AzimuthReport& a : r.value.azimuths) CHECK(a.coverage.turns == 1);
}

TEST_CASE("turn selection: all samples, one turn, or none when the turn is not there yet") {
  const std::vector<std::size_t> starts{0, 100, 230};
  const auto all = selected_range(TurnSelection{}, 3, starts, 300);
  REQUIRE(all);
  CHECK((all->first == 0 && all->end == 300));
  const auto second = selected_range(TurnSelection{false, 1}, 3, starts, 300);
  REQUIRE(second);
  CHECK((second->first == 100 && second->end == 230));
  // The last start's turn ends at the last sample.
  const auto last = selected_range(TurnSelection{false, 2}, 3, starts, 300);
  REQUIRE(last);
  CHECK((last->first == 230 && last->end == 300));
  CHECK_FALSE(selected_range(TurnSelection{false, 3}, 3, starts, 300));
  // A start past the complete turns (the turn still under way) is not selectable.
  CHECK_FALSE(selected_range(TurnSelection{false, 2}, 2, starts, 300));
  CHECK_FALSE(selected_range(TurnSelection{false, 0}, 0, {}, 300));
}

TEST_CASE("a session set of two turns: each turn selectable, the first of them by index 0") {
  SimOptions o;
  o.seed = 5;
  o.turns_per_azimuth = 2;
  o.samples_per_turn = 180;
  o.azimuths_deg = {0};
  const Simulation sim = simulate(o).value;
  const std::vector<double>& xy = sim.sets[0].xy;
  const PointSpan points{xy.data(), xy.size() / 2, nullptr};
  const SessionSetSelection all = select_session_samples(points, TurnSelection{}, FitMethod::taubin);
  REQUIRE(all.fitted);
  CHECK(all.coverage.turns == 2);
  REQUIRE(all.turn_starts.size() >= 2);
  CHECK(all.turn_starts[0] == 0);
  CHECK(all.usable());
  CHECK((all.range->first == 0 && all.range->end == 360));
  const SessionSetSelection second = select_session_samples(points, TurnSelection{false, 1}, FitMethod::taubin);
  REQUIRE(second.usable());
  CHECK(second.range->first == all.turn_starts[1]);
  CHECK_FALSE(select_session_samples(points, TurnSelection{false, 2}, FitMethod::taubin).usable());
  // No fit from moments for the geometric method, and none on five samples: nothing covered.
  for (const SessionSetSelection& none : {select_session_samples(points, TurnSelection{}, FitMethod::geometric),
                                          select_session_samples(PointSpan{xy.data(), 5, nullptr}, TurnSelection{}, FitMethod::taubin)}) {
    CHECK_FALSE(none.fitted);
    CHECK_FALSE(none.usable());
    CHECK(none.coverage.covered_deg == 0);
    CHECK(none.coverage.largest_gap_deg == 360);
  }
}

TEST_CASE("a session set's moments are summed in chunks of session_fit_chunk, as the capture restores it") {
  SimOptions o;
  o.seed = 9;
  o.samples_per_turn = 150'000;
  o.azimuths_deg = {0};
  const Simulation sim = simulate(o).value;
  const std::vector<double>& xy = sim.sets[0].xy;
  const PointSpan points{xy.data(), xy.size() / 2, nullptr};
  Moments m;
  m.add(PointSpan{xy.data(), session_fit_chunk, nullptr});
  m.add(PointSpan{xy.data() + 2 * session_fit_chunk, points.count - session_fit_chunk, nullptr});
  const Result<EllipseFit> f = fit_ellipse_moments(m, FitMethod::taubin);
  REQUIRE(f.ok());
  const Ellipse e = make_ellipse(f.value.ellipse.centre, f.value.ellipse.semi_major, f.value.ellipse.semi_minor,
                                 f.value.ellipse.angle_deg);
  const SessionSetSelection s = select_session_samples(points, TurnSelection{}, FitMethod::taubin);
  const Coverage c = measure_coverage(points, e);
  CHECK(s.coverage.covered_deg == c.covered_deg);
  CHECK(s.coverage.swept_deg == c.swept_deg);
  CHECK(s.turn_starts == turn_starts(points, e));
}
