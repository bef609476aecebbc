// Export batch summary: the page's session as a row of the summary
// `magcal batch --summary` writes (the same columns, the same CSV form:
// batchSummaryCsv from the package, whose columns are the core's table), so
// a unit calibrated at the bench joins the production line's records. The
// page keeps one session in this browser, the one it shows: one row.
import { batchSummaryCsv, summaryRecord } from '../src/index.web.js';
import { download } from './report.js';
import { state } from './page.js';
import { setAction } from './status.js';
import { toast } from './undo.js';
import { sessionText } from './saving.js';

/** SHA-256 of a text as hex (the summary's input_sha256: here of the session document Export session writes). @param {string} text */
async function sha256Hex(text) {
  const digest = await crypto.subtle.digest('SHA-256', new TextEncoder().encode(text));
  return Array.from(new Uint8Array(digest), (b) => b.toString(16).padStart(2, '0')).join('');
}

/**
 * The session's result as calibrateMany() gives it; a session without a
 * complete turn at every azimuth is a failed unit (its message names them).
 * @param {import('./session-internals').AppSession} session @param {string} unit
 * @returns {import('../index.d.ts').BatchUnitResult}
 */
function resultOf(session, unit) {
  let sets;
  try {
    sets = session.selectedSets();
  } catch (err) {
    const e = /** @type {{ code?: string, message: string }} */ (err); // INSUFFICIENT_COVERAGE, a MagcalError
    return { unit, status: 'failed', code: e.code ?? 'INTERNAL', message: e.message, calibration: null };
  }
  return state.magcal.calibrateMany([{ unit, sets, options: session.options.calibrateOptions }])[0];
}

export async function exportBatchSummary() {
  const session = state.session;
  const createdUtc = new Date().toISOString().replace(/\.\d+Z$/, 'Z');
  const stamp = createdUtc.replace(/[:]/g, '-').replace(/Z$/, '');
  try {
    const text = /** @type {string} */ (await sessionText(session, {})); // without `blob`: the text
    // The unit is the session (the page knows no serial number): named by its checksum.
    const unit = `session-${session.checksum()}`;
    const result = resultOf(session, unit);
    // No file was opened: the file column is empty, the hash is the session document's.
    const record = summaryRecord(result, { file: '', inputSha256: await sha256Hex(text), createdUtc });
    download(`magcal-summary-${stamp}.csv`, batchSummaryCsv([record]), 'text/csv');
    toast(`Batch summary exported: unit ${unit}, ${result.status}${result.status === 'failed' ? ` (${result.message})` : `, grade ${record.grade}`}.`);
  } catch (e) {
    setAction(`The batch summary could not be exported: ${/** @type {Error} */ (e).message}`, 'error');
  }
}
