#!/usr/bin/env python3
"""Every option of every command in cli/commands.json is exercised by a test.

A command's option counts as tested when a test file (under tests/ or
js/test/) names the command and has the literal --option; for an option
that several commands have (--x, --method, ...), the option must be on a
line that names the command or within WINDOW lines after one (a test's
argument list spans a few lines).
A command name counts where it stands as an argument: quoted ('calibrate',
"calibrate"), between cli_test's | separators, or after `magcal ` on a
command line. The global options count for any command. Commands that
parse their own arguments (own_options) are skipped: their options are not
in the table.

Usage: option_coverage.py REPO_ROOT  (exit 1 naming each untested option)
"""
import json
import re
import sys
from pathlib import Path

WINDOW = 15
TEST_SUFFIXES = {".py", ".mjs", ".js", ".cmake", ".txt", ".cpp", ".c", ".sh"}


def test_files(root):
    for folder in (root / "tests", root / "js" / "test"):
        for p in folder.rglob("*"):
            if p.is_file() and p.suffix in TEST_SUFFIXES and "out" not in p.parts:
                yield p


def command_pattern(name):
    return re.compile(r"""(['"|]%s['"|])|(magcal %s\b)""" % (re.escape(name), re.escape(name)))


def tested_options(files, command, names, shared=()):
    """The subset of `names` (option names) found with a mention of
    `command`: in the same file, or near it for the names in `shared`."""
    found = set()
    pattern = command_pattern(command)
    option_res = {n: re.compile(r"--%s(?![\w-])" % re.escape(n)) for n in names}
    for lines in files.values():
        last_mention = -10**9
        for i, line in enumerate(lines):
            if pattern.search(line):
                last_mention = i
            near = i - last_mention <= WINDOW
            for n, r in option_res.items():
                if n not in found and (near or (n not in shared and last_mention >= 0)) and r.search(line):
                    found.add(n)
    return found


def main():
    root = Path(sys.argv[1]).resolve()
    definition = json.loads((root / "cli" / "commands.json").read_text())
    files = {p: p.read_text(errors="replace").splitlines() for p in test_files(root)}
    global_names = [o["name"] for o in definition.get("global_options", [])]
    missing = []
    checked = 0
    owners = {}
    for c in definition["commands"]:
        for o in c.get("options", []):
            owners.setdefault(o["name"], set()).add(c["name"])
    shared = {n for n, cs in owners.items() if len(cs) > 1} | set(global_names)
    for c in definition["commands"]:
        if c.get("own_options"):
            continue
        names = [o["name"] for o in c.get("options", [])]
        found = tested_options(files, c["name"], names + global_names, shared)
        checked += len(names)
        missing += [f"magcal {c['name']} --{n}" for n in names if n not in found]
    for n in global_names:
        if not any(n in tested_options(files, c["name"], [n], shared) for c in definition["commands"]):
            missing.append(f"magcal --{n} (global)")
    if missing:
        print("options no test exercises (cli/commands.json; write a test that checks the option's effect, or remove it):")
        for m in missing:
            print(f"  {m}")
        return 1
    print(f"option_coverage: {checked} options of {len(definition['commands'])} commands, each exercised by a test")
    return 0


if __name__ == "__main__":
    sys.exit(main())
