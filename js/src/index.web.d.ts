// The types of this module are the published ones, js/index.d.ts (checked
// against this file's exports by js/test/declarations.test.mjs). TypeScript
// resolves an import of './index.web.js' to this file first, so the page's
// type check (js/app/tsconfig.json), which imports this module by its
// relative path, sees the package's declarations and not its JavaScript.
export * from '../index.js';
