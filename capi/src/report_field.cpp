// Report fields by name over the core's field table
// (magcal/report_fields.hpp): what a report gains later is readable from C
// without a new function or struct.
//
// The address of a value says which value it is, so that a caller cannot get
// one set's number where it asked for the calibration's: calibration-wide
// names (the document's K, b, azimuth_offset.*, and the report's fields)
// take MAGCAL_WHOLE; a set's fields are "azimuths.NAME" with the set's index.
// Either mismatch is an error naming the way to ask.
#include <algorithm>
#include <cstring>

#include "boundary.hpp"
#include "magcal/report_fields.hpp"

using namespace magcal_capi;

namespace {

using magcal::FieldKind;
using magcal::FieldValue;

constexpr const char kSetsPrefix[] = "azimuths.";
constexpr std::size_t kSetsPrefixLength = sizeof kSetsPrefix - 1;

// The document's own fields, above "report" (docs/calibration-json.md): the
// calibration a report gives, as magcal_calibration_from_report makes it.
struct DocumentField {
  const char* name;
  FieldKind kind;
  FieldValue (*get)(const magcal::Calibration& c);
};
FieldValue of_vec(const magcal::Vec2& p, bool is_null) {
  FieldValue f;
  f.is_null = is_null;
  f.v[0] = p(0);
  f.v[1] = p(1);
  return f;
}
const DocumentField kDocument[] = {
    {"K", FieldKind::mat2,
     [](const magcal::Calibration& c) {
       FieldValue f;
       f.v[0] = c.K(0, 0), f.v[1] = c.K(0, 1), f.v[2] = c.K(1, 0), f.v[3] = c.K(1, 1);
       return f;
     }},
    {"b", FieldKind::vec2, [](const magcal::Calibration& c) { return of_vec(c.b, false); }},
    {"azimuth_offset.m", FieldKind::vec2,
     [](const magcal::Calibration& c) { return of_vec(c.m, !c.has_azimuth_offset); }},
    {"azimuth_offset.n", FieldKind::vec2,
     [](const magcal::Calibration& c) { return of_vec(c.n, !c.has_azimuth_offset); }},
};

// One resolved name: its kind and its value.
struct Found {
  FieldKind kind;
  FieldValue value;
};

magcal_status read_field(const char* fn, const magcal_report* r, const char* name, std::size_t azimuth, Found* out) {
  MAGCAL_REQUIRE(fn, r != nullptr, "report is NULL");
  MAGCAL_REQUIRE(fn, name != nullptr, "name is NULL");
  const std::size_t n_sets = r->report.azimuths.size();
  const bool set_field = std::strncmp(name, kSetsPrefix, kSetsPrefixLength) == 0;
  if (set_field) {
    const char* member = name + kSetsPrefixLength;
    std::size_t n = 0;
    const magcal::ReportField* table = magcal::azimuth_fields(&n);
    const magcal::ReportField* f = nullptr;
    for (std::size_t i = 0; i < n && f == nullptr; ++i)
      if (std::strcmp(table[i].name, member) == 0) f = &table[i];
    if (f == nullptr) return fail(fn, MAGCAL_INVALID_ARGUMENT, std::string("no per-azimuth field named '") + member + "'");
    if (azimuth == MAGCAL_WHOLE)
      return fail(fn, MAGCAL_INVALID_ARGUMENT,
                  std::string("report field '") + name + "'" + " is a field of one set: pass its index (0 .. " + std::to_string(n_sets) +
                      " - 1) as azimuth, not MAGCAL_WHOLE");
    if (azimuth >= n_sets)
      return fail(fn, MAGCAL_INVALID_ARGUMENT,
                  "azimuth " + std::to_string(azimuth) + " is out of range (the report has " + std::to_string(n_sets) +
                      " sets)");
    *out = {f->kind, f->get(r->report, &r->report.azimuths[azimuth])};
    return MAGCAL_OK;
  }
  // Calibration-wide from here on: the index would be ignored, so only
  // MAGCAL_WHOLE says the caller knows that.
  const auto whole_only = [&]() {
    bool per_set = false;
    std::size_t n = 0;
    const magcal::ReportField* table = magcal::azimuth_fields(&n);
    for (std::size_t i = 0; i < n; ++i) per_set = per_set || std::strcmp(table[i].name, name) == 0;
    return fail(fn, MAGCAL_INVALID_ARGUMENT,
                std::string("report field '") + name + "'" + " is calibration-wide: pass MAGCAL_WHOLE as azimuth, not " +
                    std::to_string(azimuth) + (per_set ? std::string(" (set i's is 'azimuths.") + name + "')" : ""));
  };
  for (const DocumentField& d : kDocument)
    if (std::strcmp(d.name, name) == 0) {
      if (azimuth != MAGCAL_WHOLE) return whole_only();
      *out = {d.kind, d.get(magcal::calibration_of(r->report))};
      return MAGCAL_OK;
    }
  bool per_azimuth = false;
  const magcal::ReportField* f = magcal::find_report_field(name, &per_azimuth);
  if (f != nullptr && per_azimuth)
    return fail(fn, MAGCAL_INVALID_ARGUMENT,
                std::string("no report field named '") + name + "' (the per-azimuth field is 'azimuths." + name + "')");
  if (f != nullptr && f->kind == FieldKind::sets) {
    // "azimuths" itself: the number of sets, as magcal_verification_field's lists.
    if (azimuth != MAGCAL_WHOLE) return whole_only();
    FieldValue v;
    v.v[0] = static_cast<double>(n_sets);
    *out = {FieldKind::count, v};
    return MAGCAL_OK;
  }
  if (f == nullptr || f->kind == FieldKind::group)
    return fail(fn, MAGCAL_INVALID_ARGUMENT, std::string("no report field named '") + name + "'");
  if (azimuth != MAGCAL_WHOLE) return whole_only();
  if (const char* dot = std::strchr(name, '.')) {
    // A field of a group that is null (input when the sets were not parsed from text).
    const std::string group(name, dot);
    const magcal::ReportField* g = magcal::find_report_field(group.c_str(), nullptr);
    if (g && g->get(r->report, nullptr).is_null) {
      FieldValue v;
      v.is_null = true;
      *out = {f->kind, v};
      return MAGCAL_OK;
    }
  }
  *out = {f->kind, f->get(r->report, nullptr)};
  return MAGCAL_OK;
}

}  // namespace

extern "C" {

magcal_status magcal_report_field(const magcal_report* r, const char* name, size_t azimuth, double* values,
                                  size_t cap, size_t* count) {
  static const char* fn = "magcal_report_field";
  return guard(fn, [&]() -> magcal_status {
    MAGCAL_REQUIRE(fn, count != nullptr, "count is NULL");
    MAGCAL_REQUIRE(fn, values != nullptr || cap == 0, "values is NULL but cap is not 0");
    Found f{};
    if (magcal_status s = read_field(fn, r, name, azimuth, &f); s != MAGCAL_OK) return s;
    const magcal::FieldValue& v = f.value;
    if (f.kind == FieldKind::text || f.kind == FieldKind::texts)
      return fail(fn, MAGCAL_INVALID_ARGUMENT,
                  std::string("report field '") + name + "' is text: read it with magcal_report_field_text");
    std::size_t n = 0;
    if (v.is_null) n = 0;
    else if (f.kind == FieldKind::indices) n = v.indices->size();
    else if (f.kind == FieldKind::vec2 || f.kind == FieldKind::rows) n = 2;
    else if (f.kind == FieldKind::mat2) n = 4;
    else n = 1;
    *count = n;
    for (std::size_t i = 0; i < std::min(n, cap); ++i)
      values[i] = f.kind == FieldKind::indices ? static_cast<double>((*v.indices)[i]) : v.v[i];
    return MAGCAL_OK;
  });
}

magcal_status magcal_report_field_text(const magcal_report* r, const char* name, size_t azimuth, size_t item,
                                       char* buf, size_t cap, size_t* needed) {
  static const char* fn = "magcal_report_field_text";
  return guard(fn, [&]() -> magcal_status {
    Found f{};
    if (magcal_status s = read_field(fn, r, name, azimuth, &f); s != MAGCAL_OK) return s;
    const magcal::FieldValue& v = f.value;
    if (f.kind != FieldKind::text && f.kind != FieldKind::texts)
      return fail(fn, MAGCAL_INVALID_ARGUMENT,
                  std::string("report field '") + name + "' is not text: read it with magcal_report_field");
    if (v.is_null) return write_text(fn, std::string(), buf, cap, needed);
    if (f.kind == FieldKind::text) return write_text(fn, std::string(v.text), buf, cap, needed);
    if (item >= v.texts->size())
      return fail(fn, MAGCAL_INVALID_ARGUMENT,
                  "item " + std::to_string(item) + " is out of range ('" + name + "' has " +
                      std::to_string(v.texts->size()) + " entries)");
    return write_text(fn, (*v.texts)[item], buf, cap, needed);
  });
}

}  // extern "C"
