"""The function prototypes of the C ABI (capi/include/magcal.h) the package
calls, and the library's loader. No C struct is mirrored here: options go
through magcal_options handles by parameter name (magcal_param_id), report
values are read by their JSON names (magcal_report_field), and parsed samples
arrive in NumPy columns (magcal_parser_take_columns), so every call takes
handles, numbers, strings and arrays, and a library that grows a struct or
an option cannot be misread by an older copy of this file."""
import ctypes as C
import os

c_double_p = C.POINTER(C.c_double)
c_size_p = C.POINTER(C.c_size_t)

# magcal_report_field's azimuth for a calibration-wide field (MAGCAL_WHOLE, SIZE_MAX).
WHOLE = C.c_size_t(-1).value

# magcal_options_create presets (pinned numbers of the header's enum).
OPTIONS_DEFAULT, OPTIONS_DOCUMENT, OPTIONS_TRACKER = 0, 1, 2


def _find_library() -> str:
    """The libmagcal.so shipped in the wheel, else $MAGCAL_LIB."""
    env = os.environ.get("MAGCAL_LIB")
    if env:
        return env
    here = os.path.dirname(os.path.abspath(__file__))
    for name in sorted(os.listdir(here)):
        if name.startswith("libmagcal.so"):
            return os.path.join(here, name)
    raise OSError("libmagcal.so is not in the package and MAGCAL_LIB is not set")


def load() -> C.CDLL:
    lib = C.CDLL(_find_library())
    P = C.c_void_p
    sigs = {
        "magcal_version": (C.c_char_p, []),
        "magcal_set_worker_threads": (C.c_uint, [C.c_uint]),
        "magcal_status_string": (C.c_char_p, [C.c_int]),
        "magcal_last_error": (C.c_char_p, []),
        "magcal_options_create": (C.c_int, [C.c_int, C.POINTER(P)]),
        "magcal_options_free": (None, [P]),
        "magcal_options_set": (C.c_int, [P, C.c_int, C.c_double]),
        "magcal_options_get": (C.c_int, [P, C.c_int, c_double_p]),
        "magcal_param_bounds": (C.c_int, [C.c_int, c_double_p, c_double_p]),
        "magcal_param_name": (C.c_char_p, [C.c_int]),
        "magcal_param_value_name": (C.c_char_p, [C.c_int, C.c_int]),
        "magcal_param_id": (C.c_int, [C.c_int, C.c_char_p]),
        "magcal_param_choice": (C.c_int, [C.c_int, C.c_char_p, C.POINTER(C.c_int)]),
        # xy, n_points, set_counts, azimuths_deg, n_sets, options, out
        "magcal_calibrate_with": (C.c_int, [c_double_p, C.c_size_t, c_size_p, c_double_p, C.c_size_t, P,
                                            C.POINTER(P)]),
        # n, xy[], n_points[], set_counts[], azimuths_deg[], n_sets[], options, jobs, out: arrays of
        # pointers, one per capture (no struct)
        "magcal_calibrate_many": (C.c_int, [C.c_size_t, C.POINTER(c_double_p), c_size_p, C.POINTER(c_size_p),
                                            C.POINTER(c_double_p), c_size_p, P, C.c_uint, C.POINTER(P)]),
        "magcal_batch_result": (C.c_int, [P, C.c_size_t, C.POINTER(C.c_int), C.POINTER(C.c_char_p)]),
        "magcal_batch_take_report": (C.c_int, [P, C.c_size_t, C.POINTER(P)]),
        "magcal_batch_free": (None, [P]),
        "magcal_report_free": (None, [P]),
        "magcal_report_json": (C.c_int, [P, C.c_char_p, C.c_size_t, c_size_p]),
        # report, input (NULL: no title), buf, cap, needed
        "magcal_report_text": (C.c_int, [P, C.c_char_p, C.c_char_p, C.c_size_t, c_size_p]),
        # report, name, azimuth, values, cap, count
        "magcal_report_field": (C.c_int, [P, C.c_char_p, C.c_size_t, c_double_p, C.c_size_t, c_size_p]),
        # report, name, azimuth, item, buf, cap, needed
        "magcal_report_field_text": (C.c_int, [P, C.c_char_p, C.c_size_t, C.c_size_t, C.c_char_p, C.c_size_t,
                                               c_size_p]),
        "magcal_calibration_from_report": (C.c_int, [P, C.POINTER(P)]),
        "magcal_calibration_create": (C.c_int, [c_double_p, c_double_p, C.POINTER(P)]),
        "magcal_calibration_from_json": (C.c_int, [C.c_char_p, C.c_size_t, C.POINTER(P)]),
        "magcal_calibration_corrected": (C.c_int, [P, P, C.POINTER(P)]),
        "magcal_calibration_correction": (C.c_int, [P, C.POINTER(C.c_int), c_double_p, c_double_p, c_double_p]),
        "magcal_calibration_json": (C.c_int, [P, C.c_char_p, C.c_size_t, c_size_p]),
        "magcal_calibration_free": (None, [P]),
        # K, b, azimuth offset (a struct: always NULL here)
        "magcal_calibration_get": (C.c_int, [P, c_double_p, c_double_p, P]),
        "magcal_apply": (C.c_int, [P, c_double_p, C.c_size_t, c_double_p, c_double_p, C.c_double]),
        "magcal_tracker_create_with": (C.c_int, [P, P, C.POINTER(P)]),
        "magcal_tracker_free": (None, [P]),
        "magcal_tracker_push": (C.c_int, [P, c_double_p, C.c_size_t, c_double_p]),
        "magcal_tracker_offset": (C.c_int, [P, c_double_p]),
        "magcal_tracker_smoothed": (C.c_int, [P, c_double_p, C.c_size_t, c_size_p]),
        "magcal_tracker_smoothed_available": (C.c_size_t, [P]),
        "magcal_tracker_finish": (C.c_int, [P]),
        # The parser's options struct is never passed: NULL gives the defaults.
        "magcal_parser_create": (C.c_int, [P, C.POINTER(P)]),
        "magcal_parser_free": (None, [P]),
        # bytes or an address (the package feeds blocks of a buffer in place)
        "magcal_parser_feed": (C.c_int, [P, P, C.c_size_t]),
        "magcal_parser_finish": (C.c_int, [P]),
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
        # calibration, xy, n, azimuths_deg, reference, times, option_names, option_values, n_options, out
        "magcal_verify": (C.c_int, [P, c_double_p, C.c_size_t, c_double_p, c_double_p, c_double_p,
                                    C.POINTER(C.c_char_p), c_double_p, C.c_size_t, C.POINTER(P)]),
        "magcal_verification_free": (None, [P]),
        # The core's grouping (magcal_sets): by, out / columns as magcal_parser_take_columns gives them
        "magcal_sets_create": (C.c_int, [C.c_int, C.POINTER(P)]),
        "magcal_sets_free": (None, [P]),
        # sets, x, y, xy_stride, azimuth_deg, line, label, n (addresses of NumPy columns)
        "magcal_sets_add": (C.c_int, [P, P, P, C.c_size_t, P, P, P, C.c_size_t]),
        "magcal_sets_name_labels": (C.c_int, [P, C.POINTER(C.c_char_p), C.c_size_t]),
        "magcal_sets_finish": (C.c_int, [P]),
        "magcal_sets_count": (C.c_size_t, [P]),
        # sets, xy, set_counts, azimuths_deg, lines, n_sets
        "magcal_sets_data": (C.c_int, [P, C.POINTER(c_double_p), C.POINTER(c_size_p), C.POINTER(c_double_p),
                                       C.POINTER(C.POINTER(C.c_uint64)), c_size_p]),
        "magcal_sets_info": (C.c_int, [P, C.c_size_t, C.POINTER(C.c_char_p), C.POINTER(C.c_uint64),
                                       C.POINTER(C.c_uint64)]),
        "magcal_verification_field": (C.c_int, [P, C.c_char_p, C.c_size_t, c_double_p]),
        "magcal_verification_field_text": (C.c_int, [P, C.c_char_p, C.c_char_p, C.c_size_t, c_size_p]),
        "magcal_verification_samples": (C.c_int, [P, C.POINTER(c_double_p), C.POINTER(c_double_p), c_size_p]),
        # verification, json, input, reference, buf, cap, needed
        "magcal_verification_report": (C.c_int, [P, C.c_int, C.c_char_p, C.c_char_p, C.c_char_p, C.c_size_t,
                                                 c_size_p]),
        # Parser options by name / id, before the first feed.
        "magcal_parser_set": (C.c_int, [P, C.c_int, C.c_int]),
        "magcal_parser_select_time": (C.c_int, [P, C.c_double, C.c_double]),
        "magcal_parser_set_column": (C.c_int, [P, C.c_char_p, C.c_char_p, C.c_int]),
        "magcal_parser_set_delimiter": (C.c_int, [P, C.c_int]),
        # names, values, n_options, azimuths_deg, n_azimuths, out
        "magcal_simulate_with": (C.c_int, [C.POINTER(C.c_char_p), c_double_p, C.c_size_t, c_double_p, C.c_size_t,
                                           C.POINTER(P)]),
        "magcal_simulation_free": (None, [P]),
        # simulation, xy, set_counts, azimuths_deg, n_sets (borrowed pointers)
        "magcal_simulation_data": (C.c_int, [P, C.POINTER(c_double_p), C.POINTER(c_size_p), C.POINTER(c_double_p),
                                             c_size_p]),
        "magcal_simulation_field": (C.c_int, [P, C.c_char_p, c_double_p, C.c_size_t, c_size_p]),
        # xy, n, lines, turn_of_sample, n_turns
        # The device protocol: bytes and doubles only.
        "magcal_device_crc32": (C.c_uint32, [C.c_char_p, C.c_size_t]),
        "magcal_device_crc16": (C.c_uint16, [C.c_char_p, C.c_size_t]),
        # K, b, offset_mn, id, line, cap, needed, id_out, crc_out
        "magcal_device_encode_set": (C.c_int, [c_double_p, c_double_p, c_double_p, C.c_char_p, C.c_char_p,
                                               C.c_size_t, c_size_p, C.c_char_p, C.c_char_p]),
        # calibration, id, version, device_version, line, cap, needed, id_out, crc_out, version_out
        "magcal_device_encode_calibration": (C.c_int, [C.c_void_p, C.c_char_p, C.c_int, C.c_int, C.c_char_p,
                                                       C.c_size_t, c_size_p, C.c_char_p, C.c_char_p,
                                                       C.POINTER(C.c_int)]),
        # sent_version, device_version, code, correction_order, retry_v1, note, cap, needed
        "magcal_device_fallback_after_nak": (C.c_int, [C.c_int, C.c_int, C.c_char_p, C.c_int, C.POINTER(C.c_int),
                                                       C.c_char_p, C.c_size_t, c_size_p]),
        "magcal_device_encode_get": (C.c_int, [C.c_char_p, C.c_size_t, c_size_p]),
        # line, len, starts, lengths, cap, n_fields
        "magcal_device_parse_line": (C.c_int, [C.c_char_p, C.c_size_t, c_size_p, c_size_p, C.c_size_t, c_size_p]),
        "magcal_device_nak_meaning": (C.c_char_p, [C.c_char_p]),
        # set_line, set_len, reply, reply_len, matches, values, problems, cap, needed
        "magcal_device_check_readback": (C.c_int, [C.c_char_p, C.c_size_t, C.c_char_p, C.c_size_t,
                                                   C.POINTER(C.c_int), c_double_p, C.c_char_p, C.c_size_t,
                                                   c_size_p]),
        # K, b, offset_mn, field_strength, out[68], dropped_rotation_deg
        "magcal_device_encode_motioncal": (C.c_int, [c_double_p, c_double_p, c_double_p, C.c_double, C.c_char_p,
                                                     c_double_p]),
    }
    for name, (res, args) in sigs.items():
        f = getattr(lib, name)
        f.restype = res
        f.argtypes = args
    return lib


def status_names(lib):
    """The core's status names by number (magcal_status_string), up to the
    first number it does not know: the package holds no table of its own."""
    names = []
    while len(names) < 256:
        name = lib.magcal_status_string(len(names)).decode()
        if name == "UNKNOWN":
            break
        names.append(name)
    return tuple(names)
