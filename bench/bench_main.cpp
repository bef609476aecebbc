// Speed of the fitting core, measured in one run: median of repeated calls.
// Prints a Markdown table (time per call, samples per second) and, when built
// with OpenCV, the ratio to cv::fitEllipse / fitEllipseDirect / fitEllipseAMS
// on the same points. Usage: magcal_bench [--quick] [--once] [--cpu] [--sets N --per M]
// (--cpu: time by this thread's CPU clock instead of the wall clock, for a
// machine shared with other work, where wall time counts their slices too)
// (--sets: only the many-sets calibration row, N sets of M samples, with the
// process's peak RSS: run it alone to measure that row's memory).
#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "magcal/apply.hpp"
#include "magcal/calibration.hpp"
#include "magcal/ellipse_fit.hpp"
#include "magcal/simulator.hpp"
#include "magcal/stream_parser.hpp"
#include "magcal/threads.hpp"
#include "magcal/tracker.hpp"

#ifdef MAGCAL_BENCH_OPENCV
#include <opencv2/imgproc.hpp>
#endif

using namespace magcal;
using Clock = std::chrono::steady_clock;

namespace {

bool quick = false;
bool once = false;  // --once: one call per row (a slow baseline)
bool cpu_clock = false;  // --cpu
volatile double sink = 0;

// Seconds on the wall clock or on this thread's CPU clock (--cpu).
double now() {
  if (!cpu_clock) return std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

// Median seconds per call over enough repetitions to fill ~0.3 s (at least 5).
double time_it(const std::function<void()>& f) {
  std::vector<double> t;
  const double start = now();
  const double budget = quick ? 0.05 : 0.3;
  while (t.size() < (once ? 1u : 5u) || (now() - start < budget && t.size() < 2000)) {
    const double a = now();
    f();
    t.push_back(now() - a);
  }
  std::nth_element(t.begin(), t.begin() + t.size() / 2, t.end());
  return t[t.size() / 2];
}

void row(const std::string& what, std::size_t n, double sec, double ratio = 0) {
  char r[64] = "";
  if (ratio > 0) std::snprintf(r, sizeof r, "%.1fx", ratio);
  std::printf("| %s | %zu | %.3f | %.2f | %s |\n", what.c_str(), n, sec * 1e6, n / sec / 1e6, r);
}

std::vector<double> ellipse_samples(std::size_t n) {
  SimOptions o;
  o.azimuths_deg = {45};
  o.samples_per_turn = static_cast<int>(n);
  o.seed = 11;
  return simulate(o).value.sets[0].xy;
}

// Peak resident set size of this process so far, MB.
double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_maxrss) / 1024.0;  // ru_maxrss is in KB on Linux
}

// `sets` full turns of `per` samples each (evenly spaced phases from a random
// start), one per azimuth spread over 360 degrees, on one ellipse whose
// centre moves with the azimuth (b + m cos psi + n sin psi), noise 2 counts.
// What a capture that starts a new set every few lines (a timestamp read as
// the azimuth) hands calibrate().
struct ManySets {
  std::vector<std::vector<double>> xy;
  std::vector<AzimuthInput> in;
};
ManySets many_sets(std::size_t sets, int per) {
  ManySets m;
  m.xy.resize(sets);
  Rng rng(1234);
  const double t = 25 * M_PI / 180, a = 2000, bb = 1600;
  for (std::size_t i = 0; i < sets; ++i) {
    const double az = 360.0 * double(i) / double(sets);
    const double psi = az * M_PI / 180;
    const double cx = 1500 + 60 * std::cos(psi) - 20 * std::sin(psi), cy = -900 - 40 * std::cos(psi) + 30 * std::sin(psi);
    const double start = 2 * M_PI * rng.uniform();
    for (int k = 0; k < per; ++k) {
      const double ph = start + 2 * M_PI * k / per;
      const double u = a * std::cos(ph), v = bb * std::sin(ph);
      m.xy[i].push_back(cx + u * std::cos(t) - v * std::sin(t) + 2 * rng.gaussian());
      m.xy[i].push_back(cy + u * std::sin(t) + v * std::cos(t) + 2 * rng.gaussian());
    }
  }
  for (std::size_t i = 0; i < sets; ++i)
    m.in.push_back({360.0 * double(i) / double(sets), PointSpan{m.xy[i].data(), m.xy[i].size() / 2}});
  return m;
}

// calibrate() with the default options (method joint) on many short sets.
// Five-sample sets pass the default options: an ellipse through 5 points
// fits exactly (the robust refit has nothing to reject) and 5 evenly spaced
// samples cover 288 degrees (minimum 90). Prints the row with the peak RSS.
void many_sets_row(std::size_t sets, int per) {
  const ManySets m = many_sets(sets, per);
  Result<CalibrationReport> r;
  const double t = time_it([&] { r = calibrate(m.in, CalibrationOptions()); });
  if (!r.ok()) {
    std::printf("| calibrate %zu sets x %d samples, default (joint): FAILED: %s | | | | |\n", sets, per,
                r.error.message.c_str());
    return;
  }
  sink = sink + r.value.b.x();
  char what[160];
  std::snprintf(what, sizeof what, "calibrate %zu sets x %d samples, default (joint); peak RSS %.0f MB, %d joint iterations",
                sets, per, peak_rss_mb(), r.value.joint_iterations);
  row(what, sets * static_cast<std::size_t>(per), t);
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t only_sets = 0;
  int only_per = 5;
  for (int i = 1; i < argc; ++i) {
    quick |= std::strcmp(argv[i], "--quick") == 0;
    once |= std::strcmp(argv[i], "--once") == 0;
    cpu_clock |= std::strcmp(argv[i], "--cpu") == 0;
    if (std::strcmp(argv[i], "--sets") == 0 && i + 1 < argc) only_sets = std::strtoul(argv[++i], nullptr, 10);
    if (std::strcmp(argv[i], "--per") == 0 && i + 1 < argc) only_per = std::atoi(argv[++i]);
  }
  if (only_sets > 0) {
    std::printf("| operation | samples | time per call (us) | Msamples/s | |\n|---|---|---|---|---|\n");
    many_sets_row(only_sets, only_per);
    return 0;
  }
  std::printf("| operation | samples | time per call (us) | Msamples/s | vs cv::fitEllipse |\n|---|---|---|---|---|\n");
  const std::size_t sizes[] = {100, 1000, 10000, 100000, 1000000};
  for (std::size_t n : sizes) {
    if (quick && n > 10000) break;
    const auto xy = ellipse_samples(n);
    const PointSpan p{xy.data(), n};
    double cv_time = 0;
#ifdef MAGCAL_BENCH_OPENCV
    std::vector<cv::Point2f> pts(n);
    for (std::size_t i = 0; i < n; ++i) pts[i] = cv::Point2f(float(xy[2 * i]), float(xy[2 * i + 1]));
    cv_time = time_it([&] { sink = sink + cv::fitEllipse(pts).center.x; });
    row("cv::fitEllipse", n, cv_time);
    row("cv::fitEllipseDirect", n, time_it([&] { sink = sink + cv::fitEllipseDirect(pts).center.x; }));
    row("cv::fitEllipseAMS", n, time_it([&] { sink = sink + cv::fitEllipseAMS(pts).center.x; }));
#endif
    for (FitMethod m : {FitMethod::lsq, FitMethod::direct, FitMethod::taubin, FitMethod::geometric}) {
      // Moments only (what a live refit pays), and the full call with residuals.
      if (m != FitMethod::geometric) {
        const double t = time_it([&] {
          Moments mo;
          mo.add(p);
          sink = sink + fit_ellipse_moments(mo, m).value.ellipse.centre.x();
        });
        row(std::string("magcal ") + fit_method_name(m) + " (moments + solve)", n, t, cv_time > 0 ? cv_time / t : 0);
      }
      const double t = time_it([&] { sink = sink + fit_ellipse(p, m).value.ellipse.centre.x(); });
      row(std::string("magcal ") + fit_method_name(m) + " (checked, with residuals)", n, t, cv_time > 0 ? cv_time / t : 0);
    }
  }
  // Live refit: one new sample into the moments and a refit.
  {
    const auto xy = ellipse_samples(1000);
    Moments mo;
    mo.add(PointSpan{xy.data(), 1000});
    const double t = time_it([&] {
      for (int k = 0; k < 1000; ++k) {
        mo.add(xy[2 * (k % 1000)], xy[2 * (k % 1000) + 1]);
        sink = sink + fit_ellipse_moments(mo, FitMethod::direct).value.ellipse.centre.x();
      }
    });
    row("live refit: add 1 sample + direct refit (per sample)", 1, t / 1000);
    // The wasm build's batched call (addEach: the same loop in one call per
    // 1000 samples) does this very work; the row is there for js/bench's ratio.
    row("live refit, batched: addEach of 1000 samples, direct refit after each (per sample)", 1, t / 1000);
  }
  // Full calibrations, 8 azimuths.
  for (int per : {1000, 100000}) {
    if (quick && per > 1000) break;
    SimOptions o;
    o.samples_per_turn = per;
    o.drift_per_turn = 10;
    const auto sim = simulate(o).value;
    std::vector<AzimuthInput> in;
    for (const auto& s : sim.sets) in.push_back({s.azimuth_deg, PointSpan{s.xy.data(), s.xy.size() / 2}});
    const std::size_t n = 8 * static_cast<std::size_t>(per);
    row("calibrate 8 azimuths, default (joint, geometric, robust)", n,
        time_it([&] { sink = sink + calibrate(in, CalibrationOptions()).value.b.x(); }));
    row("calibrate 8 azimuths, document (mse, lsq)", n,
        time_it([&] { sink = sink + calibrate(in, document_options()).value.b.x(); }));
    if (worker_threads() > 1 && n >= 20000) {
      // The same on one thread (the wasm build has no others): the per-core
      // figure beside the machine's.
      set_worker_threads(1);
      row("calibrate 8 azimuths, default (joint, geometric, robust), one thread", n,
          time_it([&] { sink = sink + calibrate(in, CalibrationOptions()).value.b.x(); }));
      row("calibrate 8 azimuths, document (mse, lsq), one thread", n,
          time_it([&] { sink = sink + calibrate(in, document_options()).value.b.x(); }));
      set_worker_threads(0);
    }
    // Parser throughput on the same capture as CSV text.
    std::string csv = "azimuth_deg,x,y\n";
    char line[96];
    for (const auto& s : sim.sets)
      for (std::size_t i = 0; i < s.xy.size() / 2; ++i) {
        std::snprintf(line, sizeof line, "%g,%g,%g\n", s.azimuth_deg, s.xy[2 * i], s.xy[2 * i + 1]);
        csv += line;
      }
    std::vector<ParsedSample> out;
    out.reserve(n);
    const double tp = time_it([&] {
      StreamParser parser;
      out.clear();
      for (std::size_t i = 0; i < csv.size(); i += 65536)
        parser.feed(csv.data() + i, std::min<std::size_t>(65536, csv.size() - i), out);
      parser.finish(out);
    });
    std::printf("| stream parser, %.1f MB CSV | %zu | %.3f | %.2f | %.0f MB/s |\n", csv.size() / 1e6, n, tp * 1e6,
                n / tp / 1e6, csv.size() / tp / 1e6);
    Calibration c = calibration_of(calibrate(in, CalibrationOptions()).value);
    std::vector<double> xy_out(2 * static_cast<std::size_t>(per)), roll(static_cast<std::size_t>(per));
    const double ta = time_it([&] { apply_calibration(c, in[0].points, xy_out.data(), roll.data()); });
    row("apply calibration (x, y, roll)", static_cast<std::size_t>(per), ta);
    // The native output buffers are always reused: the same figure.
    row("apply calibration (x, y, roll), into reused arrays", static_cast<std::size_t>(per), ta);
    // The run-time tracker, per sample: what a rig streaming at a given rate
    // spends on it. The smoother adds its backward pass (about three steps
    // per sample) and its history (about 300 bytes per sample of lag).
    const std::size_t m = static_cast<std::size_t>(per);
    auto track = [&](TrackerOptions o) {
      return time_it([&] {
        RollTracker t(c, o);
        double acc = 0;
        for (std::size_t i = 0; i < m; ++i) acc += t.push(in[0].points.xy[2 * i], in[0].points.xy[2 * i + 1]);
        if (o.smooth_lag_deg > 0) {
          t.finish_smoothing();
          acc += double(t.pop_smoothed(roll.data(), roll.size()));
        }
        sink = sink + acc;
      });
    };
    TrackerOptions k, ks, w;
    ks.smooth_lag_deg = 180;
    w.method = TrackerMethod::window;
    row("tracker, kalman (per push)", m, track(k));
    row("tracker, kalman + smoother, lag 180 deg", m, track(ks));
    row("tracker, window", m, track(w));
    {
      // A running tracker fed one block (what wasm's pushInto does).
      RollTracker t(c, k);
      row("tracker, kalman, block into a running tracker", m, time_it([&] {
            for (std::size_t i = 0; i < m; ++i) roll[i] = t.push(in[0].points.xy[2 * i], in[0].points.xy[2 * i + 1]);
            sink = sink + roll[0];
          }));
    }
  }
  // Many short sets: the joint fit's cost is linear in their number. Peak
  // RSS here is the whole run's; use --sets N --per M for one row's.
  many_sets_row(quick ? 1000 : 10000, 5);
  many_sets_row(1000, 50);
  // 100,000 one-sample sets: past limits::max_sets, refused before any work.
  many_sets_row(100000, 1);
  return sink == 12345.678 ? 1 : 0;
}
