#!/usr/bin/env python3
"""Options of the native CLI that no other test reaches, each checked by its
effect (tests/cli/option_coverage.py lists what every test covers).

simulate's options by what they put in the capture (the true K and b of
--truth, the CSV's values, the true rolls of --truth-out, or what
calibrate measures on it); calibrate's model switches by the report lines
they remove; verify's column options by the same result as on the
canonical layout; batch's calibrate options by each unit's document being
what calibrate writes with the same option.

Usage: test_options.py MAGCAL_CLI WORK_DIR
"""
import json
import math
import os
import re
import shutil
import subprocess
import sys

CLI = sys.argv[1]
WORK = sys.argv[2]
failures = []


def run(*args, expect=0):
    p = subprocess.run([CLI, *map(str, args)], capture_output=True, text=True)
    if expect is not None and p.returncode != expect:
        raise AssertionError(f"magcal {' '.join(map(str, args))}: exit {p.returncode}, expected {expect}\n{p.stderr}")
    return p


def check(name, cond, detail=""):
    if not cond:
        failures.append(f"{name}: {detail}")
    print(("ok   " if cond else "FAIL ") + name + (f" ({detail})" if detail and not cond else ""))


def path(name):
    return os.path.join(WORK, name)


def simulate(name, *args):
    run("simulate", "--seed", 5, *args, "--out", path(name))
    return path(name)


def csv_rows(file):
    with open(file) as f:
        header = f.readline().strip().split(",")
        return header, [[float(v) for v in line.split(",")] for line in f if line.strip()]


def truth(*args):
    """The true K and b that simulate --truth prints."""
    err = run("simulate", "--seed", 1, "--azimuths", "0", "--samples", 8, "--truth", *args, "--out", path("truth.csv")).stderr
    m = re.search(r"true K = \[\[(.+?), (.+?)\], \[(.+?), (.+?)\]\]", err)
    b = re.search(r"true b = \[(.+?), (.+?)\]", err)
    return [[float(m.group(1)), float(m.group(2))], [float(m.group(3)), float(m.group(4))]], [float(b.group(1)), float(b.group(2))]


def report_table(text):
    """The per-azimuth table of the text report: a dict per row, by column name."""
    lines = text.splitlines()
    i = next(n for n, l in enumerate(lines) if l.split()[:2] == ["azimuth", "samples"])
    cols = lines[i].split()
    rows = []
    for l in lines[i + 1:]:
        if not l.strip():
            break
        rows.append(dict(zip(cols, map(float, l.split()))))
    return rows


def raw_spread(text):
    return float(re.search(r"centre spread of calibrated circles: raw ([0-9.]+)", text).group(1))


def simulate_options():
    k, b = truth("--hard-iron", "100,200")
    check("simulate --hard-iron sets the true b", b == [100, 200], b)
    k, b = truth("--scale", "1,0.5", "--soft-iron-angle", 0, "--non-orthogonality", 0)
    check("simulate --scale (with --soft-iron-angle 0 --non-orthogonality 0): K = diag(1, 2)",
          k == [[1, 0], [0, 2]], k)
    k_rot, _ = truth("--scale", "1,0.5", "--soft-iron-angle", 30, "--non-orthogonality", 0)
    check("simulate --soft-iron-angle turns K off the axes", abs(k_rot[0][1]) > 0.1, k_rot)
    k_skew, _ = truth("--scale", "1,0.5", "--soft-iron-angle", 0, "--non-orthogonality", 10)
    check("simulate --non-orthogonality couples the axes", abs(k_skew[0][1]) + abs(k_skew[1][0]) > 0.05, k_skew)

    _, rows = csv_rows(simulate("sat.csv", "--saturation", 2200))
    _, free = csv_rows(simulate("free.csv"))
    check("simulate --saturation clips |x| and |y| at the level",
          max(max(abs(r[1]), abs(r[2])) for r in rows) <= 2200 < max(max(abs(r[1]), abs(r[2])) for r in free))
    _, exact = csv_rows(simulate("exact.csv", "--quantisation", 0))
    check("simulate --quantisation 0 leaves the values off the ADC grid (default: whole counts)",
          any(r[1] != round(r[1]) for r in exact) and all(r[1] == round(r[1]) for r in free))

    cover = report_table(run("calibrate", simulate("arc.csv", "--coverage", 180)).stdout)
    check("simulate --coverage 180: calibrate measures at most 200 degrees per set",
          all(r["cover"] <= 200 for r in cover), [r["cover"] for r in cover])
    outl = report_table(run("calibrate", simulate("spikes.csv", "--outliers", 0.05)).stdout)
    check("simulate --outliers: calibrate rejects outliers in every set", all(r["outl"] > 0 for r in outl),
          [r["outl"] for r in outl])
    text = run("calibrate", simulate("weak.csv", "--field", "1000,2500", "--axial", "0,0")).stdout
    strong = run("calibrate", simulate("strong.csv", "--field", "2000,2500", "--axial", "0,0")).stdout
    # The roll axis points along the heading: the circle's radius is the
    # field across it, hypot(H sin(azimuth), V).
    across = lambda h, a: math.hypot(h * math.sin(math.radians(a)), 2500)
    errors = [w["radius"] / s["radius"] - across(1000, w["azimuth"]) / across(2000, w["azimuth"])
              for w, s in zip(report_table(text), report_table(strong))]
    check("simulate --field: the raw radius follows the field across the roll axis",
          len(errors) == 8 and all(abs(e) < 0.01 for e in errors), errors)
    still = raw_spread(text)
    moved = raw_spread(run("calibrate", simulate("axial.csv", "--field", "1000,2500", "--axial", "0.2,0.2")).stdout)
    check("simulate --axial moves the raw centres with the heading", moved > 3 * still, (still, moved))
    warm = report_table(run("calibrate", simulate("warm.csv", "--axial", "0,0", "--temperature-drift", 20)).stdout)
    cold = report_table(run("calibrate", simulate("cold.csv", "--axial", "0,0")).stdout)
    gain = [w["radius"] / c["radius"] for w, c in zip(warm, cold)]
    check("simulate --temperature-drift 20: the gain drifts over the capture (last set against the first)",
          abs(gain[-1] / gain[0] - 1) > 0.1, gain)
    truth_rolls()
    noise_correlation()


def true_rolls(name, *args):
    simulate(name, *args, "--truth-out", path(name + ".truth"))
    with open(path(name + ".truth")) as f:
        f.readline()
        return [[float(v) for v in line.split(",")] for line in f if line.strip()]


def truth_rolls():
    def firsts(start):
        rolls = true_rolls("start.csv", "--start-roll", start)
        return [r[3] for i, r in enumerate(rolls) if i == 0 or rolls[i - 1][0] != r[0]]
    shift = [(b - a) % 360 for a, b in zip(firsts(30), firsts(60))]
    check("simulate --start-roll: 30 degrees more, every set starts 30 degrees further",
          all(abs(d - 30) < 1e-6 for d in shift), shift)
    def held(rows):
        same = sum(1 for a, b in zip(rows, rows[1:]) if a[0] == b[0] and a[3] == b[3])
        return same / len(rows)
    short = held(true_rolls("p1.csv", "--pauses", 1, "--rate-variation", 0))
    long = held(true_rolls("p2.csv", "--pauses", 1, "--pause-fraction", 0.6, "--rate-variation", 0))
    check("simulate --pause-fraction: the roll stands still for that share of each turn",
          abs(short - 0.25) < 0.08 and abs(long - 0.6) < 0.08, (short, long))


def noise_correlation():
    """Lag-1 autocorrelation of the noise (the capture minus the same capture without noise)."""
    def lag1(*args):
        _, clean = csv_rows(simulate("clean.csv", "--noise", 0, "--quantisation", 0, *args))
        _, noisy = csv_rows(simulate("noisy.csv", "--noise", 20, "--quantisation", 0, *args))
        e = [n[1] - c[1] for n, c in zip(noisy, clean)]
        mean = sum(e) / len(e)
        d = [v - mean for v in e]
        return sum(a * b for a, b in zip(d, d[1:])) / sum(v * v for v in d)
    white, red = lag1(), lag1("--noise-correlation", 0.9)
    check("simulate --noise-correlation 0.9: the noise's lag-1 correlation is about 0.9",
          abs(white) < 0.2 and abs(red - 0.9) < 0.1, (white, red))


def calibrate_options():
    capture = simulate("d.csv")
    base = run("calibrate", capture).stdout
    no_offset = run("calibrate", capture, "--no-offset-model").stdout
    check("calibrate --no-offset-model: the offset model is not tested",
          "centres on the azimuth-offset model" in base and "centres on the azimuth-offset model" not in no_offset)
    no_drift = run("calibrate", capture, "--no-offset-model", "--no-centre-drift").stdout
    check("calibrate --no-centre-drift: the drift test is not run",
          "centres drifting during each set" in no_offset and "centres drifting during each set" not in no_drift)
    sat = path("sat.csv")
    clipped = report_table(run("calibrate", sat).stdout)
    kept = report_table(run("calibrate", sat, "--no-saturation").stdout)
    check("calibrate --no-saturation keeps the clipped samples",
          all(r["sat"] > 0 for r in clipped) and all(r["sat"] == 0 and r["used"] == r["samples"] for r in kept))


def relayout(src, dst, names, delimiter, extra=None, order=(0, 1, 2)):
    """src (azimuth_deg,x,y) with its columns in another order (indices into
    azimuth, x, y) under other names, another delimiter, an optional extra column."""
    _, rows = csv_rows(src)
    with open(dst, "w") as f:
        f.write(delimiter.join(names + ([extra[0]] if extra else [])) + "\n")
        for i, r in enumerate(rows):
            vals = [repr(r[k]) for k in order] + ([repr(extra[1][i])] if extra else [])
            f.write(delimiter.join(vals) + "\n")
    return dst


def verify_options():
    src = simulate("v.csv", "--truth-out", path("v.truth"))
    with open(path("v.truth")) as f:
        f.readline()
        ref = [float(l.split(",")[3]) for l in f if l.strip()]
    run("calibrate", src, "--out", path("v.json"))
    plain = relayout(src, path("v-plain.csv"), ["azimuth_deg", "x", "y"], ",", ("ref", ref))
    odd = relayout(src, path("v-odd.csv"), ["heading", "mag_a", "mag_b"], ";", ("ref", ref))
    want = json.loads(run("verify", "--calibration", path("v.json"), plain, "--reference", "ref", "--json").stdout)
    run("verify", "--calibration", path("v.json"), odd, "--reference", "ref", "--json", expect=2)  # a column the input lacks
    got = json.loads(run("verify", "--calibration", path("v.json"), odd, "--reference", "ref", "--json",
                         "--x", "mag_a", "--y", "mag_b", "--azimuth", "heading", "--delimiter", ";").stdout)
    check("verify --x --y --azimuth --delimiter read another layout to the same result",
          got["overall"] == want["overall"] and got["overall"]["count"] == len(ref),
          (got.get("overall"), want.get("overall")))


def batch_document(unit_file, *options, expect=0):
    out = path("batch-out")
    shutil.rmtree(out, ignore_errors=True)
    p = run("batch", unit_file, "--out-dir", out, "--fixed-time", "2026-01-01T00:00:00Z", *options, expect=expect)
    name = os.path.splitext(os.path.basename(unit_file))[0]
    doc = os.path.join(out, name + ".json")
    return json.load(open(doc)) if os.path.exists(doc) else None


def same_calibration(a, b):
    return a is not None and b is not None and a["K"] == b["K"] and a["b"] == b["b"] and a.get("options") == b.get("options")


def batch_options():
    """magcal batch with each of calibrate's options: the same document."""
    unit = simulate("unit-a.csv", "--azimuths", "0,60,120,180,240,300", "--outliers", "0.01", "--saturation", "3500")
    odd = relayout(unit, path("unit-b.csv"), ["mag_b", "heading", "mag_a"], ";", order=(2, 0, 1))
    with open(unit) as f, open(path("unit-t.csv"), "w") as g:
        lines = f.read().splitlines()
        g.write(lines[0] + ",stamp\n" + "".join(f"{l},{i * 0.01:.2f}\n" for i, l in enumerate(lines[1:])))
    timed = path("unit-t.csv")
    default = batch_document(unit)
    cases = [
        (unit, ["--method", "mse"], True), (unit, ["--fit", "taubin"], True), (unit, ["--k-form", "document"], True),
        (unit, ["--radius", "unit"], True), (unit, ["--bias", "mean"], True), (unit, ["--document"], True),
        (unit, ["--rows", "2:1800"], True), (unit, ["--min-coverage", "30"], False),
        (unit, ["--max-iterations", "1"], True), (unit, ["--no-outliers"], True), (unit, ["--no-saturation"], True), (unit, ["--no-offset-model"], False),
        (unit, ["--no-centre-drift"], False), (unit, ["--format", "csv"], False), (unit, ["--sets", "azimuth"], False),
        (odd, ["--x", "mag_a", "--y", "mag_b", "--azimuth", "heading", "--delimiter", ";"], None),
        (timed, ["--time", ":10", "--time-column", "stamp"], True),
    ]
    for file, options, changes in cases:
        want = json.loads(run("calibrate", file, "--json", *options).stdout)
        got = batch_document(file, *options)
        label = "batch " + " ".join(options)
        check(f"{label}: the unit's document is calibrate's with the same option", same_calibration(got, want))
        if changes is True:
            check(f"{label}: changes the calibration", not same_calibration(got, default))
        if changes is None:
            out = run("batch", file, "--out-dir", path("batch-plain"), "--fixed-time", "2026-01-01T00:00:00Z", expect=None)
            doc = os.path.join(path("batch-plain"), "unit-b.json")
            check(f"{label}: without them the unit is refused or read otherwise",
                  out.returncode != 0 or not same_calibration(json.load(open(doc)), want))


def main():
    shutil.rmtree(WORK, ignore_errors=True)
    os.makedirs(WORK)
    simulate_options()
    calibrate_options()
    verify_options()
    batch_options()
    if failures:
        print("\n".join(["failed:"] + failures))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
