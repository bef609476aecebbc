// The stream parser through the C API: arbitrary bytes in arbitrary chunks,
// with options taken from the first bytes.
#include <cstdint>
#include <cstring>
#include <vector>

#include "magcal.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 3) return 0;
  magcal_parser_options o = magcal_parser_default_options();
  const char delims[] = {0, ',', '\t', ';', ' '};
  o.delimiter = delims[data[0] % 5];
  o.max_line_length = 16 + data[1] * 8;
  o.max_samples = 1000;
  if (data[2] & 1) o.x_name = "x", o.y_name = "y";
  if (data[2] & 2) o.x_index = data[2] >> 4, o.y_index = (data[2] >> 2) & 3;
  if (data[2] & 4) o.azimuth_name = "azimuth_deg";
  magcal_parser* p = nullptr;
  if (magcal_parser_create(&o, &p) != MAGCAL_OK) return 0;
  const uint8_t seed = data[1];
  data += 3, size -= 3;
  size_t pos = 0, k = seed;
  std::vector<magcal_sample> out(64);
  while (pos < size) {
    k = (k * 1103515245u + 12345u) & 0x7fffffff;
    const size_t n = std::min<size_t>(size - pos, 1 + k % 97);
    magcal_parser_feed(p, reinterpret_cast<const char*>(data + pos), n);
    size_t got = 0;
    magcal_parser_take_samples(p, out.data(), out.size(), &got);
    pos += n;
  }
  magcal_parser_finish(p);
  size_t got = 0;
  while (magcal_parser_take_samples(p, out.data(), out.size(), &got) == MAGCAL_OK && got > 0) {
  }
  magcal_parser_rejected_count(p);
  magcal_parser_free(p);
  return 0;
}
