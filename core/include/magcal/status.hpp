// Status codes and the Result type every core function returns.
// The numeric values are pinned: the C API and the JS package expose them
// unchanged, so never renumber; only append.
#pragma once

#include <string>
#include <utility>

namespace magcal {

enum class Status : int {
  ok = 0,
  invalid_argument = 1,       // an option is out of range or a pointer is null
  too_few_samples = 2,        // fewer than 5 usable samples in a set, or no set
  non_finite = 3,             // NaN or infinity in the input
  degenerate = 4,             // all samples equal, collinear, or too little spread
  not_ellipse = 5,            // the fitted conic is a hyperbola, parabola or imaginary
  insufficient_coverage = 6,  // a set covers too little of a turn
  singular = 7,               // a result matrix is singular or ill-conditioned
  size_mismatch = 8,          // arrays of different lengths, or counts that do not add up
  parse_error = 9,            // input text that could not be read
  line_too_long = 10,         // a line past the parser's length limit
  limit_exceeded = 11,        // a configured memory cap was reached
  schema_error = 12,          // a calibration document with a wrong version or missing fields
  no_convergence = 13,        // an iterative refinement did not converge
  out_of_memory = 14,         // allocation failed
  internal = 15,              // a bug: please report it
};

// Stable upper-case name, e.g. "TOO_FEW_SAMPLES". Never null.
const char* status_name(Status s) noexcept;

struct Error {
  Status status = Status::ok;
  std::string message;
};

// A value or an error. T must be default constructible.
template <class T>
struct Result {
  T value{};
  Error error;

  bool ok() const noexcept { return error.status == Status::ok; }
  static Result failure(Status s, std::string message) {
    Result r;
    r.error = Error{s, std::move(message)};
    return r;
  }
  static Result failure(Error e) {
    Result r;
    r.error = std::move(e);
    return r;
  }
  static Result success(T v) {
    Result r;
    r.value = std::move(v);
    return r;
  }
};

}  // namespace magcal
