// The CLI's input path: CSV text -> parser -> groups by azimuth -> calibrate.
#include <cstdint>
#include <vector>

#include "magcal/calibration.hpp"
#include "magcal/stream_parser.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  magcal::ParserOptions po;
  po.max_samples = 4000;
  magcal::StreamParser p(po);
  std::vector<magcal::ParsedSample> s;
  p.feed(reinterpret_cast<const char*>(data), size, s);
  p.finish(s);
  const auto grouped = magcal::group_by_azimuth(s);
  if (!grouped.ok()) return 0;
  const magcal::SampleSets& g = grouped.value;
  std::vector<magcal::AzimuthInput> in;
  for (size_t i = 0; i < g.xy.size(); ++i)
    in.push_back({g.azimuth_deg[i], magcal::PointSpan{g.xy[i].data(), g.xy[i].size() / 2}});
  magcal::CalibrationOptions o;
  o.max_iterations = 20;
  (void)magcal::calibrate(in, o);
  return 0;
}
