// verify(): the calibrated roll against a reference angle
// (magcal/verify.hpp): errors, their statistics per azimuth, overall and by
// calibrated roll, and the harmonic deviation coefficients. The lag is
// verify_lag.cpp's.
#include "magcal/verify.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include "magcal/limits.hpp"
#include "verify/verify_stats.hpp"

namespace magcal {

const char* verify_zero_name(VerifyZero z) noexcept {
  switch (z) {
    case VerifyZero::overall: return "overall";
    case VerifyZero::azimuth: return "azimuth";
    case VerifyZero::none: return "none";
  }
  return "?";
}

bool parse_verify_zero(const char* name, VerifyZero* out) noexcept {
  if (name == nullptr) return false;
  for (VerifyZero z : {VerifyZero::overall, VerifyZero::azimuth, VerifyZero::none})
    if (std::string(name) == verify_zero_name(z)) {
      if (out) *out = z;
      return true;
    }
  return false;
}

double wrap_deg(double d) { return d - 360 * std::ceil((d - 180) / 360); }

Error validate(const VerifyOptions& o) {
  auto bad = [](std::string m) { return Error{Status::invalid_argument, std::move(m)}; };
  char b[160];
  if (!std::isfinite(o.reference_scale) || o.reference_scale == 0) {
    std::snprintf(b, sizeof b, "option reference_scale: must be a finite non-zero number, got %g", o.reference_scale);
    return bad(b);
  }
  if (!(std::abs(o.reference_offset_deg) <= limits::max_abs_angle_deg)) {
    std::snprintf(b, sizeof b, "option reference_offset_deg: must be within +-%g deg, got %g", limits::max_abs_angle_deg,
                  o.reference_offset_deg);
    return bad(b);
  }
  const int z = static_cast<int>(o.zero);
  if (z < 0 || z > static_cast<int>(VerifyZero::none))
    return bad("option zero: unknown value " + std::to_string(z) + " (overall, azimuth or none)");
  if (o.bins < 1 || o.bins > verify_max_bins)
    return bad("option bins: must be in [1, " + std::to_string(verify_max_bins) + "], got " + std::to_string(o.bins));
  if (std::isinf(o.heading_deg)) return bad("option heading_deg: must be finite or NaN (unknown)");
  return check_heading(o.heading_deg, "option heading_deg");
}

Error set_verify_option(VerifyOptions* o, const char* name, double value) {
  const std::string n = name ? name : "";
  auto whole = [&](int* out) -> Error {
    if (!(value == std::floor(value) && std::abs(value) <= 1e9))
      return {Status::invalid_argument, "option " + n + ": must be a whole number"};
    *out = static_cast<int>(value);
    return {};
  };
  if (n == "reference_scale") o->reference_scale = value;
  else if (n == "reference_offset_deg") o->reference_offset_deg = value;
  else if (n == "heading_deg") o->heading_deg = value;
  else if (n == "fit_correction") {
    if (value != 0 && value != 1) return {Status::invalid_argument, "option fit_correction: must be 0 or 1"};
    o->fit_correction = value != 0;
  }
  else if (n == "bins") return whole(&o->bins);
  else if (n == "zero") {
    int z = 0;
    if (Error e = whole(&z); e.status != Status::ok) return e;
    if (z < 0 || z > static_cast<int>(VerifyZero::none))
      return {Status::invalid_argument, "option zero: must be 0 (overall), 1 (azimuth) or 2 (none), got " + std::to_string(z)};
    o->zero = static_cast<VerifyZero>(z);
  } else {
    return {Status::invalid_argument, "no verify option named '" + n +
                                          "' (reference_scale, reference_offset_deg, zero, bins, heading_deg, fit_correction)"};
  }
  return {};
}

namespace detail {

void ErrorAccumulator::add(double e, double r) {
  ++count;
  s += std::sin(e * kRadPerDeg);
  c += std::cos(e * kRadPerDeg);
  sum2 += r * r;
  max = std::max(max, std::abs(r));
  raw2 += e * e;
  raw_max = std::max(raw_max, std::abs(e));
}

ErrorStats ErrorAccumulator::result() const {
  ErrorStats st;
  st.count = count;
  st.mean_deg = circular_mean_deg(s, c);
  if (count == 0) return st;
  const double n = static_cast<double>(count);
  st.rms_deg = std::sqrt(sum2 / n);
  st.max_deg = max;
  st.raw_rms_deg = std::sqrt(raw2 / n);
  st.raw_max_deg = raw_max;
  return st;
}

double circular_mean_deg(double s, double c) {
  return s == 0 && c == 0 ? std::numeric_limits<double>::quiet_NaN() : std::atan2(s, c) / kRadPerDeg;
}

bool solve_normal_equations(const Mat5& ata, const Vec5& aty, Vec5* x, Mat5* inverse) {
  // Scaled to a unit diagonal, so that the rank test is on the problem's
  // shape and not on the units of its columns.
  Vec5 d;
  for (int i = 0; i < 5; ++i) {
    if (!(ata(i, i) > 0) || !std::isfinite(ata(i, i))) return false;
    d(i) = 1 / std::sqrt(ata(i, i));
  }
  const Mat5 s = d.asDiagonal() * ata * d.asDiagonal();
  const Eigen::LDLT<Mat5> ldlt(s);
  if (ldlt.info() != Eigen::Success) return false;
  const Vec5 piv = ldlt.vectorD().cwiseAbs();
  // A pivot below 1e-9 of the largest: the columns are dependent to about
  // 3e-5 (the normal equations square the design's condition).
  if (!(piv.minCoeff() > 1e-9 * piv.maxCoeff())) return false;
  *x = d.asDiagonal() * ldlt.solve(Vec5(d.asDiagonal() * aty));
  if (inverse) *inverse = d.asDiagonal() * ldlt.solve(Mat5::Identity()) * d.asDiagonal();
  return x->allFinite();
}

}  // namespace detail

Result<Calibration> corrected_calibration(const Calibration& c, const Verification& v) {
  using R = Result<Calibration>;
  if (!v.correction_asked) return R::failure(Status::invalid_argument, "no correction: verify ran without fit_correction");
  if (!v.correction.fitted) return R::failure(Status::invalid_argument, "no correction was fitted: " + v.correction.reason);
  Calibration out = c;
  out.correction = RollCorrection{};
  out.correction.order = v.correction.order;
  out.correction.constant_deg = v.correction.constant_deg;
  for (int k = 0; k < v.correction.order; ++k)
    out.correction.sin_deg[k] = v.correction.sin_deg[k], out.correction.cos_deg[k] = v.correction.cos_deg[k];
  if (Error e = validate(out); e.status != Status::ok) return R::failure(e.status, "the fitted correction: " + e.message);
  return R::success(out);
}

Result<Verification> verify(const Calibration& c, const VerifySamples& in, const VerifyOptions& o) {
  using R = Result<Verification>;
  using detail::kRadPerDeg;
  if (Error e = validate(o); e.status != Status::ok) return R::failure(e);
  if (Error e = validate(c); e.status != Status::ok) return R::failure(e.status, "calibration: " + e.message);
  // A second correction would be fitted to rolls the first already bent and
  // could not be stored beside it: fit from the calibration without one.
  if (o.fit_correction && c.correction.order > 0)
    return R::failure(Status::invalid_argument,
                      "fit_correction: the calibration already has a roll correction (order " +
                          std::to_string(c.correction.order) +
                          "); fit a new one from the calibration without it, or verify without fit_correction");
  if (in.count > 0 && (in.xy == nullptr || in.reference == nullptr))
    return R::failure(Status::invalid_argument, in.xy == nullptr ? "samples: xy is null" : "samples: reference is null");

  Verification v;
  v.zero = o.zero;
  const std::size_t n = in.count;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  v.roll_deg.assign(n, nan);
  v.error_deg.assign(n, nan);

  // The calibrated roll, one apply_calibration call per run of one heading.
  auto heading_of = [&](std::size_t i) {
    if (!c.has_azimuth_offset) return nan;  // the heading changes nothing
    const double h = std::isnan(o.heading_deg) ? (in.azimuth_deg ? in.azimuth_deg[i] : nan) : o.heading_deg;
    return std::isfinite(h) ? h : nan;
  };
  std::vector<double> xy_out;
  for (std::size_t i = 0; i < n;) {
    const double h = heading_of(i);
    if (Error e = check_heading(h, "heading"); e.status != Status::ok)
      return R::failure(Status::invalid_argument, "sample " + std::to_string(i) + ": the azimuth: " + e.message);
    std::size_t j = i + 1;
    while (j < n) {
      const double hj = heading_of(j);
      if (!(hj == h || (std::isnan(hj) && std::isnan(h)))) break;
      ++j;
    }
    PointSpan span;
    span.xy = in.xy + 2 * i;
    span.count = j - i;
    xy_out.resize(2 * span.count);
    if (Error e = apply_calibration(c, span, xy_out.data(), v.roll_deg.data() + i, h); e.status != Status::ok)
      return R::failure(e);
    i = j;
  }

  // Errors; sets by azimuth value in order of first appearance.
  std::vector<double> ref_deg(n, nan);
  std::vector<std::vector<std::size_t>> sets;
  std::vector<double> set_azimuth;
  std::map<double, std::size_t> set_of;
  std::size_t unknown_set = SIZE_MAX;
  detail::ErrorAccumulator all;
  for (std::size_t i = 0; i < n; ++i) {
    // Past +-max_abs_angle_deg the wrap to (-180, 180] keeps no digit of
    // the angle (1e308 wraps to exactly 0, a perfect score): such a
    // reference is not a reading, like a non-finite one.
    double ref = o.reference_scale * in.reference[i] + o.reference_offset_deg;
    if (!(std::abs(ref) <= limits::max_abs_angle_deg)) ref = nan, ++v.reference_not_finite;
    const double e = wrap_deg(v.roll_deg[i] - ref);
    if (!std::isfinite(e) || !std::isfinite(ref)) {
      ++v.skipped;
      v.roll_deg[i] = nan;
      continue;
    }
    ref_deg[i] = ref;
    v.error_deg[i] = e;
    const double a = in.azimuth_deg ? in.azimuth_deg[i] : nan;
    std::size_t k;
    if (std::isfinite(a)) {
      auto [it, fresh] = set_of.emplace(a, sets.size());
      k = it->second;
      if (fresh) sets.emplace_back(), set_azimuth.push_back(a);
    } else {
      if (unknown_set == SIZE_MAX) unknown_set = sets.size(), sets.emplace_back(), set_azimuth.push_back(nan);
      k = unknown_set;
    }
    sets[k].push_back(i);
    all.add(e, e);
  }
  v.samples = n - v.skipped;
  if (v.samples == 0)
    return R::failure(Status::too_few_samples, "no sample with a finite calibrated roll and reference (" +
                                                   std::to_string(n) + " given)");
  const double mean = detail::circular_mean_deg(all.s, all.c);

  // Statistics after the zero, the card, and the deviation's normal equations.
  const double width = 360.0 / o.bins;
  detail::ErrorAccumulator overall;
  std::vector<detail::ErrorAccumulator> card(static_cast<std::size_t>(o.bins));
  detail::Mat5 ata = detail::Mat5::Zero();
  detail::Vec5 aty = detail::Vec5::Zero();
  std::vector<double> fit_y(n, nan), zeros(sets.size(), 0), after_zero(n, nan);
  for (std::size_t k = 0; k < sets.size(); ++k) {
    double z = 0;
    if (o.zero == VerifyZero::overall) {
      z = mean;
    } else if (o.zero == VerifyZero::azimuth) {
      double s = 0, cc = 0;
      for (std::size_t i : sets[k]) s += std::sin(v.error_deg[i] * kRadPerDeg), cc += std::cos(v.error_deg[i] * kRadPerDeg);
      z = detail::circular_mean_deg(s, cc);
    }
    zeros[k] = z;
    detail::ErrorAccumulator group;
    for (std::size_t i : sets[k]) {
      const double e = v.error_deg[i];
      const double r = wrap_deg(e - z);
      after_zero[i] = r;
      group.add(e, r);
      overall.add(e, r);
      const double t = v.roll_deg[i] - 360 * std::floor(v.roll_deg[i] / 360);
      card[std::min<std::size_t>(card.size() - 1, static_cast<std::size_t>(t / width))].add(e, r);
      // The fitted quantity: the error unwrapped around the overall mean
      // (with per-azimuth zeros, the overall mean plus the residual).
      const double d = o.zero == VerifyZero::azimuth ? mean + r : mean + wrap_deg(e - mean);
      fit_y[i] = d;
      const double rr = v.roll_deg[i] * kRadPerDeg;
      const Eigen::Matrix<double, 5, 1> f(1, std::sin(rr), std::cos(rr), std::sin(2 * rr), std::cos(2 * rr));
      ata.noalias() += f * f.transpose();
      aty.noalias() += f * d;
    }
    v.azimuths.push_back({set_azimuth[k], group.result()});
  }
  v.overall = overall.result();
  for (std::size_t b = 0; b < card.size(); ++b) v.card.push_back({b * width, (b + 1) * width, card[b].result()});
  detail::Vec5 coef;
  if (detail::solve_normal_equations(ata, aty, &coef, nullptr)) {
    v.has_coefficients = true;
    for (int p = 0; p < 5; ++p) v.coefficients[p] = coef(p);
    double s2 = 0;
    for (const auto& set : sets)
      for (std::size_t i : set) {
        const double rr = v.roll_deg[i] * kRadPerDeg;
        const double f = coef(0) + coef(1) * std::sin(rr) + coef(2) * std::cos(rr) + coef(3) * std::sin(2 * rr) +
                         coef(4) * std::cos(2 * rr);
        s2 += (fit_y[i] - f) * (fit_y[i] - f);
      }
    v.residual_rms_deg = std::sqrt(s2 / static_cast<double>(v.samples));
  }

  detail::LagInput li{in, v.roll_deg, ref_deg, sets, o.zero};
  detail::LagRemoved lag_removed;
  v.lag = detail::estimate_lag(li, o.fit_correction ? &lag_removed : nullptr);

  // The correction is of the field, not of the rig: where the reference's
  // lag is known it is fitted to the errors with the lag removed, so that a
  // rate that varies with the roll is not stored as a deviation.
  v.correction_asked = o.fit_correction;
  if (o.fit_correction && v.lag.determined) {
    std::vector<std::vector<std::size_t>> kept(sets.size());
    for (std::size_t k = 0; k < sets.size(); ++k)
      for (std::size_t i : sets[k])
        if (std::isfinite(lag_removed.r[i])) kept[k].push_back(i);
    v.correction = detail::fit_correction(v.roll_deg, lag_removed.e, lag_removed.r, kept, o.bins);
    v.correction.lag_removed = true;
  } else if (o.fit_correction) {
    v.correction = detail::fit_correction(v.roll_deg, v.error_deg, after_zero, sets, o.bins);
  }
  return R::success(std::move(v));
}

}  // namespace magcal
