// The core's option and report tables (src/generated/description.js, written
// by the wasm build from core/src/tables/option_table.cpp and report_fields.cpp)
// against what is written by hand beside them: the TypeScript types and the
// JSON schema document must name exactly the fields and values the core
// describes, and the JS JSON writer must write exactly the core's keys.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import description from '../src/generated/description.js';
import { createMagcal, calibrationToJSON } from '../src/index.node.js';

const dts = readFileSync(new URL('../index.d.ts', import.meta.url), 'utf8');
const schemaDoc = readFileSync(new URL('../../docs/calibration-json.md', import.meta.url), 'utf8');

/** Member names and types of `export interface NAME`, one member per line. */
function members(name) {
  const start = dts.indexOf(`export interface ${name} `);
  assert.ok(start >= 0, `index.d.ts has no interface ${name}`);
  let i = dts.indexOf('{', start) + 1;
  const from = i;
  for (let depth = 1; depth > 0; i++) depth += dts[i] === '{' ? 1 : dts[i] === '}' ? -1 : 0;
  const body = dts.slice(from, i - 1).replace(/\/\*[\s\S]*?\*\//g, '').replace(/\/\/.*$/gm, '');
  const out = new Map();
  for (const m of body.matchAll(/^ {2}(\w+)\??: (.+);$/gm)) out.set(m[1], m[2].trim());
  return out;
}

/** The names of an inline object type `{ a: number; b: string }`. */
const inlineNames = (type) => [...type.matchAll(/(\w+)\??:/g)].map((m) => m[1]);
/** The string literals of a union type `'a' | 'b'`. */
const literals = (type) => [...type.matchAll(/'([^']+)'/g)].map((m) => m[1]);

const jsNames = (fields, prefix = '') =>
  fields.filter((f) => f.name.startsWith(prefix) && !f.name.slice(prefix.length).includes('.')).map((f) => f.js.split('.').pop());

test('index.d.ts: CalibrationOptions and TrackerOptions name exactly the core options, choices included', () => {
  const cal = members('CalibrationOptions');
  const inReport = description.options.calibration.filter((o) => o.inReport);
  assert.deepEqual([...cal.keys()].sort(), inReport.map((o) => o.js).sort());
  const calibrate = members('CalibrateOptions');
  for (const o of description.options.calibration.filter((o) => !o.inReport)) assert.ok(calibrate.has(o.js), `CalibrateOptions lacks ${o.js}`);
  const tracker = members('TrackerOptions');
  assert.deepEqual([...tracker.keys()].sort(), description.options.tracker.map((o) => o.js).sort());
  const unions = { method: 'Method', fit: 'FitMethod', kForm: 'KForm', radius: 'RadiusMode', bias: 'BiasModel' };
  for (const o of inReport.filter((o) => o.kind === 'choice')) {
    const m = dts.match(new RegExp(`export type ${unions[o.js]} = ([^;]+);`));
    assert.ok(m, `index.d.ts has no type ${unions[o.js]}`);
    assert.deepEqual(literals(m[1]), o.choices.slice(0, o.choices.length - o.hiddenChoices), o.js);
  }
  assert.deepEqual(literals(tracker.get('method')), description.options.tracker.find((o) => o.name === 'method').choices);
});

test('index.d.ts: CalibrationReport, its groups and AzimuthReport name exactly the core fields', () => {
  const report = members('CalibrationReport');
  report.delete('text'); // the text report: a JS convenience, not a field of the document
  // Member order in a TypeScript interface carries no meaning: compared as sets.
  assert.deepEqual([...report.keys()].sort(), jsNames(description.report).sort());
  for (const g of description.report.filter((f) => f.kind === 'group')) {
    const type = report.get(g.js);
    const names = type.startsWith('{') ? inlineNames(type) : [...members(type.replace(/\s*\|\s*null$/, '')).keys()];
    assert.deepEqual(names.sort(), jsNames(description.report, `${g.name}.`).sort(), g.name);
  }
  assert.deepEqual([...members('AzimuthReport').keys()].sort(), jsNames(description.azimuth).sort());
});

test('docs/calibration-json.md: the example names exactly the core options and fields, in order', () => {
  const example = JSON.parse(schemaDoc.match(/```json\n([\s\S]*?)\n```/)[1]);
  assert.deepEqual(Object.keys(example.options), description.options.calibration.filter((o) => o.inReport).map((o) => o.name));
  const top = (fields, prefix = '') =>
    fields.filter((f) => f.name.startsWith(prefix) && !f.name.slice(prefix.length).includes('.')).map((f) => f.name.slice(prefix.length));
  assert.deepEqual(Object.keys(example.report), top(description.report));
  for (const g of description.report.filter((f) => f.kind === 'group'))
    assert.deepEqual(Object.keys(example.report[g.name]), top(description.report, `${g.name}.`), g.name);
  assert.deepEqual(Object.keys(example.report.azimuths[0]), top(description.azimuth));
  for (const o of description.options.calibration.filter((o) => o.kind === 'choice'))
    assert.match(schemaDoc.replace(/\s+/g, ' '), new RegExp(`${o.name} \`${o.choices.join('\\|')}\``), `the doc lists ${o.name}'s values`);
});

test('the JS writer writes exactly the keys the core describes, in its order', async () => {
  const m = await createMagcal({ simulator: 'atStart' });
  const sim = m.simulate({ seed: 4, samplesPerTurn: 60 });
  const cal = m.calibrate(sim.sets);
  const doc = JSON.parse(calibrationToJSON(cal));
  const names = (fields) => fields.filter((f) => !f.name.includes('.')).map((f) => f.name);
  assert.deepEqual(Object.keys(doc.report), names(description.report));
  assert.deepEqual(Object.keys(doc.report.azimuths[0]), names(description.azimuth));
  assert.deepEqual(Object.keys(doc.options), description.options.calibration.filter((o) => o.inReport).map((o) => o.name));
  // Every option's range is the core's: one just past each bound is refused by name.
  for (const o of description.options.calibration.filter((o) => o.kind === 'real' && o.highest < 1e300)) {
    assert.throws(() => m.calibrate(sim.sets, { [o.js]: o.highest * 2 + 1, radius: 'reference' }), new RegExp(`options\\.${o.js}: must be`), o.name);
  }
  for (const o of description.options.tracker.filter((o) => o.kind !== 'choice' && o.kind !== 'flag' && o.lowest > 0)) {
    assert.throws(() => m.createTracker(cal, { [o.js]: o.lowest / 2 - 1 }), new RegExp(`options\\.${o.js}: must be`), o.name);
  }
});

test('index.d.ts: StatusCode names exactly the core statuses but OK, in their pinned order', () => {
  const m = dts.match(/export type StatusCode =([^;]+);/);
  assert.ok(m, 'index.d.ts has no type StatusCode');
  assert.deepEqual(['OK', ...literals(m[1])], description.statuses);
  assert.equal(description.statuses.length, 16);
  assert.equal(description.statuses[15], 'INTERNAL');
});
