// The calibration JSON reader: arbitrary bytes; a document it accepts must
// write back and read again to the same K and b.
#include <cstdint>
#include <cstring>
#include <vector>

#include "magcal.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  magcal_calibration* c = nullptr;
  if (magcal_calibration_from_json(reinterpret_cast<const char*>(data), size, &c) != MAGCAL_OK) return 0;
  size_t need = 0;
  magcal_calibration_json(c, nullptr, 0, &need);
  std::vector<char> buf(need);
  magcal_calibration_json(c, buf.data(), buf.size(), &need);
  magcal_calibration* d = nullptr;
  if (magcal_calibration_from_json(buf.data(), need - 1, &d) != MAGCAL_OK) __builtin_trap();
  double K1[4], b1[2], K2[4], b2[2];
  magcal_calibration_get(c, K1, b1, nullptr);
  magcal_calibration_get(d, K2, b2, nullptr);
  if (std::memcmp(K1, K2, sizeof K1) != 0 || std::memcmp(b1, b2, sizeof b1) != 0) __builtin_trap();
  magcal_calibration_free(c);
  magcal_calibration_free(d);
  return 0;
}
