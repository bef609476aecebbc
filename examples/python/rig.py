#!/usr/bin/env python3
"""A rig session with a reference angle through the magcal Python package
(capi/python: NumPy over libmagcal's C API).

usage: rig.py CALIBRATION.json SESSION.csv OUT.json

Reads the capture (azimuth_deg,x,y,t_s,encoder, as
tests/data/verify-rig-distorted.csv: a field bent by roll and heading, an
encoder 20 ms late), verifies the calibration against the encoder with a
fitted deviation correction, prints the report (the deviation card before and after the
correction: the bytes `magcal verify --fit-correction` prints) and saves the
corrected calibration (JSON schema v2). From a source tree, $MAGCAL_LIB is the
built libmagcal.so and the package is taken from capi/python.
"""
import os
import sys

import numpy as np


def import_magcal():
    try:
        import magcal
        return magcal
    except ImportError:
        sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "capi", "python"))
        import magcal
        return magcal


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    cal_path, session, out_path = sys.argv[1:]
    magcal = import_magcal()
    with open(cal_path) as f:
        cal = magcal.Calibration.from_json(f.read())
    rows = np.loadtxt(session, delimiter=",", skiprows=1, ndmin=2)
    az, x, y, t, encoder = rows.T
    v = magcal.verify(cal, x, y, encoder, azimuth_deg=az, t=t, fit_correction=True)
    sys.stdout.write(v.report(input=session, reference="encoder"))
    with open(out_path, "w") as f:
        f.write(cal.corrected(v).to_json())


if __name__ == "__main__":
    main()
