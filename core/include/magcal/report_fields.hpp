// Every field of a calibration report, described once: its name (the JSON
// key; JS uses its camelCase), its kind, whether documents written before it
// existed may lack it, and how to read it from a CalibrationReport. The C
// API's JSON writer and magcal_report_field(), the Embind layer and the JS
// package's JSON reader and writer (through the description the wasm build
// writes) walk this table; docs/calibration-json.md and index.d.ts are
// checked against it by tests. A report field added here reaches them all.
//
// Thread safety: immutable static data; reading a field does not modify the
// report.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "magcal/calibration.hpp"

namespace magcal {

enum class FieldKind : int {
  number = 0,   // a double; NaN (not computed) is written as null
  count = 1,    // a whole number >= 0
  flag = 2,     // true or false
  vec2 = 3,     // [x, y]
  mat2 = 4,     // [[k11, k12], [k21, k22]]
  text = 5,     // a string, or null where the field is nullable and empty
  indices = 6,  // a list of sample indices
  texts = 7,    // a list of strings
  rows = 8,     // [first, last] source line numbers, or null
  group = 9,    // an object holding the fields whose names start with "NAME."; null when absent
  sets = 10,    // the per-azimuth list (its fields: azimuth_fields())
};
const char* field_kind_name(FieldKind k) noexcept;

// One field's value as read from a report. A field whose value is absent
// (an unknown label, a group that does not apply) has is_null set.
struct FieldValue {
  bool is_null = false;
  double v[4] = {0, 0, 0, 0};  // number, count, flag (0/1), vec2 (2), mat2 (row-major, 4)
  const char* text = "";       // text: borrowed from the report or static storage
  const std::vector<std::uint32_t>* indices = nullptr;
  const std::vector<std::string>* texts = nullptr;
};

struct ReportField {
  // Dotted path below "report" (or below one entry of "azimuths"):
  // "predicted_roll_rms_deg", "quality.grade", "roll_error_budget.K_deg".
  // A group's children follow it directly in the table.
  const char* name;
  FieldKind kind;
  // Documents written before the field existed lack it; readers accept
  // its absence (and null), writers always write it.
  bool optional;
  const char* unit;     // "deg", "input units", "samples", "" (a ratio or a name)
  const char* summary;  // one line for the schema documentation
  // a: the azimuth for per-azimuth fields; nullptr for report fields.
  FieldValue (*get)(const CalibrationReport& r, const AzimuthReport* a);
};

// The report's fields in JSON order; the last is "azimuths" (kind sets).
const ReportField* report_fields(std::size_t* count) noexcept;
// The fields of one entry of "azimuths", in JSON order.
const ReportField* azimuth_fields(std::size_t* count) noexcept;
// nullptr when neither table has this dotted name. *per_azimuth tells which.
const ReportField* find_report_field(const char* name, bool* per_azimuth) noexcept;

// Walks a report in JSON order, for the layers that write it (the C API's
// JSON, the Embind objects): leaves, groups (objects, or null when absent)
// and the per-azimuth list. Names are the last part of the dotted path.
class ReportVisitor {
 public:
  virtual ~ReportVisitor() = default;
  virtual void leaf(const char* name, const ReportField& field, const FieldValue& value) = 0;
  virtual void absent_group(const char* name) = 0;
  virtual void begin_group(const char* name) = 0;  // nullptr: an entry of the per-azimuth list
  virtual void end_group() = 0;
  virtual void begin_sets(const char* name) = 0;
  virtual void end_sets() = 0;
};
void visit_report(const CalibrationReport& r, ReportVisitor& visitor);

}  // namespace magcal
