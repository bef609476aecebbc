#!/usr/bin/python3
"""The real-data benchmark: every method on every real recording, scored the
way each recording allows (docs/evaluation.md, "Real recordings: the
benchmark").

    eval/real/benchmark.py --cli build/bin/magcal [--data DIR] [--fast] [--check] [--markdown]

Recordings are listed in eval/real/recordings.json and looked for under
tests/data/real/ (vendored) and then DIR (--data, else $MAGCAL_REAL_DATA_DIR:
the recordings kept outside the repository); an absent one is skipped with
a message. Every calibration and
every roll comes from the magcal CLI (calibrate, apply), so the benchmark
judges the product, not a copy of it. --check exits non-zero where the
issue's criteria fail (the default against the best plain single-ellipse
fit, the tracker against the fixed calibration, the prediction against the
reference, tumbles refused or graded D/E).
"""
from __future__ import annotations

import argparse
import csv
import io
import json
import math
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
VENDORED = ROOT / "tests" / "data" / "real"
SEARCH = [VENDORED]  # main() appends the outside folder

PLAIN = ["lsq", "direct", "taubin", "geometric"]
# (name, arguments, sets by turns?)
METHODS = [
    ("default", [], True),
    ("default, one set", [], False),
    ("document", ["--document"], True),
    ("default, no centre drift", ["--no-centre-drift"], True),
    ("default, no offset model", ["--no-offset-model"], True),
    ("default, bias mean", ["--bias", "mean"], True),
    ("default, no outliers", ["--no-outliers"], True),
] + [(f"plain {f}", ["--method", "traditional", "--fit", f, "--no-outliers", "--bias", "mean"], False)
     for f in PLAIN]

# The tolerances: the default within 2% (or 0.02 deg) of the best
# plain fit, the tracker within 5% of the fixed calibration, observed over
# predicted in [0.5, 2].
TOL_REL, TOL_ABS, TRACK_REL, RATIO = 0.02, 0.02, 0.05, (0.5, 2.0)


def find(rec: dict, name: str) -> Path | None:
    for base in SEARCH:
        p = base / rec["source"] / name
        if p.is_file():
            return p
    return None


def read_table(path: Path) -> tuple[list[str] | None, list[list[str]]]:
    """The file's header (None when it has none) and its data rows, as the
    CLI counts them (1-based line numbers kept in the row's position)."""
    lines = path.read_text().splitlines()
    header = None
    rows = []
    for ln in lines:
        cells = ln.split(",")
        try:
            [float(c) for c in cells]
            rows.append(cells)
        except ValueError:
            if not rows:
                header = cells
    return header, rows


def column(header: list[str] | None, rows: list[list[str]], name: str) -> np.ndarray:
    idx = header.index(name) if header and name in header else int(name)
    return np.array([float(r[idx]) for r in rows])


class Cli:
    def __init__(self, exe: str):
        self.exe = exe

    def calibrate(self, path: Path, args: list[str]) -> tuple[dict | None, str]:
        p = subprocess.run([self.exe, "calibrate", str(path), *args, "--json"], capture_output=True, text=True)
        if p.returncode != 0:
            return None, p.stderr.strip().splitlines()[-1] if p.stderr.strip() else f"exit {p.returncode}"
        return json.loads(p.stdout), ""

    def apply(self, cal: dict, path: Path, pair: list[str], track: bool = False) -> np.ndarray:
        with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as f:
            json.dump(cal, f)
            name = f.name
        try:
            args = [self.exe, "apply", "--calibration", name, str(path), "--x", pair[0], "--y", pair[1]]
            if track:
                args.append("--track")
            p = subprocess.run(args, capture_output=True, text=True, check=True)
        finally:
            os.unlink(name)
        out = np.loadtxt(io.StringIO(p.stdout), delimiter=",", skiprows=1, ndmin=2)
        return out  # x, y, roll_deg


def reference_angle(rec: dict, t_mag: np.ndarray) -> np.ndarray | None:
    ref = rec.get("reference")
    if not ref:
        return None
    path = find(rec, ref["file"])
    if path is None:
        return None
    h, rows = read_table(path)
    t = column(h, rows, ref["time"])
    w = column(h, rows, ref["rate"])
    ang = np.concatenate([[0.0], np.cumsum(0.5 * (w[1:] + w[:-1]) * np.diff(t))])
    return np.interp(t_mag, t, ang), (t, ang)


def score_reference(roll: np.ndarray, t: np.ndarray, ref: np.ndarray) -> float:
    """RMS heading error (deg) after the offset and a linear drift (an unknown
    gyro bias) are fitted, and the direction of turning matched."""
    h = np.unwrap(np.radians(roll)) * 180 / math.pi
    best = math.inf
    for sign in (1, -1):
        e = h - sign * ref
        A = np.vstack([np.ones_like(t), t - t.mean()]).T
        c, *_ = np.linalg.lstsq(A, e, rcond=None)
        best = min(best, float(np.sqrt(np.mean((e - A @ c) ** 2))))
    return best


def aligned_reference(roll: np.ndarray, t: np.ndarray, ref: np.ndarray) -> np.ndarray:
    """The gyro angle as a heading in the roll's frame: the turning direction
    matched and the offset and linear drift (the gyro's unknown bias) fitted
    to this roll, as score_reference does. What verify takes as --reference."""
    h = np.unwrap(np.radians(roll)) * 180 / math.pi
    A = np.vstack([np.ones_like(t), t - t.mean()]).T
    best = None
    for sign in (1, -1):
        e = h - sign * ref
        c, *_ = np.linalg.lstsq(A, e, rcond=None)
        rms = float(np.sqrt(np.mean((e - A @ c) ** 2)))
        if best is None or rms < best[0]:
            best = (rms, sign * ref + A @ c)
    return best[1]


def correction_held_out(cli: "Cli", rec: dict, header, rows, t, ref, masks, tmp: Path) -> dict:
    """The deviation correction held out: for each turn, the default
    calibrated on the other turns, the correction fitted by magcal verify
    --fit-correction against the gyro on those turns, both scored on the
    turn left out (each against the gyro with its own offset and drift)."""
    pair = rec["pair"]
    plain, corrected, orders = [], [], []
    for j, mj in enumerate(masks):
        train = tmp / f"{rec['id']}-ctrain-{j}.csv"
        write_subset(header, rows, ~mj, train)
        test = tmp / f"{rec['id']}-ctest-{j}.csv"
        write_subset(header, rows, mj, test)
        args = ["--x", pair[0], "--y", pair[1]] + (["--sets", "turns"] if len(masks) > 2 else [])
        cal, err = cli.calibrate(train, args)
        if cal is None:
            return {"error": err}
        roll = cli.apply(cal, train, pair)[:, 2]
        ref_train = aligned_reference(roll, t[~mj], ref[~mj])
        withref = tmp / f"{rec['id']}-cref-{j}.csv"
        with open(withref, "w") as f:
            f.write(",".join(header + ["gyro_heading_deg"]) + "\n")
            for i, r in zip(np.flatnonzero(~mj), ref_train):
                f.write(",".join(rows[i] + [repr(float(r))]) + "\n")
        with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as f:
            json.dump(cal, f)
            cal_path = f.name
        out_path = tmp / f"{rec['id']}-ccal-{j}.json"
        try:
            p = subprocess.run([cli.exe, "verify", "--calibration", cal_path, str(withref), "--x", pair[0], "--y", pair[1],
                                "--reference", "gyro_heading_deg", "--fit-correction", "--out", str(out_path)],
                               capture_output=True, text=True)
        finally:
            os.unlink(cal_path)
        if p.returncode != 0 and "no correction was fitted" in p.stderr:
            cal2 = cal  # verify found no order that predicts held-out samples better than none
            orders.append(0)
        elif p.returncode != 0:
            return {"error": p.stderr.strip().splitlines()[-1] if p.stderr.strip() else f"exit {p.returncode}"}
        else:
            cal2 = json.loads(out_path.read_text())
            orders.append(cal2["correction"]["order"])
        plain.append(score_reference(cli.apply(cal, test, pair)[:, 2], t[mj], ref[mj]))
        corrected.append(score_reference(cli.apply(cal2, test, pair)[:, 2], t[mj], ref[mj]))
    rms = lambda v: float(np.sqrt(np.mean(np.square(v))))
    return {"held_out_reference_deg": rms(plain), "held_out_corrected_deg": rms(corrected),
            "per_turn": [[float(a), float(b)] for a, b in zip(plain, corrected)], "orders": orders}


def circularity(xy: np.ndarray) -> float:
    r = np.hypot(xy[:, 0], xy[:, 1])
    return float(100 * r.std() / r.mean())


def write_subset(header, rows, keep: np.ndarray, path: Path) -> None:
    with open(path, "w") as f:
        if header:
            f.write(",".join(header) + "\n")
        for i in np.flatnonzero(keep):
            f.write(",".join(rows[i]) + "\n")


def turn_masks(cal: dict, n: int, header_lines: int) -> list[np.ndarray]:
    masks = []
    for a in cal["report"]["azimuths"]:
        first, last = a["rows"]
        m = np.zeros(n, bool)
        m[first - 1 - header_lines:last - header_lines] = True
        masks.append(m)
    return masks


def run_recording(cli: Cli, rec: dict, tmp: Path) -> dict:
    path = find(rec, rec["file"])
    if path is None:
        return {"id": rec["id"], "skipped": f"{rec['source']}/{rec['file']} is absent (outside the repository)"}
    header, rows = read_table(path)
    pair = rec["pair"]
    offset_lines = 1 if header else 0
    if rec["id"].startswith("tomisuarez2"):
        offset_lines = 3
    out = {"id": rec["id"], "license": rec["license"], "samples": len(rows), "methods": {}}
    turns_arg = ["--x", pair[0], "--y", pair[1]]
    if rec["kind"] == "tumble":
        cal, err = cli.calibrate(path, turns_arg + ["--sets", "turns"])
        out["tumble"] = {"refused": cal is None, "message": err,
                         "grade": None if cal is None else cal["report"]["quality"]["grade"]}
        return out
    t = column(header, rows, rec["time"]) if rec.get("time") else np.arange(len(rows), dtype=float)
    got = reference_angle(rec, t)
    ref = got[0] if got else None
    lag = 0.0
    if got is not None:
        # One lag per recording, found with a plain fit and used for every
        # method alike (the two sensors' clocks differ).
        cal, _ = cli.calibrate(path, turns_arg + ["--method", "traditional", "--fit", "direct", "--no-outliers"])
        roll = cli.apply(cal, path, pair)[:, 2]
        tr, ang = got[1]
        lags = np.arange(-0.3, 0.3001, 0.002)
        errs = [score_reference(roll, t, np.interp(t - L, tr, ang)) for L in lags]
        lag = float(lags[int(np.argmin(errs))])
        ref = np.interp(t - lag, tr, ang)
        out["lag_s"] = lag
    base, err = cli.calibrate(path, turns_arg + ["--sets", "turns"])
    if base is None:
        out["error"] = err
        return out
    masks = turn_masks(base, len(rows), offset_lines)
    out["turns"] = len(masks)
    for name, args, by_turns in METHODS:
        a = turns_arg + args + (["--sets", "turns"] if by_turns else [])
        cal, err = cli.calibrate(path, a)
        m = {"error": err} if cal is None else {}
        if cal is not None:
            res = cli.apply(cal, path, pair)
            m["circularity_pct"] = circularity(res[:, :2])
            m["predicted_deg"] = cal["report"]["predicted_roll_rms_deg"]
            m["grade"] = cal["report"]["quality"]["grade"]
            if ref is not None:
                m["reference_deg"] = score_reference(res[:, 2], t, ref)
                if name == "default":
                    tr = cli.apply(cal, path, pair, track=True)
                    m["tracker_deg"] = score_reference(tr[:, 2], t, ref)
        # Held out: calibrate on every other turn, score this one.
        ho_ref, ho_circ = [], []
        for j, mj in enumerate(masks if len(masks) > 1 else []):
            train = tmp / f"{rec['id']}-train-{j}.csv"
            write_subset(header, rows, ~mj, train)
            test = tmp / f"{rec['id']}-test-{j}.csv"
            write_subset(header, rows, mj, test)
            train_args = list(a)
            if by_turns and len(masks) == 2:
                train_args.remove("--sets"), train_args.remove("turns")
            c, e = cli.calibrate(train, train_args)
            if c is None:
                ho_ref, ho_circ = None, None
                m["held_out_error"] = e
                break
            r = cli.apply(c, test, pair)
            ho_circ.append(circularity(r[:, :2]))
            if ref is not None:
                ho_ref.append(score_reference(r[:, 2], t[mj], ref[mj]))
        if ho_circ:
            m["held_out_circularity_pct"] = float(np.sqrt(np.mean(np.square(ho_circ))))
        if ho_ref:
            m["held_out_reference_deg"] = float(np.sqrt(np.mean(np.square(ho_ref))))
        out["methods"][name] = m
    if ref is not None and len(masks) > 1:
        out["correction"] = correction_held_out(cli, rec, header, rows, t, ref, masks, tmp)
    return out


def key_scores(m: dict) -> list[tuple[str, float]]:
    ks = []
    for k in ("reference_deg", "held_out_reference_deg"):
        if k in m:
            ks.append((k, m[k]))
    if not ks:
        for k in ("circularity_pct", "held_out_circularity_pct"):
            if k in m:
                ks.append((k, m[k]))
    return ks


def check(results: list[dict]) -> list[tuple[str, str, str]]:
    """(recording, criterion, message) for every criterion not met."""
    failures = []
    for r in results:
        if "skipped" in r:
            continue
        if "tumble" in r:
            tb = r["tumble"]
            if not tb["refused"] and tb["grade"] not in ("D", "E"):
                failures.append((r["id"], "tumble", f"a tumble calibrated with grade {tb['grade']}"))
            continue
        if "error" in r:
            failures.append((r["id"], "error", r["error"]))
            continue
        d = r["methods"]["default"]
        if "error" in d:
            failures.append((r["id"], "error", f"default failed: {d['error']}"))
            continue
        for key, v in key_scores(d):
            best = min((r["methods"][f"plain {f}"].get(key, math.inf) for f in PLAIN), default=math.inf)
            if v > max(best * (1 + TOL_REL), best + TOL_ABS):
                failures.append((r["id"], f"default {key}", f"default {key} {v:.3f} against the best plain fit's {best:.3f}"))
        if "tracker_deg" in d and d["tracker_deg"] > d["reference_deg"] * (1 + TRACK_REL):
            failures.append((r["id"], "tracker", f"tracker {d['tracker_deg']:.3f} deg against fixed {d['reference_deg']:.3f}"))
        c = r.get("correction")
        if c is not None:
            if "error" in c:
                failures.append((r["id"], "correction", f"the correction could not be fitted: {c['error']}"))
            elif c["held_out_corrected_deg"] > c["held_out_reference_deg"] * (1 + TOL_REL):
                failures.append((r["id"], "correction", f"held out, the correction makes it worse: "
                                 f"{c['held_out_corrected_deg']:.3f} against {c['held_out_reference_deg']:.3f} deg"))
        if "held_out_reference_deg" in d:
            ratio = d["held_out_reference_deg"] / d["predicted_deg"]
            if not RATIO[0] <= ratio <= RATIO[1]:
                failures.append((r["id"], "prediction", f"held-out observed/predicted {ratio:.2f} outside [0.5, 2]"))
    return failures


def fmt(v) -> str:
    return "" if v is None else (f"{v:.3f}" if isinstance(v, float) else str(v))


def markdown(results: list[dict]) -> str:
    lines = []
    for r in results:
        if "skipped" in r:
            lines.append(f"- {r['id']}: skipped ({r['skipped']})")
            continue
        if "tumble" in r:
            tb = r["tumble"]
            lines.append(f"- {r['id']} (tumble, {r['license']}): " +
                         ("refused: " + tb["message"] if tb["refused"] else f"grade {tb['grade']}"))
            continue
        lines.append("")
        head = f"**{r['id']}** ({r['license']}, {r['samples']} samples, {r.get('turns', '?')} turns"
        if "lag_s" in r:
            head += f", gyro lag {r['lag_s']:+.3f} s"
        lines.append(head + ")")
        lines.append("")
        lines.append("| method | vs gyro (deg) | held out vs gyro | circularity % | held out circularity % | predicted (deg) | grade | tracker vs gyro |")
        lines.append("|---|---|---|---|---|---|---|---|")
        for name, m in r["methods"].items():
            if "error" in m:
                lines.append(f"| {name} | failed: {m['error'][:80]} | | | | | | |")
                continue
            lines.append("| " + " | ".join([name] + [fmt(m.get(k)) for k in (
                "reference_deg", "held_out_reference_deg", "circularity_pct", "held_out_circularity_pct",
                "predicted_deg", "grade", "tracker_deg")]) + " |")
        c = r.get("correction")
        if c is not None and "error" not in c:
            lines.append(f"| default + deviation correction (fitted on the other turns against the gyro; orders "
                         f"{', '.join(map(str, c['orders']))}) | | {fmt(c['held_out_corrected_deg'])} "
                         f"(without: {fmt(c['held_out_reference_deg'])}) | | | | | |")
        elif c is not None:
            lines.append(f"| default + deviation correction | failed: {c['error'][:80]} | | | | | | |")
    return "\n".join(lines)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cli", required=True, help="the magcal CLI to run")
    ap.add_argument("--data", default=os.environ.get("MAGCAL_REAL_DATA_DIR"),
                    help="the recordings kept outside the repository (default $MAGCAL_REAL_DATA_DIR)")
    ap.add_argument("--fast", action="store_true", help="only the recordings marked fast")
    ap.add_argument("--check", action="store_true", help="exit 1 where a criterion fails")
    ap.add_argument("--markdown", action="store_true", help="print the tables as markdown")
    ap.add_argument("--json", help="write every figure to this file")
    ns = ap.parse_args()
    if ns.data:
        SEARCH.append(Path(ns.data))
    recs = json.loads((Path(__file__).with_name("recordings.json")).read_text())["recordings"]
    if ns.fast:
        recs = [r for r in recs if r.get("fast")]
    cli = Cli(ns.cli)
    with tempfile.TemporaryDirectory() as d:
        results = [run_recording(cli, r, Path(d)) for r in recs]
    for r in results:
        if "skipped" in r:
            print(f"real-data benchmark: {r['id']} skipped: {r['skipped']}", file=sys.stderr)
    if ns.json:
        Path(ns.json).write_text(json.dumps(results, indent=1))
    print(markdown(results))
    if ns.check:
        failures = check(results)
        known = {(r["id"], k): why for r in recs for k, why in r.get("known_failures", {}).items()}
        ran = {r["id"] for r in results if "skipped" not in r}
        unexpected = [f for f in failures if (f[0], f[1]) not in known]
        failed = {(f[0], f[1]) for f in failures}
        fixed = [k for k in known if k[0] in ran and k not in failed]
        for rid, _, msg in failures:
            print(("KNOWN " if (rid, _) in known else "FAIL ") + f"{rid}: {msg}")
        for rid, crit in fixed:
            print(f"FIXED {rid}: '{crit}' now passes: remove it from known_failures")
        print(f"real-data benchmark: {len(ran)} recordings run, {len(failures)} criteria not met "
              f"({len(failures) - len(unexpected)} known), {len(fixed)} known failures now passing")
        return 1 if unexpected or fixed else 0
    return 0


if __name__ == "__main__":
    sys.exit(main())
