#include "magcal/status.hpp"

namespace magcal {

const char* status_name(Status s) noexcept {
  switch (s) {
    case Status::ok: return "OK";
    case Status::invalid_argument: return "INVALID_ARGUMENT";
    case Status::too_few_samples: return "TOO_FEW_SAMPLES";
    case Status::non_finite: return "NON_FINITE";
    case Status::degenerate: return "DEGENERATE";
    case Status::not_ellipse: return "NOT_ELLIPSE";
    case Status::insufficient_coverage: return "INSUFFICIENT_COVERAGE";
    case Status::singular: return "SINGULAR";
    case Status::size_mismatch: return "SIZE_MISMATCH";
    case Status::parse_error: return "PARSE_ERROR";
    case Status::line_too_long: return "LINE_TOO_LONG";
    case Status::limit_exceeded: return "LIMIT_EXCEEDED";
    case Status::schema_error: return "SCHEMA_ERROR";
    case Status::no_convergence: return "NO_CONVERGENCE";
    case Status::out_of_memory: return "OUT_OF_MEMORY";
    case Status::internal: return "INTERNAL";
  }
  return "UNKNOWN";
}

}  // namespace magcal
