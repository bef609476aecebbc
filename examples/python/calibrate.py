#!/usr/bin/env python3
"""Calibrate with the magcal Python package (capi/python: NumPy over libmagcal).

usage: calibrate.py [LIBMAGCAL] [CAPTURE.csv] [OPTION=VALUE ...]

With the wheel installed (`pip install magcal-*.whl`) nothing else is
needed. From a source tree, LIBMAGCAL (or $MAGCAL_LIB) is the built
libmagcal.so and the package is taken from capi/python. Without a capture
the script simulates one in NumPy; with one it reads it through the
library's stream parser (magcal.read). It prints K, b and the per-azimuth
table of the report. OPTION=VALUE pairs are calibration options by the
library's names (method=mse fit=taubin min_coverage_deg=180
reject_outliers=false; `magcal.options()` lists them with their ranges).
"""
import json
import os
import sys

import numpy as np


def import_magcal(lib_path):
    try:
        import magcal
        return magcal
    except ImportError:
        pass
    if not lib_path:
        sys.exit(__doc__)
    os.environ["MAGCAL_LIB"] = lib_path
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "capi", "python"))
    import magcal
    return magcal


def simulated_sets(seed=42, samples=360, noise=4.0):
    """8 headings of one roll turn each: h_m = S h + b + axial coupling, in counts."""
    rng = np.random.default_rng(seed)
    S = np.array([[1.0, 0.0], [0.0, 0.8]]) @ np.array([[1.0, np.sin(np.radians(3))], [0.0, 1.0]])
    b, field_h, field_v = np.array([1500.0, -900.0]), 2000.0, 2500.0
    sets = []
    for az in range(0, 360, 45):
        roll = np.sort(rng.uniform(0, 2 * np.pi, samples))
        h = field_h * np.stack([np.cos(roll), np.sin(roll)])
        m = (S @ h).T + b + field_v * np.array([0.06, -0.04]) * np.cos(np.radians(az)) \
            + rng.normal(0, noise, (samples, 2))
        sets.append((float(az), m[:, 0], m[:, 1]))
    return sets


def print_report(cal, names):
    K, b = cal.K, cal.b
    print(f"K = [[{K[0, 0]:.6f}, {K[0, 1]:.6f}], [{K[1, 0]:.6f}, {K[1, 1]:.6f}]]")
    print(f"b = [{b[0]:.3f}, {b[1]:.3f}]")
    report = json.loads(cal.report_json)["report"]
    print(f"{'azimuth':>8} {'samples':>8} {'used':>6} {'centre_x':>10} {'centre_y':>10} {'radius':>10} "
          f"{'rms_geo':>8} {'coverage':>8}")
    for name, a in zip(names, report["azimuths"]):  # the report keeps the order of the sets
        az = f"{name:8.1f}" if isinstance(name, float) else f"{name:>8}"  # a label: azimuth unknown
        print(f"{az} {a['samples']:8d} {a['used']:6d} {a['raw_centre'][0]:10.2f} {a['raw_centre'][1]:10.2f} "
              f"{a['radius']:10.2f} {a['rms_geometric']:8.3f} {a['coverage_deg']:8.1f}")
    rms = cal.predicted_roll_rms_deg  # None when the report could not predict it
    print(f"centre spread: raw {report['centre_spread_raw']:.3f}, translated {report['centre_spread_translated']:.3f}; "
          f"quality {cal.grade}, predicted roll error " + ("unknown" if rms is None else f"{rms:.3f} deg"))


def option_value(text):
    """A command-line value as calibrate() takes it: a number, a flag, else a choice's name."""
    if text.lower() in ("true", "false"):
        return text.lower() == "true"
    try:
        return float(text)
    except ValueError:
        return text


def main(argv):
    args = [a for a in argv[1:] if "=" not in a]
    options = {k: option_value(v) for k, v in (a.split("=", 1) for a in argv[1:] if "=" in a)}
    lib_path = os.environ.get("MAGCAL_LIB")
    if args and args[0].endswith((".so", ".dylib", ".dll")) or (args and ".so." in args[0]):
        lib_path = args.pop(0)
    magcal = import_magcal(lib_path)
    print(f"libmagcal {magcal.version()} ({magcal.__file__})")
    if args:
        parsed = magcal.read(args[0])
        for line, code, message in parsed["errors"]:
            print(f"{args[0]}:{line}: {message} ({code})", file=sys.stderr)
        sets = magcal.group_by_azimuth(parsed)  # SampleSets: a mapping azimuth (or label) -> (x, y)
        names = list(sets)
    else:
        sets = simulated_sets()  # [(azimuth_deg, x, y)] with NumPy arrays
        names = [az for az, _, _ in sets]
    try:
        cal = magcal.calibrate(sets, **options)  # an unknown name or a bad value: InvalidArgument
    except magcal.MagcalError as e:  # e.code is the status name, e.g. TOO_FEW_SAMPLES
        print(f"magcal error: {e}", file=sys.stderr)
        return 1
    print_report(cal, names)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
