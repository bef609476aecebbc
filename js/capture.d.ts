// Type declarations of `magcal/capture` (src/capture/index.js) and
// `magcal/capture/node` (src/capture/node.js); hand-written, checked with
// `npx tsc --noEmit --strict capture.d.ts test/capture/types.check.ts`.
import type {
  Magcal, MagcalError, CalibrateOptions, CalibrationResult, Calibration, EllipseFit, StreamParserOptions, RejectedLine,
} from './index.js';

export type TurnSelection = 'all' | number;

export interface CaptureSessionOptions {
  /** Azimuths in capture order (default 0, 45, ..., 315); no duplicates. */
  azimuthsDeg: readonly number[];
  /** Cap per azimuth (default 500000: 12 MB of x, y, t doubles); more gives LIMIT_EXCEEDED. */
  maxSamplesPerAzimuth: number;
  /** Cap over the session (default 4000000: 96 MB). */
  maxTotalSamples: number;
  /** Refit the live ellipse every N samples (default 1). */
  refitEvery: number;
  /** Recompute coverage every N samples of an azimuth (default 25). */
  coverageEvery: number;
  /** ...and at most once per this many ms per azimuth (default 100; 0 = every coverageEvery samples). */
  coverageIntervalMs: number;
  liveFitMethod: 'lsq' | 'direct' | 'taubin' | 'lsq_origin';
  /** Default selection of new azimuths: all turns, or 'one' (the first complete turn). */
  turnSelection: 'all' | 'one';
  calibrateOptions: CalibrateOptions;
}

/** Live coverage of one azimuth (detail of the 'coverage' event). */
export interface AzimuthCoverage {
  azimuthDeg: number;
  samples: number;
  coveredDeg: number;
  largestGapDeg: number;
  gapStartDeg: number;
  sweptDeg: number;
  /** Complete turns (a turn may fall 10 degrees short). */
  turns: number;
  turnStarts: number[];
  /** Centre of the live fit, or null before one succeeded. */
  centre: [number, number] | null;
  selection: TurnSelection;
  /** Samples calibrate() would use here (0: the selected turn is not complete). */
  selectedSamples: number;
}

export interface SamplesBatch {
  x: ArrayLike<number>;
  y: ArrayLike<number>;
  /** Timestamps; absent or NaN = receive time in epoch seconds. */
  t?: ArrayLike<number>;
  /** Per-sample azimuth (a recording's column); NaN or absent = the current azimuth. */
  azimuthDeg?: ArrayLike<number>;
}

export interface SourceFormat {
  header: string[];
  delimiter: string;
}

export interface CaptureSessionEventMap {
  samples: CustomEvent<{ added: number; total: number; azimuthDeg: number }>;
  coverage: CustomEvent<AzimuthCoverage>;
  turn: CustomEvent<{ azimuthDeg: number; turns: number }>;
  azimuth: CustomEvent<{ azimuthDeg: number; index: number }>;
  change: CustomEvent<{ reason: string; revision: number }>;
  calibrated: CustomEvent<{ calibration: CalibrationResult }>;
}

/** The "magcal.session" version 1 document. */
export interface SessionDocument {
  schema: 'magcal.session';
  version: 1;
  createdAt: string;
  savedAt: string;
  options: CaptureSessionOptions;
  currentAzimuthDeg: number;
  sourceFormat: SourceFormat | null;
  totalSamples: number;
  /** x, y, t: base64 of little-endian float64. */
  azimuths: { azimuthDeg: number; count: number; selection: TurnSelection; x: string; y: string; t: string }[];
  /** A "magcal.calibration" document. */
  calibration: object | null;
  calibrationCurrent: boolean;
}

export declare const DEFAULT_AZIMUTHS: readonly number[];
export declare const SESSION_DEFAULTS: Readonly<CaptureSessionOptions>;
export declare const SESSION_SCHEMA: 'magcal.session';
export declare const SESSION_VERSION: 1;

export declare class CaptureSession extends EventTarget {
  constructor(magcal: Magcal, options?: Partial<CaptureSessionOptions>);
  static fromJSON(magcal: Magcal, json: string | object): CaptureSession;
  /** fromJSON in steps, awaiting `pause()` (default: a macrotask) after each azimuth; columns may be Float64Arrays (a binary store's form). */
  static fromJSONAsync(magcal: Magcal, json: string | object, pause?: () => Promise<unknown>): Promise<CaptureSession>;
  readonly magcal: Magcal;
  readonly options: CaptureSessionOptions;
  /** Azimuths in list order (appended ones last). */
  readonly azimuthsDeg: number[];
  readonly currentAzimuthDeg: number;
  readonly totalSamples: number;
  readonly calibration: CalibrationResult | Calibration | null;
  /** True when the calibration was computed from the samples as they are now. */
  readonly calibrationCurrent: boolean;
  readonly revision: number;
  readonly sourceFormat: SourceFormat | null;
  readonly createdAt: string;
  /** options.silent: no 'change' event (the constructor's own azimuths). */
  addAzimuth(azimuthDeg: number, options?: { silent?: boolean }): void;
  removeAzimuth(azimuthDeg: number): void;
  setAzimuth(azimuthDeg: number): number;
  nextAzimuth(): number;
  previousAzimuth(): number;
  discard(azimuthDeg: number): void;
  redo(azimuthDeg: number): number;
  append(azimuthDeg: number): number;
  selectTurns(azimuthDeg: number, selection: TurnSelection): void;
  addSample(x: number, y: number, t?: number): number;
  /** Adds up to the caps, then throws LIMIT_EXCEEDED (details {accepted, rejected}). */
  addSamples(batch: SamplesBatch): number;
  flushCoverage(): void;
  coverage(): AzimuthCoverage[];
  liveFit(azimuthDeg: number): EllipseFit | null;
  samples(azimuthDeg: number): { azimuthDeg: number; x: Float64Array; y: Float64Array; t: Float64Array };
  missingAzimuths(): number[];
  /** Throws INSUFFICIENT_COVERAGE naming the azimuths without a complete turn. */
  selectedSets(): { azimuthDeg: number; x: Float64Array; y: Float64Array }[];
  calibrate(options?: CalibrateOptions): CalibrationResult;
  setSourceFormat(format: SourceFormat | null): void;
  /** FNV-1a of every sample's bytes, 8 hex digits. */
  checksum(): string;
  toJSON(): SessionDocument;
  /** Frees the live fits' wasm memory (a forgotten session's are freed when collected). */
  close(): void;
  /** The same as close(), for `using`. */
  [Symbol.dispose](): void;
  /** Dispatches a CustomEvent of this type with this detail (the page's own events on the session). */
  emit(type: string, detail?: object): void;
  /** Bumps the revision and fires 'change' with this reason. */
  changed(reason: string): void;
  /** One azimuth's state (throws naming the azimuth when it is not in the list); its shape is internal, for updateCoverage(). */
  set(azimuthDeg: number): any;
  /** Fires 'coverage' (and 'turn' when a turn completed) for set(azimuthDeg) now when `force`, else once enough samples arrived. */
  updateCoverage(set: any, force: boolean): void;
  addEventListener<K extends keyof CaptureSessionEventMap>(type: K, listener: (ev: CaptureSessionEventMap[K]) => void, options?: boolean | AddEventListenerOptions): void;
  addEventListener(type: string, listener: EventListenerOrEventListenerObject | null, options?: boolean | AddEventListenerOptions): void;
  removeEventListener<K extends keyof CaptureSessionEventMap>(type: K, listener: (ev: CaptureSessionEventMap[K]) => void, options?: boolean | EventListenerOptions): void;
  removeEventListener(type: string, listener: EventListenerOrEventListenerObject | null, options?: boolean | EventListenerOptions): void;
}

export interface CaptureResult {
  reason: 'end' | 'closed' | 'error';
  error?: unknown;
  /** Samples this capture added. */
  samples: number;
  /** Lines the parser rejected. */
  rejected: number;
  /** Bytes still held, not recorded, when a header-less stream closed before useColumns() (confirmColumns); absent otherwise. */
  heldBytes?: number;
}

export interface StreamCaptureEventMap {
  data: CustomEvent<{ added: number; samples: number; rejected: number }>;
  rejected: CustomEvent<{ lines: RejectedLine[]; rejected: number }>;
  error: CustomEvent<{ error: unknown }>;
  close: CustomEvent<CaptureResult>;
  /** A header-less stream of 3 or more columns is held (confirmColumns): name its columns with useColumns(). */
  columns: CustomEvent<{ delimiter: string; fields: number; bytes: number }>;
  held: CustomEvent<{ bytes: number; dropped: number }>;
  /** Samples read while paused (not recorded). */
  paused: CustomEvent<{ samples: number }>;
}

export interface StreamCaptureOptions {
  parser?: StreamParserOptions;
  /** Drop bytes up to the first newline unless they are a header (a source opened mid-stream). */
  skipPartialFirstLine?: boolean;
  /** Hold a header-less stream of 3 or more columns (nothing recorded) until useColumns(). */
  confirmColumns?: boolean;
}

export declare class StreamCapture extends EventTarget {
  constructor(session: CaptureSession, options?: StreamCaptureOptions);
  readonly session: CaptureSession;
  readonly samples: number;
  readonly closed: boolean;
  /** Settles with the close detail when the capture ends. */
  done: Promise<CaptureResult>;
  push(chunk: Uint8Array | string): void;
  close(): Promise<CaptureResult>;
  /** True while a header-less stream waits for its columns (confirmColumns). */
  readonly holding: boolean;
  readonly heldBytes: number;
  /** Bytes dropped from the head of the held stream (held longer than 4 MiB). */
  readonly heldDropped: number;
  /** Parses the held bytes with these columns (0-based or names; -1 or absent = none) and goes on live; returns the samples added. */
  useColumns(columns: { x: number | string; y: number | string; azimuth?: number | string; time?: number | string }): number;
  /** While true, parsed samples are counted in pausedSamples and not added to the session. */
  paused: boolean;
  pausedSamples: number;
  /** close(), for `await using`. */
  [Symbol.asyncDispose](): Promise<void>;
  /** What the page shows while the columns wait: the delimiter, the fields, the bytes held. */
  columnsInfo(): { delimiter: string; fields: number; bytes: number };
  /** Dispatches a CustomEvent of this type with this detail. */
  emit(type: string, detail?: object): void;
  addEventListener<K extends keyof StreamCaptureEventMap>(type: K, listener: (ev: StreamCaptureEventMap[K]) => void, options?: boolean | AddEventListenerOptions): void;
  addEventListener(type: string, listener: EventListenerOrEventListenerObject | null, options?: boolean | AddEventListenerOptions): void;
  removeEventListener<K extends keyof StreamCaptureEventMap>(type: K, listener: (ev: StreamCaptureEventMap[K]) => void, options?: boolean | EventListenerOptions): void;
  removeEventListener(type: string, listener: EventListenerOrEventListenerObject | null, options?: boolean | EventListenerOptions): void;
}

/** The part of a Web Serial SerialPort the capture uses. */
export interface SerialPortLike {
  open(options: { baudRate: number } & Record<string, unknown>): Promise<void>;
  close(): Promise<void>;
  readonly readable: ReadableStream<Uint8Array> | null;
}

export declare class SerialCapture extends StreamCapture {
  /** Over a port already open; openSerialCapture() opens it and starts reading. */
  constructor(session: CaptureSession, port: SerialPortLike, options?: StreamCaptureOptions);
  readonly port: SerialPortLike;
}

export interface SerialCaptureOptions extends StreamCaptureOptions {
  session: CaptureSession;
  /** Default 115200. */
  baudRate?: number;
  /** More SerialOptions (dataBits, parity, ...). */
  serialOptions?: Record<string, unknown>;
}

export declare function openSerialCapture(port: SerialPortLike, options: SerialCaptureOptions): Promise<SerialCapture>;
export declare function captureFromChunks(
  source: ReadableStream<Uint8Array> | AsyncIterable<Uint8Array | string>, session: CaptureSession, options?: StreamCaptureOptions,
): StreamCapture;

export type SaveResult =
  | { ok: true; chars: number; samples: number; savedAt: string }
  | { ok: false; reason: 'too-large' | 'quota' | 'unavailable'; chars: number; samples: number; message: string };

export interface StorageLike {
  getItem(key: string): string | null;
  setItem(key: string, value: string): void;
  removeItem(key: string): void;
}

export interface SessionStore {
  readonly key: string;
  readonly maxChars: number;
  save(session: CaptureSession): SaveResult;
  /** A summary of the stored session without reading it: `azimuths` in its list, `withSamples` those that hold samples. */
  peek(): { savedAt: string; totalSamples: number; azimuths: number; withSamples: number[]; chars: number } | null;
  load(magcal: Magcal): CaptureSession | null;
  clear(): void;
}

export declare function createSessionStore(options?: { storage?: StorageLike | null; key?: string; maxChars?: number }): SessionStore;
export declare function autoSave(
  session: CaptureSession, store: SessionStore, options?: { delayMs?: number; onResult?: (r: SaveResult) => void },
): { flush(): SaveResult; readonly pending: boolean; stop(): void };

export interface Recording {
  x: Float64Array;
  y: Float64Array;
  t: Float64Array;
  azimuthDeg: Float64Array;
  hasTime: boolean;
  rejected: number;
}
export interface ReplayOptions {
  /** Samples per second; default: the recorded timestamps. */
  rateHz?: number;
  /** Multiplies the rate (default 1). */
  speed?: number;
  signal?: AbortSignal;
}
export interface ReplayResult {
  samples: number;
  batches: number;
  seconds: number;
  samplesPerSecond: number;
  maxLateMs: number;
}
export declare function parseRecording(magcal: Magcal, text: string | Uint8Array, parserOptions?: StreamParserOptions): Recording;
export declare function replaySamples(
  samples: { x: Float64Array; y: Float64Array; t?: Float64Array; azimuthDeg?: Float64Array }, session: CaptureSession, options?: ReplayOptions,
): Promise<ReplayResult>;
export declare function replayCsv(
  text: string | Uint8Array, session: CaptureSession, options?: ReplayOptions & { parser?: StreamParserOptions },
): Promise<ReplayResult & { rejected: number }>;

/** `static const double MAGCAL_K[2][2] = ...; static const double MAGCAL_B[2] = ...;` */
export declare function calibrationHeader(calibration: Calibration, options?: { prefix?: string }): string;

export type { MagcalError };

// Node only: exported by the `node` condition (src/capture/node.js).

/** Any Node Readable (file, TCP socket, serial device opened as a file) or async iterable of chunks. */
export type ReadableLike = AsyncIterable<Uint8Array | string> & { destroy?(error?: Error): unknown };
/** Node only. Reads until the stream ends (last line flushed) or fails (samples kept). */
export declare function captureFromStream(readable: ReadableLike, session: CaptureSession, options?: StreamCaptureOptions): StreamCapture;
/** Node only. Replays a recorded CSV file at its recorded rate or at options.rateHz. */
export declare function replayCsvFile(
  path: string | URL, session: CaptureSession, options?: ReplayOptions & { parser?: StreamParserOptions },
): Promise<ReplayResult & { rejected: number }>;

/**
 * Node only: serial port settings, Web Serial's names (as openSerialCapture)
 * or the `serialport` package's own (rtscts, xon, xoff, hupcl, lock, ...).
 */
export interface SerialPortSettings {
  dataBits?: 5 | 6 | 7 | 8;
  stopBits?: 1 | 1.5 | 2;
  parity?: 'none' | 'even' | 'odd' | 'mark' | 'space';
  flowControl?: 'none' | 'hardware';
  bufferSize?: number;
  [serialportOption: string]: unknown;
}
export interface SerialPortCaptureOptions extends StreamCaptureOptions {
  session: CaptureSession;
  /** Default 115200. */
  baudRate?: number;
  serialOptions?: SerialPortSettings;
  /** A SerialPort class to use instead of the `serialport` package's (e.g. its SerialPortMock). */
  SerialPort?: new (options: Record<string, unknown>) => unknown;
}
/** Node only. A capture from one port opened with the `serialport` package. */
export declare class SerialPortCapture extends StreamCapture {
  /** Over a serialport SerialPort not open yet; openSerialPortCapture() opens it and starts reading. */
  constructor(session: CaptureSession, port: unknown, options?: StreamCaptureOptions);
  /** The serialport SerialPort. */
  readonly port: unknown;
  readonly path: string;
}
/**
 * Node only. Opens a serial port through the optional `serialport` package
 * (imported on first use; INVALID_ARGUMENT saying how to install it when it
 * is missing) and streams its lines into the session as openSerialCapture()
 * does: a disconnect ends the capture with reason 'error' keeping every
 * complete line; a new capture on the session drops the partial first line.
 */
export declare function openSerialPortCapture(path: string, options: SerialPortCaptureOptions): Promise<SerialPortCapture>;

export interface SerialPortLinkOptions extends SerialPortCaptureOptions {
  /** Reopen the port when it comes back after a disconnect (default true). */
  reconnect?: boolean;
  /** Retry interval while the port is gone, ms (default 250). */
  retryMs?: number;
}
export interface SerialPortLinkResult {
  reason: 'closed' | 'error';
  connections: number;
  /** Samples added over all connections. */
  samples: number;
  last: CaptureResult | null;
}
export interface SerialPortLinkEventMap extends StreamCaptureEventMap {
  open: CustomEvent<{ capture: SerialPortCapture; connection: number }>;
  disconnect: CustomEvent<{ result: CaptureResult; connection: number }>;
  retry: CustomEvent<{ error: unknown; attempts: number }>;
}
/** Node only. A port reopened after every disconnect, feeding one session. */
export declare class SerialPortLink extends EventTarget {
  /** Not connected yet; captureSerialPort() connects it. */
  constructor(path: string, options: SerialPortLinkOptions);
  readonly path: string;
  /** The open connection's capture, or null while the port is gone. */
  readonly capture: SerialPortCapture | null;
  readonly connections: number;
  readonly done: Promise<SerialPortLinkResult>;
  stop(): Promise<SerialPortLinkResult>;
  /** Dispatches a CustomEvent of this type with this detail. */
  emit(type: string, detail?: object): void;
  addEventListener<K extends keyof SerialPortLinkEventMap>(type: K, listener: (ev: SerialPortLinkEventMap[K]) => void, options?: boolean | AddEventListenerOptions): void;
  addEventListener(type: string, listener: EventListenerOrEventListenerObject | null, options?: boolean | AddEventListenerOptions): void;
  removeEventListener<K extends keyof SerialPortLinkEventMap>(type: K, listener: (ev: SerialPortLinkEventMap[K]) => void, options?: boolean | EventListenerOptions): void;
  removeEventListener(type: string, listener: EventListenerOrEventListenerObject | null, options?: boolean | EventListenerOptions): void;
}
/** Node only. Opens `path` (rejects if that fails) and keeps capturing across disconnects. */
export declare function captureSerialPort(path: string, options: SerialPortLinkOptions): Promise<SerialPortLink>;
