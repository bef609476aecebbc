// The published .d.ts files are hand-written; this proves they describe the
// implementation. For every subpath of package.json "exports" and each of its
// conditions, the module's runtime exports are compared with the value
// exports of the subpath's declaration file (read with the TypeScript
// checker): the same names; functions with the same parameters (count,
// rest, and no parameter optional in JS that the .d.ts calls required);
// classes with the same methods, accessors and static members; and the
// objects the API hands out (a table below) with their interfaces' members.
// Any difference fails, named as "subpath [condition] name: what".
import test from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { fileURLToPath } from 'node:url';
import ts from 'typescript';

const root = new URL('../', import.meta.url);
const pkg = JSON.parse(readFileSync(new URL('package.json', root), 'utf8'));

/** In capture.d.ts, declarations after this line exist only under the `node` condition. */
const NODE_ONLY_MARKER = '// Node only: exported by the `node` condition';

/**
 * Methods of published classes that the capture's own modules call across
 * files (so they cannot be #private) and no user should: not declared, on
 * purpose. A name here that the .d.ts declares, or that no longer exists,
 * fails too.
 */
const INTERNAL_MEMBERS = {
  StreamCapture: ['feedParser', 'finish', 'hold', 'report', 'sniffDelimiter', 'take', 'unconfirmedLayout'],
  SerialCapture: ['run'],
  SerialPortLink: ['run'],
};

// ---- the declarations -------------------------------------------------------

const program = ts.createProgram(
  [...new Set(entryPoints().map((e) => fileURLToPath(new URL(e.types, root))))],
  { strict: true, noEmit: true, target: ts.ScriptTarget.ES2022, module: ts.ModuleKind.NodeNext,
    moduleResolution: ts.ModuleResolutionKind.NodeNext, lib: ['lib.es2022.d.ts', 'lib.esnext.disposable.d.ts', 'lib.dom.d.ts'], types: [] });
const checker = program.getTypeChecker();

/** The "types" file of an exports entry (the first found, depth first), or null. */
function typesOf(entry, condition = null) {
  if (typeof entry !== 'object' || entry === null) return null;
  if (condition && entry[condition]) return typesOf(entry[condition]) ?? entry.types ?? null;
  return entry.types ?? null;
}

/** Parameters of a declared signature: [{name, optional, rest}]. */
function declaredParams(sig) {
  return sig.getParameters().map((p) => {
    const d = p.valueDeclaration;
    return { name: p.name, optional: !!(d && (d.questionToken || d.initializer)), rest: !!(d && d.dotDotDotToken) };
  });
}

/** Members of a declared object type, own declarations only (not lib.dom's EventTarget). */
function declaredMembers(type) {
  const members = new Map();
  for (const p of checker.getPropertiesOfType(type)) {
    const d = p.valueDeclaration ?? p.declarations?.[0];
    if (!d || d.getSourceFile().isDeclarationFile && /node_modules|lib\./.test(d.getSourceFile().fileName)) continue;
    if (p.name === 'prototype') continue;
    const t = checker.getTypeOfSymbol(p);
    const sigs = t.getCallSignatures();
    const optional = (p.flags & ts.SymbolFlags.Optional) !== 0;
    members.set(p.name, { optional, signatures: sigs.map(declaredParams), accessor: ts.isGetAccessor(d) || ts.isPropertyDeclaration(d) || ts.isPropertySignature(d) });
  }
  return members;
}

/** The value exports of a declaration file: name -> {kind, signatures, instance, statics, line}. */
function declaredExports(file) {
  const sf = program.getSourceFile(fileURLToPath(new URL(file, root)));
  const out = new Map();
  for (let sym of checker.getExportsOfModule(checker.getSymbolAtLocation(sf))) {
    const decl = sym.declarations?.[0];
    if (decl && (ts.isExportSpecifier(decl) && (decl.isTypeOnly || decl.parent.parent.isTypeOnly))) continue;
    const name = sym.name;
    const line = decl ? decl.getSourceFile().getLineAndCharacterOfPosition(decl.getStart()).line : 0;
    const inFile = decl?.getSourceFile() === sf;
    if (sym.flags & ts.SymbolFlags.Alias) sym = checker.getAliasedSymbol(sym);
    if (!(sym.flags & ts.SymbolFlags.Value)) continue;
    const type = checker.getTypeOfSymbol(sym);
    let kind = 'value';
    if (sym.flags & ts.SymbolFlags.Class) kind = 'class';
    else if (sym.flags & ts.SymbolFlags.Function || type.getCallSignatures().length) kind = 'function';
    const entry = { kind, line: inFile ? line : -1, signatures: type.getCallSignatures().map(declaredParams) };
    if (kind === 'class') {
      entry.instance = declaredMembers(checker.getDeclaredTypeOfSymbol(sym));
      entry.statics = declaredMembers(type);
      entry.constructor = type.getConstructSignatures().map(declaredParams);
    }
    out.set(name, entry);
  }
  return out;
}

/** Line (0-based) of NODE_ONLY_MARKER in a declaration file, or Infinity. */
function nodeOnlyFrom(file) {
  const i = readFileSync(new URL(file, root), 'utf8').split('\n').findIndex((l) => l.startsWith(NODE_ONLY_MARKER));
  return i < 0 ? Infinity : i;
}

/** An interface or type alias of a declaration file, as members. */
function declaredInterface(file, name) {
  const sf = program.getSourceFile(fileURLToPath(new URL(file, root)));
  const sym = checker.getExportsOfModule(checker.getSymbolAtLocation(sf)).find((s) => s.name === name);
  assert.ok(sym, `${file} declares ${name}`);
  return declaredMembers(checker.getDeclaredTypeOfSymbol(sym));
}

// ---- the implementation -----------------------------------------------------

/** Parameters of a runtime function, from its source text: [{name, optional, rest}]. */
function runtimeParams(fn) {
  const src = Function.prototype.toString.call(fn);
  if (/\{\s*\[native code\]\s*\}$/.test(src)) return null;
  for (const text of [`(${src})`, `({${src}})`, `(class { ${src} })`]) {
    const sf = ts.createSourceFile('f.js', text, ts.ScriptTarget.ES2022, true, ts.ScriptKind.JS);
    if (sf.parseDiagnostics.length) continue;
    let found = null;
    const visit = (n) => { if (!found && ts.isFunctionLike(n) && n.parameters) found = n; else if (!found) ts.forEachChild(n, visit); };
    visit(sf);
    if (found) return found.parameters.map((p) => ({ name: p.name.getText(), optional: !!p.initializer, rest: !!p.dotDotDotToken }));
  }
  throw new Error(`cannot parse the parameters of ${fn.name}: ${src.slice(0, 80)}`);
}

/** Symbol.dispose and Symbol.asyncDispose are Node's own symbols before Node 24 (description nodejs.dispose). */
function runtimeSymbol(name) {
  return Symbol[name];
}

/** Members of a runtime object: own keys and the methods and accessors of its classes (up to a built-in). */
function runtimeMembers(obj) {
  const members = new Map();
  for (const k of Object.keys(obj)) members.set(k, obj[k]);
  for (const k of Object.getOwnPropertySymbols(obj)) members.set(k, obj[k]);
  for (let p = Object.getPrototypeOf(obj); p && !isBuiltinPrototype(p); p = Object.getPrototypeOf(p)) {
    for (const k of Reflect.ownKeys(p)) {
      const d = Object.getOwnPropertyDescriptor(p, k);
      if (k === 'constructor' || members.has(k)) continue;
      members.set(k, d.get || d.set ? { accessor: true } : d.value);
    }
  }
  return members;
}

function isBuiltinPrototype(p) {
  return [Object.prototype, Function.prototype, EventTarget.prototype, Error.prototype].includes(p);
}

/** Static members of a runtime class (own, and of its own base classes). */
function runtimeStatics(cls) {
  const members = new Map();
  for (let c = cls; c && c !== Function.prototype && !isBuiltinPrototype(c.prototype); c = Object.getPrototypeOf(c)) {
    for (const [k, d] of Object.entries(Object.getOwnPropertyDescriptors(c))) {
      if (['length', 'name', 'prototype'].includes(k) || members.has(k)) continue;
      members.set(k, d.get || d.set ? { accessor: true } : d.value);
    }
  }
  return members;
}

// ---- the comparison ---------------------------------------------------------

/** Differences between a runtime function and its declared signatures (overloads: any may match). */
function compareFunction(where, fn, signatures, problems) {
  if (typeof fn !== 'function') return problems.push(`${where}: declared a function, is ${typeof fn}`);
  const actual = runtimeParams(fn);
  if (!actual || !signatures.length) return;
  const fits = (decl) => {
    const declRest = decl.some((p) => p.rest), actRest = actual.some((p) => p.rest);
    if (declRest !== actRest || decl.length !== actual.length) return false;
    return actual.every((p, i) => !(p.optional && !decl[i].optional));
  };
  if (!signatures.some(fits)) {
    const show = (ps) => `(${ps.map((p) => (p.rest ? '...' : '') + p.name + (p.optional ? '?' : '')).join(', ')})`;
    problems.push(`${where}: implementation ${show(actual)} against declared ${signatures.map(show).join(' | ')}`);
  }
}

/** Differences between runtime members and declared members, both ways. */
function compareMembers(where, actual, declared, problems, { instanceFieldsUnseen = false, inherited = () => false } = {}) {
  for (const [declaredName, d] of declared) {
    // Well-known symbols (Symbol.dispose) are named __@dispose@<id> by the checker.
    const wellKnown = /^__@(\w+)@\d+$/.exec(declaredName);
    const name = wellKnown ? runtimeSymbol(wellKnown[1]) : declaredName;
    const shown = `${where}.${wellKnown ? `[Symbol.${wellKnown[1]}]` : name}`;
    if (!actual.has(name)) {
      if (inherited(name)) continue; // from EventTarget or Error, which the .d.ts may re-declare with typed events.
      if (!d.optional && !(instanceFieldsUnseen && d.accessor)) problems.push(`${shown}: declared, absent`);
      continue;
    }
    const v = actual.get(name);
    if (d.signatures.length && !d.accessor) compareFunction(shown, v, d.signatures, problems);
  }
  for (const name of actual.keys()) {
    const known = typeof name === 'symbol' ? [...declared.keys()].some((k) => k.startsWith(`__@${name.description.replace(/^(Symbol|nodejs)\./, '')}@`)) : declared.has(name);
    if (!known && !(typeof name === 'string' && name.startsWith('_'))) problems.push(`${where}.${String(name)}: exists, not declared`);
  }
}

/** Differences between one module's exports and a declaration file's value exports. */
function compareModule(where, mod, declared, problems) {
  const names = new Set(Object.keys(mod).filter((k) => k !== 'default' || declared.has('default')));
  for (const [name, d] of declared) {
    if (!names.has(name)) { problems.push(`${where} ${name}: declared, not exported`); continue; }
    const v = mod[name];
    if (d.kind === 'function') compareFunction(`${where} ${name}`, v, d.signatures, problems);
    if (d.kind === 'class') {
      if (typeof v !== 'function' || !v.prototype) { problems.push(`${where} ${name}: declared a class, is ${typeof v}`); continue; }
      compareFunction(`${where} new ${name}`, v, d.constructor, problems);
      const instance = Object.create(v.prototype);
      const members = runtimeMembers(instance);
      for (const internal of internalMembersOf(v)) {
        if (!members.delete(internal)) problems.push(`${where} ${name}#.${internal}: listed internal, absent`);
        if (d.instance.has(internal)) problems.push(`${where} ${name}#.${internal}: listed internal, declared`);
      }
      compareMembers(`${where} ${name}#`, members, d.instance, problems, { instanceFieldsUnseen: true, inherited: (k) => k in instance });
      compareMembers(`${where} ${name}`, runtimeStatics(v), d.statics, problems);
    }
    if (d.kind === 'value' && v === undefined) problems.push(`${where} ${name}: declared, undefined`);
  }
  for (const name of names) if (!declared.has(name)) problems.push(`${where} ${name}: exported, not declared`);
}

/** INTERNAL_MEMBERS of a class and of its base classes. */
function internalMembersOf(cls) {
  const out = new Set();
  for (let c = cls; c && c.prototype; c = Object.getPrototypeOf(c)) for (const m of INTERNAL_MEMBERS[c.name] ?? []) out.add(m);
  return out;
}

/** Every (subpath, condition, implementation file, declaration file) of package.json "exports". */
function entryPoints() {
  const out = [];
  for (const [subpath, entry] of Object.entries(pkg.exports)) {
    if (typeof entry !== 'object' || !typesOf(entry)) continue;
    if (entry.node?.require) out.push({ subpath, condition: 'node+require', file: entry.node.require.default, types: entry.node.require.types, require: true });
    const node = typeof entry.node === 'string' ? entry.node : entry.node?.default;
    if (node) out.push({ subpath, condition: 'node', file: node, types: typesOf(entry, 'node') });
    if (entry.default) out.push({ subpath, condition: 'default', file: entry.default, types: entry.types });
  }
  return out;
}

/** Exports of a module file without running it (for the worker script, which runs as a worker). */
function staticExportCount(file) {
  const sf = ts.createSourceFile(file, readFileSync(new URL(file, root), 'utf8'), ts.ScriptTarget.ES2022, true, ts.ScriptKind.JS);
  return sf.statements.filter((s) => ts.isExportDeclaration(s) || ts.isExportAssignment(s) ||
    (ts.canHaveModifiers(s) && ts.getModifiers(s)?.some((m) => m.kind === ts.SyntaxKind.ExportKeyword))).length;
}

test('every entry point of package.json "exports" exports what its .d.ts declares, with the same signatures', async () => {
  const problems = [];
  for (const e of entryPoints()) {
    const where = `${e.subpath} [${e.condition}]`;
    if (e.file.endsWith('.wasm')) continue; // the default export is the asset's URL; wasm.d.ts says so.
    if (e.subpath === './worker/script') {
      assert.equal(staticExportCount(e.file), 0, `${where}: ${e.file} exports nothing (worker-script.d.ts: export {})`);
      continue;
    }
    const url = new URL(e.file, root);
    const mod = e.require ? createRequire(import.meta.url)(fileURLToPath(url)) : await import(url);
    let declared = declaredExports(e.types);
    if (e.condition === 'default') {
      const from = nodeOnlyFrom(e.types);
      declared = new Map([...declared].filter(([, d]) => d.line < from));
    }
    compareModule(where, mod, declared, problems);
  }
  assert.deepEqual(problems, [], problems.join('\n'));
});

test('the objects the API hands out have exactly the members of their declared interfaces', async (t) => {
  const { createMagcal } = await import(new URL('src/index.node.js', root));
  const { createCalibrationWorker } = await import(new URL('src/worker.node.js', root));
  const { createSessionStore } = await import(new URL('src/capture/index.js', root));
  const m = await createMagcal({ simulator: 'atStart' });
  const sim = m.simulate({ seed: 1n });
  const cal = m.calibrate(sim.sets);
  const worker = createCalibrationWorker();
  t.after(() => worker.terminate());
  const handedOut = [
    ['index.d.ts', 'Magcal', m],
    ['index.d.ts', 'StreamParser', m.createStreamParser({ x: 0, y: 1 })],
    ['index.d.ts', 'LiveFit', m.createLiveFit()],
    ['index.d.ts', 'RollTracker', m.createTracker(cal)],
    ['worker.d.ts', 'CalibrationWorker', worker],
    ['capture.d.ts', 'SessionStore', createSessionStore({ storage: null })],
  ];
  const problems = [];
  for (const [file, name, obj] of handedOut) compareMembers(name, runtimeMembers(obj), declaredInterface(file, name), problems);
  assert.deepEqual(problems, []);
});
