// What became of every line of a text input.
#pragma once

#include <cstdint>

namespace magcal {

// The four counts add up to `lines`: every line is a sample, a blank or
// comment line, a header, or rejected with its reason.
struct LineCounts {
  std::uint64_t lines = 0;
  std::uint64_t samples = 0;   // lines that gave a sample
  std::uint64_t skipped = 0;   // blank lines and '#' comments
  std::uint64_t header = 0;    // header lines (0 or 1)
  std::uint64_t rejected = 0;  // rejected lines (reasons kept for the first max_rejects_kept)
};

}  // namespace magcal
