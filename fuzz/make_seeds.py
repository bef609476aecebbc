#!/usr/bin/env python3
"""Writes the seed corpora of the structured fuzz targets (calibrate,
tracker, apply, cli) under fuzz/corpus/<target>/. The byte layout follows
fuzz/fuzz_input.hpp (fuzz::Input) and the draw order of each target; a
seed only needs to start the fuzzer somewhere deep, so when a target's
draw order changes, re-run this and the seeds still mean something close.
Usage: python3 fuzz/make_seeds.py"""
import os, struct

HERE = os.path.dirname(os.path.abspath(__file__))


class W:
    def __init__(self):
        self.b = bytearray()

    def byte(self, v):
        self.b.append(v & 0xFF)
        return self

    def u16(self, v):
        self.b += struct.pack('<H', v & 0xFFFF)
        return self

    def uniform(self, lo, hi, v):  # Input::uniform(lo, hi) == v
        return self.u16(round((v - lo) / (hi - lo) * 65535))

    def size(self, lo, hi, v):  # Input::size_in_range / in_range
        span, n = hi - lo, 0
        s = span
        while s:
            n += 1
            s >>= 8
        x = v - lo
        for k in reversed(range(n)):
            self.byte((x >> (8 * k)) & 0xFF)
        return self

    def option(self, lo, hi, v):  # Input::option_double, the sensible branch
        return self.byte(1).uniform(lo, hi, v)

    def bits(self, d):  # Input::bits()
        self.b += struct.pack('<d', d)
        return self

    def any_raw(self, d):  # Input::any_double(), raw-bits branch
        return self.byte(0x40).bits(d)


def save(target, name, data):
    d = os.path.join(HERE, 'corpus', target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), 'wb') as f:
        f.write(bytes(data))


def calibrate_seed(method, fit, bias, n_sets, count, mode=1):
    w = W()
    w.byte(1)  # flags: checked C API call
    for v in (method, fit, 0, 0, bias):  # method fit k_form radius bias
        w.byte(v)
    w.option(1e-3, 1e5, 1000)  # reference_radius
    w.option(0, 360, 90)  # min_coverage_deg
    w.byte(1)  # reject_outliers
    w.option(0.5, 12, 5)  # outlier_sigma
    w.byte(1)  # exclude_saturated
    w.byte(0)  # saturation: auto
    w.byte(19)  # max_iterations 20
    w.byte(1)  # compute_uncertainty
    w.size(0, 63, n_sets - 1)
    w.byte(mode)
    w.byte(0).uniform(-8000, 8000, 1500).uniform(-8000, 8000, -900)  # centre
    w.byte(0).uniform(5, 6000, 2500).uniform(0.05, 1, 0.8)  # axes
    w.uniform(-3.14159265, 3.14159265, 0.3)  # tilt
    for v in (40, -25, 10, 30):  # per-azimuth offset m, n, as a fraction of a1 (0.3 max)
        w.uniform(-0.3, 0.3, v / 2500)
    w.uniform(0, 0.05, 0.004)  # noise
    w.uniform(-10, 10, 0)  # azimuth jitter
    w.byte(0)  # no quantisation
    for i in range(n_sets):
        w.byte(0)  # azimuth: evenly spread
        w.size(0, 260, count)
        if mode == 0:
            for j in range(2 * count):
                w.byte(0x80).u16(1000 + 37 * j)  # any_double: a 16-bit integer
            continue
        w.uniform(20, 800, 360).uniform(-3.14159265, 3.14159265, 0).byte(0)
        for j in range(count):
            w.byte((j * 37) & 0x3F).byte((j * 59) & 0x3F)
    return w.b


def azimuth_seed(n_sets, count, azs):
    # draw_azimuth: selector >= 208 -> any_double: selector 0x40 -> raw bits
    w = W()
    w.byte(1)
    for v in (2, 3, 0, 0, 2):
        w.byte(v)
    w.option(1e-3, 1e5, 1000).option(0, 360, 90).byte(1).option(0.5, 12, 5).byte(1).byte(0).byte(19).byte(1)
    w.size(0, 63, n_sets - 1).byte(1)
    w.byte(0).uniform(-8000, 8000, 1500).uniform(-8000, 8000, -900)
    w.byte(0).uniform(5, 6000, 2500).uniform(0.05, 1, 0.8)
    w.uniform(-3.14159265, 3.14159265, 0.3)
    for v in (0, 0, 0, 0):
        w.uniform(-0.3, 0.3, v)
    w.uniform(0, 0.05, 0.004).uniform(-10, 10, 0).byte(0)
    for i in range(n_sets):
        w.byte(0xD0).byte(0x40).bits(azs[i])
        w.size(0, 260, count)
        w.uniform(20, 800, 360).uniform(-3.14159265, 3.14159265, 0).byte(0)
        for j in range(count):
            w.byte((j * 37) & 0x3F).byte((j * 59) & 0x3F)
    return w.b


def calibrate():
    save('calibrate', 'joint-8-sets.bin', calibrate_seed(2, 3, 2, 8, 36))
    save('calibrate', 'mse-lsq-4-sets.bin', calibrate_seed(0, 0, 0, 4, 40))
    save('calibrate', 'traditional-direct-harmonic.bin', calibrate_seed(1, 1, 1, 6, 30))
    save('calibrate', 'joint-one-set.bin', calibrate_seed(2, 2, 2, 1, 60))
    save('calibrate', 'raw-doubles.bin', calibrate_seed(2, 3, 2, 2, 8, mode=0))
    save('calibrate', 'azimuth-1e308.bin', azimuth_seed(3, 36, [1e308, 45, 90]))
    save('calibrate', 'azimuth-nan.bin', azimuth_seed(3, 36, [float('nan'), 45, 90]))
    save('calibrate', 'azimuth-1e300.bin', azimuth_seed(4, 36, [1e300, -1e300, 1e-300, 720.5]))


def tracker_seed(method, lag, kmode=0, ops=((0, 500),)):
    w = W()
    w.byte(kmode)
    if kmode == 0:
        w.uniform(1e-4, 10, 1 / 2500).uniform(0.3, 3, 1.1).uniform(-3.14159265, 3.14159265, 0.2)
        w.uniform(-0.3, 0.3, 0.05).uniform(-1e4, 1e4, 1500).uniform(-1e4, 1e4, -900)
    w.byte(method)  # enum
    w.byte(220)  # max_window: default
    w.option(1, 720, 45).option(0, 400, 200).option(0.01, 1, 1).option(90, 1000, 270)
    w.byte(1)  # predict_drift
    w.option(1e-5, 1, 0.01)
    w.byte(0)  # noise 0
    w.option(2, 20, 5)
    if lag:
        w.byte(100).uniform(1, 720, lag)
    else:
        w.byte(0)
    w.byte(220)  # smooth_max_samples default
    w.byte(0).uniform(0.1, 5000, 1)  # radius (calibrated units)
    w.uniform(-0.5, 0.5, 0.05).uniform(-0.5, 0.5, -0.02)
    w.uniform(-0.01, 0.01, 0.002).uniform(0, 0.05, 0.01)
    w.uniform(-3.14159265, 3.14159265, 0).uniform(-0.3, 0.3, 0.05)
    w.size(0, 40, len(ops) - 1)
    for kind, n in ops:
        if kind == 0:  # push
            w.byte(0).size(0, 600, n - 1).byte(0)
            for j in range(n):
                w.byte((j * 29) & 0x7E)
        elif kind == 1:  # take
            w.byte(180).size(0, 700, n)
        elif kind == 2:
            w.byte(225)  # reset
        else:
            w.byte(240)  # finish
    return w.b


def tracker():
    save('tracker', 'kalman.bin', tracker_seed(0, 0, ops=((0, 400), (0, 300))))
    save('tracker', 'kalman-smoother.bin', tracker_seed(0, 180, ops=((0, 500), (1, 100), (0, 500), (3, 0), (1, 700))))
    save('tracker', 'window.bin', tracker_seed(1, 0, ops=((0, 600), (2, 0), (0, 300))))
    save('tracker', 'smoother-reset.bin', tracker_seed(0, 90, ops=((0, 300), (2, 0), (0, 300), (1, 650))))
    save('tracker', 'identity-b.bin', tracker_seed(0, 0, kmode=1, ops=((0, 100),)))


def apply():
    # source 0: assembled document; 1: raw text; 2: create from values
    docs = {
        'identity.bin': b'{"schema":"magcal.calibration","version":1,"K":[[1,0],[0,1]],"b":[0,0]}',
        'singular.bin': b'{"schema":"magcal.calibration","version":1,"K":[[1,1],[1,1]],"b":[0,0]}',
        'zero.bin': b'{"schema":"magcal.calibration","version":1,"K":[[0,0],[0,0]],"b":[0,0]}',
        'huge.bin': b'{"schema":"magcal.calibration","version":1,"K":[[1e308,0],[0,1e308]],"b":[0,0]}',
        'offset.bin': b'{"schema":"magcal.calibration","version":1,"K":[[1.02,0.01],[0,1.25]],"b":[1500.2,-899.7],'
                      b'"azimuth_offset":{"m":[1,2],"n":[3,4]}}',
    }
    for name, text in docs.items():
        w = W().byte(1).size(0, 512, len(text))
        w.b += text
        w.byte(0).size(0, 300, 20)  # samples: sane
        for j in range(20):
            w.uniform(-40000, 40000, 1000 * j - 9000).uniform(-40000, 40000, 700 * j - 5000)
        w.byte(0xF0).byte(0x00).byte(14)  # heading: any_double -> special 1e308
        save('apply', 'json-' + name, w.b)
    # create from values, with an azimuth offset and a heading of 1e308
    w = W().byte(2).byte(1)
    for v in (1.1, 0.05, -0.02, 0.9):
        w.uniform(-3, 3, v)
    for v in (1500, -900):
        w.uniform(-1e4, 1e4, v)
    w.byte(1).byte(1)
    for v in (3, -2, 1, 4):
        w.uniform(-100, 100, v)
    w.byte(0).size(0, 300, 12)
    for j in range(12):
        w.uniform(-40000, 40000, 100 * j).uniform(-40000, 40000, -50 * j)
    w.byte(0xF0).byte(14)
    save('apply', 'create-offset-heading-1e308.bin', w.b)
    # an assembled document (source 0) with the default shape
    w = W().byte(0).byte(0)
    for _ in range(6):
        w.byte(0).uniform(-3, 3, 1)
    w.byte(0).size(0, 300, 5)
    for j in range(5):
        w.uniform(-40000, 40000, j).uniform(-40000, 40000, 1)
    w.byte(100).uniform(-720, 720, 45)
    save('apply', 'assembled.bin', w.b)


def cli():
    csv = b''.join(b'%d,%.1f,%.1f\n' % (az, 1500 + 2500 * __import__('math').cos(t * 0.1745),
                                         -900 + 2000 * __import__('math').sin(t * 0.1745))
                   for az in (0, 90, 180, 270) for t in range(36))
    # calibrate: no options, the input, then the samples
    save('cli', 'calibrate.bin', W().byte(0).size(0, 10, 0).size(0, 0, 0).b + csv)
    # calibrate --json (option index 15 of kCalibrateOpts)
    save('cli', 'calibrate-json.bin', W().byte(0).size(0, 10, 1).size(0, 1, 1).byte(15).byte(255).b + csv)
    # apply with a generated calibration (--calibration appended)
    w = W().byte(1).size(0, 10, 0).size(0, 0, 0).byte(0).byte(0)
    for v in (1, 0, 0, 1):
        w.uniform(-2 if v else -1, 2 if v else 1, v)
    w.uniform(-5000, 5000, 1500).uniform(-5000, 5000, -900).byte(0)
    save('cli', 'apply.bin', w.b + csv)
    save('cli', 'azimuth-1e308.bin', W().byte(0).size(0, 10, 0).size(0, 0, 0).b + csv.replace(b'\n0,', b'\n1e308,', 36))


if __name__ == '__main__':
    calibrate()
    tracker()
    apply()
    cli()
