// The stages of calibrate() (core/src/calibrate/calibration.cpp), in the order it runs
// them, and what they hand on to each other. Not installed.
#pragma once

#include <cstdint>
#include <vector>

#include "calibrate/prediction.hpp"
#include "fit/robust.hpp"
#include "fit/subsample.hpp"
#include "joint/joint_fit.hpp"
#include "util/set_label.hpp"
#include "magcal/calibration.hpp"

namespace magcal::detail {

// What one stage leaves for the next, beside the report itself.
struct CalibrationWork {
  std::vector<std::vector<std::uint8_t>> masks;  // per set: 1 = sample excluded (input, clipped, outlier)
  std::vector<PointSpan> spans;                  // each set's samples with its mask
  std::vector<EllipseFit> first;                 // each set's own fit (the joint fit starts from it)
  std::vector<Vec2> raw_centres;                 // the final centres, untranslated
  std::vector<Vec2> translated_centres;          // the same less each set's translation
  std::vector<EllipseUncertainty> unc;           // each set's fit covariance about its final ellipse
  std::vector<TurnStatistics> turns;             // each set's turns fitted on their own
  BiasStatistics bias;                           // what the centres say about b (prediction.cpp)
};

// The samples of all sets: the work that decides whether a per-set stage
// runs on worker threads (parallel.hpp).
inline std::size_t total_samples(const CalibrationWork& w) {
  std::size_t n = 0;
  for (const PointSpan& s : w.spans) n += s.count;
  return n;
}

// The radius the calibrated circle is scaled to.
inline double radius_for(const CalibrationOptions& o, double own) {
  switch (o.radius) {
    case RadiusMode::unit: return 1.0;
    case RadiusMode::reference: return o.reference_radius;
    case RadiusMode::mean: return own;
  }
  return own;
}

// For MSE each azimuth's final ellipse is fitted to its translated samples.
inline Vec2 sample_shift(const CalibrationOptions& o, const AzimuthReport& a) {
  return o.method == Method::mse ? Vec2(-a.translation) : Vec2::Zero();
}

// 1. Fit sets (calibrate_sets.cpp): every input checked, then each set's
// clipped samples and outliers masked and its ellipse fitted.
Error check_inputs(const std::vector<AzimuthInput>& sets);
Error fit_sets(const std::vector<AzimuthInput>& sets, const CalibrationOptions& o, CalibrationReport& rep,
               CalibrationWork& w);

// 2. Centre and translate (calibrate_shape.cpp): the optimal centre c* and
// each set's translation (steps 23-24).
void centre_and_translate(CalibrationReport& rep);

// 3. Shape (calibrate_shape.cpp): each azimuth's K_i and b_i (per-set fits,
// or one shape shared by all sets in the joint fit), their averages, and
// the checks that each arc covers enough of its turn and that K is usable.
Error fit_shape(const CalibrationOptions& o, CalibrationReport& rep, CalibrationWork& w);

// 4. Bias model (calibrate_bias.cpp): the azimuth-offset model of the
// centres, b's statistics, and the choice between the model's b and the
// mean; then where the calibrated centres land (the document's figure).
Error choose_bias(const CalibrationOptions& o, CalibrationReport& rep, CalibrationWork& w);
void calibrated_centres(CalibrationReport& rep, const CalibrationWork& w);

// 5. Uncertainty (calibrate_uncertainty.cpp): the standard errors of the
// centres, b and K, and the predicted roll errors (prediction.cpp).
void estimate_uncertainty(const CalibrationOptions& o, CalibrationReport& rep, const CalibrationWork& w);

// 6. The tracker on this capture (tracker_on_capture.cpp): the run-time
// tracker's rule run over the sets; where it would keep the fixed
// calibration, the tracker's predicted error is the fixed one.
void predict_tracker_on_capture(const std::vector<AzimuthInput>& sets, CalibrationReport& rep);

// 7. Grade: grade() (diagnostics.cpp), with frame_rotation_deg() first.

}  // namespace magcal::detail
