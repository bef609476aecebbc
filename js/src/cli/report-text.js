/**
 * The text report of `magcal calibrate`: a title naming the input, then the
 * core's report text (`report.text`, core/src/report/report_text.cpp), the same
 * bytes the native CLI prints.
 * @module magcal/cli/report-text
 */

/**
 * @param {string} source the input file ('-' for stdin)
 * @param {import('../../index.d.ts').CalibrationResult} c a result of calibrate()
 * @returns {string}
 */
export function printReport(source, c) {
  return `magcal calibration of ${source === '-' ? '<stdin>' : source}\n${c.report.text}`;
}
