// magcal_verify and the verification's fields by name, over the core's
// verify() and its field table (magcal/verify_fields.hpp).
#include <cstring>
#include <limits>
#include <string>

#include "boundary.hpp"
#include "magcal/verify.hpp"
#include "magcal/verify_fields.hpp"

using namespace magcal_capi;

struct magcal_verification {
  magcal::Verification v;
};

namespace {

// entry: the index within a list for a list's members; MAGCAL_WHOLE for
// any other field, whose value has no entry (as magcal_report_field asks),
// so an index that would be ignored is an error, not a silent answer.
magcal_status find_field(const char* fn, const magcal_verification* v, const char* name, std::size_t entry,
                         const magcal::VerifyField** field) {
  MAGCAL_REQUIRE(fn, v != nullptr, "verification is NULL");
  MAGCAL_REQUIRE(fn, name != nullptr, "name is NULL");
  const magcal::VerifyField* list = nullptr;
  const magcal::VerifyField* f = magcal::find_verify_field(name, &list);
  if (f == nullptr || f->kind == magcal::VerifyFieldKind::group)
    return fail(fn, MAGCAL_INVALID_ARGUMENT, std::string("no verification field named '") + name + "'");
  if (list == nullptr || list == f) {
    if (entry != MAGCAL_WHOLE)
      return fail(fn, MAGCAL_INVALID_ARGUMENT,
                  std::string("verification field '") + name + "' has one value: pass MAGCAL_WHOLE as entry, not " +
                      std::to_string(entry));
  } else {
    const std::size_t n = static_cast<std::size_t>(list->get(v->v, 0).number);
    if (entry == MAGCAL_WHOLE)
      return fail(fn, MAGCAL_INVALID_ARGUMENT,
                  std::string("verification field '") + name + "' is one per entry of '" + list->name +
                      "': pass the entry's index (0 .. " + std::to_string(n) + " - 1), not MAGCAL_WHOLE");
    if (entry >= n)
      return fail(fn, MAGCAL_INVALID_ARGUMENT,
                  "entry " + std::to_string(entry) + " is out of range ('" + list->name + "' has " +
                      std::to_string(n) + " entries)");
  }
  *field = f;
  return MAGCAL_OK;
}

}  // namespace

extern "C" {

magcal_status magcal_verify(const magcal_calibration* c, const double* xy, size_t n, const double* azimuths_deg,
                            const double* reference, const double* times, const char* const* option_names,
                            const double* option_values, size_t n_options, magcal_verification** out) {
  static const char* fn = "magcal_verify";
  return guard(fn, [&]() -> magcal_status {
    MAGCAL_REQUIRE(fn, out != nullptr, "out is NULL");
    *out = nullptr;
    MAGCAL_REQUIRE(fn, c != nullptr, "calibration is NULL");
    MAGCAL_REQUIRE(fn, n == 0 || (xy != nullptr && reference != nullptr), "xy or reference is NULL");
    MAGCAL_REQUIRE(fn, n_options == 0 || (option_names != nullptr && option_values != nullptr),
                   "option_names or option_values is NULL");
    magcal::VerifyOptions o;
    for (std::size_t k = 0; k < n_options; ++k) {
      MAGCAL_REQUIRE(fn, option_names[k] != nullptr, "an option name is NULL");
      if (magcal::Error e = magcal::set_verify_option(&o, option_names[k], option_values[k]);
          e.status != magcal::Status::ok)
        return fail(fn, e);
    }
    magcal::VerifySamples s;
    s.xy = xy;
    s.azimuth_deg = azimuths_deg;
    s.reference = reference;
    s.time = times;
    s.count = n;
    magcal::Result<magcal::Verification> r = magcal::verify(c->cal, s, o);
    if (!r.ok()) return fail(fn, r.error);
    *out = new magcal_verification{std::move(r.value)};
    return MAGCAL_OK;
  });
}

void magcal_verification_free(magcal_verification* v) { delete v; }

magcal_status magcal_calibration_corrected(const magcal_calibration* c, const magcal_verification* v,
                                           magcal_calibration** out) {
  static const char* fn = "magcal_calibration_corrected";
  return guard(fn, [&]() -> magcal_status {
    MAGCAL_REQUIRE(fn, out != nullptr, "out is NULL");
    *out = nullptr;
    MAGCAL_REQUIRE(fn, c != nullptr, "calibration is NULL");
    MAGCAL_REQUIRE(fn, v != nullptr, "verification is NULL");
    if (c->cal.correction.order > 0)
      return fail(fn, {magcal::Status::invalid_argument, "the calibration already has a roll correction"});
    const magcal::Result<magcal::Calibration> r = magcal::corrected_calibration(c->cal, v->v);
    if (!r.ok()) return fail(fn, r.error);
    *out = new magcal_calibration{r.value};
    clear_last_error();
    return MAGCAL_OK;
  });
}

magcal_status magcal_verification_field(const magcal_verification* v, const char* name, size_t entry,
                                        double* value) {
  static const char* fn = "magcal_verification_field";
  return guard(fn, [&]() -> magcal_status {
    MAGCAL_REQUIRE(fn, value != nullptr, "value is NULL");
    const magcal::VerifyField* f = nullptr;
    if (magcal_status s = find_field(fn, v, name, entry, &f); s != MAGCAL_OK) return s;
    if (f->kind == magcal::VerifyFieldKind::text)
      return fail(fn, MAGCAL_INVALID_ARGUMENT,
                  std::string("verification field '") + name + "' is text: read it with magcal_verification_field_text");
    const magcal::VerifyValue x = f->get(v->v, entry == MAGCAL_WHOLE ? 0 : entry);
    *value = x.is_null ? std::numeric_limits<double>::quiet_NaN() : x.number;
    return MAGCAL_OK;
  });
}

magcal_status magcal_verification_field_text(const magcal_verification* v, const char* name, char* buf,
                                             size_t cap, size_t* needed) {
  static const char* fn = "magcal_verification_field_text";
  return guard(fn, [&]() -> magcal_status {
    const magcal::VerifyField* f = nullptr;
    if (magcal_status s = find_field(fn, v, name, MAGCAL_WHOLE, &f); s != MAGCAL_OK) return s;
    if (f->kind != magcal::VerifyFieldKind::text)
      return fail(fn, MAGCAL_INVALID_ARGUMENT,
                  std::string("verification field '") + name + "' is not text: read it with magcal_verification_field");
    const magcal::VerifyValue x = f->get(v->v, 0);
    return write_text(fn, x.is_null ? std::string() : std::string(x.text), buf, cap, needed);
  });
}

magcal_status magcal_verification_samples(const magcal_verification* v, const double** roll_deg,
                                          const double** error_deg, size_t* n) {
  static const char* fn = "magcal_verification_samples";
  return guard(fn, [&]() -> magcal_status {
    MAGCAL_REQUIRE(fn, v != nullptr, "verification is NULL");
    MAGCAL_REQUIRE(fn, n != nullptr, "n is NULL");
    if (roll_deg) *roll_deg = v->v.roll_deg.data();
    if (error_deg) *error_deg = v->v.error_deg.data();
    *n = v->v.roll_deg.size();
    return MAGCAL_OK;
  });
}

magcal_status magcal_verification_report(const magcal_verification* v, int json, const char* input,
                                         const char* reference, char* buf, size_t cap, size_t* needed) {
  static const char* fn = "magcal_verification_report";
  return guard(fn, [&]() -> magcal_status {
    MAGCAL_REQUIRE(fn, v != nullptr, "verification is NULL");
    const std::string in = input ? input : "", ref = reference ? reference : "";
    return write_text(fn, json ? magcal::verification_json(v->v, in, ref) : magcal::verification_text(v->v, in, ref),
                      buf, cap, needed);
  });
}

}  // extern "C"
