// Type declarations of the `magcal` package (hand-written; checked by
// `tsc --noEmit --strict` against test/types.check.ts).

declare global {
  // For `using` (TypeScript 5.2+ with lib esnext.disposable, or Node 20's
  // Symbol.dispose); merges with the lib's declaration where it exists.
  interface SymbolConstructor {
    readonly dispose: unique symbol;
    readonly asyncDispose: unique symbol;
  }
}

/**
 * An object that owns wasm memory: close() frees it now (idempotent),
 * `using x = ...` does the same at the end of the scope, and one that is
 * forgotten is freed when garbage-collected (at the collector's pace).
 */
export interface WasmOwned {
  /** Frees the wasm memory now; later calls do nothing. */
  close(): void;
  /** The same as close(), for `using`. */
  [Symbol.dispose](): void;
}

/** Numeric input: a Float64Array is used without a copy; number[] must have no holes. */
export type Numbers = Float64Array | ArrayLike<number>;
/** 2-vector [x, y]. */
export type Vec2 = [number, number];
/** Row-major 2x2 matrix [[m11, m12], [m21, m22]]. */
export type Mat2 = [[number, number], [number, number]];
/** Samples as interleaved [x0, y0, x1, y1, ...] or as separate x and y arrays. */
export type Points = Numbers | { x: Numbers; y: Numbers } | { xy: Numbers };

/** Status names of the C API without the prefix; `code` of every MagcalError. */
export type StatusCode =
  | 'INVALID_ARGUMENT' | 'TOO_FEW_SAMPLES' | 'NON_FINITE' | 'DEGENERATE' | 'NOT_ELLIPSE'
  | 'INSUFFICIENT_COVERAGE' | 'SINGULAR' | 'SIZE_MISMATCH' | 'PARSE_ERROR' | 'LINE_TOO_LONG'
  | 'LIMIT_EXCEEDED' | 'SCHEMA_ERROR' | 'NO_CONVERGENCE' | 'OUT_OF_MEMORY' | 'INTERNAL';

/**
 * `code` of a MagcalError: a status name, or 'LOAD_FAILED' (the package's
 * own: a file it loads, the wasm, the simulator's module or a worker
 * script, could not be loaded; `details` is `{url, option, reason}`).
 */
export type ErrorCode = StatusCode | 'LOAD_FAILED';

/** Status names indexed by the core's pinned numeric code (0 = 'OK'). */
export declare const STATUS_NAMES: readonly ('OK' | StatusCode)[];
/** The calibration JSON schema name, "magcal.calibration". */
export declare const SCHEMA: string;
/** The calibration JSON schema version this package writes and the newest it reads. */
export declare const SCHEMA_VERSION: number;
/** Samples accepted in one call (bounded by the 1 GB wasm heap); more gives LIMIT_EXCEEDED. */
export declare const MAX_SAMPLES_PER_CALL: number;

/** The one error class of the package; switch on `code`, the message is for people. */
export declare class MagcalError extends Error {
  constructor(code: ErrorCode, message: string, details?: object);
  readonly name: 'MagcalError';
  /** Stable status name, e.g. 'TOO_FEW_SAMPLES', or 'LOAD_FAILED'. */
  readonly code: ErrorCode;
  /**
   * Extra context: a parser error carries `{samples}` parsed before it; a
   * LOAD_FAILED error the URL tried, the option that sets it and what happened.
   */
  readonly details?: { samples?: ParsedBatch; url?: string; option?: string; reason?: string } & Record<string, unknown>;
}

export type Method = 'mse' | 'traditional' | 'joint';
export type FitMethod = 'lsq' | 'direct' | 'taubin' | 'geometric' | 'lsq_origin';
export type KForm = 'symmetric' | 'document';
export type RadiusMode = 'mean' | 'unit' | 'reference';
export type BiasModel = 'mean' | 'harmonic' | 'automatic';

/** Calibration options as stored in a calibration (the JSON schema's `options`). */
export interface CalibrationOptions {
  method: Method;
  fit: FitMethod;
  kForm: KForm;
  radius: RadiusMode;
  /** Radius of the calibrated circle when radius = 'reference'; > 0. */
  referenceRadius: number;
  bias: BiasModel;
  /** A set covering less of a turn fails with INSUFFICIENT_COVERAGE; [0, 360]. */
  minCoverageDeg: number;
  rejectOutliers: boolean;
  /** Outlier threshold in robust sigmas; > 0. */
  outlierSigma: number;
  excludeSaturated: boolean;
  /** Explicit ADC limits when saturationLow < saturationHigh; else detected. */
  saturationLow: number;
  saturationHigh: number;
  /** 1..10000. */
  maxIterations: number;
}

/** What calibrate() accepts: any subset, over the defaults of `preset`. */
export interface CalibrateOptions extends Partial<CalibrationOptions> {
  /** 'default' (joint, geometric, symmetric K) or 'document' (the patent's MSE method). */
  preset?: 'default' | 'document';
  /** Standard errors and predicted roll error (default true). */
  computeUncertainty?: boolean;
  /** Joint: test the centres against the azimuth-offset model (default true). */
  offsetModel?: boolean;
  /** Joint: test each set's centre for a drift during the set (default true). */
  centreDrift?: boolean;
}

/**
 * One azimuth's data for calibrate(): x and y (or interleaved xy) in ADC counts.
 * azimuthDeg NaN: unknown (a labelled set or a turn; the bias is then the mean);
 * label and the source rows firstLine..lastLine go into the report.
 */
export type AzimuthSet = { azimuthDeg: number; label?: string | null; firstLine?: number; lastLine?: number } & (
  { x: Numbers; y: Numbers } | { xy: Numbers });
/** All sets in one interleaved buffer: counts[i] samples at azimuthsDeg[i], back to back. */
export interface InterleavedSets {
  xy: Numbers;
  counts: Numbers;
  azimuthsDeg: Numbers;
}

/** Per-azimuth details of a calibration (the schema's report.azimuths[i]). */
export interface AzimuthReport {
  /** NaN when unknown (a labelled set or a turn). */
  azimuthDeg: number;
  /** The set's label ("north", "turn 3"), or null. */
  label: string | null;
  /** Source rows [first, last] the set came from, or null. */
  rows: [number, number] | null;
  samples: number;
  used: number;
  /** Indices into this set's samples. */
  outliers: number[];
  saturated: number[];
  rawCentre: Vec2;
  /** The document's d_i = c_i - c*. */
  translation: Vec2;
  K: Mat2;
  b: Vec2;
  /** [semi-major, semi-minor], input units. */
  semiAxes: Vec2;
  angleDeg: number;
  radius: number;
  rmsAlgebraic: number;
  rmsGeometric: number;
  coverageDeg: number;
  largestGapDeg: number;
  gapStartDeg: number;
  turns: number;
  turnCentreSpread: number;
  centreStderr: Vec2;
  /** Input units: the centre's motion from the set's first sample to its last; [0, 0] unless report.centreDrift.accepted. */
  centreDrift: Vec2;
  predictedRollRmsDeg: number;
  /** Degrees: the largest roll error the azimuth offset causes at this azimuth when no heading is given; NaN without an offset model. */
  offsetRollErrorDeg: number;
}

/** Quality metrics of a calibration (the schema's `report`). Non-finite metrics are NaN. */
export interface CalibrationReport {
  optimalCentre: Vec2;
  centreSpreadRaw: number;
  centreSpreadTranslated: number;
  bStderr: Vec2;
  KStderr: Mat2;
  /**
   * Roll error RMS (degrees) predicted on new turns at other azimuths taken
   * like the capture, calibration applied without a heading (docs/method.md, section 9).
   */
  predictedRollRmsDeg: number;
  /** 1-sigma uncertainty of predictedRollRmsDeg. */
  predictedRollSigmaDeg: number;
  /** The same with the heading known (offset model applied); NaN without a model. */
  predictedHeadingRmsDeg: number;
  /** The same with the run-time tracker. */
  predictedTrackerRmsDeg: number;
  /**
   * The run-time tracker, run on this capture, keeps the fixed calibration for
   * most of it (its residuals are not white, or above 2% of the radius); then
   * predictedTrackerRmsDeg is predictedRollRmsDeg.
   */
  trackerHoldsFixed: boolean;
  /** predictedRollRmsDeg's parts (root sum of squares), degrees RMS. */
  rollErrorBudget: { noiseDeg: number; KDeg: number; bDeg: number; scatterDeg: number };
  /** Rotation (degrees) in K's polar decomposition K = R P: every roll moves by it against a symmetric K. */
  /** Lag-1 autocorrelation of the residuals; K's variance is widened by (1 + it) / (1 - it). */
  residualCorrelation: number;
  /** One heading (a single arc) or headings unknown: an error that keeps the circle round is not seen. */
  alongCircleUnseen: boolean;
  frameRotationDeg: number;
  /** True when b is the azimuth-offset model's (bias harmonic, or automatic where its predicted error is lower). */
  bFromOffsetModel: boolean;
  outputRadius: number;
  jointIterations: number;
  /**
   * The joint fit's test of the azimuth-offset model for its centres
   * (docs/method.md, section 4); null when not tried (azimuths unknown,
   * fewer than 5 or more than 64 sets, bias 'mean', or not the joint fit).
   */
  centreModel: { accepted: boolean; ratio: number; dof: number; limit: number } | null;
  /**
   * The joint fit's test of each set's centre drifting during the set
   * (tried where centreModel is not accepted); accepted where the ratio
   * exceeds the limit. Null when not tried.
   */
  /** correlation: the residuals' lag-1 autocorrelation (noise widened by (1 + it) / (1 - it)); largest, largestLimit: the largest fitted drift over a set and its bound, fractions of the radius; heldOutFree, heldOutDrift: the held-out sets' cost under each shape. */
  centreDrift: { accepted: boolean; ratio: number; dof: number; limit: number; correlation: number; largest: number; largestLimit: number; heldOutFree: number; heldOutDrift: number } | null;
  /** The parsed text input's line counts; null when the sets did not come from text. */
  input: LineCounts | null;
  quality: { grade: string; reasons: string[] };
  azimuths: AzimuthReport[];
  /**
   * The report as text for a person, as `magcal calibrate` prints it after
   * its title line (the core's one formatter). Present on results of
   * calibrate(); not part of the JSON document, so absent after
   * calibrationFromJSON().
   */
  text?: string;
}

/** b(psi) = b + m cos(psi) + n sin(psi) for a known heading psi. */
export interface AzimuthOffset {
  m: Vec2;
  n: Vec2;
}

/**
 * A calibration: h = K (h_m - b). What calibrate() returns (with options
 * and report) and calibrationFromJSON() reads (options and report optional).
 */
/**
 * A correction of the calibrated roll (magcal verify --fit-correction):
 * corrected = roll - (constantDeg + sum_k sinDeg[k-1] sin(k roll) +
 * cosDeg[k-1] cos(k roll)), k = 1..order, degrees. apply() and the tracker
 * apply it; calibrationToJSON() writes it (schema version 2).
 */
export interface RollCorrection {
  order: number;
  constantDeg: number;
  sinDeg: number[];
  cosDeg: number[];
}

export interface Calibration {
  K: Mat2;
  b: Vec2;
  azimuthOffset: AzimuthOffset | null;
  /** null or absent: none. */
  correction?: RollCorrection | null;
  options?: CalibrationOptions;
  report?: CalibrationReport;
}

/** A calibration as calibrate() returns it: options and report always present. */
export interface CalibrationResult extends Calibration {
  options: CalibrationOptions;
  report: CalibrationReport;
}

/** One fitted ellipse (p - centre)^T Q (p - centre) = 1, input units. */
export interface EllipseFit {
  centre: Vec2;
  Q: Mat2;
  semiMajor: number;
  semiMinor: number;
  /** Major axis from the x axis, (-90, 90]. */
  angleDeg: number;
  meanRadius: number;
  /** A x^2 + B xy + C y^2 + D x + E y + F = 0. */
  conic: { A: number; B: number; C: number; D: number; E: number; F: number };
  used: number;
  rmsAlgebraic: number;
  rmsGeometric: number;
  iterations: number;
}

/** The ellipse fields coverage() and turnStarts() need (an EllipseFit will do). */
export interface EllipseShape {
  centre: Vec2;
  semiMajor: number;
  semiMinor: number;
  angleDeg: number;
}

export interface Coverage {
  coveredDeg: number;
  largestGapDeg: number;
  gapStartDeg: number;
  /** Net angle swept in sample order (signed; |.|/360 = turns). */
  sweptDeg: number;
  turns: number;
}

export interface ApplyResult {
  x: Float64Array;
  y: Float64Array;
  /** atan2(y, x) in degrees, (-180, 180]. */
  rollDeg: Float64Array;
}

/** Simulator options (all optional; defaults are the core's SimOptions). */
export interface SimulateOptions {
  /** Below 2^64; a bigint or decimal string for seeds past 2^53. */
  seed?: number | bigint | string;
  azimuthsDeg?: Numbers;
  turnsPerAzimuth?: number;
  samplesPerTurn?: number;
  sampleRateHz?: number;
  fieldHorizontal?: number;
  fieldVertical?: number;
  scaleX?: number;
  scaleY?: number;
  softIronAngleDeg?: number;
  nonOrthogonalityDeg?: number;
  hardIron?: Numbers;
  axialCoupling?: Numbers;
  driftPerTurn?: number;
  noise?: number;
  quantisation?: number;
  rollRateVariation?: number;
  coverageDeg?: number;
  outlierFraction?: number;
  outlierMagnitude?: number;
  saturation?: number;
  /** < 0: random. */
  startRollDeg?: number;
  /** AR(1) correlation of each axis's noise per sample, [0, 0.999]; the same marginal std. */
  noiseCorrelation?: number;
  /** Tilt of the roll axis wobbling over each turn, degrees per tilt component, [0, 20]. */
  wobbleDeg?: number;
  /** Stretches per turn where the roll stands still, integer [0, 100]. */
  pausesPerTurn?: number;
  /** Share of each turn's samples the pauses hold together, (0, 0.9]. */
  pauseFraction?: number;
  /** RMS over a turn of a roll- and heading-dependent bend of the field direction, degrees, [0, 10]. */
  distortionDeg?: number;
  /** Gain and zero offset change linearly over the whole capture by this percentage, [-20, 20]. */
  temperatureDriftPct?: number;
  /** y read this fraction of a sample period after x, [0, 1]. */
  xySkew?: number;
}

export interface SimulatedSet {
  azimuthDeg: number;
  x: Float64Array;
  y: Float64Array;
  /** Timestamps, seconds. */
  t: Float64Array;
  /** The carrier's roll; wobble and distortion move the measured field's angle off it. */
  trueRollDeg: Float64Array;
  turns: { turn: number; first: number; count: number; trueCentre: Vec2 }[];
  trueRadius: number;
}

export interface Simulation {
  truth: { S: Mat2; K: Mat2; b: Vec2; m: Vec2; n: Vec2 };
  sets: SimulatedSet[];
}

export interface StreamParserOptions {
  /** Column by header name or 0-based index; defaults: x/y (mag_x, mx), azimuth_deg/azimuth. */
  x?: string | number;
  y?: string | number;
  azimuth?: string | number;
  time?: string | number;
  /** One more number per sample, carried through as batch.reference (magcal verify's reference angle); no default. */
  reference?: string | number;
  /** One character; '' (default) detects tab, ';', ',' or spaces. */
  delimiter?: string;
  /** Bytes; 16..2^24 (default 4096). Longer lines are rejected as LINE_TOO_LONG. */
  maxLineLength?: number;
  /** Samples kept before feed() throws LIMIT_EXCEEDED. */
  maxSamples?: number;
  /** Rejected lines kept in detail (all are counted). */
  maxRejectsKept?: number;
  /** NMEA-style "*hh" line checksums: 'auto' (default: checked where present, then required), 'required' or 'ignored'. */
  checksum?: 'auto' | 'required' | 'ignored';
  /** Line format (default 'auto': the first data line decides); docs/usage.md "Input formats". */
  format?: LineFormat;
  /** Input line numbers [first, last], 1-based, inclusive; null: open end. Lines outside are counted as unselected. */
  rows?: [number | null, number | null];
  /** Samples whose time column lies in [t0, t1] (its units); null: open end. Needs a time column. */
  timeRange?: [number | null, number | null];
}

/** 'csv' delimited columns; 'raw' MotionCal / SensorLab "Raw:" lines; 'keyvalue' "mx: 1 my: 2" pairs. */
export type LineFormat = 'auto' | 'csv' | 'raw' | 'keyvalue';

/** What became of every line: samples + skipped + unselected + header + rejected = lines. */
export interface LineCounts {
  lines: number;
  samples: number;
  /** Blank lines, '#' comments and device lines without a sample ("Uni:"). */
  skipped: number;
  /** Lines outside rows / timeRange (absent in counts written by hand: 0). */
  unselected?: number;
  header: number;
  rejected: number;
  /**
   * How the lines were read: the parser's format option, or what 'auto'
   * detected; null (or absent, in counts written by hand) when not known.
   */
  format?: 'csv' | 'raw' | 'keyvalue' | null;
}

/** The layout the parser detected: delimiter ('' until known), fields per line, 0-based columns (-1: none). */
export interface DetectedLayout {
  delimiter: string;
  fields: number;
  x: number;
  y: number;
  azimuth: number;
  time: number;
  /** True once a data line carried a valid checksum. */
  checksummed: boolean;
  /** The format in use: the option, or what 'auto' detected ('auto' until a data line). */
  format: LineFormat;
  /** True when the azimuth column holds text labels. */
  labelled: boolean;
  /** counts.unselected: lines outside rows/timeRange; deviceLines, of counts.skipped: device lines without a sample ("Uni:"). */
  unselected: number;
  deviceLines: number;
}

/** The library's limits (magcal/limits.hpp). */
export interface Limits {
  maxAbsSample: number;
  maxAbsAngleDeg: number;
  minLineLength: number;
  maxLineLength: number;
  maxSets: number;
  maxIterations: number;
  maxLabelLength: number;
  /** The quality grade's bands of the predicted roll error (degrees): A up to [0], B to [1], C to [2], D to [3], E above. */
  gradeBandDeg: number[];
}

/** Samples from one feed() or finish(), as columns. NaN where a column is absent. */
export interface ParsedBatch {
  count: number;
  x: Float64Array;
  y: Float64Array;
  azimuthDeg: Float64Array;
  t: Float64Array;
  /** The column chosen as ParserOptions.reference (NaN when none). */
  reference: Float64Array;
  /** 1-based source line of each sample. */
  line: Float64Array;
  /** Index into parser.labels of each sample's azimuth label; -1 for a numeric azimuth. */
  label: Int32Array;
}

export interface RejectedLine {
  line: number;
  code: StatusCode;
  message: string;
}

/** Incremental parser; finish(), close() or `using` frees its wasm memory (a forgotten one is freed when collected). */
export interface StreamParser extends WasmOwned {
  /** Parses a chunk split anywhere; throws only for LIMIT_EXCEEDED (details.samples holds the chunk's samples). */
  feed(chunk: Uint8Array | ArrayBuffer | ArrayBufferView | string): ParsedBatch;
  /** Flushes a last line without a newline and frees the parser. */
  finish(): ParsedBatch;
  /** Frees the parser without flushing. Idempotent. */
  close(): void;
  readonly rejected: RejectedLine[];
  readonly rejectedCount: number;
  readonly lines: number;
  readonly samples: number;
  readonly header: string[];
  readonly hasAzimuth: boolean;
  readonly hasTime: boolean;
  readonly counts: LineCounts;
  readonly detected: DetectedLayout;
  /** Azimuth labels in order of first appearance (batch.label indexes them); empty for a numeric azimuth column. */
  readonly labels: string[];
}

/** Accumulated moments of a growing set: refits in O(1) per new sample. Owns wasm memory (see WasmOwned). */
export interface LiveFit extends WasmOwned {
  add(points: Points): void;
  addPoint(x: number, y: number): void;
  /** Adds the samples one at a time and refits after each, in one call; NaN where a refit failed (fewer than 5 samples so far). */
  addEach(points: Points, options?: { method?: Exclude<FitMethod, 'geometric'> }): { centreX: Float64Array; centreY: Float64Array; semiMajor: Float64Array; semiMinor: Float64Array; angleDeg: Float64Array };
  readonly count: number;
  /** Algebraic fits only (default 'taubin'); 'geometric' needs the samples. */
  fit(options?: { method?: Exclude<FitMethod, 'geometric'> }): EllipseFit;
  clear(): void;
  close(): void;
}

/** Options of the run-time tracker (magcal::TrackerOptions); a value out of its range is refused (INVALID_ARGUMENT naming it), as in every layer. */
export interface TrackerOptions {
  /**
   * 'kalman' (default): a recursive circle fit, an extended Kalman filter on
   * the centre, its drift per turn and the radius, updated by every sample;
   * O(1) memory. 'window': a circle fit over the last windowDeg of roll every
   * refitSweepDeg.
   */
  method?: 'kalman' | 'window';
  /** kalman: expected centre change per turn as a fraction of the radius, (0, 1]; default 0.01. */
  driftPerTurn?: number;
  /** kalman: sample noise in calibrated units (std dev); 0 = estimated as samples come; default 0. */
  noise?: number;
  /** kalman: residuals beyond this many standard deviations do not update the centre, >= 2; default 5. */
  gateSigma?: number;
  /** window: samples kept for the circle fit (>= 16; default 4096, at most 2^24). */
  maxWindow?: number;
  /** window: refit after the roll has swept this many degrees, (0, 3600]; default 45. */
  refitSweepDeg?: number;
  /** window: a window covering less arc (degrees) is not used; default 200. */
  minArcDeg?: number;
  /** window: new offset = old + smoothing * (fit - old), (0, 1]; default 1. */
  smoothing?: number;
  /** window: the fit uses the samples of the last windowDeg of roll, [90, 3600]; default 270. */
  windowDeg?: number;
  /** window: extrapolate the centre's drift between refits; default true. */
  predictDrift?: boolean;
  /**
   * kalman: also refine each sample's roll with the samples of the next
   * smoothLagDeg of roll (a fixed-lag smoother), taken with smoothed();
   * 0 = off (default); [0, 3600]. 180 reaches the no-drift accuracy in
   * `magcal evaluate`.
   */
  smoothLagDeg?: number;
  /** kalman with smoothing: samples of history kept (about 300 bytes each; a lag needs about 1.5 lag's worth), at most 2^20, raised to at least 64; default 4096. When full, the older half is smoothed with the data there is. */
  smoothMaxSamples?: number;
}

/**
 * Run-time re-centring for a carrier that keeps rolling: applies K,
 * re-estimates the calibrated circle's centre as samples come and measures
 * the roll around it, so slow offset drift is removed in operation. Bounded
 * memory. Holds wasm memory: close() or `using` frees it (see WasmOwned).
 */
export interface RollTracker extends WasmOwned {
  /**
   * Pushes raw samples in order (numbers for one sample, or arrays of equal
   * length); returns one roll angle in degrees, (-180, 180], per sample.
   * A non-finite sample gives NaN and never enters the window.
   */
  push(x: number | Numbers, y: number | Numbers): Float64Array;
  /** push() with the rolls written into `out` (at least n values; no fresh array); returns out. */
  pushInto(x: Numbers, y: Numbers, out: Float64Array): Float64Array;
  /** Current offset estimate in calibrated space (subtracted after K). */
  readonly offset: [number, number];
  /** Centre updates since creation or the last reset() (window: refits; kalman: samples used). */
  readonly refits: number;
  /**
   * With smoothLagDeg > 0: the refined rolls ready so far, degrees, oldest
   * first (NaN where the sample was not finite). Each pushed sample gets
   * exactly one, once the carrier has rolled smoothLagDeg to 1.5 smoothLagDeg
   * past it; they wait in the tracker until taken. Empty with smoothing off.
   */
  smoothed(): Float64Array;
  /** End of a log: refines every sample pushed so far and returns all the refined rolls not yet taken. */
  finish(): Float64Array;
  /** Forgets the window, the offset and the refit count; keeps the calibration (refined rolls of earlier samples stay). */
  reset(): void;
  close(): void;
}

/** The API over one loaded wasm module (see createMagcal()). */
export interface Magcal {
  /** True once the module trapped; createMagcal() then loads a new one. */
  readonly aborted: boolean;
  /** Bytes of wasm memory the instance holds (grows on demand, never shrinks). */
  readonly heapBytes: number;
  readonly statusNames: readonly string[];
  /** Accepted names of each enum option, in the core's numeric order. */
  readonly optionNames: { method: Method[]; fit: FitMethod[]; kForm: KForm[]; radius: RadiusMode[]; bias: BiasModel[] };
  /** The core's defaults ('default') or the document's configuration ('document'). */
  defaultOptions(preset?: 'default' | 'document'): CalibrationOptions & { computeUncertainty: boolean };
  /** Fits one ellipse (default method 'geometric'). */
  fitEllipse(points: Points, options?: { method?: FitMethod }): EllipseFit;
  /**
   * Many units, each calibrated as calibrate() would, in one call of the
   * core's calibrate_many (the C API's magcal_calibrate_many, Python's
   * magcal.calibrate_many; one job in wasm); a unit that fails
   * (bad sets, too few samples, a fit that does not converge) is its own
   * result with status 'failed' and the error's code and message, not the
   * call's. options.minGrade: a grade worse than it is 'low_grade' (the
   * calibration is still returned), as `magcal batch --min-grade`. Throws
   * for a units list that is not one, and when the instance aborts.
   */
  calibrateMany(units: BatchUnit[], options?: CalibrateOptions & { minGrade?: Grade }): BatchUnitResult[];
  /** Calibrates from one set per azimuth. Errors name the set. */
  /** `input`: the parser's counts when the sets came from text; the report carries them and the grade counts the rejected share. */
  calibrate(sets: AzimuthSet[] | InterleavedSets, options?: CalibrateOptions, input?: LineCounts | null): CalibrationResult;
  /** h = K (h_m - b) and the roll angle; headingDeg is used with an azimuth offset. */
  /** With options.out ({x, y, rollDeg}, Float64Arrays of at least n) the results are written there and `out` is returned. */
  apply(calibration: Calibration, x: Numbers, y: Numbers, options?: { headingDeg?: number; out?: ApplyResult }): ApplyResult;
  /**
   * Compares the calibrated roll with a reference angle (encoder, turntable,
   * integrated gyro with its bias removed): error = roll - reference wrapped
   * to (-180, 180]; with samples.t, also the reference's lag. The core's
   * magcal::verify.
   */
  verify(
    calibration: Calibration,
    samples: { x: Numbers; y: Numbers; azimuthDeg?: Numbers | null; t?: Numbers | null },
    reference: Numbers,
    options?: VerifyOptions,
  ): Verification;
  /** verify() plus `text`: the core's text report ('text') or JSON ('json') of `magcal verify`. */
  verifyReport(
    calibration: Calibration,
    samples: { x: Numbers; y: Numbers; azimuthDeg?: Numbers | null; t?: Numbers | null },
    reference: Numbers,
    options: VerifyOptions | undefined,
    format: 'text' | 'json',
    input: string,
    referenceName: string,
  ): Verification & { text: string };
  /**
   * The core's seeded simulator. Its code is a second module (dist/magcal_sim.mjs),
   * loaded by loadSimulator() (or at start with `{simulator: 'atStart'}`);
   * before that simulate() throws INVALID_ARGUMENT saying so.
   */
  simulate(options?: SimulateOptions): Simulation;
  /** True once the simulator's module is loaded. */
  readonly simulatorLoaded: boolean;
  /** Loads the simulator's module (once; later calls resolve at once). Rejects in a web worker's instance, which has none. */
  loadSimulator(): Promise<void>;
  /** How much of a turn the samples cover around an ellipse. */
  coverage(points: Points, ellipse: EllipseShape): Coverage;
  /** Sample indices where each complete turn starts (the first is 0). */
  turnStarts(points: Points, ellipse: EllipseShape): number[];
  createStreamParser(options?: StreamParserOptions): StreamParser;
  /**
   * Parser batches into one set per azimuth or label, in order of first
   * appearance (the core's grouping, the CLI's), ready for calibrate(). More
   * than limits().maxSets distinct azimuths throws LIMIT_EXCEEDED.
   */
  groupByAzimuth(
    batches: ParsedBatch | ParsedBatch[],
    /** parser.labels, to name labelled sets (whose azimuthDeg is NaN). */
    labels?: string[],
  ): GroupedSet[];
  /**
   * An unlabelled log's batches, in input order, into one set per complete roll turn
   * ("turn 1", ...; azimuthDeg NaN). NOT_ELLIPSE naming the rows (and a rows selection)
   * when the log holds several rotation planes; INSUFFICIENT_COVERAGE without a complete turn.
   */
  splitTurns(batches: TurnBatch | TurnBatch[]): GroupedSet[];
  createLiveFit(): LiveFit;
  /** The run-time tracker's defaults. */
  defaultTrackerOptions(): Required<TrackerOptions>;
  /** The library's limits, from the core (one definition for every layer). */
  limits(): Limits;
  /** Throws MagcalError (NON_FINITE, SINGULAR, INVALID_ARGUMENT) unless K, b and the offset pass the core's rule, as the C API and the JSON reader apply it. */
  validateCalibration(calibration: { K: Mat2; b: Vec2; azimuthOffset?: { m: Vec2; n: Vec2 } | null; correction?: RollCorrection | null }): void;
  /** A run-time re-centring tracker over `calibration` (its azimuth offset is not used). */
  createTracker(calibration: Calibration, options?: TrackerOptions): RollTracker;
}

/**
 * Where the .wasm comes from; give at most one. Without options the glue
 * finds `magcal_wasm.wasm` next to itself (`new URL(..., import.meta.url)`
 * in browsers, the package's dist/ in Node).
 */
export interface CreateMagcalOptions {
  /** URL of magcal_wasm.wasm (e.g. `import wasmUrl from 'magcal/wasm?url'` in Vite); in Node also a path or a file: URL. */
  wasmUrl?: string | URL;
  /** Emscripten's hook: maps a file name ('magcal_wasm.wasm') and the glue's folder to the URL (Node: path) to load. */
  locateFile?: (path: string, prefix: string) => string;
  /** The module's bytes, already fetched or read (no request is made). */
  wasmBinary?: ArrayBuffer | Uint8Array;
  /**
   * When the simulator's module (simulate(), verify(); about 110 KB gzip,
   * its wasm inlined) loads: 'onDemand' (default: on loadSimulator(), so a
   * page that only calibrates never downloads it) or 'atStart' (with the
   * instance, so simulate() works at once).
   */
  simulator?: 'atStart' | 'onDemand';
  /**
   * URL of dist/magcal_sim.mjs when the package's own dynamic import of it
   * cannot be used (a bundler that breaks it: serve the file as it is); in
   * Node also a path. Imported as given, not bundled. The first
   * createMagcal() of a wasm source decides it for that instance.
   */
  simulatorUrl?: string | URL;
}

/**
 * Loads the wasm module and resolves to the API. Calls with the same wasm
 * source (no options, the same URL, function or buffer) share one instance.
 */
export declare function createMagcal(options?: CreateMagcalOptions): Promise<Magcal>;

/** Serialises a calibration to the versioned JSON document the native CLI writes. */
export declare function calibrationToJSON(calibration: Calibration): string;
/**
 * Reads a calibration document: PARSE_ERROR for non-JSON, SCHEMA_ERROR naming
 * the field for a wrong schema, a future version, a missing or mistyped field.
 */
export declare function calibrationFromJSON(json: string | Uint8Array | object): Calibration;

/** What splitTurns() reads of a batch (a ParsedBatch is one): the samples and their source lines. */
export type TurnBatch = Pick<ParsedBatch, 'count' | 'x' | 'y' | 'line'> & Partial<Pick<ParsedBatch, 'azimuthDeg' | 'label'>>;

/** A set from groupByAzimuth() or splitTurns(), ready for calibrate(). */
export interface GroupedSet {
  azimuthDeg: number;
  label: string | null;
  x: Float64Array;
  y: Float64Array;
  line: Float64Array;
  firstLine: number;
  lastLine: number;
}

// Workers: `magcal/worker` (worker.d.ts), so that importing `magcal` never pulls a worker into a bundle.

/** Statistics of the calibrated roll's error against a reference, degrees. */
export interface VerificationStats {
  count: number;
  /** Circular mean of the errors: the offset between the sensor's and the reference's zero. */
  meanDeg: number;
  /** RMS and largest |error| after the zero (see VerifyOptions.zero). */
  rmsDeg: number;
  maxDeg: number;
  /** The same without a zero. */
  rawRmsDeg: number;
  rawMaxDeg: number;
}
export interface VerifyOptions {
  /** Deviation card bins over [0, 360) of the calibrated roll (default 12: 30 degrees each). */
  bins?: number;
  /** Offset removed before RMS and max: the overall mean (default), each azimuth's mean, or none. */
  zero?: 'overall' | 'azimuth' | 'none';
  /** Reference angle = referenceScale * reference + referenceOffsetDeg (default 1, 0). */
  referenceScale?: number;
  referenceOffsetDeg?: number;
  /** Heading for a calibration with an azimuth offset (default: samples.azimuthDeg). */
  headingDeg?: number;
  /** Fit a deviation correction (harmonics of the calibrated roll, order by held-out RMS): Verification.correction. */
  fitCorrection?: boolean;
}
export interface Verification {
  /** Samples with a finite roll and reference; `skipped` the others, `referenceNotFinite` of them with a non-finite reference. */
  samples: number;
  skipped: number;
  referenceNotFinite: number;
  zero: 'overall' | 'azimuth' | 'none';
  overall: VerificationStats;
  /** In order of first appearance; azimuthDeg null for samples without one. */
  azimuths: (VerificationStats & { azimuthDeg: number | null })[];
  /** The deviation card: the error by calibrated roll; meanDeg is the deviation at that reading. */
  card: (VerificationStats & { fromDeg: number; toDeg: number })[];
  /** error = A + B sin r + C cos r + D sin 2r + E cos 2r (r = calibrated roll), least squares; null when undetermined. */
  coefficients: { A: number; B: number; C: number; D: number; E: number } | null;
  /** RMS left after subtracting the fitted deviation. */
  residualRmsDeg: number;
  /** The reference's lag behind the magnetometer: the reference at t reads the roll of t - lag. */
  lag: VerificationLag;
  /** The deviation correction, with options.fitCorrection (else null). */
  correction: VerificationCorrection | null;
  /** Per sample: the calibrated roll and its error (NaN where skipped). */
  rollDeg: Float64Array;
  errorDeg: Float64Array;
}
export interface VerificationLag {
  /** Whether the data tell it: time stamps increasing within each set and a roll rate that varies. */
  determined: boolean;
  /** Why not (null when determined). */
  reason: string | null;
  /** In the time stamps' units; NaN when not determined. */
  lag: number;
  /** Its standard error, residual autocorrelation allowed for. */
  standardError: number;
  /** RMS roll rate, degrees per time unit. */
  rateRms: number;
  /** Scored samples without a finite time stamp. */
  timeSkipped: number;
  /** The errors with the reference re-read at t + lag; null when not determined. */
  removed: VerificationStats | null;
}
/** correction(r) = constantDeg + sum sinDeg_k sin kr + cosDeg_k cos kr; corrected roll = roll - correction(roll). */
export interface VerificationCorrection {
  fitted: boolean;
  reason: string | null;
  /** The highest harmonic (2 to 8), the one with the smallest held-out RMS; 0 when not fitted (order 0, no correction, predicts the held-out samples best, or too few samples). */
  order: number;
  constantDeg: number;
  terms: { k: number; sinDeg: number; cosDeg: number }[];
  heldOut: { order: number; rmsDeg: number }[];
  /** The errors after the correction; null when not fitted. */
  overall: VerificationStats | null;
  card: (VerificationStats & { fromDeg: number; toDeg: number })[];
}
/** An angle difference wrapped to (-180, 180] degrees. */
export declare function wrapDeg(d: number): number;

/** A quality grade, A (best) to F. */
export type Grade = 'A' | 'B' | 'C' | 'D' | 'E' | 'F';
/** One unit of calibrateMany(): its id, its sets (as calibrate() takes them), its own options over the call's, its parser counts. */
export interface BatchUnit {
  unit: string;
  sets: AzimuthSet[] | InterleavedSets;
  options?: CalibrateOptions;
  input?: LineCounts | null;
}
/** What became of one unit of calibrateMany(). */
export interface BatchUnitResult {
  unit: string;
  status: 'ok' | 'low_grade' | 'failed';
  /** The error's status name when failed ('NOT_ELLIPSE', 'INVALID_ARGUMENT', ...), else null. */
  code: string | null;
  /** Why it failed or graded low; '' when ok. */
  message: string;
  /** null when failed. */
  calibration: CalibrationResult | null;
}
/**
 * One row of the batch summary, keyed by the columns' names in camelCase
 * (SUMMARY_COLUMNS are the snake_case names the CSV header carries). The
 * numbers are null for a unit that was not calibrated.
 */
export interface SummaryRecord {
  unit: string;
  file: string;
  inputSha256: string;
  samplesUsed: number;
  samplesRejected: number;
  grade: Grade | null;
  predictedRollRmsDeg: number | null;
  k11: number | null;
  k12: number | null;
  k21: number | null;
  k22: number | null;
  bX: number | null;
  bY: number | null;
  status: 'ok' | 'skipped' | 'low_grade' | 'failed';
  message: string;
  libraryVersion: string;
  options: string;
  /** YYYY-MM-DDTHH:MM:SSZ. */
  createdUtc: string;
}
/** The batch summary's columns, in order: the header of `magcal batch --summary` (the core's table). */
export declare const SUMMARY_COLUMNS: readonly string[];
/** The version of the core this package carries, as the summary's library_version records it. */
export declare const LIBRARY_VERSION: string;
/**
 * A unit's summary record from its calibrateMany() result; `extra` gives
 * what the calibration does not know (the capture's file name and SHA-256,
 * the options as text, the time: default now, the library version:
 * default LIBRARY_VERSION). samplesRejected counts the rejected input lines
 * (the report's input counts, when given) and the samples the fits left out.
 */
export declare function summaryRecord(
  result: BatchUnitResult,
  extra?: { file?: string; inputSha256?: string; options?: string; createdUtc?: string; libraryVersion?: string },
): SummaryRecord;
/** One record's CSV fields, as `magcal batch --summary` writes them (shortest round-trip numbers, '' for none). */
export declare function summaryFields(record: SummaryRecord): string[];
/** The summary CSV (header and one row per record, "\n" line ends): the bytes of `magcal batch --summary` for the same records. */
export declare function batchSummaryCsv(records: Iterable<SummaryRecord>): string;
/** The shortest text that reads back as the same double, in C++'s std::to_chars form ("2.5e-07"); '' for NaN and infinities. */
export declare function numberText(v: number): string;
