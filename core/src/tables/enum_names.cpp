// The names of every option enum (and of the tracker's state), one table each, in value order: the
// option table, the JSON, the CLIs and the JS package all read these.
#include "magcal/calibration.hpp"
#include "magcal/compensation.hpp"
#include "magcal/ellipse_fit.hpp"
#include "magcal/tracker.hpp"
#include "util/name_table.hpp"

namespace magcal {
namespace {

using detail::enum_name;
using detail::parse_enum;

const char* const kMethods[] = {"mse", "traditional", "joint"};
const char* const kFits[] = {"lsq", "direct", "taubin", "geometric", "lsq_origin"};
const char* const kKForms[] = {"symmetric", "document", "document_raw"};
const char* const kRadii[] = {"mean", "unit", "reference"};
const char* const kBiases[] = {"mean", "harmonic", "automatic"};
const char* const kTrackerMethods[] = {"kalman", "window"};
const char* const kTrackerStates[] = {"not_observable", "recentring", "residuals_large", "residuals_correlated"};

static_assert(sizeof kMethods / sizeof *kMethods == method_count);
static_assert(sizeof kFits / sizeof *kFits == fit_method_count);
static_assert(sizeof kKForms / sizeof *kKForms == k_form_count);
static_assert(sizeof kRadii / sizeof *kRadii == radius_mode_count);
static_assert(sizeof kBiases / sizeof *kBiases == bias_model_count);
static_assert(sizeof kTrackerMethods / sizeof *kTrackerMethods == tracker_method_count);
static_assert(sizeof kTrackerStates / sizeof *kTrackerStates == tracker_state_count);

}  // namespace

const char* method_name(Method m) noexcept { return enum_name(kMethods, m); }
bool parse_method(const char* name, Method* out) noexcept { return parse_enum(kMethods, name, out); }
const char* fit_method_name(FitMethod m) noexcept { return enum_name(kFits, m); }
bool parse_fit_method(const char* name, FitMethod* out) noexcept { return parse_enum(kFits, name, out); }
const char* k_form_name(KForm f) noexcept { return enum_name(kKForms, f); }
bool parse_k_form(const char* name, KForm* out) noexcept { return parse_enum(kKForms, name, out); }
const char* radius_mode_name(RadiusMode r) noexcept { return enum_name(kRadii, r); }
bool parse_radius_mode(const char* name, RadiusMode* out) noexcept { return parse_enum(kRadii, name, out); }
const char* bias_model_name(BiasModel b) noexcept { return enum_name(kBiases, b); }
bool parse_bias_model(const char* name, BiasModel* out) noexcept { return parse_enum(kBiases, name, out); }
const char* tracker_method_name(TrackerMethod m) noexcept { return enum_name(kTrackerMethods, m); }
bool parse_tracker_method(const char* name, TrackerMethod* out) noexcept {
  return parse_enum(kTrackerMethods, name, out);
}
const char* tracker_state_name(TrackerState s) noexcept { return enum_name(kTrackerStates, s); }

}  // namespace magcal
