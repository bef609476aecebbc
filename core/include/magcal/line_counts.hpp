// What became of every line of a text input.
#pragma once

#include <cstdint>

namespace magcal {

// How lines carry their values (docs/usage.md, "Input formats").
enum class LineFormat : int {
  automatic = 0,  // the first data line decides (raw, keyvalue, else csv)
  csv = 1,        // delimited columns, optional header
  // MotionCal / SensorLab "Raw:" lines: nine integers named ax ay az gx gy gz
  // mx my mz (x, y default to mx, my). Other "Word:numbers" lines the same
  // sketches print ("Uni:", "Cal1:") carry no raw sample: counted as skipped.
  raw = 2,
  // "key: value" or "key=value" pairs; the first data line's keys are the
  // header (the same column-name rules), later lines must repeat them.
  keyvalue = 3,
};

// Every format, in order: what a caller offers (a CLI's choices and its
// messages take the names from here).
inline constexpr LineFormat kLineFormats[] = {LineFormat::automatic, LineFormat::csv, LineFormat::raw,
                                              LineFormat::keyvalue};
const char* line_format_name(LineFormat f) noexcept;  // "auto", "csv", "raw", "keyvalue"
bool parse_line_format(const char* name, LineFormat* out) noexcept;


// The five counts add up to `lines`: every line is a sample, a blank,
// comment or device line, a line outside the selection, a header, or
// rejected with its reason.
struct LineCounts {
  std::uint64_t lines = 0;
  std::uint64_t samples = 0;     // lines that gave a sample
  std::uint64_t skipped = 0;     // blank lines, '#' comments, device lines without a sample ("Uni:")
  std::uint64_t unselected = 0;  // lines outside the row or time selection (--rows, --time)
  std::uint64_t header = 0;    // header lines (0 or 1)
  std::uint64_t rejected = 0;  // rejected lines (reasons kept for the first max_rejects_kept)
  // How the lines were read: the parser's option, or what `automatic`
  // detected; `automatic` here means not known (no data line yet, or counts
  // that did not come from a parser).
  LineFormat format = LineFormat::automatic;
};

}  // namespace magcal
