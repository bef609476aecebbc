"""Every option of `magcal calibrate` in cli/commands.json either names a row
of the core's option table ("option") or is one of the input and output
options below; each named row is reached through the table: a value lands in
the report's options under the table's name, and a bad one gets the table's
message (the core's one form, "option --FLAG: ..."), exit status 2.

Usage: test_calibrate_options.py MAGCAL_CLI COMMANDS_JSON CAPTURE_CSV"""
import json
import re
import subprocess
import sys

cli, definition, capture = sys.argv[1:4]
# Options that are no calibration option: the parser's, the sets', the output's.
NOT_IN_TABLE = {"document", "x", "y", "azimuth", "delimiter", "format", "sets", "rows", "time", "time-column", "out",
                "json"}
# A value inside each real or integer option's range, and one outside it.
INSIDE = {"min_coverage_deg": "120", "outlier_sigma": "4", "max_iterations": "50"}
OUTSIDE = {"min_coverage_deg": "400", "outlier_sigma": "0", "max_iterations": "0"}

failures = []


def check(ok, what):
    if not ok:
        failures.append(what)


def run(*args):
    return subprocess.run([cli, "calibrate", capture, *args], capture_output=True, text=True)


def options_of(*args):
    r = run(*args, "--json")
    check(r.returncode == 0, f"{' '.join(args)}: exit {r.returncode}: {r.stderr}")
    return json.loads(r.stdout)["options"] if r.returncode == 0 else {}


def usage_choices(flag):
    """The names `calibrate --help` lists for a flag (--method mse|traditional|joint):
    an option that sets a core choice lists none in the definition, the CLI
    takes them from the core's table."""
    r = subprocess.run([cli, "calibrate", "--help"], capture_output=True, text=True)
    m = re.search(rf"^  {re.escape(flag)} ([a-z_]+(?:\|[a-z_]+)+) ", r.stdout, re.M)
    return m.group(1).split("|") if m else None


def refused(args, pattern):
    r = run(*args)
    check(r.returncode == 2 and re.match(pattern, r.stderr),
          f"{' '.join(args)}: exit {r.returncode}, stderr {r.stderr!r}, expected {pattern!r}")


command = next(c for c in json.load(open(definition))["commands"] if c["name"] == "calibrate")
checked = 0
for o in command["options"]:
    flag, row = "--" + o["name"], o.get("option")
    if row is None:
        check(o["name"] in NOT_IN_TABLE, f"{flag}: names no option table row and is not an input or output option")
        continue
    checked += 1
    if "set_to" in o:
        got = options_of(flag)
        if row in got or row in ("reject_outliers", "exclude_saturated"):
            check(got.get(row) == bool(o["set_to"]), f"{flag}: options.{row} is {got.get(row)!r}")
    elif "number_option" in o:
        for choice in o["choices"]:
            check(options_of(flag, choice).get(row) == choice, f"{flag} {choice}")
        got = options_of(flag, "1000")
        check(got.get(row) == o["number_choice"] and got.get(o["number_option"]) == 1000,
              f"{flag} 1000: {row} {got.get(row)!r}, {o['number_option']} {got.get(o['number_option'])!r}")
        refused([flag, o["number_choice"]], rf"^magcal calibrate: option {flag}: '{o['number_choice']}' is not a finite "
                                            rf"number \(or [a-z, ]+\)\n$")
        refused([flag, "-5"], rf"^magcal calibrate: option {flag}: must be \[[^]]+\], got -5\n$")
    elif "choices" in o or usage_choices(flag):
        check("choices" not in o, f"{flag}: the definition restates the core's names")
        for choice in usage_choices(flag):
            got = options_of(flag, choice)
            # Under the joint method --fit is the starting fit, which the report keeps too.
            check(got.get(row) == choice, f"{flag} {choice}: options.{row} is {got.get(row)!r}")
        refused([flag, "nope"], rf"^magcal calibrate: option {flag}: unknown value 'nope' \(([a-z_]+, )+[a-z_]+\)\n$")
    else:
        check(row in INSIDE, f"{flag}: no test value for {row}")
        got = options_of(flag, INSIDE.get(row, "1"))
        check(got.get(row) == float(INSIDE.get(row, "1")), f"{flag}: options.{row} is {got.get(row)!r}")
        refused([flag, OUTSIDE.get(row, "1e300")], rf"^magcal calibrate: option {flag}: must be [^\n]+, got [^\n]+\n$")

check(checked >= 12, f"only {checked} options name a table row")
# batch applies calibrate's options to every unit: it offers each of them
# the same (the input and output options of one file aside).
commands = {c["name"]: c for c in json.load(open(definition))["commands"]}
batch = {o["name"]: o for o in commands["batch"]["options"]}
for o in command["options"]:
    if o["name"] in ("out", "json"):
        continue
    check(batch.get(o["name"]) == o, f"batch --{o['name']}: not calibrate's option ({batch.get(o['name'])!r})")
for f in failures:
    print("FAIL:", f)
print(f"{checked} calibrate options through the option table, {len(failures)} failures")
sys.exit(1 if failures else 0)
