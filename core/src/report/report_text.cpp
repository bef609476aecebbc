#include "magcal/report_text.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>

namespace magcal {
namespace {

// Appends printf-formatted text; lines are short, so one stack buffer does.
void add(std::string& out, const char* fmt, ...) {
  char buf[512];
  va_list ap;
  va_start(ap, fmt);
  const int n = std::vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  if (n > 0) out.append(buf, static_cast<std::size_t>(n) < sizeof buf ? static_cast<std::size_t>(n) : sizeof buf - 1);
}

unsigned long long ull(std::uint64_t v) { return static_cast<unsigned long long>(v); }

void input_line(std::string& out, const CalibrationReport& r) {
  if (!r.input_known) {
    std::size_t samples = 0;
    for (const AzimuthReport& a : r.azimuths) samples += a.samples;
    add(out, "input: %zu samples in %zu azimuth sets (not read from text)\n", samples, r.azimuths.size());
    return;
  }
  const LineCounts& c = r.input;
  add(out, "input: %llu lines: %llu samples in %zu azimuth sets, %llu blank or comment", ull(c.lines), ull(c.samples),
      r.azimuths.size(), ull(c.skipped));
  // Named only when a selection left lines out (the common line stays as it was).
  if (c.unselected > 0) add(out, ", %llu outside --rows/--time", ull(c.unselected));
  add(out, ", %llu header, %llu rejected", ull(c.header), ull(c.rejected));
  // The format is named only when it is not plain CSV (the common case stays as it was).
  if (c.format != LineFormat::automatic && c.format != LineFormat::csv)
    add(out, " (%s lines)", line_format_name(c.format));
  out += '\n';
}

void calibration_lines(std::string& out, const CalibrationReport& r) {
  const CalibrationOptions& o = r.options;
  // Under the joint fit the per-set fit only starts it: the joint fit ends
  // at the same K whichever starts it (docs/usage.md, --fit).
  add(out, "method %s, %s %s, k_form %s, radius %s, bias %s\n\n", method_name(o.method),
      o.method == Method::joint ? "starting fit" : "fit", fit_method_name(o.fit), k_form_name(o.k_form),
      radius_mode_name(o.radius), bias_model_name(o.bias));
  add(out, "K = [ %12.8f %12.8f ]    h = K (h_m - b)\n", r.K(0, 0), r.K(0, 1));
  add(out, "    [ %12.8f %12.8f ]\n", r.K(1, 0), r.K(1, 1));
  if (std::isfinite(r.b_stderr(0)))
    add(out, "b = [ %12.4f %12.4f ]    stderr [ %.4f %.4f ]\n", r.b(0), r.b(1), r.b_stderr(0), r.b_stderr(1));
  else
    add(out, "b = [ %12.4f %12.4f ]    stderr unknown\n", r.b(0), r.b(1));
  add(out, "calibrated radius %.4f; optimal centre c* [ %.4f %.4f ]\n\n", r.output_radius, r.optimal_centre(0),
      r.optimal_centre(1));
}

void azimuth_table(std::string& out, const CalibrationReport& r) {
  // Sets of unknown azimuth (labels, turns) are named by their label and
  // list the input rows they came from: the segments the calibration used.
  int width = 8;
  bool named = false;
  for (const AzimuthReport& a : r.azimuths)
    if (std::isnan(a.azimuth_deg)) named = true, width = std::max(width, static_cast<int>(a.label.size()));
  add(out, "%*s %8s %8s %5s %5s %11s %11s %10s %9s %8s %6s %9s%s\n", width, named ? "set" : "azimuth", "samples", "used",
      "outl", "sat", "centre_x", "centre_y", "radius", "rms_geo", "cover", "turns", "roll_rms", named ? "  rows" : "");
  for (const AzimuthReport& a : r.azimuths) {
    if (std::isnan(a.azimuth_deg))
      add(out, "%*s", width, a.label.empty() ? "-" : a.label.c_str());
    else
      add(out, "%*.2f", width, a.azimuth_deg);
    add(out, " %8zu %8zu %5zu %5zu %11.3f %11.3f %10.3f %9.4f %8.1f %6zu %9.4f", a.samples, a.used, a.outliers.size(),
        a.saturated.size(), a.raw_centre(0), a.raw_centre(1), a.radius, a.rms_geometric, a.coverage.covered_deg,
        a.coverage.turns, a.predicted_roll_rms_deg);
    if (named && a.first_line > 0) add(out, "  %llu..%llu", ull(a.first_line), ull(a.last_line));
    out += '\n';
  }
}

void summary_lines(std::string& out, const CalibrationReport& r) {
  add(out, "\ncentre spread of calibrated circles: raw %.4f, translated %.4f\n", r.centre_spread_raw,
      r.centre_spread_translated);
  if (std::isfinite(r.predicted_roll_rms_deg))
    add(out, "predicted roll error: %.4f deg RMS\n", r.predicted_roll_rms_deg);
  else
    add(out, "predicted roll error: unknown (one azimuth, or sets too small to measure their noise)\n");
  if (r.azimuth_offset.valid)
    add(out, "azimuth offset: m [ %.4f %.4f ], n [ %.4f %.4f ]\n", r.azimuth_offset.m(0), r.azimuth_offset.m(1),
        r.azimuth_offset.n(0), r.azimuth_offset.n(1));
  if (r.options.method == Method::joint) add(out, "joint iterations: %d\n", r.joint_iterations);
  if (r.centre_model.tried)
    add(out, "centres on the azimuth-offset model: %s (ratio %.1f, limit %.1f for %d degrees of freedom)\n",
        r.centre_model.accepted ? "yes, the shape refitted on it" : "no, each set keeps its own", r.centre_model.ratio,
        r.centre_model.limit, r.centre_model.dof);
  if (r.centre_drift.tried) {
    const CentreModelTest& d = r.centre_drift;
    const char* verdict = d.accepted                    ? "yes, fitted with the drift"
                          : !(d.ratio > d.limit)         ? "no"
                          : !(d.largest <= d.largest_limit) ? "no, the drift is implausibly large"
                                                         : "no, it does not fit held-out sets better";
    add(out,
        "centres drifting during each set: %s (ratio %.1f, limit %.1f for %d degrees of freedom, residual "
        "correlation %.2f; largest drift %.1f%% of the radius, limit %.0f%%)\n",
        verdict, d.ratio, d.limit, d.dof, d.correlation, 100 * d.largest, 100 * d.largest_limit);
  }
  add(out, "quality: %c\n", r.quality.grade);
  for (const std::string& reason : r.quality.reasons) {
    out += "  - ";
    out += reason;
    out += '\n';
  }
}

}  // namespace

std::string report_text(const CalibrationReport& r) {
  std::string out;
  out.reserve(1024 + 100 * r.azimuths.size());
  input_line(out, r);
  calibration_lines(out, r);
  azimuth_table(out, r);
  summary_lines(out, r);
  return out;
}

std::string report_text(const CalibrationReport& r, const std::string& source) {
  return "magcal calibration of " + (source == "-" ? std::string("<stdin>") : source) + "\n" + report_text(r);
}

}  // namespace magcal
