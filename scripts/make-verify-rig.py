#!/usr/bin/env python3
"""Write a simulated rig capture: azimuth_deg,x,y,t_s,encoder.

The samples are `magcal simulate` with the options given after `--`; the
encoder column reads the true roll (from --truth-out) of t - LAG, unwrapped
across turns and interpolated linearly between the samples of its azimuth
(extrapolated from the first two before the first), printed with 4 decimals,
as the rig of tests/core/test_verify.cpp builds it.

  scripts/make-verify-rig.py MAGCAL OUT.csv --lag 0.02 -- --seed 41
      tests/data/verify-rig.csv: no distortion, an encoder 20 ms late
  scripts/make-verify-rig.py MAGCAL OUT.csv --lag 0.02 -- --seed 41 --distortion 1
      tests/data/verify-rig-distorted.csv: the field bent 1 deg RMS by roll
      and heading (the simulator's heading-dependent distortion), the same
      encoder

and the calibrations beside them:

  MAGCAL calibrate tests/data/verify-rig.csv --out tests/data/verify-cal.json
  MAGCAL calibrate tests/data/verify-rig-distorted.csv --out tests/data/verify-cal-distorted.json
  MAGCAL verify --calibration tests/data/verify-cal-distorted.json \
      tests/data/verify-rig-distorted.csv --reference encoder --fit-correction \
      --out tests/data/verify-cal-corrected.json

(verify-cal.json was written by an older CLI: its K, b and azimuth offset are
those of today's, some of its report's predictions differ in the last digits.)
On verify-rig.csv no correction is fitted (order 0 predicts the held-out
azimuths best); on verify-rig-distorted.csv order 2, whose sin r term is the
simulator's 1 degree.

Only the standard library: the numbers are formatted from the CLI's own
%.17g text, so the file is the same on every machine.
"""
import argparse
import csv
import os
import subprocess
import sys
import tempfile


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("magcal")
    ap.add_argument("out")
    ap.add_argument("--lag", type=float, default=0.02, help="the encoder reads the true roll of t - LAG (s)")
    argv = sys.argv[1:]
    cut = argv.index("--") if "--" in argv else len(argv)
    a = ap.parse_args(argv[:cut])
    sim = argv[cut + 1:]  # the `magcal simulate` options after --
    with tempfile.TemporaryDirectory() as d:
        cap, truth = os.path.join(d, "capture.csv"), os.path.join(d, "truth.csv")
        subprocess.run([a.magcal, "simulate", *sim, "--out", cap, "--truth-out", truth], check=True)
        with open(cap) as f:
            rows = list(csv.reader(f))[1:]
        with open(truth) as f:
            tr = list(csv.reader(f))[1:]
    if len(rows) != len(tr):
        sys.exit(f"make-verify-rig: {len(rows)} samples but {len(tr)} truth rows")
    sets = {}
    for i, t in enumerate(tr):
        sets.setdefault(t[0], []).append(i)
    enc = [0.0] * len(tr)
    for idx in sets.values():
        ts = [float(tr[i][2]) for i in idx]
        u = []
        for i in idx:
            r = float(tr[i][3])
            if u:
                d = r - u[-1]
                d -= 360 * round(d / 360)
                r = u[-1] + d
            u.append(r)
        for q, i in enumerate(idx):
            tq = ts[q] - a.lag
            j = 1
            while j + 1 < len(ts) and ts[j] < tq:
                j += 1
            f = (tq - ts[j - 1]) / (ts[j] - ts[j - 1])
            enc[i] = u[j - 1] + f * (u[j] - u[j - 1])
    with open(a.out, "w", newline="") as f:
        f.write("azimuth_deg,x,y,t_s,encoder\n")
        for r, t, e in zip(rows, tr, enc):
            f.write(f"{r[0]},{r[1]},{r[2]},{float(t[2]):.2f},{e:.4f}\n")


if __name__ == "__main__":
    main()
