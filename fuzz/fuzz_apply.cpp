// Applying a calibration that comes from outside: a calibration JSON
// document assembled from fuzzed numbers and tokens (or raw bytes), or a
// fuzzed K and b through magcal_calibration_create (with a fuzzed azimuth
// offset through magcal_calibration_set_azimuth_offset), then magcal_apply
// on fuzzed samples with a fuzzed heading. Everything comes from the fuzz
// input (fuzz_input.hpp).
//
// Invariants (abort() on violation):
// - every refusal is a status with a message, never INTERNAL;
// - the C reader (magcal_calibration_from_json) and the C++ reader the CLI
//   uses (magcal_capi::calibration_from_json) agree on status and values;
// - what the JSON reader accepts, magcal_calibration_create accepts too
//   (a singular or non-finite K is refused by both, as docs promise), and
//   what create accepts writes as JSON that reads back bit-identically;
// - magcal_apply either refuses the heading (never a NaN one: that means
//   "unknown"), writing nothing, or gives, for a finite sample, finite x, y
//   and a roll in [-180, 180] that matches atan2 of x, y, whenever K, b,
//   the offset and the samples are within 1e100 in magnitude (beyond that
//   the product may overflow a double, which the API does not promise to
//   avoid); a roll is NaN or in [-180, 180] always;
// - applying in place (outputs aliasing the input) gives the same bits.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "fuzz_input.hpp"
#include "magcal.h"
#include "report_json.hpp"

namespace {

using fuzz::fin;

constexpr double kSafe = 1e100;

bool within(double v) { return std::isfinite(v) && std::fabs(v) <= kSafe; }

bool same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// A number as JSON text: usually the double itself, sometimes a token a
// hand-edited or corrupted document might hold there.
std::string number_token(fuzz::Input& in, double* value) {
  const std::uint8_t sel = in.byte();
  char buf[64];
  if (sel < 200) {
    const double v = sel < 100 ? in.uniform(-3, 3) : in.any_double();
    *value = v;
    if (!std::isfinite(v)) return std::isnan(v) ? "NaN" : (v > 0 ? "1e999" : "-1e999");
    std::snprintf(buf, sizeof buf, sel & 1 ? "%.17g" : "%.6g", v);
    return buf;
  }
  static const char* kTokens[] = {"1e999",  "-1e999", "1e-400", "-0",     "0",     "1E+308",  "null",      "true",
                                  "\"1\"",  "[]",     "{}",     "1.",     ".5",    "0x10",    "Infinity",  "-",
                                  "1e308",  "-1e308", "4.9e-324", "1e154", "00",   "+1",      "1.0e",      "9007199254740993",
                                  "2.2250738585072014e-308", "123456789012345678901234567890", "1e-320", "[1]", "\"NaN\"",
                                  "1,2", "", "0.0"};
  *value = 0;
  return kTokens[sel % (sizeof kTokens / sizeof kTokens[0])];
}

std::string document(fuzz::Input& in) {
  std::string j = "{";
  const std::uint8_t shape = in.byte();
  // schema and version, usually right.
  if (!(shape & 1)) j += "\"schema\":\"magcal.calibration\",";
  else if (in.boolean()) j += "\"schema\":\"" + in.string(12) + "\",";
  if (!(shape & 2)) j += "\"version\":1,";
  else {
    double d;
    j += "\"version\":" + number_token(in, &d) + ",";
  }
  double d;
  j += "\"K\":[[" + number_token(in, &d) + "," + number_token(in, &d) + "],[" + number_token(in, &d) + "," +
       number_token(in, &d) + "]]";
  if (!(shape & 4)) j += ",\"b\":[" + number_token(in, &d) + "," + number_token(in, &d) + "]";
  switch ((shape >> 3) & 3) {
    case 0: break;
    case 1: j += ",\"azimuth_offset\":null"; break;
    default:
      j += ",\"azimuth_offset\":{\"m\":[" + number_token(in, &d) + "," + number_token(in, &d) + "],\"n\":[" +
           number_token(in, &d) + "," + number_token(in, &d) + "]}";
  }
  if (shape & 0x20) j += ",\"report\":{\"x\":[1,2,{\"y\":null}]}";
  if (shape & 0x40) j += ",\"K\":[[1,0],[0,1]]";  // a duplicate key
  j += "}";
  if (shape & 0x80) j += in.string(8);  // trailing bytes
  return j;
}

void check_status(magcal_status s) {
  if (s == MAGCAL_OK) return;
  FUZZ_CHECK(s != MAGCAL_INTERNAL);
  FUZZ_CHECK(magcal_last_error()[0] != '\0');
}

// Applies `c` to the samples and checks the outputs.
void apply_and_check(const magcal_calibration* c, const std::vector<double>& xy, double heading) {
  const std::size_t n = xy.size() / 2;
  if (n == 0) {
    double o[2], r;
    FUZZ_CHECK(magcal_apply(c, xy.data(), 0, o, &r, heading) == MAGCAL_INVALID_ARGUMENT);
    return;
  }
  double K[4], b[2];
  magcal_azimuth_offset ao;
  FUZZ_CHECK(magcal_calibration_get(c, K, b, &ao) == MAGCAL_OK);
  bool safe = std::isnan(heading) || std::isfinite(heading);
  for (double v : K) safe = safe && within(v);
  for (double v : b) safe = safe && within(v);
  if (ao.valid)
    for (double v : {ao.m[0], ao.m[1], ao.n[0], ao.n[1]}) safe = safe && within(v);

  std::vector<double> out(2 * n), roll(n);
  const magcal_status s = magcal_apply(c, xy.data(), n, out.data(), roll.data(), heading);
  check_status(s);
  if (s != MAGCAL_OK) {  // a refusal (of the heading): the same for every call
    FUZZ_CHECK(!std::isnan(heading));  // NaN is "heading unknown", always accepted
    std::vector<double> inplace = xy;
    FUZZ_CHECK(magcal_apply(c, inplace.data(), n, inplace.data(), nullptr, heading) == s);
    FUZZ_CHECK(std::memcmp(inplace.data(), xy.data(), xy.size() * sizeof(double)) == 0);  // nothing written
    return;
  }
  for (std::size_t i = 0; i < n; ++i) {
    FUZZ_CHECK(std::isnan(roll[i]) || (roll[i] >= -180 && roll[i] <= 180));
    const bool sample_safe = within(xy[2 * i]) && within(xy[2 * i + 1]);
    if (safe && sample_safe) {
      FUZZ_CHECK(fin(out[2 * i]) && fin(out[2 * i + 1]));
      FUZZ_CHECK(fin(roll[i]));
      const double a = std::atan2(out[2 * i + 1], out[2 * i]) * 180.0 / M_PI;
      FUZZ_CHECK(std::fabs(magcal_angle_diff_deg(a, roll[i])) <= 1e-6);
    }
  }
  // In place: out_xy aliasing xy, and roll alone.
  std::vector<double> inplace = xy, roll_only(n);
  FUZZ_CHECK(magcal_apply(c, inplace.data(), n, inplace.data(), nullptr, heading) == MAGCAL_OK);
  FUZZ_CHECK(magcal_apply(c, xy.data(), n, nullptr, roll_only.data(), heading) == MAGCAL_OK);
  for (std::size_t i = 0; i < 2 * n; ++i) FUZZ_CHECK(same(inplace[i], out[i]));
  for (std::size_t i = 0; i < n; ++i) FUZZ_CHECK(same(roll_only[i], roll[i]));
  FUZZ_CHECK(magcal_apply(c, xy.data(), n, nullptr, nullptr, heading) == MAGCAL_INVALID_ARGUMENT);
}

// What create accepts must write and read back bit-identically.
void check_roundtrip(const magcal_calibration* c) {
  std::size_t need = 0;
  FUZZ_CHECK(magcal_calibration_json(c, nullptr, 0, &need) == MAGCAL_OK && need > 1);
  std::vector<char> buf(need);
  FUZZ_CHECK(magcal_calibration_json(c, buf.data(), buf.size(), &need) == MAGCAL_OK);
  magcal_calibration* d = nullptr;
  const magcal_status s = magcal_calibration_from_json(buf.data(), need - 1, &d);
  if (s != MAGCAL_OK) {
    std::fprintf(stderr, "written document refused: %s\n%s", magcal_last_error(), buf.data());
    fuzz::fail("magcal_calibration_json output is refused by magcal_calibration_from_json");
  }
  double K1[4], b1[2], K2[4], b2[2];
  magcal_azimuth_offset o1, o2;
  magcal_calibration_get(c, K1, b1, &o1);
  magcal_calibration_get(d, K2, b2, &o2);
  FUZZ_CHECK(std::memcmp(K1, K2, sizeof K1) == 0 && std::memcmp(b1, b2, sizeof b1) == 0);
  FUZZ_CHECK(o1.valid == o2.valid);
  if (o1.valid)
    FUZZ_CHECK(std::memcmp(o1.m, o2.m, sizeof o1.m) == 0 && std::memcmp(o1.n, o2.n, sizeof o1.n) == 0);
  magcal_calibration_free(d);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  fuzz::Input in(data, size);
  const std::uint8_t source = in.byte();
  magcal_calibration* c = nullptr;

  if (source % 3 == 2) {
    // K and b as values.
    double K[4], b[2];
    const bool sane = in.boolean();
    for (double& v : K) v = sane ? in.uniform(-3, 3) : in.any_double();
    for (double& v : b) v = sane ? in.uniform(-1e4, 1e4) : in.any_double();
    const magcal_status s = magcal_calibration_create(K, b, &c);
    check_status(s);
    if (s != MAGCAL_OK) {
      FUZZ_CHECK(c == nullptr);
      return 0;
    }
    check_roundtrip(c);
    if (in.boolean()) {
      magcal_azimuth_offset ao{};
      ao.valid = in.byte() % 4 != 0;
      for (double* v : {&ao.m[0], &ao.m[1], &ao.n[0], &ao.n[1]}) *v = sane ? in.uniform(-100, 100) : in.any_double();
      const magcal_status so = magcal_calibration_set_azimuth_offset(c, &ao);
      check_status(so);
      magcal_azimuth_offset back;
      FUZZ_CHECK(magcal_calibration_get(c, nullptr, nullptr, &back) == MAGCAL_OK);
      if (so == MAGCAL_OK) FUZZ_CHECK(back.valid == (ao.valid ? 1 : 0));
      check_roundtrip(c);
    }
  } else {
    // A document: assembled from tokens, or the remaining bytes as they are.
    const std::string text = source % 3 == 0 ? document(in) : in.string(512);
    const magcal_status s = magcal_calibration_from_json(text.data(), text.size(), &c);
    check_status(s);
    const magcal::Result<magcal::Calibration> cpp = magcal_capi::calibration_from_json(text.data(), text.size());
    if (!text.empty()) FUZZ_CHECK(static_cast<int>(cpp.error.status) == static_cast<int>(s));
    if (s != MAGCAL_OK) {
      FUZZ_CHECK(c == nullptr);
      return 0;
    }
    double K[4], b[2];
    FUZZ_CHECK(magcal_calibration_get(c, K, b, nullptr) == MAGCAL_OK);
    const double Kc[4] = {cpp.value.K(0, 0), cpp.value.K(0, 1), cpp.value.K(1, 0), cpp.value.K(1, 1)};
    FUZZ_CHECK(std::memcmp(K, Kc, sizeof K) == 0);
    FUZZ_CHECK(same(b[0], cpp.value.b(0)) && same(b[1], cpp.value.b(1)));
    // The reader may accept only what create accepts.
    magcal_calibration* via_create = nullptr;
    const magcal_status sc = magcal_calibration_create(K, b, &via_create);
    if (sc != MAGCAL_OK) {
      std::fprintf(stderr, "create refuses what the JSON reader accepted: %s\n", magcal_last_error());
      fuzz::fail("magcal_calibration_from_json accepts a K, b that magcal_calibration_create refuses");
    }
    magcal_calibration_free(via_create);
    check_roundtrip(c);
  }

  // The samples and the heading.
  const std::uint8_t smode = in.byte();
  const std::size_t n = in.size_in_range(0, 300);
  std::vector<double> xy(2 * n);
  for (double& v : xy) v = smode < 128 ? in.uniform(-40000, 40000) : in.any_double();
  const std::uint8_t hsel = in.byte();
  const double heading = hsel < 64 ? NAN : hsel < 160 ? in.uniform(-720, 720) : in.any_double();
  apply_and_check(c, xy, heading);
  magcal_calibration_free(c);
  return 0;
}
