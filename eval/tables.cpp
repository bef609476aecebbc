// The evaluation's tables as markdown (eval/evaluation.hpp): one per
// scenario, the optional models the default took, and predicted against
// observed.
#include "evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "magcal/limits.hpp"

namespace magcal::eval {
namespace {

// A ratio to two places, or "-" where there is none (no run had it).
std::string ratio_text(double v) {
  char b[32] = "-";
  if (std::isfinite(v)) std::snprintf(b, sizeof b, "%.2f", v);
  return b;
}

double median_of(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : (v[m - 1] + v[m]) / 2;
}

}  // namespace

std::string format_table(const std::vector<Row>& rows) {
  std::string out;
  char buf[512];
  std::string last;
  for (const auto& r : rows) {
    if (r.scenario != last) {
      std::snprintf(buf, sizeof buf,
                    "\n### %s\n\n| method | drift: RMS / max | no drift: RMS / max | heading known | K only | "
                    "\\|b - b_true\\| | K shape err | spread raw | spread transl. | like the capture: predicted / "
                    "observed |\n"
                    "|---|---|---|---|---|---|---|---|---|---|\n",
                    r.scenario.c_str());
      out += buf;
      last = r.scenario;
    }
    if (!r.ok) {
      std::snprintf(buf, sizeof buf, "| %s | failed: %s | | | | | | | | |\n", r.method.c_str(), r.error.c_str());
    } else {
      char pv[96] = "";
      if (r.runs > 0) {
        std::snprintf(pv, sizeof pv, "%.3f / %.3f", r.pred_fixed, r.obs_fixed);
        if (r.heading_runs > 0)
          std::snprintf(pv + std::strlen(pv), sizeof pv - std::strlen(pv), "; heading %.3f / %.3f", r.pred_heading,
                        r.obs_heading);
      }
      std::snprintf(buf, sizeof buf,
                    "| %s%s | %.3f / %.2f | %.3f / %.2f | %.3f / %.2f | %.3f / %.2f | %.1f | %.4f | %.1f | %.1f | %s |\n",
                    r.method.c_str(), r.failures ? " (some seeds failed)" : "", r.drift.rms, r.drift.max,
                    r.nodrift.rms, r.nodrift.max, r.heading.rms, r.heading.max, r.k_only.rms, r.k_only.max,
                    r.b_error, r.k_shape, r.spread_raw, r.spread_translated, pv);
    }
    out += buf;
    if (r.tracked.rms > 0) {
      char pv[64] = "";
      if (!r.ratio_tracker.empty()) std::snprintf(pv, sizeof pv, "%.3f / %.3f", r.pred_tracker, r.obs_tracker);
      std::snprintf(buf, sizeof buf, "| + run-time tracker | %.3f / %.2f | %.3f / %.2f | | | | | | | %s |\n", r.tracked.rms,
                    r.tracked.max, r.tracked_nodrift.rms, r.tracked_nodrift.max, pv);
      out += buf;
    }
    if (r.smoothed.rms > 0) {
      std::snprintf(buf, sizeof buf, "| + tracker, smoothed (lag %.0f deg) | %.3f / %.2f | %.3f / %.2f | | | | | | | |\n",
                    kSmoothLagDeg, r.smoothed.rms, r.smoothed.max, r.smoothed_nodrift.rms, r.smoothed_nodrift.max);
      out += buf;
    }
  }
  return out;
}

std::string format_model_choices(const std::vector<Row>& rows) {
  std::map<std::string, std::map<std::string, const Row*>> by;
  std::vector<std::string> order;
  for (const Row& r : rows) {
    if (by.find(r.scenario) == by.end()) order.push_back(r.scenario);
    by[r.scenario][r.method] = &r;
  }
  std::string out =
      "\n### The default's optional models, per scenario\n\n"
      "| scenario | truth (floor) | best the data allow | document (mse, lsq) | best method | default (joint) | "
      "default / best | centre model taken | centre drift taken | b from the offset model | tracker: drift / no "
      "drift | smoothed: drift / no drift | predicted / observed |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  char buf[900];
  auto fig = [](const Row* r) { return r && r->ok ? r->nodrift.rms : NAN; };
  for (const std::string& sc : order) {
    const auto& m = by[sc];
    auto get = [&](const char* name) -> const Row* {
      auto it = m.find(name);
      return it == m.end() ? nullptr : it->second;
    };
    const Row* def = get("joint robust (default)");
    if (!def || !def->ok) continue;
    // The best of the methods a user can run (calibrate() rows).
    const Row* best_m = nullptr;
    for (const auto& [name, r] : m)
      if (r->ok && r->runs > 0 && r->failures == 0 && (!best_m || r->nodrift.rms < best_m->nodrift.rms)) best_m = r;
    auto num = [](double v) {
      char b[32];
      if (std::isfinite(v)) std::snprintf(b, sizeof b, "%.3f", v);
      else std::snprintf(b, sizeof b, "-");
      return std::string(b);
    };
    const double bound = fig(get("best the data allow"));
    std::snprintf(buf, sizeof buf,
                  "| %s | %s | %s | %s | %s (%s) | %s | %s | %d/%d | %d/%d | %d/%d | %.3f / %.3f | %.3f / %.3f | %.3f / "
                  "%.3f |\n",
                  sc.c_str(), num(fig(get("truth (floor)"))).c_str(), num(bound).c_str(),
                  num(fig(get("document (mse, lsq)"))).c_str(), best_m ? best_m->method.c_str() : "-",
                  num(fig(best_m)).c_str(), num(def->nodrift.rms).c_str(),
                  num(bound > 0 ? def->nodrift.rms / bound : NAN).c_str(), def->centre_model_accepted,
                  def->centre_model_tried, def->centre_drift_accepted, def->centre_drift_tried,
                  def->bias_from_offset_model, def->runs, def->tracked.rms, def->tracked_nodrift.rms, def->smoothed.rms,
                  def->smoothed_nodrift.rms, def->pred_fixed, def->obs_fixed);
    out += buf;
  }
  out +=
      "\nNo drift column, degrees RMS, means over seeds. Centre model: the centres on b + m cos psi + n sin psi; "
      "centre drift: each set's centre moving during the set; taken / tried over the seeds. b from the offset "
      "model: in how many seeds b is the harmonic model's rather than the mean of the centres.\n";
  return out;
}

std::string format_prediction_summary(const std::vector<Row>& rows, const std::string& title) {
  // Rows of calibrate() with predictions: per scenario the default's median
  // ratio observed / predicted in each mode, then totals over every such row.
  std::string out =
      "\n### " + title + "\n\n"
      "| scenario | predicted | observed | median observed/predicted | inside 1-sigma | grade right | heading: "
      "median ratio | tracker: median ratio |\n|---|---|---|---|---|---|---|---|\n";
  char buf[400];
  std::vector<double> all;
  int inside = 0, right = 0, runs = 0, scen = 0, scen_in = 0;
  std::vector<double> all_h, all_t;
  for (const Row& r : rows) {
    if (r.runs == 0 || r.method != "joint robust (default)") continue;
    const double med = median_of(r.ratio);
    std::snprintf(buf, sizeof buf, "| %s | %.3f | %.3f | %s | %d/%d | %d/%d | %s | %s |\n", r.scenario.c_str(),
                  r.pred_fixed, r.obs_fixed, ratio_text(med).c_str(), r.inside_band, r.runs, r.grade_right, r.runs,
                  ratio_text(median_of(r.ratio_heading)).c_str(), ratio_text(median_of(r.ratio_tracker)).c_str());
    out += buf;
    all.insert(all.end(), r.ratio.begin(), r.ratio.end());
    all_h.insert(all_h.end(), r.ratio_heading.begin(), r.ratio_heading.end());
    all_t.insert(all_t.end(), r.ratio_tracker.begin(), r.ratio_tracker.end());
    inside += r.inside_band, right += r.grade_right, runs += r.runs;
    ++scen, scen_in += med >= 0.67 && med <= 1.5;
  }
  std::snprintf(buf, sizeof buf,
                "\nOver %d scenarios and %d runs: median observed/predicted %s (heading %s, tracker %s); "
                "scenarios with their median ratio in [0.67, 1.5]: %d/%d; runs inside the predicted 1-sigma band "
                "%.0f%%; grade in the band of the observed error %.0f%% (target 90%%).\n",
                scen, runs, ratio_text(median_of(all)).c_str(), ratio_text(median_of(all_h)).c_str(),
                ratio_text(median_of(all_t)).c_str(), scen_in, scen,
                runs ? 100.0 * inside / runs : 0.0, runs ? 100.0 * right / runs : 0.0);
  out += buf;
  return out;
}

}  // namespace magcal::eval
