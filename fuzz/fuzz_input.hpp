// A tiny, portable reader of fuzz input bytes, used by every fuzz target
// instead of clang's <fuzzer/FuzzedDataProvider.h>: that header exists only
// with clang, and the regression runner (fuzz/regress_main.cpp) builds the
// same targets with g++. The bytes must mean the same thing in both builds,
// or a reproducer found by libFuzzer would not reproduce under ctest, so
// every target reads its input through this one class and nothing else.
//
// Everything is read from the front, little-endian, and is well defined
// when the input runs out (missing bytes read as 0), so any byte string is
// a valid input and a truncated reproducer still means something.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

namespace fuzz {

class Input {
 public:
  Input(const std::uint8_t* data, std::size_t size) : p_(data), n_(size) {}

  std::size_t remaining() const { return n_; }
  bool empty() const { return n_ == 0; }

  std::uint8_t byte() {
    if (n_ == 0) return 0;
    const std::uint8_t b = *p_;
    ++p_, --n_;
    return b;
  }
  std::uint16_t u16() { return static_cast<std::uint16_t>(byte() | (unsigned(byte()) << 8)); }
  std::uint32_t u32() { return u16() | (std::uint32_t(u16()) << 16); }
  std::uint64_t u64() { return u32() | (std::uint64_t(u32()) << 32); }

  bool boolean() { return byte() & 1; }

  // An integer in [lo, hi], reading only as many bytes as the range needs.
  std::int64_t in_range(std::int64_t lo, std::int64_t hi) {
    if (hi <= lo) return lo;
    const std::uint64_t span = static_cast<std::uint64_t>(hi) - static_cast<std::uint64_t>(lo);
    std::uint64_t v = 0;
    for (std::uint64_t s = span; s != 0; s >>= 8) v = (v << 8) | byte();
    if (span != std::numeric_limits<std::uint64_t>::max()) v %= span + 1;
    return static_cast<std::int64_t>(static_cast<std::uint64_t>(lo) + v);
  }
  std::size_t size_in_range(std::size_t lo, std::size_t hi) {
    return static_cast<std::size_t>(in_range(static_cast<std::int64_t>(lo), static_cast<std::int64_t>(hi)));
  }

  // A fraction in [0, 1] from two bytes.
  double unit() { return u16() / 65535.0; }
  // A double in [lo, hi] (lo, hi finite, hi - lo finite) from two bytes.
  double uniform(double lo, double hi) { return lo + (hi - lo) * unit(); }

  // The raw bit pattern of 8 bytes: any double, NaN payloads included.
  double bits() {
    const std::uint64_t u = u64();
    double d;
    std::memcpy(&d, &u, sizeof d);
    return d;
  }

  // Any double, biased towards the values that break numerical code: one
  // selector byte, then what it selects.
  double any_double() {
    static const double kSpecial[] = {0.0,
                                      -0.0,
                                      1.0,
                                      -1.0,
                                      std::numeric_limits<double>::quiet_NaN(),
                                      -std::numeric_limits<double>::quiet_NaN(),
                                      std::numeric_limits<double>::infinity(),
                                      -std::numeric_limits<double>::infinity(),
                                      std::numeric_limits<double>::max(),
                                      -std::numeric_limits<double>::max(),
                                      std::numeric_limits<double>::min(),
                                      std::numeric_limits<double>::denorm_min(),
                                      -std::numeric_limits<double>::denorm_min(),
                                      std::numeric_limits<double>::epsilon(),
                                      1e308,
                                      -1e308,
                                      1e300,
                                      1e154,  // its square overflows
                                      1e-154, // its square underflows
                                      1e-300,
                                      360.0,
                                      180.0,
                                      90.0,
                                      1e16,   // integers stop being exact near 2^53
                                      9007199254740993.0,
                                      4294967296.0,
                                      65535.0,
                                      -32768.0,
                                      32767.0,
                                      1e-9,
                                      0.5,
                                      2.5e-324};
    const std::uint8_t sel = byte();
    switch (sel >> 6) {
      case 0: return kSpecial[sel % (sizeof kSpecial / sizeof kSpecial[0])];
      case 1: return bits();
      case 2: {  // a signed integer of 16 bits
        return static_cast<double>(static_cast<std::int16_t>(u16()));
      }
      default: {  // mantissa in [-1, 1] times 10^e, e in [-330, 330]
        const double m = static_cast<std::int16_t>(u16()) / 32768.0;
        const int e = static_cast<int>(in_range(-330, 330));
        return m * std::pow(10.0, e);
      }
    }
  }

  // Usually `usual` (a sensible draw in [lo, hi]), with probability about
  // 1/8 any double at all: options must be checked, not trusted.
  double option_double(double lo, double hi) {
    if ((byte() & 7) == 0) return any_double();
    return uniform(lo, hi);
  }

  // An enum value: usually in [0, n), sometimes out of range on purpose.
  int enum_value(int n) {
    const std::uint8_t b = byte();
    if (b < 240) return b % n;
    static const int kBad[] = {-1, 3, 4, 5, 7, 100, std::numeric_limits<int>::min(),
                               std::numeric_limits<int>::max(), 255, -2, 6, 16, 1 << 30, -100, 2, 0};
    (void)n;
    return kBad[b - 240];
  }

  std::string string(std::size_t max) {
    const std::size_t n = size_in_range(0, max);
    std::string s;
    for (std::size_t i = 0; i < n && n_ > 0; ++i) s.push_back(static_cast<char>(byte()));
    return s;
  }
  std::string rest() {
    std::string s(reinterpret_cast<const char*>(p_), n_);
    p_ += n_, n_ = 0;
    return s;
  }

 private:
  const std::uint8_t* p_;
  std::size_t n_;
};

// Aborts with a message: the fuzzer reports it as a crash with this stack,
// and the regression runner as a failed test.
[[noreturn]] inline void fail(const char* what) {
  std::fprintf(stderr, "fuzz invariant violated: %s\n", what);
  std::abort();
}
#define FUZZ_CHECK(cond)                                                   \
  do {                                                                     \
    if (!(cond)) ::fuzz::fail(#cond " (" __FILE__ ":" FUZZ_STR(__LINE__) ")"); \
  } while (0)
#define FUZZ_STR2(x) #x
#define FUZZ_STR(x) FUZZ_STR2(x)

inline bool fin(double v) { return std::isfinite(v); }
template <class M>
bool all_finite(const M& m) {
  for (int i = 0; i < m.size(); ++i)
    if (!std::isfinite(m.data()[i])) return false;
  return true;
}
// A standard error: finite and >= 0, or NaN for "unknown".
inline bool stderr_ok(double v) { return std::isnan(v) || (std::isfinite(v) && v >= 0); }

}  // namespace fuzz
