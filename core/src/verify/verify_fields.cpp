// The verification's field table (magcal/verify_fields.hpp): one row per field.
#include "magcal/verify_fields.hpp"

#include <cmath>
#include <cstring>

namespace magcal {
// Named, so that its helpers (num, kNum, ...) and the report table's
// (report_fields.cpp) of the same names can share a unity-build TU.
namespace verify_table {
namespace {

using V = const Verification&;
using E = std::size_t;
constexpr auto kNum = VerifyFieldKind::number, kCount = VerifyFieldKind::count, kFlag = VerifyFieldKind::flag,
               kText = VerifyFieldKind::text, kGroup = VerifyFieldKind::group, kList = VerifyFieldKind::list;

VerifyValue num(double x) {
  VerifyValue f;
  f.number = x;
  return f;
}
VerifyValue present(bool yes) {
  VerifyValue f;
  f.is_null = !yes;
  return f;
}
VerifyValue text(const char* s, bool null_when_empty) {
  VerifyValue f;
  f.text = s;
  f.is_null = null_when_empty && *s == '\0';
  return f;
}

// The statistics of one group of errors, wherever they are.
enum Where { kOverall, kAzimuth, kCard, kRemoved, kCorrected, kCorrectedCard };
template <Where W>
const ErrorStats& stats(V v, E e) {
  if constexpr (W == kOverall) return v.overall;
  else if constexpr (W == kAzimuth) return v.azimuths[e].stats;
  else if constexpr (W == kCard) return v.card[e].stats;
  else if constexpr (W == kRemoved) return v.lag.removed;
  else if constexpr (W == kCorrected) return v.correction.overall;
  else return v.correction.card[e].stats;
}
template <Where W> VerifyValue count_of(V v, E e) { return num(static_cast<double>(stats<W>(v, e).count)); }
template <Where W> VerifyValue mean_of(V v, E e) { return num(stats<W>(v, e).mean_deg); }
template <Where W> VerifyValue rms_of(V v, E e) { return num(stats<W>(v, e).rms_deg); }
template <Where W> VerifyValue max_of(V v, E e) { return num(stats<W>(v, e).max_deg); }
template <Where W> VerifyValue raw_rms_of(V v, E e) { return num(stats<W>(v, e).raw_rms_deg); }
template <Where W> VerifyValue raw_max_of(V v, E e) { return num(stats<W>(v, e).raw_max_deg); }

#define MAGCAL_STATS_ROWS(prefix, W)                                                                          \
  {prefix "count", kCount, "samples", "samples in the group", count_of<W>},                                  \
      {prefix "mean_deg", kNum, "deg", "circular mean of the errors (the offset)", mean_of<W>},              \
      {prefix "rms_deg", kNum, "deg", "RMS of the errors after the zero", rms_of<W>},                        \
      {prefix "max_deg", kNum, "deg", "largest error after the zero", max_of<W>},                            \
      {prefix "raw_rms_deg", kNum, "deg", "RMS of the errors without a zero", raw_rms_of<W>},                \
  {                                                                                                           \
    prefix "raw_max_deg", kNum, "deg", "largest error without a zero", raw_max_of<W>                         \
  }

template <int K> VerifyValue coefficient(V v, E) { return num(v.has_coefficients ? v.coefficients[K] : NAN); }

const VerifyField kFields[] = {
    {"samples", kCount, "samples", "samples scored", [](V v, E) { return num(static_cast<double>(v.samples)); }},
    {"skipped", kCount, "samples", "samples whose calibrated roll or reference is not finite",
     [](V v, E) { return num(static_cast<double>(v.skipped)); }},
    {"reference_not_finite", kCount, "samples", "of skipped: the reference angle is not finite or beyond +-1e6 deg",
     [](V v, E) { return num(static_cast<double>(v.reference_not_finite)); }},
    {"zero", kText, "", "offset removed before RMS and max: overall, azimuth or none",
     [](V v, E) { return text(verify_zero_name(v.zero), false); }},
    {"overall", kGroup, "", "every scored sample", [](V, E) { return present(true); }},
    MAGCAL_STATS_ROWS("overall.", kOverall),
    {"azimuths", kList, "", "per azimuth, in order of first appearance",
     [](V v, E) { return num(static_cast<double>(v.azimuths.size())); }},
    {"azimuths.azimuth_deg", kNum, "deg", "the azimuth (null: unknown)",
     [](V v, E e) {
       VerifyValue x = num(v.azimuths[e].azimuth_deg);
       x.is_null = std::isnan(x.number);
       return x;
     }},
    MAGCAL_STATS_ROWS("azimuths.", kAzimuth),
    {"card", kList, "", "the deviation card: errors by calibrated roll",
     [](V v, E) { return num(static_cast<double>(v.card.size())); }},
    {"card.from_deg", kNum, "deg", "the bin's first calibrated roll", [](V v, E e) { return num(v.card[e].from_deg); }},
    {"card.to_deg", kNum, "deg", "the bin's end (excluded)", [](V v, E e) { return num(v.card[e].to_deg); }},
    MAGCAL_STATS_ROWS("card.", kCard),
    {"coefficients", kGroup, "", "error = A + B sin r + C cos r + D sin 2r + E cos 2r; null: not determined",
     [](V v, E) { return present(v.has_coefficients); }},
    {"coefficients.A", kNum, "deg", "constant", coefficient<0>},
    {"coefficients.B", kNum, "deg", "sin r", coefficient<1>},
    {"coefficients.C", kNum, "deg", "cos r", coefficient<2>},
    {"coefficients.D", kNum, "deg", "sin 2r", coefficient<3>},
    {"coefficients.E", kNum, "deg", "cos 2r", coefficient<4>},
    {"residual_rms_deg", kNum, "deg", "RMS error after removing the fitted deviation",
     [](V v, E) { return num(v.residual_rms_deg); }},
    {"lag", kGroup, "", "the reference's lag behind the magnetometer", [](V, E) { return present(true); }},
    {"lag.determined", kFlag, "", "whether the data tell the lag", [](V v, E) { return num(v.lag.determined ? 1 : 0); }},
    {"lag.reason", kText, "", "why not (null when determined)", [](V v, E) { return text(v.lag.reason.c_str(), true); }},
    {"lag.lag", kNum, "time units", "the reference at t reads the angle of t - lag",
     [](V v, E) { return num(v.lag.lag); }},
    {"lag.standard_error", kNum, "time units", "standard error of the lag (residual autocorrelation allowed for)",
     [](V v, E) { return num(v.lag.standard_error); }},
    {"lag.rate_rms", kNum, "deg per time unit", "RMS roll rate", [](V v, E) { return num(v.lag.rate_rms); }},
    {"lag.time_skipped", kCount, "samples", "scored samples without a finite time stamp",
     [](V v, E) { return num(static_cast<double>(v.lag.time_skipped)); }},
    {"lag.removed", kGroup, "", "the errors with the reference re-read at t + lag; null: not determined",
     [](V v, E) { return present(v.lag.determined); }},
    MAGCAL_STATS_ROWS("lag.removed.", kRemoved),
    {"correction", kGroup, "", "the deviation correction (--fit-correction); null when not asked",
     [](V v, E) { return present(v.correction_asked); }},
    {"correction.fitted", kFlag, "", "whether it was fitted", [](V v, E) { return num(v.correction.fitted ? 1 : 0); }},
    {"correction.reason", kText, "", "why not (null when fitted)",
     [](V v, E) { return text(v.correction.reason.c_str(), true); }},
    {"correction.order", kCount, "", "the highest harmonic, chosen on held-out samples",
     [](V v, E) { return num(v.correction.order); }},
    {"correction.lag_removed", kFlag, "", "fitted to the errors with the reference's lag removed (when it was determined)",
     [](V v, E) { return num(v.correction.lag_removed ? 1 : 0); }},
    {"correction.constant_deg", kNum, "deg", "c0", [](V v, E) { return num(v.correction.fitted ? v.correction.constant_deg : NAN); }},
    {"correction.terms", kList, "", "a_k sin kr + b_k cos kr, k = 1..order",
     [](V v, E) { return num(static_cast<double>(v.correction.sin_deg.size())); }},
    {"correction.terms.k", kCount, "", "the harmonic", [](V, E e) { return num(static_cast<double>(e + 1)); }},
    {"correction.terms.sin_deg", kNum, "deg", "a_k", [](V v, E e) { return num(v.correction.sin_deg[e]); }},
    {"correction.terms.cos_deg", kNum, "deg", "b_k", [](V v, E e) { return num(v.correction.cos_deg[e]); }},
    {"correction.held_out", kList, "", "the orders tried and their held-out RMS",
     [](V v, E) { return num(static_cast<double>(v.correction.held_out_order.size())); }},
    {"correction.held_out.order", kCount, "", "the order", [](V v, E e) { return num(v.correction.held_out_order[e]); }},
    {"correction.held_out.rms_deg", kNum, "deg", "RMS on held-out samples (null: singular)",
     [](V v, E e) { return num(v.correction.held_out_rms_deg[e]); }},
    {"correction.overall", kGroup, "", "the errors after the correction; null when not fitted",
     [](V v, E) { return present(v.correction.fitted); }},
    MAGCAL_STATS_ROWS("correction.overall.", kCorrected),
    {"correction.card", kList, "", "the deviation card after the correction",
     [](V v, E) { return num(static_cast<double>(v.correction.card.size())); }},
    {"correction.card.from_deg", kNum, "deg", "the bin's first calibrated roll",
     [](V v, E e) { return num(v.correction.card[e].from_deg); }},
    {"correction.card.to_deg", kNum, "deg", "the bin's end (excluded)", [](V v, E e) { return num(v.correction.card[e].to_deg); }},
    MAGCAL_STATS_ROWS("correction.card.", kCorrectedCard),
};
#undef MAGCAL_STATS_ROWS

}  // namespace
}  // namespace verify_table

const VerifyField* verify_fields(std::size_t* count) noexcept {
  if (count) *count = sizeof verify_table::kFields / sizeof verify_table::kFields[0];
  return verify_table::kFields;
}

const VerifyField* find_verify_field(const char* name, const VerifyField** list) noexcept {
  if (list) *list = nullptr;
  if (name == nullptr) return nullptr;
  for (const VerifyField& f : verify_table::kFields)
    if (std::strcmp(f.name, name) == 0) {
      if (list)
        for (const VerifyField& g : verify_table::kFields) {
          const std::size_t n = std::strlen(g.name);
          if (g.kind == verify_table::kList && std::strncmp(g.name, name, n) == 0 && name[n] == '.' &&
              (*list == nullptr || std::strlen((*list)->name) < n))
            *list = &g;
        }
      return &f;
    }
  return nullptr;
}

std::string verify_field_key(const char* name) {
  const char* last = std::strrchr(name, '.');
  std::string out;
  bool up = false;
  for (const char* p = last ? last + 1 : name; *p; ++p) {
    if (*p == '_') {
      up = true;
      continue;
    }
    out += up && *p >= 'a' && *p <= 'z' ? static_cast<char>(*p - 'a' + 'A') : *p;
    up = false;
  }
  return out;
}

}  // namespace magcal
