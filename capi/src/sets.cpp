// Samples into sets, the way `magcal calibrate` forms them: the core's
// SetGrouper (one set per azimuth or azimuth label) or split_turns (one set
// per complete roll turn), behind a handle, so a program that has only
// dlopen needs no grouping of its own. magcal_calibrate_sets then calibrates
// them with their labels, rows and the parser's line counts, as the CLI does.
#include <cmath>
#include <cstring>
#include <memory>

#include "boundary.hpp"
#include "magcal/report_text.hpp"

using namespace magcal_capi;

struct magcal_sets {
  explicit magcal_sets(bool turns) : by_turns(turns), grouper(magcal::limits::max_sets, true) {}
  bool by_turns;
  bool finished = false;
  magcal::SetGrouper grouper;               // by azimuth: grouped as samples arrive
  std::vector<magcal::ParsedSample> all;    // by turns: the whole log, in order
  std::vector<std::string> label_names;     // label index -> name, from the parser or the caller
  bool has_label_names = false;
  magcal::SampleSets sets;                  // after magcal_sets_finish
  // Concatenated in magcal_calibrate_with's layout (after finish).
  std::vector<double> xy;
  std::vector<std::size_t> counts;
  std::vector<double> azimuths;
  std::vector<std::uint64_t> lines;
};

namespace {

magcal_status add_samples(const char* fn, magcal_sets* s, const magcal::ParsedSample* samples, std::size_t n) {
  if (s->by_turns) {
    s->all.insert(s->all.end(), samples, samples + n);
    return MAGCAL_OK;
  }
  const magcal::Error e = s->grouper.add(samples, n, s->has_label_names ? &s->label_names : nullptr);
  return e.status == magcal::Status::ok ? MAGCAL_OK : fail(fn, e);
}

magcal_status require_open(const char* fn, const magcal_sets* s) {
  MAGCAL_REQUIRE(fn, s != nullptr, "sets is NULL");
  MAGCAL_REQUIRE(fn, !s->finished, "the sets are finished (magcal_sets_finish): no more samples");
  return MAGCAL_OK;
}

magcal_status require_finished(const char* fn, const magcal_sets* s) {
  MAGCAL_REQUIRE(fn, s != nullptr, "sets is NULL");
  MAGCAL_REQUIRE(fn, s->finished, "the sets are not finished: call magcal_sets_finish first");
  return MAGCAL_OK;
}

}  // namespace

extern "C" {

magcal_status magcal_sets_create(int by, magcal_sets** out) {
  static const char* fn = "magcal_sets_create";
  return guard(fn, [&]() -> magcal_status {
    MAGCAL_REQUIRE(fn, out != nullptr, "out is NULL");
    *out = nullptr;
    if (by != MAGCAL_SETS_BY_AZIMUTH && by != MAGCAL_SETS_BY_TURNS)
      return fail(fn, MAGCAL_INVALID_ARGUMENT,
                  "by is " + std::to_string(by) + ": MAGCAL_SETS_BY_AZIMUTH (0) or MAGCAL_SETS_BY_TURNS (1)");
    *out = new magcal_sets(by == MAGCAL_SETS_BY_TURNS);
    return MAGCAL_OK;
  });
}

void magcal_sets_free(magcal_sets* s) { delete s; }

magcal_status magcal_sets_add(magcal_sets* s, const double* x, const double* y, size_t xy_stride,
                              const double* azimuth_deg, const uint64_t* line, const int32_t* label, size_t n) {
  static const char* fn = "magcal_sets_add";
  return guard(fn, [&]() -> magcal_status {
    if (magcal_status st = require_open(fn, s); st != MAGCAL_OK) return st;
    if (n == 0) return MAGCAL_OK;
    MAGCAL_REQUIRE(fn, x != nullptr && y != nullptr, x == nullptr ? "x is NULL" : "y is NULL");
    MAGCAL_REQUIRE(fn, xy_stride != 0, "xy_stride is 0");
    std::vector<magcal::ParsedSample> batch(n);
    for (std::size_t i = 0; i < n; ++i) {
      magcal::ParsedSample& p = batch[i];
      p.x = x[i * xy_stride];
      p.y = y[i * xy_stride];
      p.azimuth_deg = azimuth_deg ? azimuth_deg[i] : NAN;
      p.line = line ? line[i] : 0;
      p.label = label ? label[i] : -1;
      if (p.label < -1)
        return fail(fn, MAGCAL_INVALID_ARGUMENT,
                    "label[" + std::to_string(i) + "] is " + std::to_string(p.label) + ": -1 (none) or a label index");
    }
    return add_samples(fn, s, batch.data(), n);
  });
}

magcal_status magcal_sets_add_parser(magcal_sets* s, magcal_parser* p) {
  static const char* fn = "magcal_sets_add_parser";
  return guard(fn, [&]() -> magcal_status {
    if (magcal_status st = require_open(fn, s); st != MAGCAL_OK) return st;
    MAGCAL_REQUIRE(fn, p != nullptr, "parser is NULL");
    s->label_names = p->parser.labels();
    s->has_label_names = true;
    const std::size_t n = p->queue.size() - p->head;
    const magcal_status st = add_samples(fn, s, p->queue.data() + p->head, n);
    if (st != MAGCAL_OK) return st;
    p->queue.clear();
    p->head = 0;
    return MAGCAL_OK;
  });
}

magcal_status magcal_sets_name_labels(magcal_sets* s, const char* const* names, size_t n) {
  static const char* fn = "magcal_sets_name_labels";
  return guard(fn, [&]() -> magcal_status {
    if (magcal_status st = require_open(fn, s); st != MAGCAL_OK) return st;
    MAGCAL_REQUIRE(fn, names != nullptr || n == 0, "names is NULL");
    std::vector<std::string> v(n);
    for (std::size_t i = 0; i < n; ++i) {
      if (names[i] == nullptr) return fail(fn, MAGCAL_INVALID_ARGUMENT, "names[" + std::to_string(i) + "] is NULL");
      v[i] = names[i];
    }
    s->label_names = std::move(v);
    s->has_label_names = true;
    return MAGCAL_OK;
  });
}

magcal_status magcal_sets_finish(magcal_sets* s) {
  static const char* fn = "magcal_sets_finish";
  return guard(fn, [&]() -> magcal_status {
    if (magcal_status st = require_open(fn, s); st != MAGCAL_OK) return st;
    if (s->by_turns) {
      magcal::Result<magcal::SampleSets> t = magcal::split_turns(s->all);
      if (!t.ok()) return fail(fn, t.error);
      s->sets = std::move(t.value);
      s->all = {};
    } else {
      if (s->has_label_names) s->grouper.name_labels(s->label_names);
      s->sets = s->grouper.take();
    }
    const magcal::SampleSets& g = s->sets;
    std::size_t total = 0;
    for (const auto& xy : g.xy) total += xy.size() / 2;
    s->xy.reserve(2 * total);
    s->lines.reserve(total);
    for (std::size_t k = 0; k < g.xy.size(); ++k) {
      s->xy.insert(s->xy.end(), g.xy[k].begin(), g.xy[k].end());
      s->lines.insert(s->lines.end(), g.line[k].begin(), g.line[k].end());
      s->counts.push_back(g.xy[k].size() / 2);
    }
    s->azimuths = g.azimuth_deg;
    // The concatenated copy is what callers read: the per-set vectors go.
    for (auto& v : s->sets.xy) v = {};
    for (auto& v : s->sets.line) v = {};
    s->finished = true;
    return MAGCAL_OK;
  });
}

size_t magcal_sets_count(const magcal_sets* s) { return s && s->finished ? s->counts.size() : 0; }

magcal_status magcal_sets_data(const magcal_sets* s, const double** xy, const size_t** set_counts,
                               const double** azimuths_deg, const uint64_t** lines, size_t* n_sets) {
  static const char* fn = "magcal_sets_data";
  return guard(fn, [&]() -> magcal_status {
    if (magcal_status st = require_finished(fn, s); st != MAGCAL_OK) return st;
    if (xy) *xy = s->xy.data();
    if (set_counts) *set_counts = s->counts.data();
    if (azimuths_deg) *azimuths_deg = s->azimuths.data();
    if (lines) *lines = s->lines.data();
    if (n_sets) *n_sets = s->counts.size();
    return MAGCAL_OK;
  });
}

magcal_status magcal_sets_info(const magcal_sets* s, size_t index, const char** label, uint64_t* first_line,
                               uint64_t* last_line) {
  static const char* fn = "magcal_sets_info";
  return guard(fn, [&]() -> magcal_status {
    if (magcal_status st = require_finished(fn, s); st != MAGCAL_OK) return st;
    if (index >= s->counts.size())
      return fail(fn, MAGCAL_INVALID_ARGUMENT,
                  "index " + std::to_string(index) + " is out of range (" + std::to_string(s->counts.size()) +
                      " sets)");
    if (label) *label = s->sets.label[index].c_str();
    if (first_line) *first_line = s->sets.first_line[index];
    if (last_line) *last_line = s->sets.last_line[index];
    return MAGCAL_OK;
  });
}

magcal_status magcal_calibrate_sets(const magcal_sets* s, const magcal_parser* p, const magcal_options* options,
                                    magcal_report** out) {
  static const char* fn = "magcal_calibrate_sets";
  return guard(fn, [&]() -> magcal_status {
    MAGCAL_REQUIRE(fn, out != nullptr, "out is NULL");
    *out = nullptr;
    if (magcal_status st = require_finished(fn, s); st != MAGCAL_OK) return st;
    if (options != nullptr && options->tracker)
      return fail(fn, MAGCAL_INVALID_ARGUMENT, "options are tracker options; calibration options needed");
    const magcal::CalibrationOptions opt = options ? options->cal : magcal::CalibrationOptions{};
    if (s->counts.empty()) return fail(fn, MAGCAL_TOO_FEW_SAMPLES, "the sets hold no sample");
    std::vector<magcal::AzimuthInput> in(s->counts.size());
    std::size_t offset = 0;
    for (std::size_t i = 0; i < in.size(); ++i) {
      in[i].azimuth_deg = s->azimuths[i];
      in[i].points.xy = s->xy.data() + 2 * offset;
      in[i].points.count = s->counts[i];
      in[i].label = s->sets.label[i];
      in[i].first_line = s->sets.first_line[i];
      in[i].last_line = s->sets.last_line[i];
      offset += s->counts[i];
    }
    magcal::Result<magcal::CalibrationReport> r =
        p != nullptr ? magcal::calibrate(in, opt, p->parser.counts()) : magcal::calibrate(in, opt);
    if (!r.ok()) return fail(fn, r.error);
    auto handle = std::make_unique<magcal_report>();
    handle->report = std::move(r.value);
    *out = handle.release();
    return MAGCAL_OK;
  });
}

magcal_status magcal_report_text(const magcal_report* r, const char* input, char* buf, size_t cap, size_t* needed) {
  static const char* fn = "magcal_report_text";
  return guard(fn, [&]() -> magcal_status {
    MAGCAL_REQUIRE(fn, r != nullptr, "report is NULL");
    const std::string text = input ? magcal::report_text(r->report, input) : magcal::report_text(r->report);
    return write_text(fn, text, buf, cap, needed);
  });
}

}  // extern "C"
