// The columns of a batch summary: one row per unit (one capture, one
// calibration) of a production run, as `magcal batch` writes them to its CSV
// and JSON Lines summaries and to its database's calibrations table, and as
// the JS package writes them (batchSummaryCsv, through the description the
// wasm build writes). A column added here reaches them all.
//
// Thread safety: immutable static data.
#pragma once

#include <cstddef>

#include "magcal/report_fields.hpp"

namespace magcal {

struct SummaryColumn {
  const char* name;  // CSV header, JSONL key and database column
  // number: a double in its shortest round-trip form, empty (CSV) or null
  // (JSONL) when the unit was not calibrated or the value is not finite;
  // count: a whole number >= 0; text: as is, quoted in CSV where needed.
  FieldKind kind;
  // The field of the calibration document (docs/calibration-json.md) the
  // value comes from, as a dotted path ("K", "report.quality.grade"), with
  // the element of a vec2 or mat2 (row-major); "" for a column of the run
  // (unit, file, status, ...).
  const char* document_field;
  int element;
};
// What each column means, and its unit, is in docs/usage.md ("Summary
// columns"); the table carries no text beyond the names, since the page's
// on-demand module (js/test/size.test.mjs) carries it.

// The columns in order; *n receives their count.
const SummaryColumn* summary_columns(std::size_t* n) noexcept;

// The status of a unit in a summary row, by the batch's rule: calibrated
// (ok), reused from the previous run (skipped), calibrated but graded worse
// than asked (low_grade), or not calibrated (failed).
const char* const* summary_statuses(std::size_t* n) noexcept;

}  // namespace magcal
