#!/usr/bin/env python3
"""Where the bytes of a wasm module are, by area of the source (docs/performance.md).

Usage:
  python3 scripts/wasm-size-by-area.py [WASM [SYMBOLS]] [--top N] [--list AREA]
                                       [--save FILE.json] [--diff FILE.json]

WASM defaults to js/dist/magcal_wasm.wasm and SYMBOLS to the symbol map
beside it (emcc --emit-symbol-map, "index:name" per line, the names
demangled with \\xx escapes; scripts/build-wasm.sh copies the main module's
to js/dist/magcal_wasm.symbols). No names section and no other tool is
needed, so it runs on the shipped build itself.

Each function body of the code section is given to an area by its name
(AREAS below: a regular expression over the demangled name with its
namespaces, first match wins). Columns: functions, raw bytes of their
bodies, "gzip alone" (the area's bodies gzipped -9 together) and "gzip
share" (the gzip alone scaled so that the areas add up to the whole code
section gzipped alone: an estimate of what removing the area saves in the
shipped, gzipped .wasm). The data section (strings, tables) and the other
sections are listed apart: their bytes have no function name.

At -O3 with LTO much is inlined into its caller (calibrate() holds most of
the calibration and some of Eigen's small solvers), so an area is the code
of the functions that remain under its names, not a source file's.

--top N       the N largest functions with their areas
--list AREA   every function of the areas whose name contains AREA
--save FILE   the per-function sizes as JSON, for a later --diff
--diff FILE   the change per area (and the largest per-function changes)
              against a saved FILE
"""
import argparse
import gzip
import json
import os
import re
import sys

# (area, pattern): first match wins, so the specific areas come first.
AREAS = [
    ('Embind runtime (registration, invokers, wire types)',
     r'^(void |bool |int |double |unsigned [a-z]+ |char const\* )?emscripten::|_embind_|__embind|^embind_|EmscriptenBindingInitializer|raw_destructor|getActualType|__getTypeName'),
    ('bindings (wasm/bind_*.cpp, convert.hpp, sets.hpp)',
     r'^([^:]*[ *&])?(\(anonymous namespace\)|magcal_wasm)::|^emscripten::val \(anonymous|JsReport'),
    ('verify (core/src/verify; in the module loaded on demand)', r'[Vv]erif|lag_removed'),
    ('roll correction stored in a calibration (corrected_roll, its checks)', r'RollCorrection|correction|corrected_roll'),
    ('device protocol (core/src/device)', r'[Dd]evice|ReadBack|checkReadBack'),
    ('simulator (core/src/sim)', r'[Ss]imulat|SimOptions'),
    ('centre models (joint/joint_fit_offset.cpp, joint_fit_drift.cpp, dense_least_squares.cpp)',
     r'OffsetModel|fit_on_offset_model|refit_on_offset_model|model_system|drift|[Dd]rift|held_out|full_turns|freeze|base_of|\bunpack\b|'
     r'gauss_newton_dense|levenberg_marquardt_dense|::Subset|::subset\(|fit_shape\(magcal::detail::\(anonymous namespace\)::Subset'),
    ('joint fit (joint/joint_fit.cpp)', r'Joint|joint|::accumulate\(std::__2::vector<magcal::detail::JointSet|stepped\(|robust_noise_variance|frame_samples_used'),
    ('parser, fast_float, line formats, time stamps (core/src/parse)',
     r'StreamParser|parse_decimal|fast_float|LineFormat|line_format|split_key_values|motioncal_line|label_like|count_fields|'
     r'iso8601|time_stamp|[Cc]hecksum|ParserOptions|ParsedSample|RejectedLine|equal_ignoring_case|excerpt_of_names|set_label|ColumnRef'),
    ('sets: turn splitter, grouper (core/src/sets)', r'SampleSets|split_turns|SetGrouper|find_pieces|first_variance|grid_of|splits_alone|::partition\(|::rows\(|RunFits|Phaser|phase_block|::split\(std::__2::vector<magcal::ParsedSample'),
    ('number text (util/number_text, shortest_decimal)', r'number_text|shortest|Shortest|decimal_digits'),
    ('tracker (core/src/track)', r'RollTracker|[Tt]racker|[Kk]alman|smooth'),
    ('report fields and text, grade (core/src/report, diagnostics.cpp)',
     r'visit_fields|visit_report|report_text|ReportVisitor|ReportField|FieldValue|::grade\(|along_circle_unseen|'
     r'::add\(std::__2::basic_string<char, std::__2::char_traits<char>, std::__2::allocator<char> >&, char const\*, \.\.\.\)|::\$_\d+::__invoke\(magcal::CalibrationReport'),
    ('option table (tables/option_table.cpp)', r'OptionSpec|get_field<|set_field<|check_option|find_option|choice_from_name|option_specs|camel_case|validate\(magcal::(Calibration|Tracker)Options'),
    ('prediction, uncertainty, bias choice (calibrate/prediction.cpp, calibrate_bias.cpp, calibrate_uncertainty.cpp, harmonic_fit.cpp)',
     r'predict|bias_statistics|fit_constrained_coupling|fit_radius_model|frame_rotation_deg|harmonic|over_circle|radius_weight|roll_var|turn_variance|'
     r'azimuth_offset|calibrated_centres|centre_uncertainties|choose_bias|residual_correlation|robust_residual_ms|turn_statistics|max_pairwise|'
     r'stderr|estimate_uncertainty|per_set_errors|solve_whitened|whitener'),
    ('calibration (calibrate/*.cpp, fit/robust.cpp, saturation.cpp)',
     r'magcal::calibrate|calibration_of|CalibrationReport|AzimuthReport|Capture|robust|rejection_rounds|mark_saturated|quantum|average_k_and_b|'
     r'centre_and_translate|check_coverage|check_k|joint_shape|per_azimuth_shapes|AzimuthInput|validate\(magcal::Calibration const'),
    ('fits, coverage, apply (core/src/fit, core/src/apply)',
     r'fit_ellipse|Moments|circle_fit|refine_geometric|[Ee]llipse|[Cc]onic|compensation|coverage|turn_starts|apply_calibration|check_finite|levenberg_marquardt|::accumulate\(magcal::PointSpan|Frame'),
    ('other magcal (status, enum names, limits, parallel)', r'magcal::'),
    ('Eigen (out of line: solvers, decompositions, products)', r'Eigen::'),
    ('libc++ (string, vector, sort, map, function) and C++ ABI',
     r'^([^(]*[ *&])?std::|operator new|operator delete|__cxxabiv1|__cxa_|__dynamic_cast|is_equal\(std::type_info|type_info'),
    ('libc: malloc, printf, libm, string',
     r'^(dl|em)?(malloc|free|calloc|realloc|sbrk|memcpy|__memcpy|memset|memmove|memchr|memcmp|strlen|strcmp|strncmp|atoi|snprintf|vsnprintf|vfprintf|printf_core|'
     r'fmt_[a-z]+|pop_arg(_long_double)?|__vfprintf_internal|sn_write|pad|out|remainder|sq|claim_more_memory|attempt_allocate|getint|frexp|scalbn|lround|round|hypot|fmod|atan2?|sin|cos|tan|exp|log|log10|pow|sqrt|__sin|__cos|__tan|__rem_pio2(_large)?|'
     r'__towrite|__lockfile|__unlockfile|__fwritex|checkint|R|abort_message|strtod|__stpcpy|wctomb|__wcrtomb|frexpl|__lctrans.*|__errno_location|'
     r'emscripten_builtin_.*|__emscripten_stdout_.*|sbrk|stackSave|stackRestore|stackAlloc|_emscripten_stack.*|__set_stack_limits|__wasm_call_ctors|__ashlti3|__lshrti3|__multi3|__trunctfdf2|__extenddftf2|__fpclassifyl|__signbitl)$'),
]
COMPILED = [(a, re.compile(p)) for a, p in AREAS]


def leb(b, i):
    r = s = 0
    while True:
        x = b[i]
        i += 1
        r |= (x & 0x7F) << s
        s += 7
        if x < 0x80:
            return r, i


def read_module(path):
    b = open(path, 'rb').read()
    if b[:4] != b'\0asm':
        sys.exit(f'{path}: not a wasm module')
    i, secs = 8, []
    imported = 0
    bodies = []
    while i < len(b):
        sid = b[i]
        sz, j = leb(b, i + 1)
        name = ['custom', 'type', 'import', 'function', 'table', 'memory', 'global', 'export', 'start',
                'element', 'code', 'data', 'datacount'][sid] if sid < 13 else f'id{sid}'
        if sid == 0:
            n, k = leb(b, j)
            name = 'custom:' + b[k:k + n].decode('utf-8', 'replace')
        if sid == 2:
            n, k = leb(b, j)
            for _ in range(n):
                for _ in range(2):
                    ln, k = leb(b, k)
                    k += ln
                kind = b[k]
                k += 1
                if kind == 0:
                    _, k = leb(b, k)
                    imported += 1
                elif kind == 1:
                    k += 1
                    f, k = leb(b, k)
                    _, k = leb(b, k)
                    if f & 1:
                        _, k = leb(b, k)
                elif kind == 2:
                    f, k = leb(b, k)
                    _, k = leb(b, k)
                    if f & 1:
                        _, k = leb(b, k)
                elif kind == 3:
                    k += 2
        if sid == 10:
            n, k = leb(b, j)
            for idx in range(n):
                bsz, k = leb(b, k)
                bodies.append((imported + idx, b[k:k + bsz]))
                k += bsz
        secs.append((name, j + sz - i, b[j:j + sz]))
        i = j + sz
    return b, secs, bodies


def read_symbols(path):
    names = {}
    if not path or not os.path.exists(path):
        return names
    for line in open(path, encoding='utf-8', errors='replace'):
        line = line.rstrip('\n')
        if not line:
            continue
        k, _, v = line.partition(':')
        names[int(k)] = re.sub(r'\\([0-9a-fA-F]{2})', lambda m: chr(int(m.group(1), 16)), v)
    return names


def area_of(name):
    return next((a for a, rx in COMPILED if rx.search(name)), 'other (unnamed or unmatched)')


def gz(data):
    return len(gzip.compress(data, 9, mtime=0))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('wasm', nargs='?', default='js/dist/magcal_wasm.wasm')
    ap.add_argument('symbols', nargs='?')
    ap.add_argument('--top', type=int, default=0)
    ap.add_argument('--list')
    ap.add_argument('--save')
    ap.add_argument('--diff')
    a = ap.parse_args()
    sym = a.symbols or (re.sub(r'\.wasm$', '', a.wasm) + '.symbols')
    if not os.path.exists(sym) and os.path.exists(re.sub(r'\.wasm$', '.mjs.symbols', a.wasm)):
        sym = re.sub(r'\.wasm$', '.mjs.symbols', a.wasm)
    b, secs, bodies = read_module(a.wasm)
    names = read_symbols(sym)
    if not names:
        print(f'(no symbol map at {sym}: every function is "other")', file=sys.stderr)
    funcs = []
    for idx, body in bodies:
        n = names.get(idx, f'(function {idx})')
        funcs.append({'index': idx, 'name': n, 'area': area_of(n), 'raw': len(body), 'body': body})
    code = b''.join(f['body'] for f in funcs)
    code_gz = gz(code)
    by = {}
    for f in funcs:
        by.setdefault(f['area'], []).append(f)
    alone = {ar: gz(b''.join(f['body'] for f in fs)) for ar, fs in by.items()}
    scale = code_gz / sum(alone.values())
    rows = []
    for ar, fs in sorted(by.items(), key=lambda kv: -sum(f['raw'] for f in kv[1])):
        rows.append({'area': ar, 'functions': len(fs), 'raw': sum(f['raw'] for f in fs),
                     'gzip_alone': alone[ar], 'gzip_share': round(alone[ar] * scale)})
    print(f'{a.wasm}: {len(b):,} B, gzip -9 {gz(b):,} B; {len(funcs)} function bodies, '
          f'code {len(code):,} B ({code_gz:,} B gzip alone)')
    print('sections: ' + ', '.join(f'{n} {s:,} B' for n, s, _ in secs))
    data = next((d for n, _, d in secs if n == 'data'), b'')
    print()
    print('| area | functions | raw B | gzip alone B | gzip share B |')
    print('|---|---:|---:|---:|---:|')
    for r in rows:
        print(f"| {r['area']} | {r['functions']} | {r['raw']:,} | {r['gzip_alone']:,} | {r['gzip_share']:,} |")
    print(f'| code section, all | {len(funcs)} | {len(code):,} | {code_gz:,} | {code_gz:,} |')
    print(f'| data section (strings, tables) | | {len(data):,} | {gz(data):,} | |')
    if a.top:
        print(f'\nlargest {a.top} functions:')
        for f in sorted(funcs, key=lambda f: -f['raw'])[:a.top]:
            print(f"  {f['raw']:7,} B  {f['area'][:28]:28}  {f['name'][:150]}")
    if a.list:
        for ar, fs in by.items():
            if a.list.lower() not in ar.lower():
                continue
            print(f'\n{ar}:')
            for f in sorted(fs, key=lambda f: -f['raw']):
                print(f"  {f['raw']:7,} B  {f['name'][:180]}")
    if a.diff:
        old = json.load(open(a.diff))
        oa = {r['area']: r for r in old['areas']}
        print(f"\nchange against {a.diff} ({old['wasm']}: gzip -9 {old['gzip']:,} B -> {gz(b):,} B, "
              f"{gz(b) - old['gzip']:+,} B):")
        print('| area | raw B | gzip share B |')
        print('|---|---:|---:|')
        for ar in sorted(set(oa) | set(by), key=lambda x: -(abs((next((r['raw'] for r in rows if r['area'] == x), 0)) - oa.get(x, {}).get('raw', 0)))):
            new = next((r for r in rows if r['area'] == ar), {'raw': 0, 'gzip_share': 0})
            o = oa.get(ar, {'raw': 0, 'gzip_share': 0})
            if new['raw'] != o['raw'] or new['gzip_share'] != o['gzip_share']:
                print(f"| {ar} | {o['raw']:,} -> {new['raw']:,} ({new['raw'] - o['raw']:+,}) | "
                      f"{o['gzip_share']:,} -> {new['gzip_share']:,} ({new['gzip_share'] - o['gzip_share']:+,}) |")
        of = {}
        for f in old['functions']:
            of[f['name']] = of.get(f['name'], 0) + f['raw']
        nf = {}
        for f in funcs:
            nf[f['name']] = nf.get(f['name'], 0) + f['raw']
        ch = sorted(((nf.get(k, 0) - of.get(k, 0), k) for k in set(of) | set(nf)), key=lambda t: -abs(t[0]))
        print('\nlargest per-function changes (raw B):')
        for d, k in [c for c in ch if c[0]][:25]:
            print(f'  {d:+8,}  {of.get(k, 0):7,} -> {nf.get(k, 0):7,}  {k[:140]}')
    if a.save:
        json.dump({'wasm': a.wasm, 'bytes': len(b), 'gzip': gz(b), 'code_gzip': code_gz, 'areas': rows,
                   'functions': [{k: f[k] for k in ('index', 'name', 'area', 'raw')} for f in funcs]},
                  open(a.save, 'w'), indent=0)


if __name__ == '__main__':
    main()
