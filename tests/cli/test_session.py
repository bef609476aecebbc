"""magcal calibrate and batch on a capture session ("magcal.session" JSON):
the page's export calibrates from the samples its turn selection names, and
every kind of bad session is refused with what is wrong and where.

tests/data/session-page.json is the page's Export session of four azimuths
of two simulated turns each (js/scripts/make-session-fixture.mjs): 0 deg with
turnSelection 'one' (its first turn), 90 deg its second turn, 180 and 270 deg
all samples.

Usage: test_session.py MAGCAL_CLI SESSION_JSON WORK_DIR"""
import base64
import copy
import json
import math
import os
import re
import struct
import subprocess
import sys

cli, fixture, work = (os.path.abspath(p) for p in sys.argv[1:4])
os.makedirs(work, exist_ok=True)
failures = []
page = json.load(open(fixture))


def check(ok, what):
    if not ok:
        failures.append(what)


def run(*args):
    return subprocess.run([cli, *args], capture_output=True, text=True, cwd=work)


def write(name, doc_or_text):
    path = os.path.join(work, name)
    with open(path, "w") as f:
        f.write(doc_or_text if isinstance(doc_or_text, str) else json.dumps(doc_or_text))
    return path


def doubles(values):
    return base64.b64encode(struct.pack("<%dd" % len(values), *values)).decode()


def column(doc, i, key):
    raw = base64.b64decode(doc["azimuths"][i][key])
    return list(struct.unpack("<%dd" % (len(raw) // 8), raw))


# The export as it is: the selected samples of every azimuth.
r = run("calibrate", fixture, "--json")
check(r.returncode == 0, f"calibrate the page's session: exit {r.returncode}: {r.stderr}")
if r.returncode == 0:
    rep = json.loads(r.stdout)
    counts = [a["samples"] for a in rep["report"]["azimuths"]]
    # The first turn at 0 deg, the second at 90 deg, every sample at 180 and 270 deg.
    total = [a["count"] for a in page["azimuths"]]
    check(counts[2:] == total[2:], f"all samples at 180 and 270 deg: {counts} of {total}")
    check(0 < counts[0] < total[0] and 0 < counts[1] < total[1], f"one turn at 0 and 90 deg: {counts} of {total}")
text = run("calibrate", fixture)
check(text.returncode == 0 and re.search(r"\ninput: \d+ samples in 4 azimuth sets \(not read from text\)\n", text.stdout),
      f"the text report: {text.stdout[:300]} {text.stderr}")

# The same session through batch, which reads calibrate's inputs.
b = run("batch", fixture, "--out-dir", "cal", "--summary", "s.csv", "--jobs", "1")
check(b.returncode == 0, f"batch of the session: exit {b.returncode}: {b.stderr}")
if b.returncode == 0:
    rows = open(os.path.join(work, "s.csv")).read().splitlines()
    check(len(rows) == 2 and ",ok," in rows[1], f"batch summary: {rows}")

# Bad sessions: (name, change to the page's document or a text, stderr pattern).
nan_x = column(page, 0, "x")
nan_x[5] = math.nan


def edited(change):
    d = copy.deepcopy(page)
    change(d)
    return d


cases = [
    ("schema", edited(lambda d: d.update(schema="magcal.calibration")),
     r'field "schema" must be "magcal\.session", got "magcal\.calibration" \(SCHEMA_ERROR\)'),
    ("version", edited(lambda d: d.update(version=2)), r"version 2 is newer than this magcal reads \(1\) \(SCHEMA_ERROR\)"),
    ("no-azimuths", edited(lambda d: d.pop("azimuths")), r'field "azimuths" must be an array, got undefined \(SCHEMA_ERROR\)'),
    ("lengths", edited(lambda d: d["azimuths"][1].update(y=doubles(column(page, 1, "y")[:-1]))),
     r'field "azimuths\[1\]\.y" holds \d+ base64 characters, expected \d+ for \d+ samples \(SCHEMA_ERROR\)'),
    ("base64", edited(lambda d: d["azimuths"][2].update(t="*" + d["azimuths"][2]["t"][1:])),
     r'field "azimuths\[2\]\.t" is not valid base64 at character 0 \(SCHEMA_ERROR\)'),
    ("count", edited(lambda d: d["azimuths"][0].update(count=-1)),
     r'field "azimuths\[0\]\.count" must be a non-negative integer, got -1 \(SCHEMA_ERROR\)'),
    ("non-finite", edited(lambda d: d["azimuths"][0].update(x=doubles(nan_x))),
     r'field "azimuths\[0\]" sample 5 is not finite \(x = NaN, y = [-0-9.e]+\) \(NON_FINITE\)'),
    ("empty-set", edited(lambda d: d["azimuths"][1].update(count=0, x="", y="", t="")),
     r"no complete turn yet at azimuth 90° \(0 samples, 0° covered\); roll the carrier a full turn there first "
     r"\(INSUFFICIENT_COVERAGE\)"),
    ("no-such-turn", edited(lambda d: d["azimuths"][3].update(selection=7)),
     r"no complete turn yet at azimuth 270° \(\d+ samples, \d+° covered\).* \(INSUFFICIENT_COVERAGE\)"),
    ("selection", edited(lambda d: d["azimuths"][3].update(selection="two")),
     r'field "azimuths\[3\]\.selection" must be "all" or a turn index, got "two" \(SCHEMA_ERROR\)'),
    ("per-azimuth-cap", edited(lambda d: d["options"].update(maxSamplesPerAzimuth=100)),
     r'field "azimuths\[0\]\.count" \d+ exceeds options\.maxSamplesPerAzimuth \(100\) \(LIMIT_EXCEEDED\)'),
    ("total-cap", edited(lambda d: d["options"].update(maxTotalSamples=300)),
     r"the samples up to azimuths\[1\] \(\d+\) exceed options\.maxTotalSamples \(300\) \(LIMIT_EXCEEDED\)"),
    ("option", edited(lambda d: d["options"].update(colour="red")),
     r"field \"options\": unknown session option 'colour'; known: azimuthsDeg, .* \(SCHEMA_ERROR\)"),
    ("duplicate", edited(lambda d: d["azimuths"][1].update(azimuthDeg=0)),
     r'field "azimuths\[1\]\.azimuthDeg" 0 repeats an earlier azimuth \(SCHEMA_ERROR\)'),
    ("current", edited(lambda d: d.update(currentAzimuthDeg=45)),
     r'field "currentAzimuthDeg" 45 is not one of the azimuths \(SCHEMA_ERROR\)'),
    ("calibration", edited(lambda d: d.update(calibration={"schema": "magcal.calibration"})),
     r'field "calibration": .* \(SCHEMA_ERROR\)'),
    ("malformed", json.dumps(page)[:-40], r"the JSON is malformed at byte \d+ \(PARSE_ERROR\)"),
]
for name, doc, pattern in cases:
    path = write(f"{name}.json", doc)
    r = run("calibrate", path)
    # A document that is not what the capture writes says so; one without the turns it selects says which.
    prefix = "" if "INSUFFICIENT_COVERAGE" in pattern else r"not a magcal\.session document: "
    check(r.returncode == 1 and re.fullmatch(r"magcal calibrate: " + re.escape(path) + ": " + prefix + pattern + r"\n", r.stderr),
          f"{name}: exit {r.returncode}, stderr {r.stderr!r}")

# Too large: a document past the readers' 256 MiB is refused before parsing
# (a sparse file: nothing is written but its first byte).
big = os.path.join(work, "big.json")
with open(big, "wb") as f:
    f.write(b"{")
    f.truncate((256 << 20) + 1)
r = run("calibrate", big)
check(r.returncode == 1 and r.stderr == f"magcal calibrate: {big}: the session is larger than 268435456 bytes (LIMIT_EXCEEDED)\n",
      f"too large: exit {r.returncode}, stderr {r.stderr!r}")
os.remove(big)

for f in failures:
    print("FAIL:", f)
print(f"{len(cases) + 4} session checks, {len(failures)} failed")
sys.exit(1 if failures else 0)
