// magcal apply: calibration JSON + samples -> CSV x,y,roll_deg.
#include <cmath>
#include <cstdio>
#include <deque>
#include <limits>

#include "args.hpp"
#include "commands.hpp"
#include "input.hpp"
#include "magcal/tracker.hpp"
#include "report_json.hpp"

namespace {

constexpr char kApplyCmd[] = "apply";  // the command, in its messages

// One line on stderr: how many rolls came from the re-estimated centre and
// how many from the fixed calibration, by the tracker's reason.
void report_tracker_states(const std::size_t (&by_state)[magcal::tracker_state_count]) {
  std::fprintf(stderr, "magcal apply: tracker:");
  const char* sep = " ";
  for (int s = 0; s < magcal::tracker_state_count; ++s) {
    if (by_state[s] == 0) continue;
    std::fprintf(stderr, "%s%zu %s", sep, by_state[s], magcal::tracker_state_name(static_cast<magcal::TrackerState>(s)));
    sep = ", ";
  }
  std::fprintf(stderr, "%s\n", *sep == ' ' ? " no samples" : "");
}

}  // namespace

int run_apply(int argc, char** argv) {
  cli::Args a;
  if (const int rc = cli::begin_command(kApplyCmd, argc, argv, &a); rc >= 0) return rc;
  std::string err;
  const std::string* cal_path = a.value("calibration");
  if (!cal_path) return cli::fail(kApplyCmd, "option --calibration FILE.json is required", 2);
  double heading = std::numeric_limits<double>::quiet_NaN();
  if (const std::string* v = a.value("heading"))
    if (!cli::to_double("heading", *v, &heading, &err)) return cli::fail(kApplyCmd, err, 2);
  if (const magcal::Error he = magcal::check_heading(heading, "--heading"); he.status != magcal::Status::ok)
    return cli::fail(kApplyCmd, he.message, 2);
  magcal::ParserOptions po;
  if (!cli::parser_options_from(a, &po, &err)) return cli::fail(kApplyCmd, err, 2);

  magcal::Calibration calibration;
  if (!cli::read_calibration(kApplyCmd, *cal_path, &calibration)) return 1;

  const bool track = a.has("track");
  if (track && a.value("heading")) return cli::fail(kApplyCmd, "--heading cannot be combined with --track", 2);
  magcal::TrackerOptions to;
  if (const std::string* v = a.value("track-method")) {
    if (!track) return cli::fail(kApplyCmd, "--track-method needs --track", 2);
    if (*v == "window") to.method = magcal::TrackerMethod::window;
    else if (*v != "kalman") return cli::fail(kApplyCmd, "--track-method: '" + *v + "' is not kalman or window", 2);
  }
  if (const std::string* v = a.value("track-lag")) {
    if (!track) return cli::fail(kApplyCmd, "--track-lag needs --track", 2);
    if (!cli::to_double("track-lag", *v, &to.smooth_lag_deg, &err)) return cli::fail(kApplyCmd, err, 2);
    if (!(to.smooth_lag_deg >= 0 && to.smooth_lag_deg <= 3600))
      return cli::fail(kApplyCmd, "--track-lag: " + *v + " is not in [0, 3600] degrees", 2);
    if (to.smooth_lag_deg > 0 && to.method != magcal::TrackerMethod::kalman)
      return cli::fail(kApplyCmd, "--track-lag needs --track-method kalman", 2);
  }
  const bool smooth = track && to.smooth_lag_deg > 0;

  std::fputs("x,y,roll_deg\n", stdout);
  const bool fixed_heading = std::isfinite(heading);
  std::vector<double> xy, out_xy, roll;
  magcal::RollTracker tracker(calibration, to);
  std::deque<double> pending;  // smoothed: calibrated x,y of the rows whose roll is not ready yet
  // Samples by where their roll came from, reported at the end: a tracker
  // that kept the fixed calibration says so and why.
  std::size_t by_state[magcal::tracker_state_count] = {};
  auto push_tracked = [&](double x, double y) {
    const double r = tracker.push(x, y);
    ++by_state[static_cast<int>(tracker.state())];
    return r;
  };
  auto print_smoothed = [&] {
    double r[256];
    while (std::size_t got = tracker.pop_smoothed(r, 256))
      for (std::size_t k = 0; k < got; ++k) {
        std::printf("%.10g,%.10g,%.6f\n", pending[0], pending[1], r[k]);
        pending.pop_front();
        pending.pop_front();
      }
  };
  auto track_sink = [&](std::vector<magcal::ParsedSample>& batch) {
    // The tracker ignores any azimuth offset, so x,y do too (heading NaN).
    xy.clear();
    for (const magcal::ParsedSample& s : batch) {
      xy.push_back(s.x);
      xy.push_back(s.y);
    }
    out_xy.resize(xy.size());
    roll.resize(xy.size() / 2);
    magcal::PointSpan span;
    span.xy = xy.data();
    span.count = xy.size() / 2;
    magcal::apply_calibration(calibration, span, out_xy.data(), nullptr, std::numeric_limits<double>::quiet_NaN());
    if (!smooth) {
      for (std::size_t k = 0; k < roll.size(); ++k)
        std::printf("%.10g,%.10g,%.6f\n", out_xy[2 * k], out_xy[2 * k + 1], push_tracked(xy[2 * k], xy[2 * k + 1]));
      return;
    }
    // Smoothed: a row waits until its refined roll is ready.
    for (std::size_t k = 0; k < roll.size(); ++k) {
      push_tracked(xy[2 * k], xy[2 * k + 1]);
      pending.push_back(out_xy[2 * k]);
      pending.push_back(out_xy[2 * k + 1]);
    }
    print_smoothed();
  };
  auto sink = [&](std::vector<magcal::ParsedSample>& batch) {
    if (track) return track_sink(batch);
    // One call per run of equal headings keeps apply_calibration vectorised.
    std::size_t i = 0;
    while (i < batch.size()) {
      const double h = fixed_heading ? heading : batch[i].azimuth_deg;
      std::size_t j = i;
      xy.clear();
      auto same_heading = [&](double a) { return fixed_heading || a == h || (std::isnan(a) && std::isnan(h)); };
      while (j < batch.size() && same_heading(batch[j].azimuth_deg)) {
        xy.push_back(batch[j].x);
        xy.push_back(batch[j].y);
        ++j;
      }
      out_xy.resize(xy.size());
      roll.resize(xy.size() / 2);
      magcal::PointSpan span;
      span.xy = xy.data();
      span.count = xy.size() / 2;
      magcal::apply_calibration(calibration, span, out_xy.data(), roll.data(), h);
      for (std::size_t k = 0; k < roll.size(); ++k)
        std::printf("%.10g,%.10g,%.6f\n", out_xy[2 * k], out_xy[2 * k + 1], roll[k]);
      i = j;
    }
  };
  cli::InputStats stats;
  const bool read = cli::read_samples(kApplyCmd, a.positional[0], po, sink, &stats);
  if (smooth) {  // the last rows, also after a read error: every sample read gets its row
    tracker.finish_smoothing();
    print_smoothed();
  }
  if (track) report_tracker_states(by_state);
  if (!read) return stats.exit_code;
  if (stats.samples == 0) {
    int code = 1;
    const std::string why = cli::no_samples_error(a.positional[0], stats, &code);
    return cli::fail(kApplyCmd, why, code);
  }
  return std::fflush(stdout) == 0 ? 0 : cli::fail(kApplyCmd, "cannot write to stdout");
}
