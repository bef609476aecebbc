#include "magcal/batch_summary.hpp"

#include <iterator>

namespace magcal {
namespace {

constexpr SummaryColumn kColumns[] = {
    {"unit", FieldKind::text, "", 0},
    {"file", FieldKind::text, "", 0},
    {"input_sha256", FieldKind::text, "", 0},
    {"samples_used", FieldKind::count, "", 0},
    {"samples_rejected", FieldKind::count, "", 0},
    {"grade", FieldKind::text, "report.quality.grade", 0},
    {"predicted_roll_rms_deg", FieldKind::number, "report.predicted_roll_rms_deg", 0},
    {"k11", FieldKind::number, "K", 0},
    {"k12", FieldKind::number, "K", 1},
    {"k21", FieldKind::number, "K", 2},
    {"k22", FieldKind::number, "K", 3},
    {"b_x", FieldKind::number, "b", 0},
    {"b_y", FieldKind::number, "b", 1},
    {"status", FieldKind::text, "", 0},
    {"message", FieldKind::text, "", 0},
    {"library_version", FieldKind::text, "", 0},
    {"options", FieldKind::text, "", 0},
    {"created_utc", FieldKind::text, "", 0},
};

constexpr const char* kStatuses[] = {"ok", "skipped", "low_grade", "failed"};

}  // namespace

const SummaryColumn* summary_columns(std::size_t* n) noexcept {
  *n = std::size(kColumns);
  return kColumns;
}

const char* const* summary_statuses(std::size_t* n) noexcept {
  *n = std::size(kStatuses);
  return kStatuses;
}

}  // namespace magcal
