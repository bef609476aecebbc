// The types of this module are the published ones, js/device.d.ts (checked
// against this file's exports by js/test/declarations.test.mjs). TypeScript
// resolves an import of './device/index.js' to this file first, so the page's
// type check (js/app/tsconfig.json) sees the package's declarations, not its
// JavaScript.
export * from '../../device.js';
