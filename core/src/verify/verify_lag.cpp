// The reference's lag behind the magnetometer (LagEstimate in
// magcal/verify.hpp). With the reference at t reading the angle of t - L,
// error(t) = roll(t) - ref(t) ~ L * rate(t): the error is regressed on the
// roll rate, with the harmonic deviation terms beside it so that a
// deviation which happens to follow the rate is not read as lag, and with
// the zero's intercepts (per azimuth or overall) taken out by centring. The
// reference is then re-read at t + L and the fit repeated, so that the
// linearisation's error shrinks with the step.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "verify/verify_stats.hpp"

namespace magcal::detail {
namespace {

struct Track {  // one set's samples with time stamps, in time order
  std::vector<std::size_t> idx;
  std::vector<double> t, u, rate;  // time, unwrapped reference (deg), its rate (deg per time unit)
};

// The unwrapped reference of track `k` at time `tq` (inside its span), linear between samples.
double reference_at(const Track& k, double tq) {
  const auto it = std::upper_bound(k.t.begin(), k.t.end(), tq);
  const std::size_t j = std::min<std::size_t>(std::max<std::ptrdiff_t>(it - k.t.begin(), 1), k.t.size() - 1);
  const double f = (tq - k.t[j - 1]) / (k.t[j] - k.t[j - 1]);
  return k.u[j - 1] + f * (k.u[j] - k.u[j - 1]);
}

struct Row {
  std::size_t track, sample;
  double e, r, roll, rate;  // raw error and error after the zero (deg), roll (deg), rate
};

// The errors with the reference re-read at t + lag, zeroed like the rest.
std::vector<Row> shifted_errors(const LagInput& in, const std::vector<Track>& tracks, double lag) {
  std::vector<Row> rows;
  for (std::size_t k = 0; k < tracks.size(); ++k) {
    const Track& tr = tracks[k];
    for (std::size_t j = 0; j < tr.idx.size(); ++j) {
      const double tq = tr.t[j] + lag;
      if (!(tq >= tr.t.front() && tq <= tr.t.back())) continue;
      const double roll = in.roll_deg[tr.idx[j]];
      rows.push_back({k, tr.idx[j], wrap_deg(roll - reference_at(tr, tq)), 0, roll, tr.rate[j]});
    }
  }
  std::vector<double> s(tracks.size(), 0), c(tracks.size(), 0);
  double sa = 0, ca = 0;
  for (const Row& w : rows) {
    const double se = std::sin(w.e * kRadPerDeg), ce = std::cos(w.e * kRadPerDeg);
    s[w.track] += se, c[w.track] += ce, sa += se, ca += ce;
  }
  for (Row& w : rows) {
    const double z = in.zero == VerifyZero::none      ? 0
                     : in.zero == VerifyZero::azimuth ? circular_mean_deg(s[w.track], c[w.track])
                                                      : circular_mean_deg(sa, ca);
    w.r = wrap_deg(w.e - z);
  }
  return rows;
}

}  // namespace

LagEstimate estimate_lag(const LagInput& in, LagRemoved* removed) {
  LagEstimate L;
  const VerifySamples& s = in.samples;
  if (s.time == nullptr) {
    L.reason = "no time column";
    return L;
  }
  std::vector<Track> tracks;
  double rate2 = 0;
  std::size_t rated = 0;
  for (const auto& set : in.sets) {
    Track tr;
    for (std::size_t i : set) {
      if (!std::isfinite(s.time[i])) {
        ++L.time_skipped;
        continue;
      }
      if (!tr.t.empty() && !(s.time[i] > tr.t.back())) {
        L.reason = "the time stamps do not increase within a set (sample " + std::to_string(i) + ")";
        return L;
      }
      tr.idx.push_back(i);
      tr.t.push_back(s.time[i]);
      const double ref = in.ref_deg[i];
      tr.u.push_back(tr.u.empty() ? ref : tr.u.back() + wrap_deg(ref - tr.u.back()));
    }
    const std::size_t m = tr.t.size();
    if (m < 3) continue;
    tr.rate.resize(m);
    for (std::size_t j = 0; j < m; ++j) {
      const std::size_t a = j == 0 ? 0 : j - 1, b = j + 1 == m ? j : j + 1;
      tr.rate[j] = (tr.u[b] - tr.u[a]) / (tr.t[b] - tr.t[a]);
      rate2 += tr.rate[j] * tr.rate[j];
    }
    rated += m;
    tracks.push_back(std::move(tr));
  }
  if (tracks.empty()) {
    L.reason = "no set has 3 samples with time stamps";
    return L;
  }
  L.rate_rms = std::sqrt(rate2 / static_cast<double>(rated));
  if (!std::isfinite(L.rate_rms)) {
    L.reason = "the roll rate is not finite (time stamps too close for the reference's steps)";
    L.rate_rms = std::numeric_limits<double>::quiet_NaN();
    return L;
  }
  const std::size_t groups = in.zero == VerifyZero::none ? 0 : in.zero == VerifyZero::azimuth ? tracks.size() : 1;

  double lag = 0, se = std::numeric_limits<double>::quiet_NaN();
  bool converged = false;
  for (int iteration = 0; iteration < 30 && !converged; ++iteration) {
    const std::vector<Row> rows = shifted_errors(in, tracks, lag);
    if (2 * rows.size() < rated) {
      L.reason = "the lag found leaves fewer than half the samples inside their sets' time spans";
      return L;
    }
    const std::size_t p = 5;
    if (rows.size() < p + groups + 10) {
      L.reason = "too few samples with time stamps";
      return L;
    }
    // Columns sin r, cos r, sin 2r, cos 2r, rate and the error after the
    // zero, centred per zero group (the zero's intercepts).
    const std::size_t ng = std::max<std::size_t>(groups, 1);
    std::vector<Eigen::Matrix<double, 6, 1>> sum(ng, Eigen::Matrix<double, 6, 1>::Zero());
    std::vector<std::size_t> cnt(ng, 0);
    auto columns = [](const Row& w) {
      const double rr = w.roll * kRadPerDeg;
      Eigen::Matrix<double, 6, 1> x;
      x << std::sin(rr), std::cos(rr), std::sin(2 * rr), std::cos(2 * rr), w.rate, w.r;
      return x;
    };
    auto group_of = [&](const Row& w) { return in.zero == VerifyZero::azimuth ? w.track : 0; };
    if (groups > 0)
      for (const Row& w : rows) sum[group_of(w)] += columns(w), ++cnt[group_of(w)];
    Mat5 ata = Mat5::Zero();
    Vec5 aty = Vec5::Zero();
    double rate_ss = 0;
    std::vector<Eigen::Matrix<double, 6, 1>> centred(rows.size());
    for (std::size_t q = 0; q < rows.size(); ++q) {
      Eigen::Matrix<double, 6, 1> x = columns(rows[q]);
      if (groups > 0) x -= sum[group_of(rows[q])] / static_cast<double>(cnt[group_of(rows[q])]);
      centred[q] = x;
      ata.noalias() += x.head<5>() * x.head<5>().transpose();
      aty.noalias() += x.head<5>() * x(5);
      rate_ss += rows[q].rate * rows[q].rate;
    }
    Vec5 beta;
    Mat5 inv;
    // The rate's variation that neither the zero nor the harmonics explain:
    // below 1% (in RMS) of the rate itself, a lag cannot be told apart.
    const bool solved = solve_normal_equations(ata, aty, &beta, &inv);
    if (!solved || !(1 / inv(4, 4) > 1e-4 * rate_ss)) {
      L.reason = "the roll rate does not vary apart from the roll angle and the zero (constant-rate turns?): a lag "
                 "cannot be told from an offset or a deviation";
      return L;
    }
    double rss = 0, lag1 = 0;
    for (std::size_t q = 0; q < rows.size(); ++q) {
      const double res = centred[q](5) - centred[q].head<5>().dot(beta);
      rss += res * res;
      if (q > 0 && rows[q].track == rows[q - 1].track) {
        const double prev = centred[q - 1](5) - centred[q - 1].head<5>().dot(beta);
        lag1 += res * prev;
      }
    }
    const double dof = static_cast<double>(rows.size() - p - groups);
    // Neighbouring residuals are correlated (the noise of a real sensor,
    // a deviation the harmonics miss): the standard error grows with the
    // lag-1 autocorrelation rho as for an AR(1) series, sqrt((1 + rho) / (1 - rho)).
    const double rho = rss > 0 ? std::clamp(lag1 / rss, 0.0, 0.99) : 0;
    se = std::sqrt(rss / dof * inv(4, 4) * (1 + rho) / (1 - rho));
    const double step = beta(4);
    lag += step;
    if (!std::isfinite(lag)) {
      L.reason = "the lag fit diverged";
      return L;
    }
    converged = std::abs(step) <= 1e-3 * se || step == 0;
  }
  if (!converged) {
    L.reason = "the lag fit did not converge in 30 steps";
    return L;
  }
  L.determined = true;
  L.lag = lag;
  L.standard_error = se;
  ErrorAccumulator acc;
  if (removed) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    removed->e.assign(in.roll_deg.size(), nan);
    removed->r.assign(in.roll_deg.size(), nan);
  }
  for (const Row& w : shifted_errors(in, tracks, lag)) {
    acc.add(w.e, w.r);
    if (removed) removed->e[w.sample] = w.e, removed->r[w.sample] = w.r;
  }
  L.removed = acc.result();
  return L;
}

}  // namespace magcal::detail
