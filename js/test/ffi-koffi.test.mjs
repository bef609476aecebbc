// libmagcal from Node through koffi (a plain FFI: no binding of our own, no
// header): parse, group by the library's rules, calibrate, print, and get
// the bytes the native CLI prints for the same file. Needs the native build:
// MAGCAL_LIB, or MAGCAL_NATIVE_CLI (the library is build/capi/ beside bin/).
import test from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { existsSync, readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import koffi from 'koffi';

const cli = process.env.MAGCAL_NATIVE_CLI;
const lib = process.env.MAGCAL_LIB || (cli ? join(dirname(cli), '..', 'capi', 'libmagcal.so') : '');
const skip = !(lib && existsSync(lib) && cli) && 'MAGCAL_NATIVE_CLI (and its build/capi/libmagcal.so) not set';
const data = (f) => fileURLToPath(new URL(`../../examples/data/${f}`, import.meta.url));

// MAGCAL_SETS_BY_AZIMUTH, MAGCAL_SETS_BY_TURNS, MAGCAL_INVALID_ARGUMENT and
// MAGCAL_WHOLE (SIZE_MAX): the header's pinned numbers.
const BY_AZIMUTH = 0, BY_TURNS = 1, INVALID_ARGUMENT = 1, WHOLE = 2n ** 64n - 1n;

function bind() {
  const l = koffi.load(lib);
  const f = (sig) => l.func(sig);
  return {
    lastError: f('const char* magcal_last_error()'),
    statusString: f('const char* magcal_status_string(int)'),
    parserCreate: f('int magcal_parser_create(void* options, _Out_ void** out)'),
    parserFeed: f('int magcal_parser_feed(void* p, const uint8_t* bytes, size_t n)'),
    parserFinish: f('int magcal_parser_finish(void* p)'),
    parserFree: f('void magcal_parser_free(void* p)'),
    setsCreate: f('int magcal_sets_create(int by, _Out_ void** out)'),
    setsAddParser: f('int magcal_sets_add_parser(void* s, void* p)'),
    setsFinish: f('int magcal_sets_finish(void* s)'),
    setsCount: f('size_t magcal_sets_count(void* s)'),
    setsInfo: f('int magcal_sets_info(void* s, size_t i, _Out_ const char** label, _Out_ uint64_t* first, _Out_ uint64_t* last)'),
    setsFree: f('void magcal_sets_free(void* s)'),
    calibrateSets: f('int magcal_calibrate_sets(void* s, void* p, void* options, _Out_ void** out)'),
    reportJson: f('int magcal_report_json(void* r, _Out_ uint8_t* buf, size_t cap, _Out_ size_t* needed)'),
    reportText: f('int magcal_report_text(void* r, const char* input, _Out_ uint8_t* buf, size_t cap, _Out_ size_t* needed)'),
    reportField: f('int magcal_report_field(void* r, const char* name, uint64_t azimuth, _Out_ double* values, size_t cap, _Out_ size_t* count)'),
    reportFree: f('void magcal_report_free(void* r)'),
  };
}

function calibrateFile(L, path, by) {
  const ok = (s, what) => assert.equal(s, 0, `${what}: ${L.statusString(s)}: ${L.lastError()}`);
  const p = [null], s = [null], r = [null];
  ok(L.parserCreate(null, p), 'parser_create');
  const bytes = readFileSync(path);
  for (let at = 0; at < bytes.length; at += 4096) {
    const part = bytes.subarray(at, at + 4096);
    ok(L.parserFeed(p[0], part, part.length), 'feed');
  }
  ok(L.parserFinish(p[0]), 'finish');
  ok(L.setsCreate(by, s), 'sets_create');
  ok(L.setsAddParser(s[0], p[0]), 'sets_add_parser');
  ok(L.setsFinish(s[0]), 'sets_finish');
  const n = Number(L.setsCount(s[0]));
  const label = [null], first = [0], last = [0];
  ok(L.setsInfo(s[0], 0, label, first, last), 'sets_info');
  ok(L.calibrateSets(s[0], p[0], null, r), 'calibrate_sets');
  L.setsFree(s[0]);
  L.parserFree(p[0]);
  const text = (json) => {
    const need = [0];
    ok(json ? L.reportJson(r[0], null, 0, need) : L.reportText(r[0], path, null, 0, need), 'size');
    const buf = Buffer.alloc(Number(need[0]));
    ok(json ? L.reportJson(r[0], buf, buf.length, need) : L.reportText(r[0], path, buf, buf.length, need), 'report');
    return buf.subarray(0, buf.length - 1).toString('utf8');
  };
  const field = (name, azimuth) => {
    const v = new Float64Array(4), count = [0];
    const status = L.reportField(r[0], name, azimuth, v, 4, count);
    return { status, values: [...v.subarray(0, Number(count[0]))] };
  };
  const out = { sets: n, firstLabel: label[0], firstLine: Number(first[0]), json: text(true), text: text(false), field };
  return { ...out, free: () => L.reportFree(r[0]) };
}

const native = (...args) => {
  const run = spawnSync(cli, args, { encoding: 'utf8', maxBuffer: 1 << 26 });
  assert.equal(run.status, 0, run.stderr);
  return run.stdout;
};

test('koffi: the bundled capture through libmagcal equals magcal calibrate (JSON and text)', { skip }, () => {
  const L = bind();
  const path = data('capture.csv');
  const c = calibrateFile(L, path, BY_AZIMUTH);
  try {
    assert.equal(c.sets, 8);
    assert.equal(c.firstLabel, '');
    assert.equal(c.firstLine, 2);
    assert.equal(c.json, native('calibrate', path, '--json'));
    assert.equal(c.text, native('calibrate', path));
    const doc = JSON.parse(c.json);
    // The calibration's b by name, not azimuth 0's; an index where none applies is refused.
    const b = c.field('b', WHOLE);
    assert.equal(b.status, 0);
    assert.deepEqual(b.values, doc.b);
    assert.ok(Math.abs(b.values[0] - 1499.56) < 0.01 && Math.abs(b.values[1] + 899.38) < 0.01, String(b.values));
    const b0 = c.field('azimuths.b', 0n);
    assert.deepEqual(b0.values, doc.report.azimuths[0].b);
    assert.ok(Math.abs(b0.values[0] - 1608.5) < 0.1 && Math.abs(b0.values[1] + 949.3) < 0.1, String(b0.values));
    assert.equal(c.field('b', 0n).status, INVALID_ARGUMENT);
    assert.match(L.lastError(), /calibration-wide: pass MAGCAL_WHOLE/);
    assert.equal(c.field('predicted_roll_rms_deg', 3n).status, INVALID_ARGUMENT);
    assert.deepEqual(c.field('predicted_roll_rms_deg', WHOLE).values, [doc.report.predicted_roll_rms_deg]);
  } finally {
    c.free();
  }
});

test('koffi: a MotionCal log split into turns equals magcal calibrate --sets turns', { skip }, () => {
  const L = bind();
  const path = data('motioncal-raw.txt');
  const c = calibrateFile(L, path, BY_TURNS);
  try {
    assert.ok(c.sets >= 2, String(c.sets));
    assert.equal(c.firstLabel, 'turn 1');
    assert.equal(c.json, native('calibrate', path, '--sets', 'turns', '--json'));
    assert.equal(c.text, native('calibrate', path, '--sets', 'turns'));
  } finally {
    c.free();
  }
});
