#!/usr/bin/env python3
"""Calibrate with libmagcal through ctypes (standard library only).

usage: calibrate.py [LIBMAGCAL] [CAPTURE.csv]

LIBMAGCAL is the path to libmagcal.so (default: $MAGCAL_LIB). Without a CSV
the script simulates a capture; with one it reads it through the library's
own stream parser (columns azimuth_deg,x,y). It prints K, b and the
per-azimuth table.
"""
import ctypes as C
import math
import os
import sys

c_double_p = C.POINTER(C.c_double)
c_size_p = C.POINTER(C.c_size_t)


class CalibrationOptions(C.Structure):
    _fields_ = [("method", C.c_int), ("fit", C.c_int), ("k_form", C.c_int), ("radius", C.c_int),
                ("reference_radius", C.c_double), ("bias", C.c_int), ("min_coverage_deg", C.c_double),
                ("reject_outliers", C.c_int), ("outlier_sigma", C.c_double), ("exclude_saturated", C.c_int),
                ("saturation_low", C.c_double), ("saturation_high", C.c_double),
                ("max_iterations", C.c_int), ("compute_uncertainty", C.c_int)]


class AzimuthInfo(C.Structure):
    _fields_ = [("azimuth_deg", C.c_double), ("samples", C.c_size_t), ("used", C.c_size_t),
                ("n_outliers", C.c_size_t), ("n_saturated", C.c_size_t),
                ("raw_centre", C.c_double * 2), ("translation", C.c_double * 2), ("K", C.c_double * 4),
                ("b", C.c_double * 2), ("semi_axes", C.c_double * 2), ("angle_deg", C.c_double),
                ("radius", C.c_double), ("rms_algebraic", C.c_double), ("rms_geometric", C.c_double),
                ("coverage_deg", C.c_double), ("largest_gap_deg", C.c_double), ("gap_start_deg", C.c_double),
                ("turns", C.c_size_t), ("turn_centre_spread", C.c_double), ("centre_stderr", C.c_double * 2),
                ("predicted_roll_rms_deg", C.c_double)]


class SimOptions(C.Structure):
    _fields_ = [("seed", C.c_uint64), ("azimuths_deg", c_double_p), ("n_azimuths", C.c_size_t),
                ("turns_per_azimuth", C.c_int), ("samples_per_turn", C.c_int)] + [
                   (name, C.c_double) for name in
                   ("sample_rate_hz", "field_horizontal", "field_vertical", "scale_x", "scale_y",
                    "soft_iron_angle_deg", "non_orthogonality_deg")] + [
                   ("hard_iron", C.c_double * 2), ("axial_coupling", C.c_double * 2)] + [
                   (name, C.c_double) for name in
                   ("drift_per_turn", "noise", "quantisation", "roll_rate_variation", "coverage_deg",
                    "outlier_fraction", "outlier_magnitude", "saturation", "start_roll_deg")]


class Sample(C.Structure):
    _fields_ = [("x", C.c_double), ("y", C.c_double), ("azimuth_deg", C.c_double), ("t", C.c_double),
                ("line", C.c_uint64)]


class MagcalError(RuntimeError):
    def __init__(self, lib, code):
        self.code = code
        name = lib.magcal_status_string(code).decode()
        super().__init__(f"{name}: {lib.magcal_last_error().decode()}")


def load(path):
    lib = C.CDLL(path)
    P = C.c_void_p
    sigs = {
        "magcal_version": ([], C.c_char_p),
        "magcal_status_string": ([C.c_int], C.c_char_p),
        "magcal_last_error": ([], C.c_char_p),
        "magcal_calibration_default_options": ([], CalibrationOptions),
        "magcal_calibrate_checked": ([c_double_p, C.c_size_t, c_size_p, c_double_p, C.c_size_t,
                                      C.POINTER(CalibrationOptions), C.POINTER(P)], C.c_int),
        "magcal_report_free": ([P], None),
        "magcal_report_K": ([P, c_double_p], C.c_int),
        "magcal_report_b": ([P, c_double_p], C.c_int),
        "magcal_report_azimuth_count": ([P], C.c_size_t),
        "magcal_report_azimuth": ([P, C.c_size_t, C.POINTER(AzimuthInfo)], C.c_int),
        "magcal_report_centre_spread": ([P, c_double_p, c_double_p], C.c_int),
        "magcal_report_quality_grade": ([P], C.c_char),
        "magcal_sim_default_options": ([], SimOptions),
        "magcal_simulate": ([C.POINTER(SimOptions), C.POINTER(P)], C.c_int),
        "magcal_simulation_free": ([P], None),
        "magcal_simulation_data": ([P, C.POINTER(c_double_p), C.POINTER(c_size_p), C.POINTER(c_double_p),
                                    c_size_p], C.c_int),
        "magcal_parser_create": ([P, C.POINTER(P)], C.c_int),
        "magcal_parser_free": ([P], None),
        "magcal_parser_feed": ([P, C.c_char_p, C.c_size_t], C.c_int),
        "magcal_parser_finish": ([P], C.c_int),
        "magcal_parser_take_samples": ([P, C.POINTER(Sample), C.c_size_t, c_size_p], C.c_int),
        "magcal_parser_rejected_count": ([P], C.c_uint64),
        "magcal_parser_rejected_kept": ([P], C.c_size_t),
        "magcal_parser_rejected": ([P, C.c_size_t, C.POINTER(C.c_uint64), C.POINTER(C.c_int),
                                    C.POINTER(C.c_char_p)], C.c_int),
    }
    for name, (args, res) in sigs.items():
        fn = getattr(lib, name)
        fn.argtypes, fn.restype = args, res
    return lib


def check(lib, code):
    if code != 0:
        raise MagcalError(lib, code)


def simulated_sets(lib):
    """[(azimuth, [x0, y0, x1, y1, ...]), ...] from the library's simulator."""
    opt = lib.magcal_sim_default_options()
    opt.seed, opt.drift_per_turn = 42, 3.0
    sim = C.c_void_p()
    check(lib, lib.magcal_simulate(C.byref(opt), C.byref(sim)))
    try:
        xy, counts, az, n = c_double_p(), c_size_p(), c_double_p(), C.c_size_t()
        check(lib, lib.magcal_simulation_data(sim, C.byref(xy), C.byref(counts), C.byref(az), C.byref(n)))
        sets, offset = [], 0
        for i in range(n.value):
            k = counts[i]
            sets.append((az[i], xy[2 * offset:2 * (offset + k)]))
            offset += k
        return sets
    finally:
        lib.magcal_simulation_free(sim)


def csv_sets(lib, path):
    """Reads a capture through the library's parser, grouped by azimuth."""
    parser = C.c_void_p()
    check(lib, lib.magcal_parser_create(None, C.byref(parser)))
    groups = {}
    buf = (Sample * 4096)()
    got = C.c_size_t()

    def drain():
        while True:
            check(lib, lib.magcal_parser_take_samples(parser, buf, len(buf), C.byref(got)))
            for s in buf[:got.value]:
                groups.setdefault(s.azimuth_deg if not math.isnan(s.azimuth_deg) else 0.0, []).extend((s.x, s.y))
            if got.value < len(buf):
                return
    try:
        with open(path, "rb") as f:
            for chunk in iter(lambda: f.read(1 << 16), b""):
                check(lib, lib.magcal_parser_feed(parser, chunk, len(chunk)))
                drain()
        check(lib, lib.magcal_parser_finish(parser))
        drain()
        for i in range(lib.magcal_parser_rejected_kept(parser)):
            line, reason, msg = C.c_uint64(), C.c_int(), C.c_char_p()
            check(lib, lib.magcal_parser_rejected(parser, i, C.byref(line), C.byref(reason), C.byref(msg)))
            print(f"{path}:{line.value}: {msg.value.decode()}", file=sys.stderr)
    finally:
        lib.magcal_parser_free(parser)
    return list(groups.items())


def calibrate(lib, sets):
    flat = [v for _, xy in sets for v in xy]
    xy = (C.c_double * len(flat))(*flat)
    counts = (C.c_size_t * len(sets))(*[len(s[1]) // 2 for s in sets])
    az = (C.c_double * len(sets))(*[s[0] for s in sets])
    opt = lib.magcal_calibration_default_options()
    report = C.c_void_p()
    check(lib, lib.magcal_calibrate_checked(xy, len(flat) // 2, counts, az, len(sets), C.byref(opt),
                                            C.byref(report)))
    return report


def print_report(lib, report):
    K, b = (C.c_double * 4)(), (C.c_double * 2)()
    check(lib, lib.magcal_report_K(report, K))
    check(lib, lib.magcal_report_b(report, b))
    print(f"K = [[{K[0]:.6f}, {K[1]:.6f}], [{K[2]:.6f}, {K[3]:.6f}]]")
    print(f"b = [{b[0]:.3f}, {b[1]:.3f}]")
    print(f"{'azimuth':>8} {'samples':>8} {'used':>6} {'centre_x':>10} {'centre_y':>10} {'radius':>10} "
          f"{'rms_geo':>8} {'coverage':>8}")
    info = AzimuthInfo()
    for i in range(lib.magcal_report_azimuth_count(report)):
        check(lib, lib.magcal_report_azimuth(report, i, C.byref(info)))
        print(f"{info.azimuth_deg:8.1f} {info.samples:8d} {info.used:6d} {info.raw_centre[0]:10.2f} "
              f"{info.raw_centre[1]:10.2f} {info.radius:10.2f} {info.rms_geometric:8.3f} {info.coverage_deg:8.1f}")
    raw, tr = C.c_double(), C.c_double()
    check(lib, lib.magcal_report_centre_spread(report, C.byref(raw), C.byref(tr)))
    print(f"centre spread: raw {raw.value:.3f}, translated {tr.value:.3f}; "
          f"quality {lib.magcal_report_quality_grade(report).decode()}")


def main(argv):
    args = argv[1:]
    lib_path = os.environ.get("MAGCAL_LIB")
    if args and not args[0].lower().endswith(".csv"):
        lib_path = args.pop(0)
    if not lib_path:
        print(__doc__, file=sys.stderr)
        return 2
    lib = load(lib_path)
    print(f"libmagcal {lib.magcal_version().decode()} from {lib_path}")
    sets = csv_sets(lib, args[0]) if args else simulated_sets(lib)
    report = calibrate(lib, sets)
    try:
        print_report(lib, report)
    finally:
        lib.magcal_report_free(report)
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv))
    except MagcalError as e:
        print(f"magcal error: {e}", file=sys.stderr)
        sys.exit(1)
