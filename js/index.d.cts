// Types of `magcal` for CommonJS consumers (package.json exports: node ->
// require): the same declarations as index.d.ts, which TypeScript would not
// let a CommonJS file import directly (TS1479). At run time require('magcal')
// needs Node 20.19+ or 22.12+; elsewhere use `await import('magcal')`.
export * from './index.js';
