"""The one place that mirrors the C ABI (capi/include/magcal.h): struct
layouts and function prototypes. The option structs are passed by pointer
here but returned by value from the *_default_options() calls, so a change
to a struct in the header must be repeated here (the tests compare the
defaults read through these mirrors with the header's documented ones)."""
import ctypes as C
import os

c_double_p = C.POINTER(C.c_double)
c_size_p = C.POINTER(C.c_size_t)

STATUS_NAMES = (
    "OK", "INVALID_ARGUMENT", "TOO_FEW_SAMPLES", "NON_FINITE", "DEGENERATE", "NOT_ELLIPSE",
    "INSUFFICIENT_COVERAGE", "SINGULAR", "SIZE_MISMATCH", "PARSE_ERROR", "LINE_TOO_LONG",
    "LIMIT_EXCEEDED", "SCHEMA_ERROR", "NO_CONVERGENCE", "OUT_OF_MEMORY", "INTERNAL",
)

METHODS = {"mse": 0, "traditional": 1, "joint": 2}
FITS = {"lsq": 0, "direct": 1, "taubin": 2, "geometric": 3, "lsq_origin": 4}


class CalibrationOptions(C.Structure):
    _fields_ = [("method", C.c_int), ("fit", C.c_int), ("k_form", C.c_int), ("radius", C.c_int),
                ("reference_radius", C.c_double), ("bias", C.c_int), ("min_coverage_deg", C.c_double),
                ("reject_outliers", C.c_int), ("outlier_sigma", C.c_double), ("exclude_saturated", C.c_int),
                ("saturation_low", C.c_double), ("saturation_high", C.c_double),
                ("max_iterations", C.c_int), ("compute_uncertainty", C.c_int)]


class TrackerOptions(C.Structure):
    _fields_ = [("max_window", C.c_size_t), ("refit_sweep_deg", C.c_double), ("min_arc_deg", C.c_double),
                ("smoothing", C.c_double), ("window_deg", C.c_double), ("predict_drift", C.c_int),
                ("method", C.c_int), ("drift_per_turn", C.c_double), ("noise", C.c_double),
                ("gate_sigma", C.c_double), ("smooth_lag_deg", C.c_double), ("smooth_max_samples", C.c_size_t)]


class Sample(C.Structure):
    _fields_ = [("x", C.c_double), ("y", C.c_double), ("azimuth_deg", C.c_double), ("t", C.c_double),
                ("line", C.c_uint64)]


def _find_library():
    """The libmagcal.so shipped in the wheel, else $MAGCAL_LIB."""
    env = os.environ.get("MAGCAL_LIB")
    if env:
        return env
    here = os.path.dirname(os.path.abspath(__file__))
    for name in sorted(os.listdir(here)):
        if name.startswith("libmagcal.so"):
            return os.path.join(here, name)
    raise OSError("libmagcal.so is not in the package and MAGCAL_LIB is not set")


def load():
    lib = C.CDLL(_find_library())
    P = C.c_void_p
    sigs = {
        "magcal_version": (C.c_char_p, []),
        "magcal_status_string": (C.c_char_p, [C.c_int]),
        "magcal_last_error": (C.c_char_p, []),
        "magcal_calibration_default_options": (CalibrationOptions, []),
        "magcal_document_options": (CalibrationOptions, []),
        "magcal_calibrate_checked": (C.c_int, [c_double_p, C.c_size_t, c_size_p, c_double_p, C.c_size_t,
                                               C.POINTER(CalibrationOptions), C.POINTER(P)]),
        "magcal_report_free": (None, [P]),
        "magcal_report_K": (C.c_int, [P, c_double_p]),
        "magcal_report_b": (C.c_int, [P, c_double_p]),
        "magcal_report_quality_grade": (C.c_char, [P]),
        "magcal_report_predicted_roll": (C.c_int, [P, c_double_p]),
        "magcal_report_json": (C.c_int, [P, C.c_char_p, C.c_size_t, c_size_p]),
        "magcal_calibration_from_report": (C.c_int, [P, C.POINTER(P)]),
        "magcal_calibration_create": (C.c_int, [c_double_p, c_double_p, C.POINTER(P)]),
        "magcal_calibration_from_json": (C.c_int, [C.c_char_p, C.c_size_t, C.POINTER(P)]),
        "magcal_calibration_json": (C.c_int, [P, C.c_char_p, C.c_size_t, c_size_p]),
        "magcal_calibration_free": (None, [P]),
        "magcal_calibration_get": (C.c_int, [P, c_double_p, c_double_p, P]),
        "magcal_apply": (C.c_int, [P, c_double_p, C.c_size_t, c_double_p, c_double_p, C.c_double]),
        "magcal_tracker_default_options": (TrackerOptions, []),
        "magcal_tracker_create": (C.c_int, [P, C.POINTER(TrackerOptions), C.POINTER(P)]),
        "magcal_tracker_free": (None, [P]),
        "magcal_tracker_push": (C.c_int, [P, c_double_p, C.c_size_t, c_double_p]),
        "magcal_tracker_offset": (C.c_int, [P, c_double_p]),
        "magcal_parser_create": (C.c_int, [P, C.POINTER(P)]),
        "magcal_parser_free": (None, [P]),
        # bytes or an address (the package feeds blocks of a buffer in place)
        "magcal_parser_feed": (C.c_int, [P, P, C.c_size_t]),
        "magcal_parser_finish": (C.c_int, [P]),
        "magcal_parser_take_samples": (C.c_int, [P, C.POINTER(Sample), C.c_size_t, c_size_p]),
        "magcal_parser_pending": (C.c_size_t, [P]),
        "magcal_parser_lines": (C.c_uint64, [P]),
        "magcal_parser_rejected_count": (C.c_uint64, [P]),
        "magcal_parser_rejected_kept": (C.c_size_t, [P]),
        "magcal_parser_rejected": (C.c_int, [P, C.c_size_t, C.POINTER(C.c_uint64), C.POINTER(C.c_int),
                                             C.POINTER(C.c_char_p)]),
        "magcal_parser_info": (C.c_int64, [P, C.c_int]),
        "magcal_parser_label": (C.c_char_p, [P, C.c_size_t]),
        # x, y, xy_stride, azimuth_deg, t, line, label, cap, n_out (addresses: columns taken in place)
        "magcal_parser_take_columns": (C.c_int, [P, P, P, C.c_size_t, P, P, P, P, C.c_size_t, c_size_p]),
    }
    for name, (res, args) in sigs.items():
        f = getattr(lib, name)
        f.restype = res
        f.argtypes = args
    return lib
