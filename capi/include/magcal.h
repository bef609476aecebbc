/* magcal C API: calibration of dual-axis magnetometers by multi-azimuth
 * ellipse fitting (see docs/method.md for the method).
 *
 * Conventions that hold for every function below unless its comment says
 * otherwise:
 * - Units: samples are in the sensor's units (ADC counts); angles in degrees.
 *   Sample arrays are interleaved x0, y0, x1, y1, ...
 * - Errors: functions return a magcal_status; on failure the out-parameters
 *   are left untouched (handles: set to NULL) and magcal_last_error() holds a
 *   message naming the function, the argument and, for data, the set/sample/
 *   line. Required pointers that are NULL and required counts that are 0 give
 *   MAGCAL_INVALID_ARGUMENT. Handles stay usable after any error.
 * - Ownership: a handle returned through `**out` belongs to the caller, who
 *   frees it with the matching *_free function (which accepts NULL). Pointers
 *   returned by getters are borrowed: valid until the handle is freed.
 *   Input arrays are borrowed for the duration of the call only.
 * - Thread safety: functions are reentrant; distinct handles may be used from
 *   distinct threads; a handle is not safe to mutate from two threads at once
 *   (const handles may be read concurrently). magcal_last_error is per thread.
 * - Untrusted input: sample arrays, JSON text and parser bytes may come from
 *   anywhere; they are validated, never trusted, with bounded memory.
 * - No C++ exception crosses this boundary.
 */
#ifndef MAGCAL_H
#define MAGCAL_H

#include <stddef.h>
#include <stdint.h>

#if defined(_WIN32) && !defined(MAGCAL_STATIC)
#  if defined(MAGCAL_BUILDING)
#    define MAGCAL_API __declspec(dllexport)
#  else
#    define MAGCAL_API __declspec(dllimport)
#  endif
#elif defined(__GNUC__) || defined(__clang__)
#  define MAGCAL_API __attribute__((visibility("default")))
#else
#  define MAGCAL_API
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* ---- version ----------------------------------------------------------- */
#define MAGCAL_VERSION_MAJOR 0
#define MAGCAL_VERSION_MINOR 3
#define MAGCAL_VERSION_PATCH 0
#define MAGCAL_VERSION_NUMBER \
  (MAGCAL_VERSION_MAJOR * 10000 + MAGCAL_VERSION_MINOR * 100 + MAGCAL_VERSION_PATCH)
/* Highest calibration JSON schema version this library reads and writes. */
#define MAGCAL_JSON_SCHEMA_VERSION 2

/* Run-time version "MAJOR.MINOR.PATCH" (static storage). Compare with the
 * macros to detect a header/library mismatch. */
MAGCAL_API const char* magcal_version(void);
/* Run-time MAGCAL_VERSION_NUMBER. */
MAGCAL_API int magcal_version_number(void);

/* ---- threads ------------------------------------------------------------ */
/* magcal_calibrate* may start worker threads of its own for the length of a
 * call on 20,000 samples or more (its per-azimuth stages; joined before it
 * returns). This caps them process-wide, the calling thread included:
 * 0 = the machine's cores (the default), 1 = the calling thread only. The
 * result never depends on it. Thread safe; takes effect at the next call.
 * Returns the threads a large calibration would now use (>= 1; 1 in a
 * build without threads). Since 0.3. */
MAGCAL_API unsigned magcal_set_worker_threads(unsigned n);

/* ---- status ------------------------------------------------------------ */
/* Pinned numbers, identical to magcal::Status: never renumbered. */
typedef enum magcal_status {
  MAGCAL_OK = 0,
  MAGCAL_INVALID_ARGUMENT = 1,
  MAGCAL_TOO_FEW_SAMPLES = 2,
  MAGCAL_NON_FINITE = 3,
  MAGCAL_DEGENERATE = 4,
  MAGCAL_NOT_ELLIPSE = 5,
  MAGCAL_INSUFFICIENT_COVERAGE = 6,
  MAGCAL_SINGULAR = 7,
  MAGCAL_SIZE_MISMATCH = 8,
  MAGCAL_PARSE_ERROR = 9,
  MAGCAL_LINE_TOO_LONG = 10,
  MAGCAL_LIMIT_EXCEEDED = 11,
  MAGCAL_SCHEMA_ERROR = 12,
  MAGCAL_NO_CONVERGENCE = 13,
  MAGCAL_OUT_OF_MEMORY = 14,
  MAGCAL_INTERNAL = 15
} magcal_status;

/* Name without prefix, e.g. "TOO_FEW_SAMPLES"; "UNKNOWN" for other values.
 * Static storage, never NULL. */
MAGCAL_API const char* magcal_status_string(magcal_status s);
/* Message of the last failed call on this thread ("" after a success).
 * Valid until the next magcal_ call on the same thread. Never NULL. */
MAGCAL_API const char* magcal_last_error(void);

/* ---- calibration options ----------------------------------------------- */
enum { MAGCAL_METHOD_MSE = 0, MAGCAL_METHOD_TRADITIONAL = 1, MAGCAL_METHOD_JOINT = 2 };
enum {
  MAGCAL_FIT_LSQ = 0, MAGCAL_FIT_DIRECT = 1, MAGCAL_FIT_TAUBIN = 2,
  MAGCAL_FIT_GEOMETRIC = 3, MAGCAL_FIT_LSQ_ORIGIN = 4
};
enum { MAGCAL_K_SYMMETRIC = 0, MAGCAL_K_DOCUMENT = 1 };
enum { MAGCAL_RADIUS_MEAN = 0, MAGCAL_RADIUS_UNIT = 1, MAGCAL_RADIUS_REFERENCE = 2 };
enum { MAGCAL_BIAS_MEAN = 0, MAGCAL_BIAS_HARMONIC = 1, MAGCAL_BIAS_AUTOMATIC = 2 };


/* ---- options by parameter, report fields by name: the ABI that grows -----
 * The ABI rule. From 0.3 on, no struct in this header changes its layout and
 * no function changes its signature; what grows, grows by number or by name:
 * - an option added later gets a new MAGCAL_PARAM_* number (pinned, never
 *   reused), set and read on an opaque magcal_options handle, its bounds
 *   queryable with magcal_param_bounds;
 * - a report field added later is read by its JSON name with
 *   magcal_report_field (the names are docs/calibration-json.md's).
 * So a program built against an older header keeps working against a newer
 * library (a test builds a consumer against the 0.2 header and runs it
 * against this one), and an unknown parameter or field is a
 * MAGCAL_INVALID_ARGUMENT naming it, never a misread struct. The option
 * structs of 0.2 (magcal_compat_0_2.h) stay for existing callers, frozen: options added after 0.2 are reachable only
 * by parameter. A dlopen user (Python's ctypes, say) needs no struct at all:
 * every call below takes handles, numbers and strings.
 *
 * The parameters are the core's option table (magcal/option_table.hpp); the
 * numbers below equal its ids (a test checks every one). */
typedef struct magcal_options magcal_options;

/* Presets for magcal_options_create. */
enum {
  MAGCAL_OPTIONS_DEFAULT = 0,   /* calibration: the library's defaults */
  MAGCAL_OPTIONS_DOCUMENT = 1,  /* calibration: the document's configuration */
  MAGCAL_OPTIONS_TRACKER = 2    /* the run-time tracker's defaults */
};

/* Calibration parameters (MAGCAL_OPTIONS_DEFAULT or _DOCUMENT handles). */
enum {
  MAGCAL_PARAM_METHOD = 100,            /* MAGCAL_METHOD_* */
  MAGCAL_PARAM_FIT = 101,               /* MAGCAL_FIT_* */
  MAGCAL_PARAM_K_FORM = 102,            /* MAGCAL_K_* */
  MAGCAL_PARAM_RADIUS = 103,            /* MAGCAL_RADIUS_* */
  MAGCAL_PARAM_REFERENCE_RADIUS = 104,  /* input units, checked only with MAGCAL_RADIUS_REFERENCE */
  MAGCAL_PARAM_BIAS = 105,              /* MAGCAL_BIAS_* */
  MAGCAL_PARAM_MIN_COVERAGE_DEG = 106,
  MAGCAL_PARAM_REJECT_OUTLIERS = 107,   /* 0 or 1 */
  MAGCAL_PARAM_OUTLIER_SIGMA = 108,
  MAGCAL_PARAM_EXCLUDE_SATURATED = 109, /* 0 or 1 */
  MAGCAL_PARAM_SATURATION_LOW = 110,
  MAGCAL_PARAM_SATURATION_HIGH = 111,
  MAGCAL_PARAM_MAX_ITERATIONS = 112,
  MAGCAL_PARAM_COMPUTE_UNCERTAINTY = 113, /* 0 or 1 */
  MAGCAL_PARAM_OFFSET_MODEL = 114,        /* 0 or 1: joint, test the azimuth-offset model (default 1) */
  MAGCAL_PARAM_CENTRE_DRIFT = 115         /* 0 or 1: joint, test centres drifting during a set (default 1) */
};

/* Tracker parameters (MAGCAL_OPTIONS_TRACKER handles). */
enum {
  MAGCAL_PARAM_TRACKER_METHOD = 200,    /* magcal_tracker_method */
  MAGCAL_PARAM_DRIFT_PER_TURN = 201,
  MAGCAL_PARAM_NOISE = 202,
  MAGCAL_PARAM_GATE_SIGMA = 203,
  MAGCAL_PARAM_MAX_WINDOW = 204,
  MAGCAL_PARAM_REFIT_SWEEP_DEG = 205,
  MAGCAL_PARAM_MIN_ARC_DEG = 206,
  MAGCAL_PARAM_SMOOTHING = 207,
  MAGCAL_PARAM_WINDOW_DEG = 208,
  MAGCAL_PARAM_PREDICT_DRIFT = 209,     /* 0 or 1 */
  MAGCAL_PARAM_SMOOTH_LAG_DEG = 210,
  MAGCAL_PARAM_SMOOTH_MAX_SAMPLES = 211
};

/* A new options handle holding the preset's values. Free with
 * magcal_options_free. An unknown preset: MAGCAL_INVALID_ARGUMENT. */
MAGCAL_API magcal_status magcal_options_create(int preset, magcal_options** out);
MAGCAL_API void magcal_options_free(magcal_options* o);
/* Sets one parameter. Every value is a double (choices and flags are whole
 * numbers). Out of range, not a whole number where one is needed, or a
 * parameter of the other family (a tracker parameter on calibration
 * options): MAGCAL_INVALID_ARGUMENT naming the option and its range; the
 * handle keeps its previous value. */
MAGCAL_API magcal_status magcal_options_set(magcal_options* o, int param, double value);
MAGCAL_API magcal_status magcal_options_get(const magcal_options* o, int param, double* value);
/* The valid range of a parameter, inclusive (a bound that is exclusive,
 * such as outlier_sigma > 0, is reported as is: check the set's status). */
MAGCAL_API magcal_status magcal_param_bounds(int param, double* lowest, double* highest);
/* The parameter's option name ("min_coverage_deg"; static storage), or NULL
 * for an unknown number. */
MAGCAL_API const char* magcal_param_name(int param);
/* The name of a choice parameter's value ("joint" for MAGCAL_PARAM_METHOD,
 * 2), or NULL when the parameter is not a choice or the value is not one. */
MAGCAL_API const char* magcal_param_value_name(int param, int value);
/* The value of a choice parameter's name (the inverse of
 * magcal_param_value_name): MAGCAL_INVALID_ARGUMENT "option method: unknown
 * value 'best' (mse, traditional, joint)" for a name it does not have (the
 * core's check and message, the one every binding reports), or for a
 * parameter that is not a choice. Since 0.3. */
MAGCAL_API magcal_status magcal_param_choice(int param, const char* name, int* value);
/* The parameter number of an option name of a preset's family
 * (MAGCAL_OPTIONS_TRACKER for the tracker's), or -1 when there is none. */
MAGCAL_API int magcal_param_id(int preset, const char* name);

/* ---- calibrate and the report ------------------------------------------ */
typedef struct magcal_report magcal_report;

/* Calibrates from n_sets sets (one per azimuth; a set may hold several
 * turns). Set i has set_counts[i] samples, stored consecutively in xy after
 * those of set i-1; azimuths_deg[i] is its heading (north 0, east positive;
 * NULL or NaN: unknown). xy holds 2*n_points doubles; a mismatch with the
 * sum of set_counts, or an overflowing sum, gives MAGCAL_SIZE_MISMATCH.
 * `options` may be NULL for the defaults (a tracker handle here is
 * MAGCAL_INVALID_ARGUMENT). n_sets == 0 or a set with fewer than 5 usable
 * samples gives MAGCAL_TOO_FEW_SAMPLES; NaN/inf MAGCAL_NON_FINITE; equal or
 * collinear samples MAGCAL_DEGENERATE. Cost: linear in the samples (times
 * max_iterations for joint/geometric). The one calibrate entry point of
 * this API (the 0.2 ones are in magcal_compat_0_2.h). */
MAGCAL_API magcal_status magcal_calibrate_with(const double* xy, size_t n_points, const size_t* set_counts,
                                               const double* azimuths_deg, size_t n_sets,
                                               const magcal_options* options, magcal_report** out);

MAGCAL_API void magcal_report_free(magcal_report* report);

/* Number of azimuth sets (input order); 0 for NULL. */
MAGCAL_API size_t magcal_report_azimuth_count(const magcal_report* r);
/* The `azimuth` of a calibration-wide report field: the field belongs to
 * the whole calibration, not to one set. Since 0.3. */
#define MAGCAL_WHOLE ((size_t)-1)
/* One numeric report field by its JSON name. The address says which value:
 * - calibration-wide, with azimuth MAGCAL_WHOLE: the document's "K", "b",
 *   "azimuth_offset.m", "azimuth_offset.n" (the calibration
 *   magcal_calibration_from_report makes) and the report's fields
 *   ("predicted_roll_rms_deg", "roll_error_budget.K_deg", "input.rejected");
 *   "azimuths" gives the number of sets;
 * - one set's, with its index (input order) in `azimuth`: "azimuths.NAME"
 *   ("azimuths.b", "azimuths.coverage_deg", "azimuths.outliers").
 * Any other index for a calibration-wide field, MAGCAL_WHOLE or an index out
 * of range for a set's, or a set's field without "azimuths." is
 * MAGCAL_INVALID_ARGUMENT naming the way to ask: never one set's value where
 * the calibration's was meant. *count gets the number of values: 1 for a
 * number, count or flag (1/0), 2 for a vector or rows, 4 for a matrix
 * (row-major), the list's length for index lists, 0 for a null field (an
 * absent group or azimuth offset, a numeric azimuth's rows); values gets
 * min(cap, *count) of them (values may be NULL with cap 0 to ask for the
 * count). NaN stands for a number not computed. An unknown name or a text
 * field (use magcal_report_field_text): MAGCAL_INVALID_ARGUMENT. */
MAGCAL_API magcal_status magcal_report_field(const magcal_report* r, const char* name, size_t azimuth,
                                             double* values, size_t cap, size_t* count);
/* A text field ("quality.grade", "input.format"; a set's "azimuths.label")
 * or one entry of a text list ("quality.reasons", entry `item`) as a
 * NUL-terminated string, addressed as magcal_report_field, written like
 * magcal_report_json (buf NULL and cap 0 ask for *needed). A null field
 * gives "" with MAGCAL_OK. */
MAGCAL_API magcal_status magcal_report_field_text(const magcal_report* r, const char* name, size_t azimuth,
                                                  size_t item, char* buf, size_t cap, size_t* needed);

/* The calibration JSON document (docs/calibration-json.md, with "report"),
 * snprintf-style: *needed (may be NULL) gets the size including the NUL.
 * Writes buf only when cap >= that size. Returns MAGCAL_OK when written or
 * for a size query (buf NULL, cap 0); MAGCAL_LIMIT_EXCEEDED when cap is too
 * small (buf untouched). */
MAGCAL_API magcal_status magcal_report_json(const magcal_report* r, char* buf, size_t cap,
                                            size_t* needed);

/* The azimuth-offset model, centre(psi) = b + m cos psi + n sin psi: a
 * report's (magcal_report_field "azimuth_offset") or one set on a calibration. */
typedef struct magcal_azimuth_offset {
  int valid;  /* needs the harmonic bias model and >= 3 distinct azimuths */
  double b[2], m[2], n[2]; /* centre(psi) = b + m cos psi + n sin psi */
} magcal_azimuth_offset;

/* ---- a calibration to apply -------------------------------------------- */
typedef struct magcal_calibration magcal_calibration;

MAGCAL_API magcal_status magcal_calibration_from_report(const magcal_report* r,
                                                        magcal_calibration** out);
/* From values: K row-major, b. Non-finite gives MAGCAL_NON_FINITE, det K == 0
 * MAGCAL_SINGULAR. No azimuth offset. */
MAGCAL_API magcal_status magcal_calibration_create(const double K[4], const double b[2],
                                                   magcal_calibration** out);
/* Reads a calibration JSON document of `len` bytes (no NUL needed). Malformed
 * JSON gives MAGCAL_PARSE_ERROR (with the byte offset); a wrong schema, a
 * newer version or a missing/mistyped field MAGCAL_SCHEMA_ERROR naming it;
 * more than 16 MiB or nesting deeper than 64 MAGCAL_LIMIT_EXCEEDED. */
MAGCAL_API magcal_status magcal_calibration_from_json(const char* text, size_t len,
                                                      magcal_calibration** out);
/* The calibration alone as JSON (no "report"); same contract as magcal_report_json. */
MAGCAL_API magcal_status magcal_calibration_json(const magcal_calibration* c, char* buf,
                                                 size_t cap, size_t* needed);
MAGCAL_API void magcal_calibration_free(magcal_calibration* c);
/* K, b and the optional azimuth offset; any pointer may be NULL. */
MAGCAL_API magcal_status magcal_calibration_get(const magcal_calibration* c, double K[4],
                                                double b[2], magcal_azimuth_offset* offset);
/* Sets (offset->valid != 0) or clears the azimuth-dependent offset. */
MAGCAL_API magcal_status magcal_calibration_set_azimuth_offset(magcal_calibration* c,
                                                               const magcal_azimuth_offset* offset);
/* The roll correction (docs/method.md, "The deviation correction"):
 * corrected roll = roll - (constant_deg + sum_k sin_deg[k-1] sin(k roll) +
 * cos_deg[k-1] cos(k roll)), k = 1..order, degrees; order 0 means none.
 * magcal_apply and the tracker apply it; magcal_calibration_json writes
 * it (schema version 2). At most MAGCAL_MAX_ROLL_CORRECTION_ORDER terms.
 * Get: *order (may be NULL) and the first `order` terms of sin_deg and
 * cos_deg (each may be NULL; room for MAGCAL_MAX_ROLL_CORRECTION_ORDER).
 * Set: order 0 clears it (constant_deg must then be 0); otherwise the
 * terms are checked as by magcal_calibration_create (finite, within +-180,
 * a slope that keeps the roll one-to-one) and an error names the term.
 * Since 0.3. */
#define MAGCAL_MAX_ROLL_CORRECTION_ORDER 8
MAGCAL_API magcal_status magcal_calibration_correction(const magcal_calibration* c, int* order,
                                                       double* constant_deg, double* sin_deg, double* cos_deg);
MAGCAL_API magcal_status magcal_calibration_set_correction(magcal_calibration* c, int order, double constant_deg,
                                                           const double* sin_deg, const double* cos_deg);

/* h = K (h_m - b) for n samples; out_xy gets 2n doubles, out_roll_deg n
 * angles in (-180, 180]; either may be NULL, not both. heading_deg is used
 * only when finite and the calibration has an azimuth offset (pass NAN
 * otherwise). Non-finite samples give non-finite outputs, not an error.
 * Outputs may alias the input. */
MAGCAL_API magcal_status magcal_apply(const magcal_calibration* c, const double* xy, size_t n,
                                      double* out_xy, double* out_roll_deg, double heading_deg);
/* ---- run-time re-centring tracker ------------------------------------- */
/* For a carrier that keeps rolling: applies K (h = K (h_m - b)), then
 * re-estimates the centre of the calibrated circle in operation, so slow
 * offset drift that no fixed calibration removes is removed. The roll angle
 * is atan2 of (h - offset). Two methods:
 * MAGCAL_TRACKER_KALMAN (default): a recursive circle fit, an extended
 *   Kalman filter on the centre, its drift per turn and the radius, updated
 *   by every sample's radial residual (the roll swept is its clock). O(1)
 *   memory and time per push; residuals beyond gate_sigma do not update it.
 * MAGCAL_TRACKER_WINDOW: a circle fit over the samples of the last
 *   window_deg of roll, every refit_sweep_deg, with (predict_drift) linear
 *   extrapolation of the centre; memory bounded by max_window samples, a
 *   refit costs O(window).
 * With smooth_lag_deg > 0 (kalman only) the tracker also refines each
 * sample's roll once the carrier has rolled smooth_lag_deg further (a
 * fixed-lag smoother: the centre at a sample is estimated from the samples
 * on both sides of it). push still returns the immediate rolls; take the
 * refined ones with magcal_tracker_smoothed, in push order, one per pushed
 * sample, and call magcal_tracker_finish at the end of a log. */
typedef struct magcal_tracker magcal_tracker;

typedef enum magcal_tracker_method {
  MAGCAL_TRACKER_KALMAN = 0,
  MAGCAL_TRACKER_WINDOW = 1
} magcal_tracker_method;

/* A tracker applying `c` (copied: c may be freed afterwards; its azimuth
 * offset, if any, is not used), with an options handle of the
 * MAGCAL_OPTIONS_TRACKER family (NULL: the defaults; a calibration handle
 * here is MAGCAL_INVALID_ARGUMENT). */
MAGCAL_API magcal_status magcal_tracker_create_with(const magcal_calibration* c, const magcal_options* options,
                                                    magcal_tracker** out);

MAGCAL_API void magcal_tracker_free(magcal_tracker* t);
/* Pushes n raw samples (xy interleaved, 2n doubles) in order; out_roll_deg
 * gets n roll angles in degrees, (-180, 180], each with the centre current
 * when its sample arrived. A non-finite sample gives NaN and never enters
 * the estimate (not an error). out_roll_deg may alias xy. With smoothing
 * on, a push may allocate: on MAGCAL_OUT_OF_MEMORY the samples before the
 * failing one were pushed and their rolls written (an exception to the
 * rule that outputs are untouched on failure). */
MAGCAL_API magcal_status magcal_tracker_push(magcal_tracker* t, const double* xy, size_t n,
                                             double* out_roll_deg);
/* Current offset estimate in calibrated space (subtracted after K). */
MAGCAL_API magcal_status magcal_tracker_offset(const magcal_tracker* t, double offset[2]);
/* Centre updates since creation or the last reset (window: accepted refits;
 * kalman: samples that updated the filter); 0 for NULL. */
MAGCAL_API size_t magcal_tracker_refits(const magcal_tracker* t);
/* Where the last pushed sample's roll came from, by name (static storage;
 * NULL for NULL): "not_observable" (the fixed calibration: less than a turn
 * rolled since the start or the last reset), "recentring" (the re-estimated
 * centre), "residuals_large" or "residuals_correlated" (the fixed
 * calibration: the residuals say the tracker's model does not hold, above 2%
 * of the radius or not white). */
MAGCAL_API const char* magcal_tracker_state(const magcal_tracker* t);
/* Forgets the window or the filter state, the offset (back to 0) and the
 * update count; keeps the calibration and the options. With smoothing, the
 * samples pushed before are smoothed first and stay available. */
MAGCAL_API magcal_status magcal_tracker_reset(magcal_tracker* t);
/* Moves up to `cap` refined rolls (degrees, (-180, 180]; NaN where the
 * sample was not finite) into out_roll_deg, oldest first, and sets *count
 * to how many. Each pushed sample gets exactly one, later: those of the
 * last smooth_lag_deg to 1.5 smooth_lag_deg of roll wait until the carrier
 * has rolled on, or until magcal_tracker_finish. Refined rolls wait in the
 * tracker (8 bytes each) until taken, so take them after every push.
 * out_roll_deg may be NULL when cap is 0. With smoothing off, *count is 0. */
MAGCAL_API magcal_status magcal_tracker_smoothed(magcal_tracker* t, double* out_roll_deg, size_t cap,
                                                 size_t* count);
/* Refined rolls ready to be taken by magcal_tracker_smoothed; 0 for NULL. */
MAGCAL_API size_t magcal_tracker_smoothed_available(const magcal_tracker* t);
/* End of a log: smooths every sample pushed so far with the data there is
 * and makes all of their refined rolls available. Pushing may go on. */
MAGCAL_API magcal_status magcal_tracker_finish(magcal_tracker* t);

/* Smallest signed difference a - b of two angles in degrees, in [-180, 180). */
MAGCAL_API double magcal_angle_diff_deg(double a, double b);

/* ---- one ellipse ------------------------------------------------------- */
typedef struct magcal_ellipse {
  double centre[2];
  double Q[4];           /* (p - c)^T Q (p - c) = 1, row-major, symmetric */
  double semi_major, semi_minor, angle_deg;
  double conic[6];       /* A B C D E F of A x^2 + B xy + C y^2 + D x + E y + F = 0 */
  size_t used;
  double rms_algebraic;  /* dimensionless */
  double rms_geometric;  /* input units (Sampson distance) */
  int iterations;        /* geometric fit only */
} magcal_ellipse;

/* Fits one ellipse (fit_method MAGCAL_FIT_*) to n samples (n >= 5). */
MAGCAL_API magcal_status magcal_fit_ellipse(const double* xy, size_t n, int fit_method,
                                            magcal_ellipse* out);

/* ---- incremental text parser ------------------------------------------- */
typedef struct magcal_parser magcal_parser;

/* A column by header name (when the name is non-NULL and non-empty) or by
 * 0-based index (>= 0); neither: the parser's defaults (x/y and azimuth_deg
 * by name, else 2 columns = x,y and 3+ = azimuth,x,y). Names are copied. */
typedef struct magcal_parser_options {
  const char* x_name;       int x_index;
  const char* y_name;       int y_index;
  const char* azimuth_name; int azimuth_index;
  const char* time_name;    int time_index;
  char delimiter;           /* 0: detect */
  size_t max_line_length;   /* bytes; 16..1<<24 */
  size_t max_samples;       /* total samples before MAGCAL_LIMIT_EXCEEDED */
  size_t max_rejects_kept;  /* rejected lines kept in detail (all are counted) */
} magcal_parser_options;

typedef struct magcal_sample {
  double x, y;
  double azimuth_deg;  /* NaN without an azimuth column */
  double t;            /* NaN without a time column */
  uint64_t line;       /* 1-based source line */
} magcal_sample;

MAGCAL_API magcal_parser_options magcal_parser_default_options(void);
/* `options` may be NULL for the defaults. */
MAGCAL_API magcal_status magcal_parser_create(const magcal_parser_options* options,
                                              magcal_parser** out);
MAGCAL_API void magcal_parser_free(magcal_parser* p);
/* Parses n bytes split anywhere (n == 0 is a no-op). Bad lines are counted
 * and kept, not fatal; an error return means a limit was reached. Parsed
 * samples queue in the parser until taken. */
MAGCAL_API magcal_status magcal_parser_feed(magcal_parser* p, const char* bytes, size_t n);
/* Flushes a last line without a newline. */
MAGCAL_API magcal_status magcal_parser_finish(magcal_parser* p);
/* Moves up to cap queued samples (oldest first) into out; *n_out gets how many. */
MAGCAL_API magcal_status magcal_parser_take_samples(magcal_parser* p, magcal_sample* out,
                                                    size_t cap, size_t* n_out);
/* Samples queued, lines seen, lines rejected (all), rejected lines kept; 0 for NULL. */
MAGCAL_API size_t magcal_parser_pending(const magcal_parser* p);
MAGCAL_API uint64_t magcal_parser_lines(const magcal_parser* p);
MAGCAL_API uint64_t magcal_parser_rejected_count(const magcal_parser* p);
MAGCAL_API size_t magcal_parser_rejected_kept(const magcal_parser* p);
/* Details of kept rejected line `index`; message borrowed. Any out may be NULL. */
MAGCAL_API magcal_status magcal_parser_rejected(const magcal_parser* p, size_t index,
                                                uint64_t* line, magcal_status* reason,
                                                const char** message);
/* 1 when the input has an azimuth column, 0 otherwise (or not yet known). */
MAGCAL_API int magcal_parser_has_azimuth(const magcal_parser* p);
/* Forgets all input and queued samples; keeps the options. */
MAGCAL_API magcal_status magcal_parser_reset(magcal_parser* p);

/* What the parser has seen and detected, by id; ids are pinned, new ones
 * are only appended, so a program built against this header keeps working
 * against a newer library. The line counts add up:
 * LINES = SAMPLES + SKIPPED + UNSELECTED + HEADER + REJECTED, after every feed.
 * Returns -1 (and sets the last error) for a NULL parser or an unknown id. */
enum {
  MAGCAL_PARSER_LINES = 0,       /* lines seen */
  MAGCAL_PARSER_SAMPLES = 1,     /* lines that gave a sample */
  MAGCAL_PARSER_SKIPPED = 2,     /* blank lines, '#' comments and device lines (DEVICE_LINES) */
  MAGCAL_PARSER_HEADER = 3,      /* header lines (0 or 1) */
  MAGCAL_PARSER_REJECTED = 4,    /* rejected lines (same as magcal_parser_rejected_count) */
  MAGCAL_PARSER_DELIMITER = 5,   /* the delimiter byte in use; 0 until detected */
  MAGCAL_PARSER_FIELDS = 6,      /* fields per line; 0 until detected */
  MAGCAL_PARSER_X_COLUMN = 7,    /* 0-based columns used; -1 none or not yet known */
  MAGCAL_PARSER_Y_COLUMN = 8,
  MAGCAL_PARSER_AZIMUTH_COLUMN = 9,
  MAGCAL_PARSER_TIME_COLUMN = 10,
  MAGCAL_PARSER_CHECKSUMMED = 11, /* 1 once a data line carried a valid checksum */
  MAGCAL_PARSER_FORMAT_IN_USE = 12, /* MAGCAL_FORMAT_*: the option, or what AUTO detected (AUTO until a data line) */
  MAGCAL_PARSER_LABELS = 13,      /* distinct azimuth labels (text in the azimuth column); see magcal_parser_label */
  MAGCAL_PARSER_UNSELECTED = 14,  /* lines outside the row/time selection (not in SKIPPED since 0.3) */
  MAGCAL_PARSER_DEVICE_LINES = 15 /* of SKIPPED: device lines without a sample ("Uni:" in the raw format) */
};
MAGCAL_API int64_t magcal_parser_info(const magcal_parser* p, int id);

/* Parameters set by id after magcal_parser_create and before the first
 * feed (MAGCAL_INVALID_ARGUMENT afterwards, for an unknown id, or for a
 * value outside magcal_parser_param_bounds). */
enum {
  MAGCAL_PARSER_CHECKSUM = 0,
  MAGCAL_PARSER_FORMAT = 1,      /* MAGCAL_FORMAT_* */
  MAGCAL_PARSER_FIRST_LINE = 2,  /* rows: 1-based input line numbers, inclusive; 0 = open end */
  MAGCAL_PARSER_LAST_LINE = 3
};
/* Values of MAGCAL_PARSER_FORMAT (magcal::LineFormat): AUTO detects from
 * the first data line; CSV delimited columns; RAW MotionCal / SensorLab
 * "Raw:ax,ay,az,gx,gy,gz,mx,my,mz" lines (x, y default to mx, my; other
 * "Word:" lines such as "Uni:" are skipped); KEYVALUE "mx: 12 my: -40" or
 * "X=1,Y=2" pairs, the keys resolved like header names. */
enum { MAGCAL_FORMAT_AUTO = 0, MAGCAL_FORMAT_CSV = 1, MAGCAL_FORMAT_RAW = 2, MAGCAL_FORMAT_KEYVALUE = 3 };
/* Values of MAGCAL_PARSER_CHECKSUM: an NMEA-style "*hh" at the end of a
 * line, the XOR of the bytes before '*' (after a leading '$'). AUTO: checked
 * where present, and required on every data line once one had it. */
enum { MAGCAL_CHECKSUM_AUTO = 0, MAGCAL_CHECKSUM_REQUIRED = 1, MAGCAL_CHECKSUM_IGNORED = 2 };
MAGCAL_API magcal_status magcal_parser_set(magcal_parser* p, int param, int value);
MAGCAL_API magcal_status magcal_parser_param_bounds(int param, int* lowest, int* highest);
/* Time selection, before the first feed like magcal_parser_set: samples
 * whose time column lies outside [t_min, t_max] are counted as unselected
 * (MAGCAL_PARSER_UNSELECTED); +-INFINITY for an open end. A finite bound
 * needs a time column (feed fails with MAGCAL_INVALID_ARGUMENT otherwise). */
MAGCAL_API magcal_status magcal_parser_select_time(magcal_parser* p, double t_min, double t_max);
/* As magcal_parser_take_samples, with each sample's azimuth label index
 * (magcal_parser_label; -1 for a numeric azimuth) into label_out (cap
 * entries; may be NULL). A labelled sample's azimuth_deg is NaN. */
MAGCAL_API magcal_status magcal_parser_take_labelled(magcal_parser* p, magcal_sample* out, int32_t* label_out,
                                                     size_t cap, size_t* n_out);
/* As magcal_parser_take_labelled, into separate arrays (one per field, as
 * NumPy and other column stores keep them): sample i's x goes to
 * x[i * xy_stride] and y to y[i * xy_stride] (xy_stride 1: two plain arrays;
 * 2 with y = x + 1: the interleaved xy of magcal_calibrate_with and
 * magcal_apply), its azimuth_deg, t, line and label (-1 numeric) to [i] of
 * the arrays given; azimuth_deg, t, line and label may each be NULL. */
MAGCAL_API magcal_status magcal_parser_take_columns(magcal_parser* p, double* x, double* y, size_t xy_stride,
                                                    double* azimuth_deg, double* t, uint64_t* line,
                                                    int32_t* label, size_t cap, size_t* n_out);
/* Azimuth label `index` (0 .. MAGCAL_PARSER_LABELS - 1), borrowed until
 * magcal_parser_reset or _free; NULL out of range. */
MAGCAL_API const char* magcal_parser_label(const magcal_parser* p, size_t index);

/* ---- samples into sets, as `magcal calibrate` forms them ----------------
 * The core's grouping behind a handle, so a program with only dlopen needs
 * no rule of its own: MAGCAL_SETS_BY_AZIMUTH, one set per distinct azimuth
 * (a NaN azimuth counts as 0) or azimuth label, in order of first
 * appearance, rows of one azimuth need not be contiguous, more than 10000
 * distinct azimuths is MAGCAL_LIMIT_EXCEEDED naming the line; or
 * MAGCAL_SETS_BY_TURNS, one set per complete roll turn of an unlabelled log
 * (label "turn N", azimuth NaN), split at magcal_sets_finish (the
 * CLI's --sets turns: MAGCAL_NOT_ELLIPSE naming the rows for a log holding
 * several rotation planes). Feed with magcal_sets_add / _add_parser, then
 * magcal_sets_finish, then read or calibrate. A handle is not safe to use
 * from two threads at once; distinct handles are independent. Since 0.3. */
typedef struct magcal_sets magcal_sets;
enum { MAGCAL_SETS_BY_AZIMUTH = 0, MAGCAL_SETS_BY_TURNS = 1 };
/* A new, empty handle; `by` another value: MAGCAL_INVALID_ARGUMENT. */
MAGCAL_API magcal_status magcal_sets_create(int by, magcal_sets** out);
MAGCAL_API void magcal_sets_free(magcal_sets* s);
/* Adds n samples in columns, magcal_parser_take_columns' layout: sample i's
 * x at x[i * xy_stride], y at y[i * xy_stride]; azimuth_deg[i] (NULL: none,
 * one set at 0), line[i] (source line; NULL: 0), label[i] (-1 a numeric
 * azimuth, else a label index whose name magcal_sets_name_labels gives;
 * NULL: none). The arrays are read during the call only; untrusted values
 * are kept as they are (the calibration checks them). After
 * magcal_sets_finish: MAGCAL_INVALID_ARGUMENT. */
MAGCAL_API magcal_status magcal_sets_add(magcal_sets* s, const double* x, const double* y, size_t xy_stride,
                                         const double* azimuth_deg, const uint64_t* line, const int32_t* label,
                                         size_t n);
/* Moves every sample queued in the parser into the sets (the parser's
 * queue is emptied, as by magcal_parser_take_samples) and takes the label
 * names from it. */
MAGCAL_API magcal_status magcal_sets_add_parser(magcal_sets* s, magcal_parser* p);
/* The names of label indices 0 .. n-1 (copied), for samples added with
 * labels; a label with no name is called "label N". */
MAGCAL_API magcal_status magcal_sets_name_labels(magcal_sets* s, const char* const* names, size_t n);
/* Ends the input and forms the sets (by turns: splits the log here, with
 * split_turns' errors). Once only. */
MAGCAL_API magcal_status magcal_sets_finish(magcal_sets* s);
/* The number of sets; 0 before magcal_sets_finish or for NULL. */
MAGCAL_API size_t magcal_sets_count(const magcal_sets* s);
/* All sets concatenated in magcal_calibrate_with's layout, with each
 * sample's source line in the same order (any pointer may be NULL;
 * borrowed until the handle is freed). Before finish: MAGCAL_INVALID_ARGUMENT. */
MAGCAL_API magcal_status magcal_sets_data(const magcal_sets* s, const double** xy, const size_t** set_counts,
                                          const double** azimuths_deg, const uint64_t** lines, size_t* n_sets);
/* Set `index`'s label ("" for a numeric azimuth; borrowed), first and last
 * source line (0: not known); any out pointer may be NULL. */
MAGCAL_API magcal_status magcal_sets_info(const magcal_sets* s, size_t index, const char** label,
                                          uint64_t* first_line, uint64_t* last_line);
/* Calibrates the finished sets like magcal_calibrate_with, with each set's
 * label and rows, and, with a parser (may be NULL), its line counts (the
 * report's "input" group and the grade's share of rejected lines): the
 * report `magcal calibrate` gives for the same input and options. */
MAGCAL_API magcal_status magcal_calibrate_sets(const magcal_sets* s, const magcal_parser* p,
                                               const magcal_options* options, magcal_report** out);
/* The report as text, the bytes `magcal calibrate` prints (a title naming
 * `input`, "-" for standard input, then the report; input NULL: the report
 * alone), written like magcal_report_json. Numbers use the C library's
 * printf in the current LC_NUMERIC locale. */
MAGCAL_API magcal_status magcal_report_text(const magcal_report* r, const char* input, char* buf, size_t cap,
                                            size_t* needed);

/* ---- simulator ----------------------------------------------------------- */
typedef struct magcal_simulation magcal_simulation;

/* Mirrors magcal::SimOptions. azimuths_deg NULL with n_azimuths 0 means the
 * default 8 headings 0, 45, ..., 315; the array is copied. */
typedef struct magcal_sim_options {
  uint64_t seed;
  const double* azimuths_deg; size_t n_azimuths;
  int turns_per_azimuth, samples_per_turn;
  double sample_rate_hz, field_horizontal, field_vertical;
  double scale_x, scale_y, soft_iron_angle_deg, non_orthogonality_deg;
  double hard_iron[2], axial_coupling[2];
  double drift_per_turn, noise, quantisation, roll_rate_variation, coverage_deg;
  double outlier_fraction, outlier_magnitude, saturation, start_roll_deg;
} magcal_sim_options;

typedef struct magcal_sim_truth {
  double S[4], K[4];  /* sensitivity and its inverse, row-major */
  double b[2], m[2], n[2];
} magcal_sim_truth;

/* One set; pointers borrowed from the simulation. */
typedef struct magcal_sim_set {
  double azimuth_deg;
  size_t count;
  const double* xy;             /* 2*count */
  const double* t_s;            /* count */
  const double* true_roll_deg;  /* count */
  double true_radius;
} magcal_sim_set;

MAGCAL_API magcal_sim_options magcal_sim_default_options(void);
/* Deterministic for given options on every platform. */
MAGCAL_API magcal_status magcal_simulate(const magcal_sim_options* options,
                                         magcal_simulation** out);
MAGCAL_API void magcal_simulation_free(magcal_simulation* s);
MAGCAL_API size_t magcal_simulation_set_count(const magcal_simulation* s);
MAGCAL_API magcal_status magcal_simulation_set(const magcal_simulation* s, size_t index,
                                               magcal_sim_set* out);
/* All sets concatenated in the layout magcal_calibrate takes (borrowed). */
MAGCAL_API magcal_status magcal_simulation_data(const magcal_simulation* s, const double** xy,
                                                const size_t** set_counts,
                                                const double** azimuths_deg, size_t* n_sets);
MAGCAL_API magcal_status magcal_simulation_truth(const magcal_simulation* s,
                                                 magcal_sim_truth* out);



/* ---- many captures at once --------------------------------------------- */
/* The outcome of magcal_calibrate_many: per capture a status, a message and
 * a report. Free with magcal_batch_free. Since 0.3. */
typedef struct magcal_batch magcal_batch;

/* Calibrates n captures with the same options (NULL: the defaults) on up to
 * `jobs` threads started and joined within the call (0: the machine's cores,
 * 1: the calling thread). Capture i is the arguments of
 * magcal_calibrate_with: xy[i] (interleaved x,y), n_points[i] samples in
 * n_sets[i] sets of set_counts[i][k] samples at azimuths_deg[i][k] degrees;
 * the arrays are only read, during the call. Each capture runs on one
 * thread and its report is the one magcal_calibrate_with gives, whatever
 * `jobs` (a capture of 20,000 samples or more may also use the library's
 * own threads, magcal_set_worker_threads). A capture that fails does not
 * stop the others: its status and message are in the batch. Returns
 * MAGCAL_OK once every capture was tried (read each with
 * magcal_batch_result), MAGCAL_INVALID_ARGUMENT for a NULL out, a NULL
 * array with n > 0 or tracker options, MAGCAL_OUT_OF_MEMORY. Thread safe.
 * Since 0.3. */
MAGCAL_API magcal_status magcal_calibrate_many(size_t n, const double* const* xy, const size_t* n_points,
                                               const size_t* const* set_counts, const double* const* azimuths_deg,
                                               const size_t* n_sets, const magcal_options* options, unsigned jobs,
                                               magcal_batch** out);
/* Capture i's status and message ("" when it succeeded; static until the
 * batch is freed); status or message may be NULL. i out of range:
 * MAGCAL_INVALID_ARGUMENT. Since 0.3. */
MAGCAL_API magcal_status magcal_batch_result(const magcal_batch* b, size_t i, magcal_status* status,
                                             const char** message);
/* Moves capture i's report to the caller, who frees it with
 * magcal_report_free. A capture that failed, or whose report was taken
 * already, gives *out NULL and MAGCAL_INVALID_ARGUMENT. Since 0.3. */
MAGCAL_API magcal_status magcal_batch_take_report(magcal_batch* b, size_t i, magcal_report** out);
/* Frees the batch and the reports not taken; NULL is accepted. Since 0.3. */
MAGCAL_API void magcal_batch_free(magcal_batch* b);

/* ---- verification against a reference angle ------------------------------
 * magcal_verify compares the calibrated roll (magcal_apply's) with a
 * reference angle per sample (an encoder, a turntable's index, a gyro
 * integral): error = calibrated roll - reference, wrapped to (-180, 180]
 * degrees; per azimuth and overall the mean offset, RMS and largest error
 * after the zero, and raw; the deviation card (the errors in bins of
 * calibrated roll); the deviation coefficients A + B sin r + C cos r +
 * D sin 2r + E cos 2r; and, with time stamps and a roll rate that varies,
 * the reference's lag behind the magnetometer with its standard error and
 * the errors with the lag removed (docs/usage.md, "magcal verify").
 *
 * Inputs (caller-owned, read during the call only): xy, n interleaved raw
 * samples (input units); azimuths_deg (NULL: none), n headings in degrees,
 * which group the samples into sets and, for a calibration with an azimuth
 * offset, are its heading; reference, n values, in degrees after
 * reference_scale; times (NULL: none), n time stamps in any unit (the lag is
 * reported in it), increasing within each set. Options by name, as
 * n_options pairs (option_names[k], option_values[k]): "reference_scale"
 * (reference deg = scale * value + offset; default 1, finite, not 0),
 * "reference_offset_deg" (default 0), "zero" (0 the overall mean offset
 * removed, the default; 1 each azimuth's; 2 none), "bins" (deviation card
 * bins, [1, 3600], default 12), "heading_deg" (overrides azimuths_deg for an
 * azimuth offset; NaN: the azimuths), "fit_correction" (1: fit a deviation
 * correction, harmonics of the calibrated roll whose order 2..8 has the
 * smallest held-out RMS, none where order 0 (no correction) predicts the
 * held-out samples better; fields "correction.*"). Untrusted input: any value may be NaN,
 * infinite or huge; a sample whose roll or reference is not finite is
 * skipped and counted ("skipped", "reference_not_finite"), a time stamp that
 * is not finite is left out of the lag ("lag.time_skipped"). An unknown
 * option, a value out of range, a bad calibration, a NULL array with n > 0:
 * MAGCAL_INVALID_ARGUMENT (or the calibration's status) naming it; no
 * usable sample: MAGCAL_TOO_FEW_SAMPLES. On success *out is a new handle
 * (free with magcal_verification_free); on failure NULL. Thread safe
 * (stateless); a handle is read-only after creation and may be read from
 * several threads. */
typedef struct magcal_verification magcal_verification;
MAGCAL_API magcal_status magcal_verify(const magcal_calibration* c, const double* xy, size_t n,
                                       const double* azimuths_deg, const double* reference, const double* times,
                                       const char* const* option_names, const double* option_values,
                                       size_t n_options, magcal_verification** out);
MAGCAL_API void magcal_verification_free(magcal_verification* v);
/* A new calibration: `c` with the correction `v` fitted (magcal_verify with
 * the option fit_correction) as its roll correction. MAGCAL_INVALID_ARGUMENT
 * naming why when none was fitted or `c` has one already. Since 0.3. */
MAGCAL_API magcal_status magcal_calibration_corrected(const magcal_calibration* c, const magcal_verification* v,
                                                      magcal_calibration** out);
/* One numeric field by its dotted name (the JSON's keys in snake_case):
 * "samples", "overall.rms_deg", "lag.lag", "lag.standard_error",
 * "lag.removed.rms_deg", "coefficients.B", "lag.determined" (1/0), each
 * with entry MAGCAL_WHOLE; a list's name ("azimuths", "card") gives its
 * entry count (entry MAGCAL_WHOLE), and its members ("azimuths.azimuth_deg",
 * "card.mean_deg") take the entry's index in `entry`, as magcal_report_field
 * addresses a report's. Degrees unless the name says otherwise; the lag in
 * the time stamps' unit. NaN for a value not computed or null (an
 * undetermined lag, absent coefficients, an unknown azimuth). An unknown
 * name, a group's name, a text field, an index for a field that has one
 * value, MAGCAL_WHOLE for a list's member or an entry out of range:
 * MAGCAL_INVALID_ARGUMENT, the message naming the way to ask. */
MAGCAL_API magcal_status magcal_verification_field(const magcal_verification* v, const char* name, size_t entry,
                                                   double* value);
/* A text field ("zero", "lag.reason"; "" when null) written like
 * magcal_report_json (buf NULL and cap 0 ask for *needed). */
MAGCAL_API magcal_status magcal_verification_field_text(const magcal_verification* v, const char* name, char* buf,
                                                        size_t cap, size_t* needed);
/* Per input sample, the calibrated roll and its error, degrees (NaN where
 * skipped): arrays of *n values owned by the handle, valid until it is freed. */
MAGCAL_API magcal_status magcal_verification_samples(const magcal_verification* v, const double** roll_deg,
                                                     const double** error_deg, size_t* n);
/* `magcal verify`'s text report (json 0) or JSON (json 1), the bytes the
 * CLIs print, naming `input` and `reference` (either may be NULL: ""); written
 * like magcal_report_json. */
MAGCAL_API magcal_status magcal_verification_report(const magcal_verification* v, int json, const char* input,
                                                    const char* reference, char* buf, size_t cap, size_t* needed);

/* ---- parser columns and the simulator by name --------------------------- */
/* The parser's column for `role` ("x", "y", "azimuth", "time") by header
 * name (name non-NULL and non-empty; copied) or 0-based index (index >= 0);
 * neither (NULL and -1) back to the default. Like magcal_parser_set: after
 * magcal_parser_create, before the first feed, otherwise or for an unknown
 * role MAGCAL_INVALID_ARGUMENT naming it. */
MAGCAL_API magcal_status magcal_parser_set_column(magcal_parser* p, const char* role, const char* name, int index);
/* The delimiter byte (0: detect from the first line); one that cannot
 * separate numbers (a digit, '.', '-', '#', '*', ...) is refused. */
MAGCAL_API magcal_status magcal_parser_set_delimiter(magcal_parser* p, int delimiter);
/* magcal_simulate with options by name, n_options pairs (names[k],
 * values[k]), over magcal::SimOptions' defaults: "seed" (an integer),
 * "turns_per_azimuth", "samples_per_turn", "sample_rate_hz",
 * "field_horizontal", "field_vertical", "scale_x", "scale_y",
 * "soft_iron_angle_deg", "non_orthogonality_deg", "hard_iron_x",
 * "hard_iron_y", "axial_coupling_x", "axial_coupling_y", "drift_per_turn",
 * "noise", "quantisation", "roll_rate_variation", "coverage_deg",
 * "outlier_fraction", "outlier_magnitude", "saturation", "start_roll_deg",
 * "noise_correlation", "wobble_deg", "pauses_per_turn", "pause_fraction",
 * "distortion_deg", "temperature_drift_pct", "xy_skew" (units and ranges:
 * core/include/magcal/simulator.hpp); azimuths_deg NULL with n_azimuths 0:
 * the default 8 headings. Arrays are read during the call only. An unknown
 * name or a value out of range: MAGCAL_INVALID_ARGUMENT naming it. Free the
 * result with magcal_simulation_free; thread safe (no shared state). */
MAGCAL_API magcal_status magcal_simulate_with(const char* const* names, const double* values, size_t n_options,
                                              const double* azimuths_deg, size_t n_azimuths,
                                              magcal_simulation** out);
/* A simulation's numbers by name, copied into values (the first cap of
 * them; *count gets how many there are): "t_s" (seconds) and "true_roll_deg"
 * per sample over all sets in magcal_simulation_data's order, "true_radius"
 * per set (field units), "truth.S" and "truth.K" (4, row-major), "truth.b",
 * "truth.m", "truth.n" (2, input units). Unknown name: MAGCAL_INVALID_ARGUMENT. */
MAGCAL_API magcal_status magcal_simulation_field(const magcal_simulation* s, const char* name, double* values,
                                                 size_t cap, size_t* count);

/* ---- device protocol --------------------------------------------------- */
/* Storing a calibration on a device over a byte link (docs/device-protocol.md,
 * core/include/magcal/device_protocol.hpp): the host's half of the magcal
 * line protocol, version 1, and MotionCal's 68-byte packet. The bytes are
 * the ones tests/data/device-protocol.golden pins and
 * examples/firmware/magcal_receiver.c reads. Plain functions of their
 * arguments: thread safe, no handle, nothing to free; every array is
 * caller-owned and read or written during the call only. Text out is
 * written like magcal_report_json (buf NULL and cap 0 ask for *needed). */

/* Longest line (bytes, without '\n') a receiver accepts; a calibration id's
 * room with its NUL; a CRC's room (8 hex digits and NUL). */
#define MAGCAL_DEVICE_LINE_MAX 400
#define MAGCAL_DEVICE_ID_CAP 33
#define MAGCAL_DEVICE_CRC_CAP 9

/* CRC-32 (IEEE 802.3: reflected 0xEDB88320, init and xorout 0xFFFFFFFF) and
 * CRC-16 as Adafruit_Sensor_Calibration computes it (CRC-16/MODBUS) of n
 * bytes (data may be NULL when n is 0). */
MAGCAL_API uint32_t magcal_device_crc32(const unsigned char* data, size_t n);
MAGCAL_API uint16_t magcal_device_crc16(const unsigned char* data, size_t n);
/* The SET line that stores h = K (h_m - b(psi)) on a device, with its '\n':
 * K (4, row-major), b (2, input unit), offset_mn NULL for no azimuth offset
 * or {m0, m1, n0, n1} (b(psi) = b + m cos psi + n sin psi). id NULL or "":
 * the calibration's default id (CRC-32 of its numbers, 8 hex digits), else
 * 1 to 32 of [A-Za-z0-9._-]. id_out (MAGCAL_DEVICE_ID_CAP bytes) and crc_out
 * (MAGCAL_DEVICE_CRC_CAP: the line's CRC, the one the device's ACK names)
 * receive NUL-terminated text and may be NULL. A value not finite, K
 * singular, a bad id: MAGCAL_INVALID_ARGUMENT naming it. */
MAGCAL_API magcal_status magcal_device_encode_set(const double K[4], const double b[2], const double* offset_mn,
                                                  const char* id, char* line, size_t cap, size_t* needed,
                                                  char* id_out, char* crc_out);
/* Protocol version 2 (docs/device-protocol.md): the SET line of calibration
 * `c`, with its roll correction in version 2. version 0: the core's choice
 * for a device that speaks device_version (0 not known, 1 or 2): 2 when `c`
 * has a correction and the device is not known to speak only 1, else 1;
 * version 1 or 2 forces it (1 leaves the correction out). The version
 * written goes to *version_out (may be NULL); id, line, id_out and crc_out
 * as magcal_device_encode_set's. A correction beyond the core's limits:
 * MAGCAL_INVALID_ARGUMENT (or MAGCAL_NON_FINITE) naming the term. */
MAGCAL_API magcal_status magcal_device_encode_calibration(const magcal_calibration* c, const char* id, int version,
                                                          int device_version, char* line, size_t cap, size_t* needed,
                                                          char* id_out, char* crc_out, int* version_out);
/* After the device answered NAK `code` to a SET sent in sent_version, to a
 * device that speaks device_version (0 not known): *retry_v1 1 when the host
 * should send the same calibration again in version 1 (the correction, of
 * correction_order terms, then stays on the host), and the sentence saying
 * so for the user into note (written like magcal_report_json; may be NULL
 * with cap 0). The one rule every host follows (the CLIs, the page, Python). */
MAGCAL_API magcal_status magcal_device_fallback_after_nak(int sent_version, int device_version, const char* code,
                                                          int correction_order, int* retry_v1, char* note, size_t cap,
                                                          size_t* needed);
/* The GET line (the read-back request), with its '\n'. */
MAGCAL_API magcal_status magcal_device_encode_get(char* line, size_t cap, size_t* needed);
/* Reads one line a device sent (len bytes, with or without "\r\n"; any
 * bytes: untrusted). A magcal message: MAGCAL_OK, *n_fields its field count
 * with the verb first ("ACK", "NAK", "CAL", ...), and the first cap of them
 * as byte ranges of `line`, starts[i] and lengths[i] (both may be NULL with
 * cap 0). A line that is not a magcal message (the device's own output):
 * MAGCAL_OK with *n_fields 0. A magcal line that is broken (checksum, frame,
 * version, length): MAGCAL_PARSE_ERROR, magcal_last_error saying what. */
MAGCAL_API magcal_status magcal_device_parse_line(const char* line, size_t len, size_t* starts, size_t* lengths,
                                                  size_t cap, size_t* n_fields);
/* What a NAK code means ("CRC", "FORMAT", "VERSION", "LENGTH", "VALUE",
 * "VERB", "EMPTY"): static text, or NULL for a code this library does not know. */
MAGCAL_API const char* magcal_device_nak_meaning(const char* code);
/* Compares a device's read-back (reply: its CAL line) with the SET line that
 * was sent (set_line, as magcal_device_encode_set wrote it): id, packet CRC
 * and the 11 numbers within float precision (|got - sent| <= 2^-23 |sent| +
 * FLT_MIN: a device may store float). *matches 1 when all agree, else 0 and
 * the problems, one per line, into problems (written like
 * magcal_report_json; may be NULL with cap 0). values (11, may be NULL)
 * receives the numbers read back (NaN where unreadable). A set_line that is
 * not a SET line: MAGCAL_INVALID_ARGUMENT; a reply that is not a CAL line is
 * a mismatch, not an error. */
MAGCAL_API magcal_status magcal_device_check_readback(const char* set_line, size_t set_len, const char* reply,
                                                      size_t reply_len, int* matches, double* values,
                                                      char* problems, size_t cap, size_t* needed);
/* K and b as MotionCal's 68-byte packet into out: 0x75 0x54, 16 float32
 * little endian, CRC-16; soft iron S of K = R S (R a rotation, whose angle
 * goes to *dropped_rotation_deg, may be NULL), field_strength (finite, > 0,
 * e.g. the report's output radius). The packet has no field for an azimuth
 * offset: offset_mn (as magcal_device_encode_set's) must be NULL, else
 * MAGCAL_INVALID_ARGUMENT saying so. */
MAGCAL_API magcal_status magcal_device_encode_motioncal(const double K[4], const double b[2], const double* offset_mn,
                                                        double field_strength, unsigned char out[68],
                                                        double* dropped_rotation_deg);

/* ---- the 0.2 generation (frozen): option structs, one getter per figure */
#include "magcal_compat_0_2.h"

#ifdef __cplusplus
}
#endif

#endif /* MAGCAL_H */
