/* magcal C API, the 0.2 generation: option structs and one getter per
 * report figure. Kept, frozen and tested byte for byte (tests/capi/abi:
 * a consumer built against the 0.2 header gives the output of one built
 * against the current API), for programs written against 0.2. New code uses
 * magcal.h's options handle (magcal_calibrate_with), report fields by name
 * (magcal_report_field) and magcal_tracker_create_with: every option and
 * field is reachable there, and nothing here grows. Included by magcal.h;
 * not meant to be included on its own. */
#ifndef MAGCAL_COMPAT_0_2_H
#define MAGCAL_COMPAT_0_2_H

#ifndef MAGCAL_H
#  error "include magcal.h, which includes this header"
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* ---- options as structs -------------------------------------------------- */
/* Mirrors magcal::CalibrationOptions as of 0.2, frozen (the ABI rule
 * below): options added later are set by parameter (magcal_calibrate_with).
 * Ranges: magcal_param_bounds, docs/calibration-json.md. */
typedef struct magcal_calibration_options {
  int method;               /* MAGCAL_METHOD_* */
  int fit;                  /* MAGCAL_FIT_*: per-azimuth estimator */
  int k_form;               /* MAGCAL_K_* */
  int radius;               /* MAGCAL_RADIUS_* */
  double reference_radius;  /* used with MAGCAL_RADIUS_REFERENCE; > 0 */
  int bias;                 /* MAGCAL_BIAS_* */
  double min_coverage_deg;  /* [0, 360] */
  int reject_outliers;      /* boolean */
  double outlier_sigma;     /* > 0, robust sigmas */
  int exclude_saturated;    /* boolean */
  double saturation_low;    /* explicit ADC limits when low < high, else auto */
  double saturation_high;
  int max_iterations;       /* 1..10000 */
  int compute_uncertainty;  /* boolean */
} magcal_calibration_options;

/* The library's recommended defaults (joint fit, symmetric K). */
MAGCAL_API magcal_calibration_options magcal_calibration_default_options(void);
/* The source document's configuration: MSE translation, least squares,
 * document K form, the ellipse's own radius, b = mean. */
MAGCAL_API magcal_calibration_options magcal_document_options(void);
/* MAGCAL_INVALID_ARGUMENT naming the first option out of range. */
MAGCAL_API magcal_status magcal_validate_options(const magcal_calibration_options* options);

/* ---- calibrate with an options struct ------------------------------------ */
/* Calibrates from n_sets sets (one per azimuth; a set may hold several
 * turns). Set i has set_counts[i] samples, stored consecutively in xy after
 * those of set i-1; azimuths_deg[i] is its heading (north 0, east positive).
 * `options` may be NULL for the defaults. n_sets == 0 or a set with fewer
 * than 5 usable samples gives MAGCAL_TOO_FEW_SAMPLES; NaN/inf gives
 * MAGCAL_NON_FINITE; equal or collinear samples MAGCAL_DEGENERATE.
 * Cost: linear in the samples (times max_iterations for joint/geometric). */
MAGCAL_API magcal_status magcal_calibrate(const double* xy, const size_t* set_counts,
                                          const double* azimuths_deg, size_t n_sets,
                                          const magcal_calibration_options* options,
                                          magcal_report** out);
/* As magcal_calibrate, with the total sample count of xy (2*n_points doubles)
 * checked against the sum of set_counts: a mismatch or an overflowing sum
 * gives MAGCAL_SIZE_MISMATCH. Prefer it when xy comes from elsewhere. */
MAGCAL_API magcal_status magcal_calibrate_checked(const double* xy, size_t n_points,
                                                  const size_t* set_counts,
                                                  const double* azimuths_deg, size_t n_sets,
                                                  const magcal_calibration_options* options,
                                                  magcal_report** out);

/* ---- the report, one getter per figure ----------------------------------- */
/* K row-major [k11 k12 k21 k22] and b [bx by]: h = K (h_m - b). */
MAGCAL_API magcal_status magcal_report_K(const magcal_report* r, double K[4]);
MAGCAL_API magcal_status magcal_report_b(const magcal_report* r, double b[2]);
MAGCAL_API magcal_status magcal_report_options(const magcal_report* r,
                                               magcal_calibration_options* out);
/* Total samples given and used (after outlier/saturation removal). */
MAGCAL_API magcal_status magcal_report_sample_counts(const magcal_report* r, size_t* samples,
                                                     size_t* used);

typedef struct magcal_azimuth_info {
  double azimuth_deg;
  size_t samples, used, n_outliers, n_saturated;
  double raw_centre[2];   /* step 22 fit centre, raw data */
  double translation[2];  /* d_i = c_i - c* */
  double K[4];            /* K_i row-major */
  double b[2];            /* b_i */
  double semi_axes[2];    /* major, minor of the ellipse behind K_i, b_i */
  double angle_deg;       /* major axis from x, (-90, 90] */
  double radius;          /* mean radius sqrt(a1 a2) */
  double rms_algebraic, rms_geometric;
  double coverage_deg, largest_gap_deg, gap_start_deg;
  size_t turns;
  double turn_centre_spread;
  double centre_stderr[2];
  double predicted_roll_rms_deg;
} magcal_azimuth_info;

/* Per-azimuth details; index >= count gives MAGCAL_INVALID_ARGUMENT. */
MAGCAL_API magcal_status magcal_report_azimuth(const magcal_report* r, size_t index,
                                               magcal_azimuth_info* out);
/* Indices (into that set's samples) rejected as outliers / as saturated.
 * Writes min(cap, total) entries to `out` (may be NULL when cap == 0) and the
 * total to *n_total. */
MAGCAL_API magcal_status magcal_report_outliers(const magcal_report* r, size_t index,
                                                uint32_t* out, size_t cap, size_t* n_total);
MAGCAL_API magcal_status magcal_report_saturated(const magcal_report* r, size_t index,
                                                 uint32_t* out, size_t cap, size_t* n_total);
/* The document's figure: spread of calibrated circle centres, raw and after
 * translation (input units after K). Either pointer may be NULL. */
MAGCAL_API magcal_status magcal_report_centre_spread(const magcal_report* r, double* raw,
                                                     double* translated);
MAGCAL_API magcal_status magcal_report_optimal_centre(const magcal_report* r, double c[2]);
MAGCAL_API magcal_status magcal_report_b_stderr(const magcal_report* r, double se[2]);
MAGCAL_API magcal_status magcal_report_K_stderr(const magcal_report* r, double se[4]);
/* Roll error (degrees RMS) predicted on new turns at other azimuths taken
 * like the capture, calibration applied without a heading (its parts and the
 * other modes: magcal_report_prediction), and the radius of the calibrated
 * circle. */
MAGCAL_API magcal_status magcal_report_predicted_roll(const magcal_report* r, double* rms_deg);
MAGCAL_API magcal_status magcal_report_output_radius(const magcal_report* r, double* radius);
/* Grade 'A' (best) .. 'E' (worst: predicted roll error beyond 2 deg); 0 for NULL. */
MAGCAL_API char magcal_report_quality_grade(const magcal_report* r);
MAGCAL_API size_t magcal_report_quality_reason_count(const magcal_report* r);
/* Borrowed, NUL-terminated; NULL when index is out of range. */
MAGCAL_API const char* magcal_report_quality_reason(const magcal_report* r, size_t index);

MAGCAL_API magcal_status magcal_report_azimuth_offset(const magcal_report* r,
                                                      magcal_azimuth_offset* out);

/* The error a user will see (docs/method.md, section 9), degrees RMS, on new
 * turns at other azimuths taken like the capture. Appended to the ABI. */
typedef struct magcal_prediction {
  double roll_rms_deg;      /* calibration applied without a heading (= magcal_report_predicted_roll) */
  double roll_sigma_deg;    /* 1-sigma uncertainty of roll_rms_deg */
  double heading_rms_deg;   /* with the heading known (offset model applied); NaN without a model */
  double tracker_rms_deg;   /* with the run-time tracker */
  double noise_deg, k_deg, b_deg, scatter_deg; /* the budget: roll_rms_deg is their root sum of squares */
  double frame_rotation_deg; /* rotation in K's polar decomposition K = R P */
  int b_from_model;          /* 1 when b is the azimuth-offset model's, 0 for the mean of the centres */
} magcal_prediction;
MAGCAL_API magcal_status magcal_report_prediction(const magcal_report* r, magcal_prediction* out);

/* ---- the tracker with an options struct ---------------------------------- */
/* Mirrors magcal::TrackerOptions as of 0.2, frozen (the ABI rule below):
 * options added later are set by parameter (magcal_tracker_create_with).
 * Start from magcal_tracker_default_options(). Every value is checked by
 * the core's rule (magcal/option_table.hpp): one out of its range is
 * MAGCAL_INVALID_ARGUMENT naming it, never replaced. */
typedef struct magcal_tracker_options {
  size_t max_window;       /* window: samples kept for the circle fit; [16, 1<<24], default 4096 */
  double refit_sweep_deg;  /* window: refit after the roll has swept this much; (0, 3600], default 45 */
  double min_arc_deg;      /* window: a window covering less is not used; [0, window_deg], default 200 */
  double smoothing;        /* window: new offset = old + smoothing * (fit - old); (0, 1], default 1 */
  double window_deg;       /* window: the fit uses the last window_deg of roll; [90, 3600], default 270 */
  int predict_drift;       /* window: boolean, extrapolate the centre's motion; default 1 */
  int method;              /* magcal_tracker_method; default MAGCAL_TRACKER_KALMAN */
  double drift_per_turn;   /* kalman: expected centre change per turn, fraction of the radius; (0, 1], default 0.01 */
  double noise;            /* kalman: sample noise, calibrated units (std dev); 0 = estimated; default 0 */
  double gate_sigma;       /* kalman: residuals beyond this many std devs are not used; >= 2, default 5 */
  double smooth_lag_deg;   /* kalman: refine each roll with the next smooth_lag_deg of roll; 0 = off (default);
                              [0, 3600], else MAGCAL_INVALID_ARGUMENT (as is > 0 with the window method);
                              180 reaches the no-drift accuracy in `magcal evaluate` */
  size_t smooth_max_samples; /* kalman with smoothing: history kept, about 300 bytes per sample;
                              [64, 1<<20], default 4096. A lag needs
                              about 1.5 lag's worth of samples; when full (a slow or stalled roll), the
                              older half is smoothed with the data there is. */
} magcal_tracker_options;

MAGCAL_API magcal_tracker_options magcal_tracker_default_options(void);
/* A tracker applying `c` (copied: c may be freed afterwards; its azimuth
 * offset, if any, is not used). `options` may be NULL for the defaults;
 * an option out of range gives MAGCAL_INVALID_ARGUMENT naming it. */
MAGCAL_API magcal_status magcal_tracker_create(const magcal_calibration* c,
                                               const magcal_tracker_options* options,
                                               magcal_tracker** out);

#ifdef __cplusplus
}
#endif

#endif /* MAGCAL_COMPAT_0_2_H */
