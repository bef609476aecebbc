#!/usr/bin/env python3
"""magcal batch end to end (ctest -R cli.batch): Debian's python3, standard library only.

    test_batch.py MAGCAL WORKDIR CASE

`setup` simulates 200 small units (magcal simulate --seed N --samples 90) and
the bad ones into WORKDIR/units and writes WORKDIR/manifest.csv; every other
case uses them, each in its own WORKDIR/CASE folder:

  equivalence  each good unit's DIR/<unit>.json equals `magcal calibrate FILE --out`
               byte for byte; every unit in the summary, in manifest order, with
               the right status, hash and message; exit status 3; no JSON for a bad unit
  jobs         --jobs 1 and --jobs 2 write the same summary bytes (CSV and JSONL)
  resume       a rerun skips every unit; a changed capture or option is redone, alone;
               --force redoes all; a deleted JSON is redone
  db           the SQLite file holds one row per unit and run, a runs row per run,
               schema version 1; magcal history lists a unit's rows
  operands     files and folders as operands; unit ids from file names; exit 0 when all are good
  errors       manifest and option errors name the line and stop the run before it starts
  findings     every bad manifest row in one run; what a folder passes over is noted, an
               empty folder refused; a unit failing on a rerun keeps its previous JSON;
               a missing column is named, with one exit status for name and index
"""
import csv
import hashlib
import io
import json
import os
import shutil
import sqlite3
import subprocess
import sys

MAGCAL, WORK, CASE = sys.argv[1], sys.argv[2], sys.argv[3]
UNITS = os.path.join(WORK, "units")
MANIFEST = os.path.join(WORK, "manifest.csv")
N_GOOD = 200
FIXED = "2026-12-24T12:00:00Z"
COLUMNS = ("unit,file,input_sha256,samples_used,samples_rejected,grade,predicted_roll_rms_deg,"
           "k11,k12,k21,k22,b_x,b_y,status,message,library_version,options,created_utc").split(",")
# Units that must fail, each with what its message must say. (A capture of
# one azimuth is not among them: magcal calibrates one turn, graded at best
# B since the coupling across headings is not measured; --min-grade A
# catches it.)
BAD = {
    "bad-truncated": "INSUFFICIENT_COVERAGE",
    "bad-missing": "cannot open: No such file",
    "bad-unreadable": "cannot read: Is a directory",
    "bad-garbage": "no samples read",
}
ONE_AZIMUTH = "one-azimuth"


def run(*args, expect=None, env=None):
    p = subprocess.run([MAGCAL, *args], capture_output=True, text=True, env=env)
    if expect is not None and p.returncode != expect:
        sys.exit(f"FAIL: magcal {' '.join(args)}: exit {p.returncode}, expected {expect}\n"
                 f"stdout: {p.stdout[-2000:]}\nstderr: {p.stderr[-2000:]}")
    return p


def check(cond, what):
    if not cond:
        sys.exit("FAIL: " + what)


def good_units():
    return [f"unit-{i:04d}" for i in range(1, N_GOOD + 1)]


def fresh(name):
    d = os.path.join(WORK, name)
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(d)
    return d


def sha256(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def read_summary(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    check(rows[0] == COLUMNS, f"summary header {rows[0]}")
    return [dict(zip(COLUMNS, r)) for r in rows[1:]]


def batch(out, *extra, expect=3, jobs="2"):
    return run("batch", "--manifest", MANIFEST, "--out-dir", os.path.join(out, "cal"),
               "--summary", os.path.join(out, "summary.csv"), "--summary-jsonl", os.path.join(out, "summary.jsonl"),
               "--jobs", jobs, "--fixed-time", FIXED, *extra, expect=expect)


def setup():
    shutil.rmtree(WORK, ignore_errors=True)
    os.makedirs(UNITS)
    rows = []
    for i, unit in enumerate(good_units(), 1):
        path = os.path.join(UNITS, unit + ".csv")
        run("simulate", "--seed", str(i), "--samples", "90", "--out", path, expect=0)
        rows.append((unit, path, ""))
        if i == 50:  # the bad ones among the good, so order is tested across them
            rows.append(("bad-missing", os.path.join(UNITS, "no-such-file.csv"), ""))
            rows.append(("bad-unreadable", os.path.join(UNITS, "a-folder.csv"), ""))
        if i == 120:
            rows.append(("bad-truncated", os.path.join(UNITS, "bad-truncated.csv"), ""))
            rows.append((ONE_AZIMUTH, os.path.join(UNITS, ONE_AZIMUTH + ".csv"), ""))
            rows.append(("bad-garbage", os.path.join(UNITS, "bad-garbage.csv"), ""))
    os.makedirs(os.path.join(UNITS, "a-folder.csv"))  # opens, but cannot be read (root reads any file)
    with open(os.path.join(UNITS, "unit-0001.csv"), "rb") as f:
        head = f.read(200)
    with open(os.path.join(UNITS, "bad-truncated.csv"), "wb") as f:
        f.write(head)  # cut mid-line, inside the first azimuth
    run("simulate", "--seed", "7", "--samples", "90", "--azimuths", "0", "--out",
        os.path.join(UNITS, ONE_AZIMUTH + ".csv"), expect=0)
    with open(os.path.join(UNITS, "bad-garbage.csv"), "wb") as f:
        f.write(b"\x00\x01\x02 not a capture\n\xff\xfe,,\n")
    # One unit with its own options: a capture whose columns have other names.
    alt = os.path.join(UNITS, "alt-columns.csv")
    with open(os.path.join(UNITS, "unit-0003.csv")) as src, open(alt, "w") as dst:
        lines = src.read().splitlines()
        dst.write("heading,mag_x,mag_y\n" + "\n".join(lines[1:]) + "\n")
    rows.append(("alt-columns", alt, "--azimuth heading --x mag_x --y mag_y"))
    with open(MANIFEST, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["unit", "file", "options"])
        w.writerows(rows)


def equivalence():
    out = fresh("equivalence")
    p = batch(out)
    check("failed" in p.stdout, "the final line counts failures: " + p.stdout)
    rows = read_summary(os.path.join(out, "summary.csv"))
    with open(MANIFEST, newline="") as f:
        manifest = list(csv.DictReader(f))
    check([r["unit"] for r in rows] == [m["unit"] for m in manifest], "summary rows in manifest order")
    one = os.path.join(out, "one.json")
    for r, m in zip(rows, manifest):
        u = r["unit"]
        check(r["created_utc"] == FIXED, f"{u}: created_utc {r['created_utc']}")
        check(r["file"] == m["file"], f"{u}: file {r['file']}")
        check(r["library_version"] != "", f"{u}: library version")
        if u in BAD:
            check(r["status"] == "failed", f"{u}: status {r['status']}")
            check(any(k in r["message"] for k in BAD[u].split("|")), f"{u}: message {r['message']!r}")
            check(r["grade"] == "" and r["k11"] == "", f"{u}: no numbers for a failed unit")
            check(not os.path.exists(os.path.join(out, "cal", u + ".json")), f"{u}: no JSON for a failed unit")
            unreadable = u in ("bad-missing", "bad-unreadable")
            check(r["input_sha256"] == ("" if unreadable else sha256(m["file"])), f"{u}: hash {r['input_sha256']!r}")
            continue
        check(r["status"] == "ok", f"{u}: status {r['status']} {r['message']}")
        check(r["input_sha256"] == sha256(m["file"]), f"{u}: input_sha256")
        check(r["grade"] in "ABCDEF" and len(r["grade"]) == 1, f"{u}: grade {r['grade']}")
        for k in ("predicted_roll_rms_deg", "k11", "k12", "k21", "k22", "b_x", "b_y"):
            float(r[k])
        n_samples = 90 if u == ONE_AZIMUTH else 8 * 90
        check(int(r["samples_used"]) + int(r["samples_rejected"]) == n_samples, f"{u}: samples {r['samples_used']}")
        # The recorded options are canonical: the definition's order, each once.
        want = "--x mag_x --y mag_y --azimuth heading" if u == "alt-columns" else m["options"]
        check(r["options"] == want, f"{u}: options {r['options']!r}")
        run("calibrate", m["file"], "--out", one, *m["options"].split(), expect=0)
        with open(one, "rb") as a, open(os.path.join(out, "cal", u + ".json"), "rb") as b:
            doc = b.read()
            check(a.read() == doc, f"{u}: batch JSON differs from magcal calibrate --out")
        cal = json.loads(doc)
        check(abs(cal["K"][0][0] - float(r["k11"])) <= 1e-12 * abs(cal["K"][0][0]), f"{u}: k11 in the summary")
    with open(os.path.join(out, "summary.jsonl")) as f:
        lines = [json.loads(line) for line in f]
    check([o["unit"] for o in lines] == [r["unit"] for r in rows], "JSONL rows in order")
    check(all(list(o) == COLUMNS for o in lines), "JSONL keys are the summary columns")
    # --min-grade A: the units graded worse are low_grade (exit 3 even with no failure).
    grades = {r["unit"]: r["grade"] for r in rows if r["status"] == "ok"}
    check(grades[ONE_AZIMUTH] in "BCDEF", f"one azimuth graded {grades[ONE_AZIMUTH]}: at best B")
    picked = good_units()[:20] + [ONE_AZIMUTH]
    run("batch", *[os.path.join(UNITS, u + ".csv") for u in picked], "--min-grade", "A",
        "--summary", os.path.join(out, "grade.csv"), "--jobs", "2", expect=3)
    for r in read_summary(os.path.join(out, "grade.csv")):
        want = "ok" if grades[r["unit"]] == "A" else "low_grade"
        check(r["status"] == want, f"{r['unit']}: --min-grade A, grade {r['grade']}: {r['status']}")
    check(sum(r["status"] == "low_grade" for r in read_summary(os.path.join(out, "grade.csv"))) >= 1, "low_grade")
    print(f"equivalence: {N_GOOD + 2} JSON documents equal magcal calibrate's; {len(BAD)} failures isolated")


def jobs():
    out1, out2 = fresh("jobs1"), fresh("jobs2")
    batch(out1, jobs="1")
    batch(out2, jobs="2")
    for name in ("summary.csv", "summary.jsonl"):
        with open(os.path.join(out1, name), "rb") as a, open(os.path.join(out2, name), "rb") as b:
            check(a.read() == b.read(), f"{name}: --jobs 1 and --jobs 2 differ")
    env = dict(os.environ, SOURCE_DATE_EPOCH="1798113600")  # 2026-12-24T12:00:00Z
    p = run("batch", os.path.join(UNITS, "unit-0001.csv"), "--summary", os.path.join(out1, "epoch.csv"), env=env,
            expect=0)
    check(read_summary(os.path.join(out1, "epoch.csv"))[0]["created_utc"] == FIXED, "SOURCE_DATE_EPOCH: " + p.stderr)
    print("jobs: the summaries of --jobs 1 and --jobs 2 are the same bytes")


def statuses(out):
    return {r["unit"]: r for r in read_summary(os.path.join(out, "summary.csv"))}


def resume():
    out = fresh("resume")
    batch(out)
    first = statuses(out)
    mtimes = {u: os.stat(os.path.join(out, "cal", u + ".json")).st_mtime_ns for u in good_units()}
    # The same run again: every good unit skipped, with its first numbers; the bad ones tried again.
    batch(out)
    again = statuses(out)
    for u, r in again.items():
        want = "failed" if u in BAD else "skipped"
        check(r["status"] == want, f"rerun {u}: {r['status']} {r['message']}")
        if u not in BAD:
            for k in ("input_sha256", "grade", "k11", "k22", "b_x", "b_y", "samples_used", "created_utc"):
                check(r[k] == first[u][k], f"rerun {u}: {k} {r[k]} != {first[u][k]}")
    check(all(os.stat(os.path.join(out, "cal", u + ".json")).st_mtime_ns == mtimes[u] for u in good_units()),
          "a skipped unit's JSON is not rewritten")
    # One capture changes, one JSON is deleted: those two are redone, nothing else.
    changed = os.path.join(WORK, "resume-units")
    shutil.rmtree(changed, ignore_errors=True)
    shutil.copytree(UNITS, changed)
    run("simulate", "--seed", "999", "--samples", "90", "--out", os.path.join(changed, "unit-0042.csv"), expect=0)
    with open(MANIFEST) as f:
        text = f.read().replace(UNITS + "/", changed + "/")
    manifest2 = os.path.join(out, "manifest2.csv")
    with open(manifest2, "w") as f:
        f.write(text)
    os.remove(os.path.join(out, "cal", "unit-0100.json"))
    run("batch", "--manifest", manifest2, "--out-dir", os.path.join(out, "cal"), "--summary",
        os.path.join(out, "summary.csv"), "--jobs", "2", "--fixed-time", FIXED, expect=3)
    third = statuses(out)
    redone = sorted(u for u, r in third.items() if r["status"] == "ok")
    check(redone == ["unit-0042", "unit-0100"], f"redone after a change: {redone}")
    check(third["unit-0042"]["input_sha256"] != first["unit-0042"]["input_sha256"], "the changed unit's new hash")
    check(third["unit-0100"]["k11"] == first["unit-0100"]["k11"], "a deleted JSON is redone to the same numbers")
    # An option changed for every unit: all redone; --force: all redone.
    batch(out, "--outlier-sigma", "6")
    check(all(r["status"] in ("ok", "failed") for r in statuses(out).values()), "a changed option redoes every unit")
    batch(out, "--outlier-sigma", "6", "--force")
    check(all(r["status"] in ("ok", "failed") for r in statuses(out).values()), "--force redoes every unit")
    batch(out, "--outlier-sigma", "6")
    check(sum(r["status"] == "skipped" for r in statuses(out).values()) == N_GOOD + 2, "skipped after --force")
    # A second run on the same folder while one holds it is refused.
    import fcntl
    with open(os.path.join(out, "cal", ".magcal-batch.lock"), "a") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        p = batch(out, expect=1)
        check("another magcal batch is writing to this folder" in p.stderr, p.stderr)
    print("resume: a rerun skips unchanged units and redoes exactly the changed ones")


def db():
    out = fresh("db")
    path = os.path.join(out, "record.sqlite")
    batch(out, "--db", path)
    batch(out, "--db", path)  # the second run: skipped units get their row too
    con = sqlite3.connect(path)
    check(con.execute("PRAGMA user_version").fetchone()[0] == 1, "schema version 1")
    n_units = N_GOOD + 2 + len(BAD)
    runs = con.execute("SELECT id, units, ok, skipped, failed, finished_utc FROM runs ORDER BY id").fetchall()
    check(len(runs) == 2, f"runs: {runs}")
    check(runs[0][1:5] == (n_units, N_GOOD + 2, 0, len(BAD)), f"first run totals {runs[0]}")
    check(runs[1][1:5] == (n_units, 0, N_GOOD + 2, len(BAD)), f"second run totals {runs[1]}")
    per = con.execute("SELECT run_id, unit, COUNT(*) FROM calibrations GROUP BY run_id, unit").fetchall()
    check(len(per) == 2 * n_units and all(c == 1 for _, _, c in per), "one row per unit and run")
    row = con.execute("SELECT status, grade, k11, calibration_json, input_sha256, options, created_utc FROM calibrations "
                      "WHERE unit = 'unit-0007' AND run_id = ?", (runs[0][0],)).fetchone()
    with open(os.path.join(out, "cal", "unit-0007.json")) as f:
        check(row[3] == f.read(), "calibration_json is the unit's document")
    check(row[0] == "ok" and row[4] == sha256(os.path.join(UNITS, "unit-0007.csv")) and row[6] == FIXED, str(row[:3]))
    bad = con.execute("SELECT status, message, calibration_json FROM calibrations WHERE unit = 'bad-missing'").fetchall()
    check(all(s == "failed" and "cannot open" in m and j is None for s, m, j in bad), f"bad-missing rows {bad}")
    con.close()
    p = run("history", "unit-0007", "--db", path, expect=0)
    check("unit unit-0007: 2 calibration records" in p.stdout and "skipped" in p.stdout, p.stdout)
    p = run("history", "unit-0007", "--db", path, "--json", expect=0)
    h = json.loads(p.stdout)
    check([r["status"] for r in h] == ["ok", "skipped"], f"history statuses {[r['status'] for r in h]}")
    check(h[0]["calibration"]["schema"] == "magcal.calibration", "history carries the document")
    run("history", "no-such-unit", "--db", path, expect=1)
    run("history", "unit-0007", "--db", os.path.join(out, "absent.sqlite"), expect=1)
    # A newer schema is refused, not written over.
    con = sqlite3.connect(path)
    con.execute("PRAGMA user_version = 9")
    con.commit()
    con.close()
    p = run("batch", os.path.join(UNITS, "unit-0001.csv"), "--db", path, expect=1)
    check("newer" in p.stderr, p.stderr)
    print("db: one row per unit and run, history lists them")


def operands():
    out = fresh("operands")
    folder = os.path.join(out, "in")
    os.makedirs(folder)
    for u in good_units()[:10]:
        shutil.copy(os.path.join(UNITS, u + ".csv"), folder)
    with open(os.path.join(folder, "notes.md"), "w") as f:
        f.write("not a capture\n")
    os.makedirs(os.path.join(folder, "old.csv"))  # a folder is not a unit
    shutil.copy(os.path.join(UNITS, "unit-0011.csv"), os.path.join(out, "SN-4711.txt"))
    p = run("batch", folder, os.path.join(out, "SN-4711.txt"), "--summary", os.path.join(out, "s.csv"), "--progress",
            "jsonl", expect=0)
    rows = read_summary(os.path.join(out, "s.csv"))
    check([r["unit"] for r in rows] == good_units()[:10] + ["SN-4711"], f"units {[r['unit'] for r in rows]}")
    # What the folder passed over is noted first (findings tests the note itself).
    lines = p.stderr.splitlines()
    check(lines[0] == f"magcal batch: {folder}: note: passed over 1 file not named *.csv or *.txt (notes.md), "
          "1 folder (old.csv)", lines[0])
    events = [json.loads(line) for line in lines[1:]]
    check(events[-1]["event"] == "end" and events[-1]["done"] == 11 and events[-1]["failed"] == 0, str(events[-1]))
    p = run("batch", folder, "--progress", "text", expect=0)
    check("10/10 done, 0 failed" in p.stderr, p.stderr)
    # The run's own summary in the folder is not a unit, on the first run or the next.
    for _ in range(2):
        run("batch", folder, "--summary", os.path.join(folder, "summary.csv"), expect=0)
        check(len(read_summary(os.path.join(folder, "summary.csv"))) == 10, "the summary is not a unit")
    p = run("batch", os.path.join(folder, "summary.csv"), "--summary", os.path.join(folder, "summary.csv"), expect=2)
    check("is the --summary file" in p.stderr, p.stderr)
    print("operands: folders and files, ids from file names")


def errors():
    out = fresh("errors")
    def manifest(text):
        path = os.path.join(out, "m.csv")
        with open(path, "w") as f:
            f.write(text)
        return path
    unit = os.path.join(UNITS, "unit-0001.csv")
    cases = [
        (f"unit,file\nA,{unit}\nA,{unit}\n", "m.csv:3: unit A is also named by .*m.csv:2"),
        (f"unit,file,options\nA,{unit},--colour red\n", "m.csv:2: unit A: options: unknown option --colour"),
        (f"unit,file,options\nA,{unit},--min-coverage 400\n", "m.csv:2: unit A: options: option --min-coverage"),
        (f"unit,path\nA,{unit}\n", "m.csv:1: unknown column 'path'"),
        (f"unit,file\n../x,{unit}\n", "m.csv:2: the unit id '../x'"),
        (f"unit,file\nA,\"{unit}\n", "m.csv:2: unterminated quoted field"),
        (f"unit,file\nA\n", "m.csv:2: 1 fields, the header has 2"),
    ]
    import re
    for text, want in cases:
        p = run("batch", "--manifest", manifest(text), "--out-dir", os.path.join(out, "cal"), expect=2)
        check(re.search(want, p.stderr), f"manifest {text!r}: stderr {p.stderr!r}, wanted {want}")
        check(not os.path.exists(os.path.join(out, "cal")), "nothing is written before the run starts")
    p = run("batch", expect=2)
    check("no units" in p.stderr, p.stderr)
    # A second --manifest would replace the first's units: refused, both named.
    first = manifest(f"unit,file\nA,{unit}\n")
    p = run("batch", "--manifest", first, "--manifest", first, "--out-dir", os.path.join(out, "cal"), expect=2)
    check("option --manifest given twice" in p.stderr, p.stderr)
    p = run("batch", unit, "--jobs", "0", expect=2)
    check("--jobs" in p.stderr, p.stderr)
    p = run("batch", unit, "--fixed-time", "2026-02-30T00:00:00Z", expect=2)
    check("--fixed-time" in p.stderr, p.stderr)
    p = run("batch", unit, "--out", "x.json", expect=2)
    check("unknown option --out" in p.stderr, p.stderr)
    print("errors: bad manifests and options stop the run with their place")


def findings():
    import re
    out = fresh("findings")
    unit = os.path.join(UNITS, "unit-0001.csv")
    # Every bad row of a manifest, each with its line, in one run.
    m = os.path.join(out, "m.csv")
    with open(m, "w") as f:
        f.write(f"unit,file,options\nA,{unit},\n../x,{unit},\nB\nC,{unit},--colour red\nA,{unit},\n"
                f"D,\"{unit}\n")
    p = run("batch", "--manifest", m, "--out-dir", os.path.join(out, "cal"), expect=2)
    for want in (r"m\.csv:3: the unit id '\.\./x'", r"m\.csv:4: 1 fields, the header has 3",
                 r"m\.csv:5: unit C: options: unknown option --colour", r"m\.csv:6: unit A is also named by .*m\.csv:2",
                 r"m\.csv:7: unterminated quoted field", r"5 problems in the units; nothing was calibrated"):
        check(re.search(want, p.stderr), f"manifest: {want} not in {p.stderr!r}")
    check(not os.path.exists(os.path.join(out, "cal")), "nothing is written when a row is bad")
    # A folder: what it passes over is noted by kind; one without a capture is refused.
    folder = os.path.join(out, "in")
    os.makedirs(os.path.join(folder, "old.csv"))
    for name in ("notes.md", ".hidden.csv"):
        with open(os.path.join(folder, name), "w") as f:
            f.write("not a capture\n")
    p = run("batch", folder, unit, expect=2)
    check("in: the folder holds no capture (*.csv, *.txt); passed over 1 file not named *.csv or *.txt (notes.md), "
          "1 folder (old.csv), 1 hidden entry (.hidden.csv)" in p.stderr, p.stderr)
    empty = os.path.join(out, "empty")
    os.makedirs(empty)
    p = run("batch", empty, unit, expect=2)
    check("empty: the folder holds no capture (*.csv, *.txt)\n" in p.stderr, p.stderr)
    shutil.copy(unit, folder)
    p = run("batch", folder, "--errors", "json", expect=0)
    notes = [json.loads(line) for line in p.stderr.splitlines()]
    check(notes == [{"command": "batch", "code": "NOTE", "message": "passed over 1 file not named *.csv or *.txt "
                     "(notes.md), 1 folder (old.csv), 1 hidden entry (.hidden.csv)", "file": folder, "line": None}],
          f"folder note: {notes}")
    # A rerun whose unit now fails keeps the last good calibration, and says so.
    caps = os.path.join(out, "caps")
    os.makedirs(caps)
    cap = os.path.join(caps, "SN-1.csv")
    shutil.copy(unit, cap)
    cal, summary = os.path.join(out, "keep"), os.path.join(out, "keep.csv")
    run("batch", cap, "--out-dir", cal, "--summary", summary, "--fixed-time", FIXED, expect=0)
    with open(os.path.join(cal, "SN-1.json"), "rb") as f:
        good = f.read()
    with open(unit, "rb") as src, open(cap, "wb") as dst:
        dst.write(src.read(200))  # cut inside the first azimuth
    run("batch", cap, "--out-dir", cal, "--summary", summary, "--fixed-time", FIXED, expect=3)
    row = read_summary(summary)[0]
    check(row["status"] == "failed" and "INSUFFICIENT_COVERAGE" in row["message"], str(row))
    check(row["message"].endswith(f"; the previous calibration {cal}/SN-1.json (of {FIXED}) is kept"), row["message"])
    with open(os.path.join(cal, "SN-1.json"), "rb") as f:
        check(f.read() == good, "the previous calibration is kept byte for byte")
    check(not any(n.endswith(".tmp") for n in os.listdir(cal)), f"no temporary left: {os.listdir(cal)}")
    # A column the options choose that the capture lacks: named as calibrate
    # names it, and one exit status (2) for a name and an index.
    columns = [
        (["--x", "nope"], "unit-0001.csv:1: no column named 'nope' (x); columns: azimuth_deg, x, y"),
        (["--x", "9"], "unit-0001.csv:1: column index 9 chosen, but the header has 3 columns"),
        (["--x", "9", "--y", "10"], "unit-0001.csv:1: column index 9 chosen, but the header has 3 columns"),
        (["--azimuth", "heading"], "unit-0001.csv:1: no column named 'heading' (azimuth)"),
    ]
    for opts, want in columns:
        p = run("calibrate", unit, *opts, expect=2)
        check(want in p.stderr.splitlines()[-1], f"calibrate {opts}: {p.stderr.splitlines()[-1]!r}")
        run("batch", unit, *opts, "--summary", summary, expect=3)
        row = read_summary(summary)[0]
        check(row["status"] == "failed" and want in row["message"] and "no samples read" in row["message"],
              f"batch {opts}: {row['message']!r}")
    print("findings: every bad row named; folders noted; a failed rerun keeps its JSON; columns named")


{"setup": setup, "equivalence": equivalence, "jobs": jobs, "resume": resume, "db": db, "operands": operands,
 "errors": errors, "findings": findings}[CASE]()
