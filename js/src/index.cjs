// CommonJS entry of `magcal` (package.json exports: node -> require). The
// package is ES modules; Node 20.19+ and 22.12+ load them with require()
// (none of its modules uses top-level await), older Nodes cannot, and for
// those this says what to write instead of ERR_REQUIRE_ESM.
'use strict';
try {
  module.exports = require('./index.node.js');
} catch (e) {
  if (e && e.code === 'ERR_REQUIRE_ESM') {
    const err = new Error(
      `magcal: require('magcal') needs Node 20.19+ or 22.12+ (this is ${process.version}), which load ES modules with require(); ` +
        "here use import() instead: const { createMagcal } = await import('magcal'); " +
        "(TypeScript with module: node16/nodenext keeps that import() in CommonJS output)");
    err.code = 'ERR_REQUIRE_ESM';
    err.cause = e;
    throw err;
  }
  throw e;
}
