// The multi-azimuth calibration (docs/method.md) and its report: calibrate()
// runs the stages of core/src/calibrate/calibrate_stages.hpp in order.
#include "magcal/calibration.hpp"

#include "calibrate/calibrate_stages.hpp"
#include "calibrate/prediction.hpp"

namespace magcal {

Result<CalibrationReport> calibrate(const std::vector<AzimuthInput>& sets, const CalibrationOptions& o,
                                    const LineCounts& input) {
  Result<CalibrationReport> r = calibrate(sets, o);
  if (!r.ok()) return r;
  r.value.input_known = true;
  r.value.input = input;
  r.value.quality = detail::grade(r.value);
  return r;
}

Result<CalibrationReport> calibrate(const std::vector<AzimuthInput>& sets, const CalibrationOptions& o) {
  using R = Result<CalibrationReport>;
  Error e = validate(o);
  if (e.status == Status::ok) e = detail::check_inputs(sets);
  if (e.status != Status::ok) return R::failure(e);
  CalibrationReport rep;
  rep.options = o;
  detail::CalibrationWork w;
  // 1. Fit sets: each set's clipped samples and outliers masked, its ellipse fitted.
  e = detail::fit_sets(sets, o, rep, w);
  if (e.status != Status::ok) return R::failure(e);
  // 2. Centre and translate: the optimal centre and each set's translation.
  detail::centre_and_translate(rep);
  // 3. Shape: K_i and b_i of each azimuth and their averages K, b.
  e = detail::fit_shape(o, rep, w);
  if (e.status != Status::ok) return R::failure(e);
  // 4. Bias model: the mean of the centres or the azimuth-offset model's b.
  e = detail::choose_bias(o, rep, w);
  if (e.status != Status::ok) return R::failure(e);
  detail::calibrated_centres(rep, w);
  // 5. Uncertainty: standard errors and the predicted roll errors.
  detail::estimate_uncertainty(o, rep, w);
  // 6. The tracker's rule on this capture: the fixed prediction where it would hold.
  detail::predict_tracker_on_capture(sets, rep);
  // 7. Grade: from the predicted error, with what K does to the frame.
  rep.frame_rotation_deg = detail::frame_rotation_deg(rep.K);
  rep.along_circle_unseen = detail::along_circle_unseen(rep);
  rep.quality = detail::grade(rep);
  return R::success(std::move(rep));
}

}  // namespace magcal
