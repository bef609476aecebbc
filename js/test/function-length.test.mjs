// No function of the package's JavaScript is longer than MAX_LINES lines
// (docs/architecture.md: functions read as their steps). Every .js, .mjs and
// .cjs file under FOLDERS is parsed with the TypeScript parser; functions,
// methods, accessors and arrow functions count from their first line to
// their last, nested ones separately (an outer function's count includes
// the inner ones' lines, so splitting the inner one out is what helps).
import test from 'node:test';
import assert from 'node:assert/strict';
import { readdirSync, readFileSync } from 'node:fs';
import { join, relative } from 'node:path';
import { fileURLToPath } from 'node:url';
import ts from 'typescript';

/** Folders of js/ whose files are checked. */
const FOLDERS = ['src', 'bin', 'scripts', 'app'];
const MAX_LINES = 100;
const jsRoot = fileURLToPath(new URL('../', import.meta.url));

function* sourceFiles(dir) {
  for (const e of readdirSync(dir, { withFileTypes: true })) {
    const p = join(dir, e.name);
    if (e.isDirectory()) yield* sourceFiles(p);
    else if (/\.(m|c)?js$/.test(e.name)) yield p;
  }
}

/** The name a reader would search for: the declaration's, or the variable or property it is assigned to. */
function functionName(node) {
  if (node.name) return node.name.getText();
  const p = node.parent;
  if (p && (ts.isVariableDeclaration(p) || ts.isPropertyAssignment(p) || ts.isPropertyDeclaration(p)) && p.name) return p.name.getText();
  if (p && ts.isBinaryExpression(p)) return p.left.getText();
  return '(anonymous)';
}

/** [{line, name, lines}] of every function in a file longer than max. */
function longFunctions(file, max = MAX_LINES) {
  const sf = ts.createSourceFile(file, readFileSync(file, 'utf8'), ts.ScriptTarget.Latest, true, ts.ScriptKind.JS);
  const out = [];
  const visit = (node) => {
    if (ts.isFunctionLike(node) && node.body) {
      const first = sf.getLineAndCharacterOfPosition(node.getStart(sf)).line;
      const last = sf.getLineAndCharacterOfPosition(node.getEnd()).line;
      if (last - first + 1 > max) out.push({ line: first + 1, name: functionName(node), lines: last - first + 1 });
    }
    ts.forEachChild(node, visit);
  };
  visit(sf);
  return out;
}

test(`no function in js/{${FOLDERS.join(',')}} is longer than ${MAX_LINES} lines`, () => {
  const found = [];
  for (const folder of FOLDERS) {
    for (const file of sourceFiles(join(jsRoot, folder))) {
      for (const f of longFunctions(file)) found.push(`${relative(jsRoot, file)}:${f.line}: ${f.name} (${f.lines} lines)`);
    }
  }
  assert.deepEqual(found, [], `split these into named steps:\n${found.join('\n')}`);
});

test('the check finds a long function (a generated one of MAX_LINES + 1 lines)', async () => {
  const { writeFileSync, mkdtempSync, rmSync } = await import('node:fs');
  const { tmpdir } = await import('node:os');
  const dir = mkdtempSync(join(tmpdir(), 'magcal-length-'));
  try {
    const body = Array.from({ length: MAX_LINES - 1 }, (_, i) => `  const v${i} = ${i};`).join('\n');
    writeFileSync(join(dir, 'long.js'), `export function long() {\n${body}\n}\nconst short = () => {\n${body.split('\n').slice(1).join('\n')}\n};\n`);
    assert.deepEqual(longFunctions(join(dir, 'long.js')), [{ line: 1, name: 'long', lines: MAX_LINES + 1 }]);
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
});
