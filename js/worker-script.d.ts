// Type of `magcal/worker/script`: the calibration worker's script, imported
// only for its side effect (a bundler's worker entry); it exports nothing.
export {};
