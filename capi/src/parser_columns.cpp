// magcal_parser_take_columns: the parser's queued samples into caller-owned
// columns (structure of arrays). Array hosts such as NumPy keep one array per
// field; taking the 40-byte magcal_sample records and splitting them on the
// host side costs a second pass over fresh memory per sample, which on 1 M
// samples was most of the Python package's parse time.
#include "boundary.hpp"

using namespace magcal_capi;

extern "C" {

magcal_status magcal_parser_take_columns(magcal_parser* p, double* x, double* y, size_t xy_stride,
                                         double* azimuth_deg, double* t, uint64_t* line, int32_t* label,
                                         size_t cap, size_t* n_out) {
  static const char* fn = "magcal_parser_take_columns";
  return guard(fn, [&]() -> magcal_status {
    MAGCAL_REQUIRE(fn, p != nullptr, "parser is NULL");
    MAGCAL_REQUIRE(fn, n_out != nullptr, "n_out is NULL");
    *n_out = 0;
    MAGCAL_REQUIRE(fn, x != nullptr && y != nullptr, x == nullptr ? "x is NULL" : "y is NULL");
    MAGCAL_REQUIRE(fn, xy_stride != 0, "xy_stride is 0");
    MAGCAL_REQUIRE(fn, cap != 0, "cap is 0");
    const std::size_t avail = p->queue.size() - p->head;
    const std::size_t n = avail < cap ? avail : cap;
    const magcal::ParsedSample* s = p->queue.data() + p->head;
    // One loop per destination: each is a sequential write stream the
    // compiler can keep in registers, instead of six interleaved ones.
    for (std::size_t i = 0; i < n; ++i) {
      x[i * xy_stride] = s[i].x;
      y[i * xy_stride] = s[i].y;
    }
    if (azimuth_deg)
      for (std::size_t i = 0; i < n; ++i) azimuth_deg[i] = s[i].azimuth_deg;
    if (t)
      for (std::size_t i = 0; i < n; ++i) t[i] = s[i].t;
    if (line)
      for (std::size_t i = 0; i < n; ++i) line[i] = s[i].line;
    if (label)
      for (std::size_t i = 0; i < n; ++i) label[i] = s[i].label;
    p->head += n;
    // Fully drained: reuse the queue's storage for the next feed (a partial
    // take is compacted by the next magcal_parser_feed).
    if (p->head == p->queue.size()) {
      p->queue.clear();
      p->head = 0;
    }
    *n_out = n;
    return MAGCAL_OK;
  });
}

}  // extern "C"
