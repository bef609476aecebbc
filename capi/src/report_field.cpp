// Report fields by name over the core's field table
// (magcal/report_fields.hpp): what a report gains later is readable from C
// without a new function or struct.
#include <algorithm>
#include <cstring>

#include "boundary.hpp"
#include "magcal/report_fields.hpp"

using namespace magcal_capi;

namespace {

// The field and its value, or a failure naming the name or the index.
magcal_status read_field(const char* fn, const magcal_report* r, const char* name, std::size_t azimuth,
                         const magcal::ReportField** field, magcal::FieldValue* value) {
  MAGCAL_REQUIRE(fn, r != nullptr, "report is NULL");
  MAGCAL_REQUIRE(fn, name != nullptr, "name is NULL");
  bool per_azimuth = false;
  const magcal::ReportField* f = magcal::find_report_field(name, &per_azimuth);
  if (f == nullptr || f->kind == magcal::FieldKind::group || f->kind == magcal::FieldKind::sets)
    return fail(fn, MAGCAL_INVALID_ARGUMENT, std::string("no report field named '") + name + "'");
  const magcal::AzimuthReport* a = nullptr;
  if (per_azimuth) {
    if (azimuth >= r->report.azimuths.size())
      return fail(fn, MAGCAL_INVALID_ARGUMENT,
                  "azimuth " + std::to_string(azimuth) + " is out of range (the report has " +
                      std::to_string(r->report.azimuths.size()) + " sets)");
    a = &r->report.azimuths[azimuth];
  } else if (const char* dot = std::strchr(name, '.')) {
    // A field of a group that is null (input when the sets were not parsed from text).
    const std::string group(name, dot);
    const magcal::ReportField* g = magcal::find_report_field(group.c_str(), nullptr);
    if (g && g->get(r->report, nullptr).is_null) {
      value->is_null = true;
      *field = f;
      return MAGCAL_OK;
    }
  }
  *field = f;
  *value = f->get(r->report, a);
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
    const magcal::ReportField* f = nullptr;
    magcal::FieldValue v;
    if (magcal_status s = read_field(fn, r, name, azimuth, &f, &v); s != MAGCAL_OK) return s;
    if (f->kind == magcal::FieldKind::text || f->kind == magcal::FieldKind::texts)
      return fail(fn, MAGCAL_INVALID_ARGUMENT,
                  std::string("report field '") + name + "' is text: read it with magcal_report_field_text");
    std::size_t n = 0;
    if (v.is_null) n = 0;
    else if (f->kind == magcal::FieldKind::indices) n = v.indices->size();
    else if (f->kind == magcal::FieldKind::vec2 || f->kind == magcal::FieldKind::rows) n = 2;
    else if (f->kind == magcal::FieldKind::mat2) n = 4;
    else n = 1;
    *count = n;
    for (std::size_t i = 0; i < std::min(n, cap); ++i)
      values[i] = f->kind == magcal::FieldKind::indices ? static_cast<double>((*v.indices)[i]) : v.v[i];
    return MAGCAL_OK;
  });
}

magcal_status magcal_report_field_text(const magcal_report* r, const char* name, size_t azimuth, size_t item,
                                       char* buf, size_t cap, size_t* needed) {
  static const char* fn = "magcal_report_field_text";
  return guard(fn, [&]() -> magcal_status {
    const magcal::ReportField* f = nullptr;
    magcal::FieldValue v;
    if (magcal_status s = read_field(fn, r, name, azimuth, &f, &v); s != MAGCAL_OK) return s;
    if (f->kind != magcal::FieldKind::text && f->kind != magcal::FieldKind::texts)
      return fail(fn, MAGCAL_INVALID_ARGUMENT,
                  std::string("report field '") + name + "' is not text: read it with magcal_report_field");
    if (v.is_null) return write_text(fn, std::string(), buf, cap, needed);
    if (f->kind == magcal::FieldKind::text) return write_text(fn, std::string(v.text), buf, cap, needed);
    if (item >= v.texts->size())
      return fail(fn, MAGCAL_INVALID_ARGUMENT,
                  "item " + std::to_string(item) + " is out of range ('" + name + "' has " +
                      std::to_string(v.texts->size()) + " entries)");
    return write_text(fn, (*v.texts)[item], buf, cap, needed);
  });
}

}  // extern "C"
