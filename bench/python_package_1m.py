"""The Python package against the native CLI on 1 M samples (issue 15's
1.3x target): parse the CSV with magcal.parse, group by azimuth in NumPy,
calibrate. Prints the CPU and wall time; time the native CLI beside it:

    build/bin/magcal simulate --seed 3 --samples 125000 --out /tmp/m1.csv
    MAGCAL_LIB=build/capi/libmagcal.so /usr/bin/python3 bench/python_package_1m.py /tmp/m1.csv
    /usr/bin/time -f "native: %U+%S s CPU, %e s wall" build/bin/magcal calibrate /tmp/m1.csv > /dev/null

Debian's python3 (with python3-numpy); the package from capi/python.
"""
import os
import sys
import time

t0, w0 = time.process_time(), time.perf_counter()
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "capi", "python"))
import numpy as np  # noqa: E402
import magcal  # noqa: E402

s = magcal.parse(open(sys.argv[1], "rb").read())
az = s["azimuth_deg"]
cal = magcal.calibrate({a: (s["x"][az == a], s["y"][az == a]) for a in np.unique(az)})
print("python: %.3f s CPU, %.3f s wall" % (time.process_time() - t0, time.perf_counter() - w0))
