// Samples into one set per azimuth, as they arrive, with the cap on sets.
#include <cmath>
#include <cstdio>

#include "magcal/stream_parser.hpp"

namespace magcal {

SetGrouper::SetGrouper(std::size_t max_sets, bool keep_lines)
    : max_sets_(max_sets), keep_lines_(keep_lines), last_az_(NAN) {}

Error SetGrouper::add(const ParsedSample* samples, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    const ParsedSample& s = samples[i];
    const double az = std::isnan(s.azimuth_deg) ? 0.0 : s.azimuth_deg;
    if (!(az == last_az_)) {
      auto it = index_.find(az);
      if (it == index_.end()) {
        if (sets_.azimuth_deg.size() >= max_sets_) {
          char b[200];
          std::snprintf(b, sizeof b,
                        "line %llu: more than %zu distinct azimuths (the cap on sets); is the azimuth column "
                        "really an azimuth?",
                        static_cast<unsigned long long>(s.line), max_sets_);
          return {Status::limit_exceeded, b};
        }
        it = index_.emplace(az, sets_.azimuth_deg.size()).first;
        sets_.azimuth_deg.push_back(az);
        sets_.xy.emplace_back();
        if (keep_lines_) sets_.line.emplace_back();
      }
      last_ = it->second;
      last_az_ = az;
    }
    sets_.xy[last_].push_back(s.x);
    sets_.xy[last_].push_back(s.y);
    if (keep_lines_) sets_.line[last_].push_back(s.line);
  }
  return {};
}

Result<SampleSets> group_by_azimuth(const std::vector<ParsedSample>& samples, std::size_t max_sets) {
  SetGrouper g(max_sets);
  Error e = g.add(samples.data(), samples.size());
  if (e.status != Status::ok) return Result<SampleSets>::failure(std::move(e));
  return Result<SampleSets>::success(g.take());
}

}  // namespace magcal
