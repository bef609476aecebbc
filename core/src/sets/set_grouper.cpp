// Samples into one set per azimuth (or azimuth label), as they arrive, with
// the cap on sets.
#include <cmath>
#include <cstdio>

#include "magcal/stream_parser.hpp"

namespace magcal {

SetGrouper::SetGrouper(std::size_t max_sets, bool keep_lines)
    : max_sets_(max_sets), keep_lines_(keep_lines), last_az_(NAN) {}

Error SetGrouper::add(const ParsedSample* samples, std::size_t n, const std::vector<std::string>* labels) {
  for (std::size_t i = 0; i < n; ++i) {
    const ParsedSample& s = samples[i];
    const bool labelled = s.label >= 0;
    const double az = labelled || std::isnan(s.azimuth_deg) ? 0.0 : s.azimuth_deg;
    if (labelled ? s.label != last_label_ : (last_label_ != -1 || !(az == last_az_))) {
      std::size_t found = sets_.azimuth_deg.size();
      if (labelled) {
        auto it = label_sets_.find(s.label);
        if (it != label_sets_.end()) found = it->second;
      } else {
        auto it = index_.find(az);
        if (it != index_.end()) found = it->second;
      }
      if (found == sets_.azimuth_deg.size()) {
        if (sets_.azimuth_deg.size() >= max_sets_) {
          char b[200];
          std::snprintf(b, sizeof b,
                        "line %llu: more than %zu distinct azimuths (the cap on sets); is the azimuth column "
                        "really an azimuth?",
                        static_cast<unsigned long long>(s.line), max_sets_);
          return {Status::limit_exceeded, b};
        }
        if (labelled) {
          label_sets_.emplace(s.label, found);
          const bool known = labels && static_cast<std::size_t>(s.label) < labels->size();
          sets_.label.push_back(known ? (*labels)[static_cast<std::size_t>(s.label)]
                                      : "label " + std::to_string(s.label));
          sets_.azimuth_deg.push_back(NAN);
          label_of_set_.push_back(s.label);
        } else {
          index_.emplace(az, found);
          sets_.label.emplace_back();
          sets_.azimuth_deg.push_back(az);
          label_of_set_.push_back(-1);
        }
        sets_.xy.emplace_back();
        sets_.first_line.push_back(s.line);
        sets_.last_line.push_back(s.line);
        if (keep_lines_) sets_.line.emplace_back();
      }
      last_ = found;
      last_az_ = az;
      last_label_ = labelled ? s.label : -1;
    }
    sets_.xy[last_].push_back(s.x);
    sets_.xy[last_].push_back(s.y);
    sets_.last_line[last_] = s.line;
    if (keep_lines_) sets_.line[last_].push_back(s.line);
  }
  return {};
}

void SetGrouper::name_labels(const std::vector<std::string>& labels) {
  for (std::size_t k = 0; k < label_of_set_.size(); ++k)
    if (label_of_set_[k] >= 0 && static_cast<std::size_t>(label_of_set_[k]) < labels.size())
      sets_.label[k] = labels[static_cast<std::size_t>(label_of_set_[k])];
}

Result<SampleSets> group_by_azimuth(const std::vector<ParsedSample>& samples, std::size_t max_sets,
                                    const std::vector<std::string>* labels) {
  SetGrouper g(max_sets);
  Error e = g.add(samples.data(), samples.size(), labels);
  if (e.status != Status::ok) return Result<SampleSets>::failure(std::move(e));
  return Result<SampleSets>::success(g.take());
}

}  // namespace magcal
