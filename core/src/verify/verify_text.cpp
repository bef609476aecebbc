// The text report of `magcal verify` (verification_text in
// magcal/verify_fields.hpp), the one implementation both CLIs print.
#include <cmath>
#include <cstdio>
#include <string>

#include "magcal/verify_fields.hpp"

namespace magcal {
namespace {

// %{width}.{prec}f, with "nan" for any NaN (glibc would print "-nan" for some).
std::string f(double v, int prec, int width = 0) {
  char b[64];
  if (std::isnan(v)) std::snprintf(b, sizeof b, "%*s", width, "nan");
  else std::snprintf(b, sizeof b, "%*.*f", width, prec, v);
  return b;
}
std::string pad(const std::string& s, std::size_t width) {
  return s.size() >= width ? s : std::string(width - s.size(), ' ') + s;
}
std::string pad(std::size_t n, std::size_t width) { return pad(std::to_string(n), width); }
std::string g(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.6g", v);
  return std::isnan(v) ? "nan" : b;
}

std::string row(const std::string& name, const ErrorStats& s) {
  return pad(name, 8) + " " + pad(s.count, 8) + " " + f(s.mean_deg, 4, 10) + " " + f(s.rms_deg, 4, 9) + " " +
         f(s.max_deg, 4, 9) + " " + f(s.raw_rms_deg, 4, 9);
}

// A deviation card: the header and one line per bin ("-" where a bin is empty).
std::string card_table(const std::vector<CardBin>& card) {
  std::string o = pad("from", 8) + " " + pad("to", 8) + " " + pad("samples", 8) + " " + pad("mean", 10) + " " +
                  pad("rms", 9) + " " + pad("max", 9) + "\n";
  for (const CardBin& b : card) {
    const bool any = b.stats.count > 0;
    o += f(b.from_deg, 1, 8) + " " + f(b.to_deg, 1, 8) + " " + pad(b.stats.count, 8) + " " +
         (any ? f(b.stats.mean_deg, 4, 10) : pad("-", 10)) + " " + (any ? f(b.stats.rms_deg, 4, 9) : pad("-", 9)) +
         " " + (any ? f(b.stats.max_deg, 4, 9) : pad("-", 9)) + "\n";
  }
  return o;
}

}  // namespace

std::string verification_text(const Verification& v, const std::string& input, const std::string& reference) {
  const char* zero_text = v.zero == VerifyZero::overall   ? "the overall mean offset removed"
                          : v.zero == VerifyZero::azimuth ? "each azimuth's mean offset removed"
                                                          : "no offset removed";
  std::string o = "magcal verification of " + input + " against '" + reference + "': " + std::to_string(v.samples) +
                  " samples, " + std::to_string(v.azimuths.size()) + " azimuth" + (v.azimuths.size() == 1 ? "" : "s");
  if (v.skipped) {
    o += ", " + std::to_string(v.skipped) + " skipped (not finite";
    if (v.reference_not_finite) o += "; the reference in " + std::to_string(v.reference_not_finite);
    o += ")";
  }
  o += "\nerror = calibrated roll - reference, degrees, in (-180, 180]; rms and max with ";
  o += zero_text;
  o += "\n\n";
  o += pad("azimuth", 8) + " " + pad("samples", 8) + " " + pad("mean_off", 10) + " " + pad("rms", 9) + " " +
       pad("max", 9) + " " + pad("raw_rms", 9) + "\n";
  for (const AzimuthCheck& a : v.azimuths) o += row(std::isnan(a.azimuth_deg) ? "-" : f(a.azimuth_deg, 2), a.stats) + "\n";
  o += row("overall", v.overall) + "\n\n";
  o += "deviation card: error by calibrated roll, " + std::to_string(v.card.size()) + " bins of " +
       f(360.0 / static_cast<double>(v.card.size()), 1) + " deg\n";
  o += card_table(v.card) + "\n";
  if (v.has_coefficients) {
    const double* k = v.coefficients;
    o += "deviation coefficients, error = A + B sin r + C cos r + D sin 2r + E cos 2r (r = calibrated roll):\n";
    o += "  A " + f(k[0], 4) + "  B " + f(k[1], 4) + "  C " + f(k[2], 4) + "  D " + f(k[3], 4) + "  E " + f(k[4], 4) +
         " deg\n";
    o += "  after removing the fitted deviation: " + f(v.residual_rms_deg, 4) + " deg RMS\n";
  } else {
    o += "deviation coefficients: not determined (the rolls do not span enough of a turn)\n";
  }
  o += "\n";
  if (v.correction_asked) {
    const DeviationCorrection& c = v.correction;
    if (!c.fitted) {
      o += "deviation correction: not fitted (" + c.reason + ")";
      if (!c.held_out_order.empty()) {
        o += "; held-out RMS by order:";
        for (std::size_t k = 0; k < c.held_out_order.size(); ++k)
          o += std::string(k ? "," : "") + " " + std::to_string(c.held_out_order[k]) + " " + f(c.held_out_rms_deg[k], 4);
        o += " deg";
      }
      o += "\n\n";
    } else {
      o += "deviation correction, error = C0 + sum a_k sin kr + b_k cos kr, k = 1.." + std::to_string(c.order) +
           " (order by held-out RMS, one azimuth predicted from the others:";
      for (std::size_t k = 0; k < c.held_out_order.size(); ++k)
        o += std::string(k ? "," : "") + " " + std::to_string(c.held_out_order[k]) + " " + f(c.held_out_rms_deg[k], 4);
      o += " deg):\n  C0 " + f(c.constant_deg, 4);
      for (std::size_t k = 0; k < c.sin_deg.size(); ++k)
        o += "  a" + std::to_string(k + 1) + " " + f(c.sin_deg[k], 4) + " b" + std::to_string(k + 1) + " " + f(c.cos_deg[k], 4);
      const ErrorStats& before = c.lag_removed ? v.lag.removed : v.overall;
      o += " deg\n  corrected roll = roll - correction(roll): rms " + f(c.overall.rms_deg, 4) + ", max " +
           f(c.overall.max_deg, 4) + " deg (before: rms " + f(before.rms_deg, 4) + ", max " + f(before.max_deg, 4) +
           ")" + (c.lag_removed ? ", both with the reference's lag removed" : "") + "\n";
      o += "deviation card after the correction\n";
      o += card_table(c.card) + "\n";
    }
  }
  const LagEstimate& l = v.lag;
  if (l.determined) {
    o += "reference lag: " + g(l.lag) + " +- " + g(l.standard_error) +
         " time units (standard error; the reference at t reads the roll of t - lag), roll rate " + g(l.rate_rms) +
         " deg per time unit RMS\n";
    o += "  with the lag removed: " + std::to_string(l.removed.count) + " samples, mean_off " +
         f(l.removed.mean_deg, 4) + ", rms " + f(l.removed.rms_deg, 4) + ", max " + f(l.removed.max_deg, 4) +
         " deg (without: rms " + f(v.overall.rms_deg, 4) + ", max " + f(v.overall.max_deg, 4) + ")\n";
  } else {
    o += "reference lag: not determined (" + l.reason + ")\n";
  }
  return o;
}

}  // namespace magcal
