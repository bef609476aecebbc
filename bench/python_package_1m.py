"""The Python package against the native CLI on 1 M samples (issue 15's
1.3x target), whole processes on the same CSV: `magcal calibrate FILE`
against a Python process that imports NumPy and magcal, reads and parses
the file (magcal.read), groups it (magcal.group_by_azimuth) and calibrates
(magcal.calibrate). Prints the median CPU (user + system) and wall time of
each over --runs runs, interleaved, their ratios, the interpreter's own
start-up (`python3 -c pass`, `python3 -c "import numpy"`) and the Python
process's stages (median), so the remainder can be named.

    cmake --build build --target magcal_shared magcal_cli
    /usr/bin/python3 bench/python_package_1m.py --build build [--runs 7] [CSV]

Without CSV it writes `magcal simulate --seed 3 --samples 125000` (8
azimuths x 125,000 = 1 M samples) to a temporary file. Debian's python3
(python3-numpy); the package from capi/python over BUILD/capi/libmagcal.so.
"""
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
PACKAGE = os.path.join(HERE, "..", "capi", "python")


def child(path):
    """One timed pipeline; prints its stages (CPU, wall) as JSON. The child
    imports only what the pipeline needs (the driver's modules would add
    their import time to the Python figure)."""
    marks = [("start", time.process_time(), time.perf_counter())]

    def mark(name):
        marks.append((name, time.process_time(), time.perf_counter()))
    import numpy  # noqa: F401
    mark("import numpy")
    sys.path.insert(0, PACKAGE)
    import magcal
    mark("import magcal")
    parsed = magcal.read(path, time=False, line=False)
    mark("read + parse")
    sets = magcal.group_by_azimuth(parsed)
    mark("group")
    cal = magcal.calibrate(sets)
    mark("calibrate")
    import json
    stages = {b[0]: [b[1] - a[1], b[2] - a[2]] for a, b in zip(marks, marks[1:])}
    print(json.dumps({"stages": stages, "samples": int(sets.counts.sum()), "sets": len(sets),
                      "K": cal.K.ravel().tolist(), "b": cal.b.tolist()}))


def timed(cmd, env=None):
    """(CPU user + system, wall, stdout) of one child process."""
    import resource
    import subprocess
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    w0 = time.perf_counter()
    out = subprocess.run(cmd, env=env, check=True, stdout=subprocess.PIPE).stdout
    wall = time.perf_counter() - w0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return cpu, wall, out


def main():
    import argparse
    import json
    import statistics
    import subprocess
    import tempfile
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("csv", nargs="?")
    ap.add_argument("--build", default=os.path.join(HERE, "..", "build"), help="the CMake build directory")
    ap.add_argument("--runs", type=int, default=7)
    ap.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    a = ap.parse_args()
    cli = os.path.join(a.build, "bin", "magcal")
    lib = os.path.join(a.build, "capi", "libmagcal.so")
    for f in (cli, lib):
        if not os.path.exists(f):
            sys.exit(f"{f} not found: cmake --build {a.build} --target magcal_shared magcal_cli")
    tmp = None
    if a.csv is None:
        tmp = tempfile.NamedTemporaryFile(suffix=".csv", delete=False)
        tmp.close()
        subprocess.run([cli, "simulate", "--seed", "3", "--samples", "125000", "--out", tmp.name], check=True)
        a.csv = tmp.name
    # The package's bytecode is cached as an installed wheel's is (pip
    # compiles it): without a cache every run would compile the source again
    # (about 7 ms, where PYTHONDONTWRITEBYTECODE is set).
    cache = tempfile.mkdtemp(prefix="magcal-pycache-")
    env = dict(os.environ, MAGCAL_LIB=lib, PYTHONPYCACHEPREFIX=cache)
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    py = sys.executable
    # Warm-up, not counted: the file in the page cache, the bytecode cache written.
    timed([cli, "calibrate", a.csv], env)
    timed([py, os.path.abspath(__file__), "--child", a.csv], env)
    size = os.path.getsize(a.csv)
    runs = {"native": [], "python": [], "python -c pass": [], "python -c 'import numpy'": []}
    stages, result = [], None
    try:
        for i in range(a.runs):
            # Interleaved, the order alternating, so that a change in the
            # machine's load hits both alike.
            for which in (("native", "python") if i % 2 == 0 else ("python", "native")):
                if which == "native":
                    cpu, wall, _ = timed([cli, "calibrate", a.csv], env)
                else:
                    cpu, wall, out = timed([py, os.path.abspath(__file__), "--child", a.csv], env)
                    result = json.loads(out)
                    stages.append(result["stages"])
                runs[which].append((cpu, wall))
            runs["python -c pass"].append(timed([py, "-c", "pass"], env)[:2])
            runs["python -c 'import numpy'"].append(timed([py, "-c", "import numpy"], env)[:2])
    finally:
        if tmp:
            os.unlink(tmp.name)
        import shutil
        shutil.rmtree(cache, ignore_errors=True)
    med = {k: (statistics.median(c for c, _ in v), statistics.median(w for _, w in v)) for k, v in runs.items()}
    load = os.getloadavg()[0]
    print(f"{result['samples']:,} samples in {result['sets']} sets, {size:,} bytes; "
          f"median of {a.runs} runs; load average {load:.1f} at the end")
    print(f"{'process':28s} {'CPU s':>7s} {'wall s':>7s}")
    for k, (c, w) in med.items():
        print(f"{k:28s} {c:7.3f} {w:7.3f}")
    nc, nw = med["native"]
    pc, pw = med["python"]
    print(f"ratio python / native: CPU {pc / nc:.2f}x, wall {pw / nw:.2f}x (target 1.3x)")
    pairs = list(zip(runs["python"], runs["native"]))
    print("median of the per-run ratios: CPU %.2fx, wall %.2fx" % (
        statistics.median(p[0] / n[0] for p, n in pairs), statistics.median(p[1] / n[1] for p, n in pairs)))
    print("python stages (median, in-process):")
    for name in stages[0]:
        c = statistics.median(s[name][0] for s in stages)
        w = statistics.median(s[name][1] for s in stages)
        print(f"  {name:26s} {c:7.3f} {w:7.3f}")
    base = med["python -c 'import numpy'"][0]
    print(f"python without its start-up and NumPy import: {pc - base:.3f} s CPU = {(pc - base) / nc:.2f}x native")


if __name__ == "__main__":
    if sys.argv[1:2] == ["--child"]:
        child(sys.argv[2])
    else:
        main()
