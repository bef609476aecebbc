#!/usr/bin/env python3
"""The pipeline a Python user would write instead of magcal: NumPy reads the
CSV (azimuth_deg,x,y), OpenCV's fitEllipse fits each azimuth's turn, and the
document's steps 22-27 (docs/method.md section 4) average the sets: raw
centres, their mean c*, each set translated by c_i - c*, refitted, K_i as the
symmetric root R U Lambda^(1/2) U^T with R the ellipse's mean radius,
b_i its centre, K and b the means.

Usage: peer_opencv.py CAPTURE.csv [--repeat N] [--cpu]
(--cpu: this process's CPU time instead of the wall clock, on a shared machine)
Prints one line per stage (read, group, fit + average, total; the median of
N runs in the same process, after one warm-up) and the K and b found, so the
numbers can be checked against `magcal calibrate --document`.
Needs Debian's python3-numpy and python3-opencv (scripts/bench.sh installs
them; they are not part of the test dependencies).
"""
import sys
import time

import cv2
import numpy as np


def read(path):
    return np.loadtxt(path, delimiter=",", skiprows=1, dtype=np.float64)


def group(data):
    az = data[:, 0]
    keys, inv = np.unique(az, return_inverse=True)
    order = np.argsort(inv, kind="stable")
    counts = np.bincount(inv)
    xy = data[order, 1:3]
    return keys, np.split(xy, np.cumsum(counts)[:-1])


def k_and_b(ellipse):
    (cx, cy), (w, h), angle = ellipse
    a1, a2 = w / 2.0, h / 2.0
    t = np.deg2rad(angle)
    u = np.array([[np.cos(t), -np.sin(t)], [np.sin(t), np.cos(t)]])
    radius = np.sqrt(a1 * a2)
    k = radius * u @ np.diag([1.0 / a1, 1.0 / a2]) @ u.T
    return k, np.array([cx, cy])


def calibrate(sets):
    raw = [cv2.fitEllipse(s.astype(np.float32)) for s in sets]  # step 22
    centres = np.array([e[0] for e in raw], dtype=np.float64)
    c_star = centres.mean(axis=0)  # step 23
    ks, bs = [], []
    for s, c in zip(sets, centres):
        moved = (s - (c - c_star)).astype(np.float32)  # steps 24-25
        k, b = k_and_b(cv2.fitEllipse(moved))  # step 26
        ks.append(k)
        bs.append(b)
    return np.mean(ks, axis=0), np.mean(bs, axis=0)  # step 27


def main():
    args = sys.argv[1:]
    if not args:
        sys.exit("usage: peer_opencv.py CAPTURE.csv [--repeat N] [--cpu]")
    path = args[0]
    repeat = int(args[args.index("--repeat") + 1]) if "--repeat" in args else 5
    clock = time.process_time if "--cpu" in args else time.perf_counter
    times = {"read": [], "group": [], "fit": [], "total": []}
    for i in range(repeat + 1 if repeat > 0 else 1):
        t0 = clock()
        data = read(path)
        t1 = clock()
        keys, sets = group(data)
        t2 = clock()
        k, b = calibrate(sets)
        t3 = clock()
        if i == 0 and repeat > 0:
            continue  # warm-up
        for name, v in (("read", t1 - t0), ("group", t2 - t1), ("fit", t3 - t2), ("total", t3 - t0)):
            times[name].append(v)
    for name, v in times.items():
        print(f"numpy+opencv {name}: {1e3 * float(np.median(v)):.1f} ms")
    print(f"numpy+opencv: {len(sets)} azimuths, {data.shape[0]} samples; K = {k.tolist()}, b = {b.tolist()}")


if __name__ == "__main__":
    main()
