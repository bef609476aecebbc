// The types of this module are the published ones, js/capture.d.ts (checked
// against this file's exports by js/test/declarations.test.mjs; its Node-only
// part is src/capture/node.js's). TypeScript resolves an import of
// './capture/index.js' to this file first, so the page's type check
// (js/app/tsconfig.json) sees the package's declarations, not its JavaScript.
export * from '../../capture.js';
