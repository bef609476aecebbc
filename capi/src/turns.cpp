// magcal_split_turns: the CLI's `--sets turns` (magcal::split_turns) for
// hosts holding samples in arrays; the answer is a turn index per sample,
// so the host keeps its own arrays and nothing is copied back.
#include <limits>
#include <string>
#include <vector>

#include "boundary.hpp"
#include "magcal/stream_parser.hpp"

using namespace magcal_capi;

extern "C" {

magcal_status magcal_split_turns(const double* xy, size_t n, const uint64_t* lines, int32_t* turn_of_sample,
                                 size_t* n_turns) {
  static const char* fn = "magcal_split_turns";
  return guard(fn, [&]() -> magcal_status {
    MAGCAL_REQUIRE(fn, n_turns != nullptr, "n_turns is NULL");
    *n_turns = 0;
    MAGCAL_REQUIRE(fn, xy != nullptr || n == 0, "xy is NULL but n is not 0");
    MAGCAL_REQUIRE(fn, turn_of_sample != nullptr || n == 0, "turn_of_sample is NULL but n is not 0");
    MAGCAL_REQUIRE(fn, n <= magcal::limits::default_max_samples,
                   std::to_string(n) + " samples exceed the limit of " +
                       std::to_string(magcal::limits::default_max_samples));
    std::vector<magcal::ParsedSample> samples(n);
    for (size_t i = 0; i < n; ++i) {
      samples[i].x = xy[2 * i];
      samples[i].y = xy[2 * i + 1];
      samples[i].azimuth_deg = std::numeric_limits<double>::quiet_NaN();
      samples[i].line = lines ? lines[i] : i + 1;
      turn_of_sample[i] = -1;
    }
    magcal::Result<magcal::SampleSets> r = magcal::split_turns(samples);
    if (!r.ok()) return fail(fn, r.error);
    // The turns hold samples in input order: walk both to map lines back to
    // indices (lines need not be unique or start at 1).
    size_t at = 0;
    for (size_t k = 0; k < r.value.line.size(); ++k) {
      for (const std::uint64_t line : r.value.line[k]) {
        while (at < n && samples[at].line != line) ++at;
        if (at == n) return fail(fn, MAGCAL_INTERNAL, "internal error: a turn's sample is not in the input");
        turn_of_sample[at++] = static_cast<int32_t>(k);
      }
    }
    *n_turns = r.value.line.size();
    return MAGCAL_OK;
  });
}

}  // extern "C"
