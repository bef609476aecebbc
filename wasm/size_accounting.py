#!/usr/bin/env python3
"""Where the bytes of a wasm module are, by source area (docs/performance.md).

Usage: python3 wasm/size_accounting.py MODULE.wasm

The module must keep its function names: link a separate build with
--profiling-funcs, e.g.
  emcmake cmake -S . -B build-size -DCMAKE_TOOLCHAIN_FILE=$PWD/wasm/toolchain.cmake \
    "-DCMAKE_CROSSCOMPILING_EMULATOR=node;--no-experimental-fetch" \
    -DMAGCAL_BUILD_WASM=ON -DMAGCAL_BUILD_TESTS=OFF "-DMAGCAL_WASM_LINK_OPT=-O3;--profiling-funcs"
  cmake --build build-size --target magcal_wasm
  python3 wasm/size_accounting.py build-size/wasm/magcal_wasm.wasm
(the names section changes nothing else). Needs wasm-objdump (Debian's wabt)
and c++filt. Each function body is assigned to an area by its demangled
name; an area's gzip share is its bodies gzipped together, scaled so that
the areas add up to the code section gzipped alone. At -O3 much is inlined
into its caller (calibrate() holds most of the calibration and some Eigen),
so the areas are those of the functions that remain, not of source files.
"""
import gzip
import re
import subprocess
import sys

AREAS = [
    ('simulator (bind_simulate.cpp, simulator.cpp)', r'simulat|Sim(Options|Truth|Set|Turn)'),
    ('parser (stream parser, fast_float, line formats, set grouper, turn splitter)',
     r'StreamParser|parse_decimal|fast_float|LineFormat|line_format|SetGrouper|TurnSplitter|split_turns|turn_starts|Parser::|parser_options|ParserOptions|read_parser|checksum|limits_js'),
    ('tracker (kalman, smoother, window)', r'RollTracker|Tracker|tracker|kalman|smooth'),
    ('libc and runtime (malloc, printf family, strtod, libm, string, C++ ABI)',
     r'^(dlmalloc|dlfree|dlrealloc|sbrk|emscripten_builtin|malloc|free|memcpy|memset|memmove|memchr|strlen|strcmp|__)|printf|fmt_|pop_arg|pad|out\b|getint|frexp|scalbn|atan|exp|log|pow|sqrt|hypot|fmod|strto|^sin$|^cos$'),
    ('libc++ (string, vector, sort)', r'^(void |bool |unsigned int |char\* )?std::|operator new|operator delete'),
    ('Embind bindings (wasm/bind_*.cpp, convert.hpp)', r'emscripten::|_js\(|embind|^\(anonymous namespace\)::|magcal_wasm::'),
    ('Eigen (out of line: EigenSolver, JacobiSVD, QR, LDLT, products)', r'^(void |bool )?Eigen::|Eigen::internal'),
    ('calibration (joint fit, robust rounds, diagnostics, prediction, grade, report text)',
     r'magcal::(calibrate|detail::(grade|robust|solve_joint|.*levenberg|.*accumulate|.*rejection|.*stage)|.*joint|.*predict|.*diagnos|.*report|.*saturat|.*coverage|.*budget|text_report|validate\(magcal::Cal)'),
    ('fits and the rest of the core (ellipse fits, geometric fit, moments, compensation, apply)', r'magcal::'),
]


def leb(b, i):
    r = s = 0
    while True:
        x = b[i]
        i += 1
        r |= (x & 0x7F) << s
        s += 7
        if x < 0x80:
            return r, i


def main(path):
    b = open(path, 'rb').read()
    i, secs = 8, {}
    while i < len(b):
        sid = b[i]
        sz, i = leb(b, i + 1)
        secs.setdefault(sid, (i, sz))
        i += sz
    start, _ = secs[10]
    n, j = leb(b, start)
    bodies = []
    for _ in range(n):
        sz, j = leb(b, j)
        bodies.append(b[j:j + sz])
        j += sz
    listing = subprocess.run(['wasm-objdump', '-x', '-j', 'Code', path], capture_output=True, text=True, check=True).stdout
    raw = [m.group(1) for m in re.finditer(r'- func\[\d+\] size=\d+ <(.*)>', listing)]
    if len(raw) != n:
        sys.exit(f'{path}: {n} function bodies but {len(raw)} names: link with --profiling-funcs')
    names = subprocess.run(['c++filt'], input='\n'.join(raw), capture_output=True, text=True, check=True).stdout.splitlines()
    parts = {}
    for name, body in zip(names, bodies):
        area = next((a for a, rx in AREAS if re.search(rx, name)), 'other')
        parts.setdefault(area, []).append(body)
    code_gz = len(gzip.compress(b''.join(bodies), 9))
    alone = {a: len(gzip.compress(b''.join(p), 9)) for a, p in parts.items()}
    scale = code_gz / sum(alone.values())
    ds, dsz = secs.get(11, (0, 0))
    print(f'{path}: {len(b):,} B ({len(gzip.compress(b, 9)):,} B gzip -9 with its names section); '
          f'code {sum(map(len, bodies)):,} B ({code_gz:,} B gzip alone), data {dsz:,} B ({len(gzip.compress(b[ds:ds + dsz], 9)):,} B gzip alone)')
    print('| area | code, raw | code, gzip share |\n|---|---|---|')
    for a in sorted(parts, key=lambda a: -sum(map(len, parts[a]))):
        print(f'| {a} | {sum(map(len, parts[a])):,} | {round(alone[a] * scale):,} |')


if __name__ == '__main__':
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
