// magcal_fit_ellipse: one set, one ellipse.
#include <cstring>
#include <limits>

#include "boundary.hpp"
#include "magcal/ellipse_fit.hpp"

using namespace magcal_capi;

extern "C" magcal_status magcal_fit_ellipse(const double* xy, size_t n, int fit_method, magcal_ellipse* out) {
  static const char* fn = "magcal_fit_ellipse";
  return guard(fn, [&]() -> magcal_status {
    MAGCAL_REQUIRE(fn, out != nullptr, "out is NULL");
    MAGCAL_REQUIRE(fn, fit_method >= MAGCAL_FIT_LSQ && fit_method <= MAGCAL_FIT_LSQ_ORIGIN,
                   "fit_method " + std::to_string(fit_method) + " is out of range [0, 4]");
    if (n < 5)
      return fail(fn, MAGCAL_TOO_FEW_SAMPLES, std::to_string(n) + " samples given; an ellipse needs at least 5");
    MAGCAL_REQUIRE(fn, xy != nullptr, "xy is NULL");
    MAGCAL_REQUIRE(fn, n <= std::numeric_limits<std::size_t>::max() / (2 * sizeof(double)), "n is too large");
    magcal::PointSpan pts;
    pts.xy = xy;
    pts.count = n;
    magcal::Result<magcal::EllipseFit> r = magcal::fit_ellipse(pts, static_cast<magcal::FitMethod>(fit_method));
    if (!r.ok()) return fail(fn, r.error);
    const magcal::EllipseFit& f = r.value;
    magcal_ellipse e;
    std::memset(&e, 0, sizeof e);
    e.centre[0] = f.ellipse.centre(0);
    e.centre[1] = f.ellipse.centre(1);
    e.Q[0] = f.ellipse.Q(0, 0);
    e.Q[1] = f.ellipse.Q(0, 1);
    e.Q[2] = f.ellipse.Q(1, 0);
    e.Q[3] = f.ellipse.Q(1, 1);
    e.semi_major = f.ellipse.semi_major;
    e.semi_minor = f.ellipse.semi_minor;
    e.angle_deg = f.ellipse.angle_deg;
    const double conic[6] = {f.conic.A, f.conic.B, f.conic.C, f.conic.D, f.conic.E, f.conic.F};
    std::memcpy(e.conic, conic, sizeof conic);
    e.used = f.used;
    e.rms_algebraic = f.rms_algebraic;
    e.rms_geometric = f.rms_geometric;
    e.iterations = f.iterations;
    *out = e;
    return MAGCAL_OK;
  });
}
