#!/usr/bin/env python3
"""The include graph between core/src's stage folders: prints each folder's
private includes of other folders and fails when they form a cycle, or when a
public header (core/include) includes a private one. Run by ctest
(core.include_layers) and by hand: python3 scripts/include-layers.py."""
import pathlib
import re
import sys

root = pathlib.Path(__file__).resolve().parent.parent / "core"
include = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)
folders = sorted(p.name for p in (root / "src").iterdir() if p.is_dir())
edges = {f: set() for f in folders}
problems = []

loose = [p.name for p in (root / "src").iterdir() if p.is_file()]
if loose:
    problems.append("files directly in core/src: " + ", ".join(sorted(loose)))

for path in sorted((root / "src").rglob("*")):
    if path.suffix not in (".cpp", ".hpp"):
        continue
    here = path.relative_to(root / "src").parts[0]
    for target in include.findall(path.read_text()):
        head = target.split("/")[0]
        if head == "magcal":
            continue
        if head not in edges:
            problems.append(f"{path.relative_to(root)}: \"{target}\" is not a path from core/src")
        elif head != here:
            edges[here].add(head)

for path in sorted((root / "include").rglob("*.hpp")):
    for target in include.findall(path.read_text()):
        if not target.startswith("magcal/"):
            problems.append(f"{path.relative_to(root)}: public header includes \"{target}\"")

# Depth-first search for a cycle among the folders.
state = {}
def visit(f, trail):
    state[f] = "open"
    for g in sorted(edges[f]):
        if state.get(g) == "open":
            problems.append("cycle: " + " -> ".join(trail[trail.index(g):] + [g]))
        elif g not in state:
            visit(g, trail + [g])
    state[f] = "done"
for f in folders:
    if f not in state:
        visit(f, [f])

for f in folders:
    print(f"{f:10} -> {', '.join(sorted(edges[f])) or '(nothing)'}")
for p in problems:
    print("include-layers: " + p, file=sys.stderr)
sys.exit(1 if problems else 0)
