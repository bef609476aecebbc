/**
 * Exports that need no wasm: the same in the Node and the browser entry.
 * @module magcal/common
 */
export { MagcalError, STATUS_NAMES } from './errors.js';
export { calibrationToJSON, calibrationFromJSON, SCHEMA, SCHEMA_VERSION } from './json.js';
export { MAX_SAMPLES_PER_CALL } from './validate.js';
export { wrapDeg } from './verify.js';
export { LIBRARY_VERSION, SUMMARY_COLUMNS, batchSummaryCsv, numberText, summaryFields, summaryRecord } from './batch.js';
