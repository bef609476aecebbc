#include "report_text.hpp"

#include <cmath>

#include "magcal/apply.hpp"
#include "report_json.hpp"

namespace cli {

void print_report(std::FILE* out, const std::string& source, const InputStats& input,
                  const magcal::CalibrationReport& r) {
  const magcal::CalibrationOptions& o = r.options;
  std::fprintf(out, "magcal calibration of %s\n", source == "-" ? "<stdin>" : source.c_str());
  const magcal::LineCounts& c = input.counts;
  std::fprintf(out, "input: %llu lines: %llu samples in %zu azimuth sets, %llu blank or comment, %llu header, %llu rejected\n",
               static_cast<unsigned long long>(c.lines), static_cast<unsigned long long>(c.samples), r.azimuths.size(),
               static_cast<unsigned long long>(c.skipped), static_cast<unsigned long long>(c.header),
               static_cast<unsigned long long>(c.rejected));
  std::fprintf(out, "method %s, fit %s, k_form %s, radius %s, bias %s\n\n", magcal::method_name(o.method),
               magcal::fit_method_name(o.fit), magcal::k_form_name(o.k_form), magcal::radius_mode_name(o.radius),
               magcal_capi::bias_name(o.bias));

  std::fprintf(out, "K = [ %12.8f %12.8f ]    h = K (h_m - b)\n", r.K(0, 0), r.K(0, 1));
  std::fprintf(out, "    [ %12.8f %12.8f ]\n", r.K(1, 0), r.K(1, 1));
  if (std::isfinite(r.b_stderr(0)))
    std::fprintf(out, "b = [ %12.4f %12.4f ]    stderr [ %.4f %.4f ]\n", r.b(0), r.b(1), r.b_stderr(0), r.b_stderr(1));
  else
    std::fprintf(out, "b = [ %12.4f %12.4f ]    stderr unknown\n", r.b(0), r.b(1));
  std::fprintf(out, "calibrated radius %.4f; optimal centre c* [ %.4f %.4f ]\n\n", r.output_radius,
               r.optimal_centre(0), r.optimal_centre(1));

  std::fprintf(out, "%8s %8s %8s %5s %5s %11s %11s %10s %9s %8s %6s %9s\n", "azimuth", "samples", "used", "outl",
               "sat", "centre_x", "centre_y", "radius", "rms_geo", "cover", "turns", "roll_rms");
  for (const magcal::AzimuthReport& a : r.azimuths)
    std::fprintf(out, "%8.2f %8zu %8zu %5zu %5zu %11.3f %11.3f %10.3f %9.4f %8.1f %6zu %9.4f\n", a.azimuth_deg,
                 a.samples, a.used, a.outliers.size(), a.saturated.size(), a.raw_centre(0), a.raw_centre(1),
                 a.radius, a.rms_geometric, a.coverage.covered_deg, a.coverage.turns, a.predicted_roll_rms_deg);

  std::fprintf(out, "\ncentre spread of calibrated circles: raw %.4f, translated %.4f\n", r.centre_spread_raw,
               r.centre_spread_translated);
  if (std::isfinite(r.predicted_roll_rms_deg))
    std::fprintf(out, "predicted roll error: %.4f deg RMS\n", r.predicted_roll_rms_deg);
  else
    std::fprintf(out, "predicted roll error: unknown (one azimuth, or sets too small to measure their noise)\n");
  if (r.azimuth_offset.valid)
    std::fprintf(out, "azimuth offset: m [ %.4f %.4f ], n [ %.4f %.4f ]\n", r.azimuth_offset.m(0),
                 r.azimuth_offset.m(1), r.azimuth_offset.n(0), r.azimuth_offset.n(1));
  if (o.method == magcal::Method::joint) std::fprintf(out, "joint iterations: %d\n", r.joint_iterations);
  std::fprintf(out, "quality: %c\n", r.quality.grade);
  for (const std::string& reason : r.quality.reasons) std::fprintf(out, "  - %s\n", reason.c_str());
}

}  // namespace cli
