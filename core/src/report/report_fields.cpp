// The report's field table (magcal/report_fields.hpp): one row per field.
#include "magcal/report_fields.hpp"

#include <cmath>
#include <cstring>

#include "magcal/apply.hpp"

namespace magcal {
namespace {

using R = const CalibrationReport&;
using A = const AzimuthReport*;

FieldValue num(double x) {
  FieldValue f;
  f.v[0] = x;
  return f;
}
FieldValue flag(bool b) { return num(b ? 1 : 0); }
FieldValue vec(const Vec2& p) {
  FieldValue f;
  f.v[0] = p(0);
  f.v[1] = p(1);
  return f;
}
FieldValue mat(const Mat2& m) {
  FieldValue f;
  f.v[0] = m(0, 0);
  f.v[1] = m(0, 1);
  f.v[2] = m(1, 0);
  f.v[3] = m(1, 1);
  return f;
}
FieldValue text(const char* s, bool null_when_empty) {
  FieldValue f;
  f.is_null = null_when_empty && *s == '\0';
  f.text = s;
  return f;
}

// The grade as a one-letter string with static storage.
const char* grade_text(char g) {
  static const char kGrades[] = "A\0B\0C\0D\0E";
  return g >= 'A' && g <= 'E' ? kGrades + 2 * (g - 'A') : "?";
}
FieldValue present(bool yes) {
  FieldValue f;
  f.is_null = !yes;
  return f;
}
FieldValue rows(std::uint64_t first, std::uint64_t last) {
  FieldValue f;
  f.is_null = first == 0;
  f.v[0] = static_cast<double>(first);
  f.v[1] = static_cast<double>(last);
  return f;
}
FieldValue list(const std::vector<std::uint32_t>& v) {
  FieldValue f;
  f.indices = &v;
  return f;
}
FieldValue list(const std::vector<std::string>& v) {
  FieldValue f;
  f.texts = &v;
  return f;
}

constexpr auto kNum = FieldKind::number, kCount = FieldKind::count, kFlag = FieldKind::flag,
               kVec = FieldKind::vec2, kMat = FieldKind::mat2, kText = FieldKind::text,
               kIndices = FieldKind::indices, kTexts = FieldKind::texts, kRows = FieldKind::rows,
               kGroup = FieldKind::group, kSets = FieldKind::sets;

const ReportField kReport[] = {
    {"optimal_centre", kVec, false, "input units", "c*, the mean of the raw centres (the document's step 23)",
     [](R r, A) { return vec(r.optimal_centre); }},
    {"centre_spread_raw", kNum, false, "calibrated units",
     "largest distance between calibrated centres K (c_i - b), untranslated data",
     [](R r, A) { return num(r.centre_spread_raw); }},
    {"centre_spread_translated", kNum, false, "calibrated units", "the same after the translation",
     [](R r, A) { return num(r.centre_spread_translated); }},
    {"b_stderr", kVec, false, "input units", "standard error of b", [](R r, A) { return vec(r.b_stderr); }},
    {"K_stderr", kMat, false, "", "standard error of each element of K", [](R r, A) { return mat(r.K_stderr); }},
    {"predicted_roll_rms_deg", kNum, false, "deg",
     "the roll error RMS predicted on new turns at other azimuths (docs/method.md, section 9)",
     [](R r, A) { return num(r.predicted_roll_rms_deg); }},
    {"predicted_roll_sigma_deg", kNum, true, "deg", "1-sigma uncertainty of that prediction",
     [](R r, A) { return num(r.predicted_roll_sigma_deg); }},
    {"predicted_heading_rms_deg", kNum, true, "deg", "the same with the heading known at run time",
     [](R r, A) { return num(r.predicted_heading_rms_deg); }},
    {"predicted_tracker_rms_deg", kNum, true, "deg", "the same with the run-time tracker",
     [](R r, A) { return num(r.predicted_tracker_rms_deg); }},
    {"tracker_holds_fixed", kFlag, true, "",
     "the run-time tracker, run on this capture, keeps the fixed calibration for most of it (its residuals "
     "are not white, or above 2% of the radius): its prediction is the fixed one",
     [](R r, A) { return flag(r.tracker_holds_fixed); }},
    {"roll_error_budget", kGroup, true, "", "the parts of predicted_roll_rms_deg (root sum of squares)",
     [](R, A) { return present(true); }},
    {"roll_error_budget.noise_deg", kNum, false, "deg", "a new turn's roll read from noisy samples",
     [](R r, A) { return num(r.roll_error_noise_deg); }},
    {"roll_error_budget.K_deg", kNum, false, "deg", "K's uncertainty", [](R r, A) { return num(r.roll_error_k_deg); }},
    {"roll_error_budget.b_deg", kNum, false, "deg", "b's uncertainty", [](R r, A) { return num(r.roll_error_b_deg); }},
    {"roll_error_budget.scatter_deg", kNum, false, "deg", "a new turn's centre off b (coupling, drift)",
     [](R r, A) { return num(r.roll_error_scatter_deg); }},
    {"residual_correlation", kNum, true, "",
     "lag-1 autocorrelation of the residuals; K's (one set: b's) variance widened by (1 + it) / (1 - it)",
     [](R r, A) { return num(r.residual_correlation); }},
    {"along_circle_unseen", kFlag, true, "",
     "one heading (a single arc) or headings unknown: an error that keeps the circle round is not seen "
     "(check with a reference: verify)",
     [](R r, A) { return flag(r.along_circle_unseen); }},
    {"frame_rotation_deg", kNum, true, "deg", "the rotation in K's polar decomposition: every roll moves by it",
     [](R r, A) { return num(r.frame_rotation_deg); }},
    {"b_from_offset_model", kFlag, true, "", "b is the azimuth-offset model's (harmonic or automatic)",
     [](R r, A) { return flag(r.azimuth_offset.used_for_b); }},
    {"output_radius", kNum, false, "calibrated units", "radius of the calibrated circle",
     [](R r, A) { return num(r.output_radius); }},
    {"joint_iterations", kCount, false, "", "iterations of the joint fit",
     [](R r, A) { return num(r.joint_iterations); }},
    {"centre_model", kGroup, true, "",
     "the joint fit's test of the azimuth-offset model for its centres; null when not tried",
     [](R r, A) { return present(r.centre_model.tried); }},
    {"centre_model.accepted", kFlag, false, "", "the centres are the model's and the shape was refitted on it",
     [](R r, A) { return flag(r.centre_model.accepted); }},
    {"centre_model.ratio", kNum, false, "", "the model's cost less the free fit's, over the noise variance",
     [](R r, A) { return num(r.centre_model.ratio); }},
    {"centre_model.dof", kCount, false, "", "the ratio's degrees of freedom, 2 sets - 6",
     [](R r, A) { return num(r.centre_model.dof); }},
    {"centre_model.limit", kNum, false, "", "accepted at or below: chi-square's 95% point",
     [](R r, A) { return num(r.centre_model.limit); }},
    {"centre_drift", kGroup, true, "",
     "the joint fit's test of each set's centre drifting during the set; null when not tried",
     [](R r, A) { return present(r.centre_drift.tried); }},
    {"centre_drift.accepted", kFlag, false, "", "the centres drift: the fit is the drift model's",
     [](R r, A) { return flag(r.centre_drift.accepted); }},
    {"centre_drift.ratio", kNum, false, "", "the free fit's cost less the drift model's, over the noise variance",
     [](R r, A) { return num(r.centre_drift.ratio); }},
    {"centre_drift.dof", kCount, false, "", "the ratio's degrees of freedom, 2 sets",
     [](R r, A) { return num(r.centre_drift.dof); }},
    {"centre_drift.limit", kNum, false, "", "accepted above: chi-square's 95% point",
     [](R r, A) { return num(r.centre_drift.limit); }},
    {"centre_drift.correlation", kNum, false, "",
     "the residuals' lag-1 autocorrelation; the noise variance is widened by (1 + it) / (1 - it)",
     [](R r, A) { return num(r.centre_drift.correlation); }},
    {"centre_drift.largest", kNum, false, "radius", "the largest fitted drift over a set, a fraction of its radius",
     [](R r, A) { return num(r.centre_drift.largest); }},
    {"centre_drift.largest_limit", kNum, false, "radius", "accepted at or below: a drift hard iron can make",
     [](R r, A) { return num(r.centre_drift.largest_limit); }},
    {"centre_drift.held_out_free", kNum, false, "",
     "held-out sets' cost with the free fit's shape (k-fold over the sets); 0 where the tests above failed",
     [](R r, A) { return num(r.centre_drift.held_out_free); }},
    {"centre_drift.held_out_drift", kNum, false, "",
     "the same with the drift model's shape; accepted only where lower",
     [](R r, A) { return num(r.centre_drift.held_out_drift); }},
    {"quality", kGroup, false, "", "the grade and its reasons", [](R, A) { return present(true); }},
    {"quality.grade", kText, false, "", "A (best) to E (predicted roll error beyond 2 deg), from the predicted error",
     [](R r, A) { return text(grade_text(r.quality.grade), false); }},
    {"quality.reasons", kTexts, false, "", "what costs accuracy, each with its cost",
     [](R r, A) { return list(r.quality.reasons); }},
    {"input", kGroup, true, "", "the parsed text's line counts; null when the sets did not come from text",
     [](R r, A) { return present(r.input_known); }},
    {"input.lines", kCount, false, "lines", "lines read", [](R r, A) { return num(double(r.input.lines)); }},
    {"input.samples", kCount, false, "samples", "lines that gave a sample",
     [](R r, A) { return num(double(r.input.samples)); }},
    {"input.skipped", kCount, false, "lines", "blank, comment and device lines (\"Uni:\")",
     [](R r, A) { return num(double(r.input.skipped)); }},
    {"input.unselected", kCount, true, "lines", "lines outside the row or time selection (--rows, --time)",
     [](R r, A) { return num(double(r.input.unselected)); }},
    {"input.header", kCount, false, "lines", "header lines", [](R r, A) { return num(double(r.input.header)); }},
    {"input.rejected", kCount, false, "lines", "lines that could not be read",
     [](R r, A) { return num(double(r.input.rejected)); }},
    {"input.format", kText, true, "", "how the lines were read (csv, raw, keyvalue); null when not known",
     [](R r, A) {
       return text(r.input.format == LineFormat::automatic ? "" : line_format_name(r.input.format), true);
     }},
    {"azimuths", kSets, false, "", "one entry per set, in input order", [](R, A) { return present(true); }},
};

const ReportField kAzimuth[] = {
    {"azimuth_deg", kNum, false, "deg", "the set's heading; null when unknown (a label or a turn)",
     [](R, A a) { return num(a->azimuth_deg); }},
    {"samples", kCount, false, "samples", "samples given", [](R, A a) { return num(double(a->samples)); }},
    {"used", kCount, false, "samples", "samples in the fit", [](R, A a) { return num(double(a->used)); }},
    {"outliers", kIndices, false, "", "indices of the samples rejected as outliers",
     [](R, A a) { return list(a->outliers); }},
    {"saturated", kIndices, false, "", "indices of the samples taken for clipped",
     [](R, A a) { return list(a->saturated); }},
    {"raw_centre", kVec, false, "input units", "the ellipse centre c_i (step 22)",
     [](R, A a) { return vec(a->raw_centre); }},
    {"translation", kVec, false, "input units", "d_i = c_i - c* (step 24)", [](R, A a) { return vec(a->translation); }},
    {"K", kMat, false, "", "K_i (step 26)", [](R, A a) { return mat(a->K); }},
    {"b", kVec, false, "input units", "b_i (step 26)", [](R, A a) { return vec(a->b); }},
    {"semi_axes", kVec, false, "input units", "the ellipse's semi-major and semi-minor axes",
     [](R, A a) { return vec(Vec2(a->ellipse.semi_major, a->ellipse.semi_minor)); }},
    {"angle_deg", kNum, false, "deg", "the ellipse's tilt", [](R, A a) { return num(a->ellipse.angle_deg); }},
    {"radius", kNum, false, "input units", "the ellipse's mean radius", [](R, A a) { return num(a->radius); }},
    {"rms_algebraic", kNum, false, "", "RMS algebraic residual", [](R, A a) { return num(a->rms_algebraic); }},
    {"rms_geometric", kNum, false, "input units", "RMS distance of the samples from the ellipse",
     [](R, A a) { return num(a->rms_geometric); }},
    {"coverage_deg", kNum, false, "deg", "roll angle covered", [](R, A a) { return num(a->coverage.covered_deg); }},
    {"largest_gap_deg", kNum, false, "deg", "the largest roll gap",
     [](R, A a) { return num(a->coverage.largest_gap_deg); }},
    {"gap_start_deg", kNum, false, "deg", "where that gap starts", [](R, A a) { return num(a->coverage.gap_start_deg); }},
    {"turns", kCount, false, "", "whole turns in the set", [](R, A a) { return num(a->coverage.turns); }},
    {"turn_centre_spread", kNum, false, "input units", "RMS distance of the per-turn centres from their mean",
     [](R, A a) { return num(a->turn_centre_spread); }},
    {"centre_stderr", kVec, false, "input units", "standard error of the centre",
     [](R, A a) { return vec(a->centre_stderr); }},
    {"centre_drift", kVec, false, "input units",
     "the centre's motion from the set's first sample to its last; 0 unless report.centre_drift was accepted",
     [](R, A a) { return vec(a->centre_drift); }},
    {"predicted_roll_rms_deg", kNum, false, "deg", "the roll error the centre's uncertainty predicts",
     [](R, A a) { return num(a->predicted_roll_rms_deg); }},
    {"label", kText, true, "", "the set's name (a text azimuth or a turn); null for a numeric azimuth",
     [](R, A a) { return text(a->label.c_str(), true); }},
    {"rows", kRows, true, "", "[first, last] source line numbers; null when not from text",
     [](R, A a) { return rows(a->first_line, a->last_line); }},
    {"offset_roll_error_deg", kNum, true, "deg",
     "the largest roll error the azimuth offset causes here without a heading; null without an offset model",
     [](R r, A a) {
       const auto i = static_cast<std::size_t>(a - r.azimuths.data());
       const std::vector<double>& e = r.azimuth_offset.roll_error_deg;
       return num(i < e.size() ? e[i] : NAN);
     }},
};

}  // namespace

const char* field_kind_name(FieldKind k) noexcept {
  switch (k) {
    case FieldKind::number: return "number";
    case FieldKind::count: return "count";
    case FieldKind::flag: return "flag";
    case FieldKind::vec2: return "vec2";
    case FieldKind::mat2: return "mat2";
    case FieldKind::text: return "text";
    case FieldKind::indices: return "indices";
    case FieldKind::texts: return "texts";
    case FieldKind::rows: return "rows";
    case FieldKind::group: return "group";
    case FieldKind::sets: return "sets";
  }
  return "unknown";
}

const ReportField* report_fields(std::size_t* count) noexcept {
  if (count) *count = sizeof kReport / sizeof kReport[0];
  return kReport;
}

const ReportField* azimuth_fields(std::size_t* count) noexcept {
  if (count) *count = sizeof kAzimuth / sizeof kAzimuth[0];
  return kAzimuth;
}

const ReportField* find_report_field(const char* name, bool* per_azimuth) noexcept {
  if (!name) return nullptr;
  for (const bool az : {false, true}) {
    std::size_t n = 0;
    const ReportField* f = az ? azimuth_fields(&n) : report_fields(&n);
    for (std::size_t i = 0; i < n; ++i)
      if (std::strcmp(f[i].name, name) == 0) {
        if (per_azimuth) *per_azimuth = az;
        return &f[i];
      }
  }
  return nullptr;
}

namespace {

// The fields of one object (the report, or one azimuth): a group's children
// follow it in the table and share its "NAME." prefix.
void visit_fields(const ReportField* f, std::size_t n, const CalibrationReport& r, const AzimuthReport* a,
                  ReportVisitor& v) {
  for (std::size_t i = 0; i < n; ++i) {
    if (f[i].kind == FieldKind::sets) {
      v.begin_sets(f[i].name);
      std::size_t m = 0;
      const ReportField* af = azimuth_fields(&m);
      for (const AzimuthReport& each : r.azimuths) {
        v.begin_group(nullptr);
        visit_fields(af, m, r, &each, v);
        v.end_group();
      }
      v.end_sets();
      continue;
    }
    if (f[i].kind != FieldKind::group) {
      v.leaf(f[i].name, f[i], f[i].get(r, a));
      continue;
    }
    const std::size_t prefix = std::strlen(f[i].name);
    std::size_t end = i + 1;
    while (end < n && std::strncmp(f[end].name, f[i].name, prefix) == 0 && f[end].name[prefix] == '.') ++end;
    if (f[i].get(r, a).is_null) {
      v.absent_group(f[i].name);
    } else {
      v.begin_group(f[i].name);
      for (std::size_t k = i + 1; k < end; ++k) v.leaf(f[k].name + prefix + 1, f[k], f[k].get(r, a));
      v.end_group();
    }
    i = end - 1;
  }
}

}  // namespace

void visit_report(const CalibrationReport& r, ReportVisitor& visitor) {
  std::size_t n = 0;
  const ReportField* f = report_fields(&n);
  visit_fields(f, n, r, nullptr, visitor);
}

}  // namespace magcal
