"""magcal: dual-axis magnetometer calibration over libmagcal's C ABI.

    import magcal, numpy as np
    cal = magcal.calibrate([(0.0, x0, y0), (90.0, x1, y1), ...])   # or {az: (x, y)}
    xy, roll = cal.apply(x, y)
    with cal.tracker() as t: roll = t.push(x, y)
    parsed = magcal.read("capture.csv", x="mag_x", y="mag_y")      # columns as arrays; parser options
    sim = magcal.simulate(seed=3, noise=2)                         # data with ground truth
    res = magcal.capture("/dev/ttyUSB0", "session.json", idle_s=2)  # pyserial: a rig's port
    magcal.send("/dev/ttyUSB0", cal)                               # store it on the device, read back
    cal = magcal.calibrate(magcal.group_by_azimuth(parsed))
    cal = magcal.calibrate(sets, method="mse", min_coverage_deg=180)  # options by name
    magcal.options("tracker")                                      # names, defaults, ranges

Arrays go to the library as one contiguous float64 buffer each (no Python
loop per sample). Failures raise MagcalError subclasses named after the C
API's status (magcal.TooFewSamples, code 'TOO_FEW_SAMPLES', ...).
Options are set by name on the library's magcal_options handles and report
values read by their JSON names: no C struct is mirrored (see _abi.py).

Units: samples in the sensor's input units (ADC counts), angles in degrees,
times in the time column's unit (seconds for simulate() and capture()).
Ownership: every array returned is the caller's (a copy or a fresh array);
handles (Calibration, Tracker, Verification) free their library object on
close(), `with` or garbage collection. Thread safety: the functions share no
state and may run on several threads (ctypes releases the GIL during a
call); a Calibration or Verification may be read from several threads, a
Tracker or a port is one thread's at a time. Untrusted input: parse(),
read(), capture() and magcal.device.parse_line() take any bytes; bad lines
are counted and reported, never raised.
"""
from __future__ import annotations

import ctypes as C
import json as _json
import os as _os
from collections.abc import Mapping
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np

from . import _abi, _parse, device
from ._parse import SampleSets
from ._handle import _Handle

__all__ = ["device", "split_turns", "simulate", "Simulation", "capture", "CaptureResult", "send", "SendResult", "read_session",
           "verify", "Verification", "calibrate", "calibrate_many", "options", "parse", "read", "group_by_azimuth", "SampleSets", "Calibration", "Tracker",
           "MagcalError", "STATUS_NAMES", "version", "set_worker_threads"]

_lib = _abi.load()
_Handle._lib = _lib
STATUS_NAMES = _abi.status_names(_lib)


class MagcalError(Exception):
    """Any non-OK status; `code` is the status name, e.g. 'TOO_FEW_SAMPLES'."""

    code = "INTERNAL"

    def __init__(self, message: str) -> None:
        super().__init__(f"{self.code}: {message}")
        self.message = message


def _camel(name):
    return "".join(p.capitalize() for p in name.lower().split("_"))


# One exception class per status: magcal.TooFewSamples, magcal.NonFinite, ...
_ERRORS = {}
_BY_NAME = {}
for _i, _name in enumerate(STATUS_NAMES[1:], start=1):
    _cls = type(_camel(_name), (MagcalError,), {"code": _name})
    _ERRORS[_i] = _BY_NAME[_name] = _cls
    globals()[_cls.__name__] = _cls
    __all__.append(_cls.__name__)


def _check(status: int) -> None:
    if status != 0:
        raise _ERRORS.get(status, _BY_NAME["INTERNAL"])(_lib.magcal_last_error().decode("utf-8", "replace"))


device._lib, device._check = _lib, _check
_parse.invalid = lambda message: _ERRORS[1](message)  # type: ignore[assignment]
InvalidArgument = _ERRORS[1]


def version() -> str:
    """The library's version (magcal_version), which is the package's."""
    return str(_lib.magcal_version().decode())


__version__ = version()


def set_worker_threads(n: int) -> int:
    """Caps the threads calibrate() starts for large inputs (process-wide):
    0 = the machine's cores (the default), 1 = the calling thread only. The
    result never depends on it. Returns the threads a large calibration would
    now use."""
    if not isinstance(n, int) or n < 0 or n > 1 << 16:
        raise _BY_NAME["INVALID_ARGUMENT"](f"set_worker_threads takes an integer in [0, 65536], got {n!r}")
    return int(_lib.magcal_set_worker_threads(n))


def _f64(a, name):
    a = np.ascontiguousarray(a, dtype=np.float64)
    if a.ndim != 1:
        raise _BY_NAME["INVALID_ARGUMENT"](f"{name} must be one-dimensional, got shape {a.shape}")
    return a


def _dptr(a):
    return a.ctypes.data_as(_abi.c_double_p)


def _interleave(x, y):
    x, y = _f64(x, "x"), _f64(y, "y")
    if x.shape != y.shape:
        raise _BY_NAME["SIZE_MISMATCH"](f"x has {x.size} samples, y {y.size}")
    xy = np.empty(2 * x.size)
    xy[0::2], xy[1::2] = x, y
    return xy


# What the messages call each preset's family of options.
_FAMILIES = {_abi.OPTIONS_DEFAULT: "calibration", _abi.OPTIONS_DOCUMENT: "calibration",
             _abi.OPTIONS_TRACKER: "tracker"}


def _choices(param):
    """{name: number} of a choice parameter ({} for a number or a flag):
    the library names its values 0, 1, ... until the first without a name."""
    out, v = {}, 0
    while True:
        name = _lib.magcal_param_value_name(param, v)
        if name is None:
            return out
        out[name.decode()] = v
        v += 1


def _option_names(preset):
    """The option names of a preset's family, as the library lists them
    (parameter numbers are blocks of 100 per family: calibration 100.., tracker 200..)."""
    base = 200 if preset == _abi.OPTIONS_TRACKER else 100
    names = (_lib.magcal_param_name(i) for i in range(base, base + 100))
    return [n.decode() for n in names if n is not None]


def _param_value(param, name, value):
    """A Python value as the double magcal_options_set takes: a choice's name
    as its number, a bool as 0/1, a number as it is (the library checks it)."""
    if isinstance(value, str):
        v = C.c_int()  # the core's check and message (choice_from_name)
        _check(_lib.magcal_param_choice(param, value.encode(), C.byref(v)))
        return float(v.value)
    if isinstance(value, (bool, np.bool_)):
        return 1.0 if value else 0.0
    try:
        return float(value)
    except (TypeError, ValueError):
        raise _BY_NAME["INVALID_ARGUMENT"](f"{name} takes a number, got {value!r}") from None


class _Options:
    """A magcal_options handle holding a preset's values and the keyword
    arguments set on it by name; None leaves the preset's value."""

    def __init__(self, preset, options):
        self._h = C.c_void_p()
        _check(_lib.magcal_options_create(preset, C.byref(self._h)))
        try:
            for name, value in options.items():
                if value is None:
                    continue
                param = _lib.magcal_param_id(preset, name.encode())
                if param < 0:
                    raise _BY_NAME["INVALID_ARGUMENT"](f"unknown {_FAMILIES[preset]} option {name!r} "
                                     f"(the options: {', '.join(_option_names(preset))})")
                # Out of range: the library's message names the option and its range.
                _check(_lib.magcal_options_set(self._h, param, _param_value(param, name, value)))
        except BaseException:
            self.close()
            raise

    def close(self):
        if self._h:
            _lib.magcal_options_free(self._h)
            self._h = C.c_void_p()

    def __enter__(self):
        return self._h

    def __exit__(self, *exc):
        self.close()


def options(kind="calibration"):
    """The options calibrate() ("calibration" or "document", the presets) or
    a tracker ("tracker") takes by keyword: {name: (default, lowest, highest,
    choices)}, as the library reports them (choices {name: number}, empty
    for a number or a flag). A newer library's new options appear here
    without a change to the package."""
    presets = {"calibration": _abi.OPTIONS_DEFAULT, "document": _abi.OPTIONS_DOCUMENT,
               "tracker": _abi.OPTIONS_TRACKER}
    if kind not in presets:
        raise _BY_NAME["INVALID_ARGUMENT"](f"kind must be one of {', '.join(presets)}, got {kind!r}")
    preset, out = presets[kind], {}
    with _Options(preset, {}) as h:
        for name in _option_names(preset):
            param = _lib.magcal_param_id(preset, name.encode())
            v, lo, hi = C.c_double(), C.c_double(), C.c_double()
            _check(_lib.magcal_options_get(h, param, C.byref(v)))
            _check(_lib.magcal_param_bounds(param, C.byref(lo), C.byref(hi)))
            choices = _choices(param)
            names = {n: c for c, n in choices.items()}
            default = names.get(int(v.value), v.value) if choices else v.value
            out[name] = (default, lo.value, hi.value, choices)
    return out


def _report_number(report, name):
    """A one-number report field by its JSON name; None when it is null."""
    v, n = C.c_double(), C.c_size_t()
    _check(_lib.magcal_report_field(report, name.encode(), _abi.WHOLE, C.byref(v), 1, C.byref(n)))
    return v.value if n.value else None


def _report_text(report, name):
    need = C.c_size_t()
    _check(_lib.magcal_report_field_text(report, name.encode(), _abi.WHOLE, 0, None, 0, C.byref(need)))
    buf = C.create_string_buffer(need.value)
    _check(_lib.magcal_report_field_text(report, name.encode(), _abi.WHOLE, 0, buf, need.value, C.byref(need)))
    return buf.value.decode()


class Calibration(_Handle):
    """K (2x2) and b (2,), with the report when it came from calibrate()."""

    _free = "magcal_calibration_free"

    K: np.ndarray
    b: np.ndarray
    grade: Optional[str]
    predicted_roll_rms_deg: Optional[float]
    output_radius: Optional[float]
    report_json: Optional[str]

    def __init__(self, handle: Any, report: Any = None) -> None:
        self._h = C.c_void_p(handle)
        K, b = (C.c_double * 4)(), (C.c_double * 2)()
        _check(_lib.magcal_calibration_get(self._h, K, b, None))
        self.K = np.array(K[:]).reshape(2, 2)
        self.b = np.array(b[:])
        self.grade = None
        self.predicted_roll_rms_deg = None
        self.output_radius = None
        self.report_json = None
        self.report_text = None
        if report is not None:
            # By the report's JSON names (docs/calibration-json.md), as any later field would be read.
            self.grade = _report_text(report, "quality.grade")
            self.predicted_roll_rms_deg = _report_number(report, "predicted_roll_rms_deg")
            self.output_radius = _report_number(report, "output_radius")
            self.report_json = _json_of(_lib.magcal_report_json, report)
            # The CLI's text report without its title line (magcal_report_text).
            self.report_text = _json_of(lambda h, buf, cap, need: _lib.magcal_report_text(h, None, buf, cap, need),
                                        report)

    @property
    def azimuth_offset(self) -> Optional[Tuple[np.ndarray, np.ndarray]]:
        """(m, n) of the azimuth offset model b(psi) = b + m cos psi + n sin
        psi, input units; None without one (from the calibration document)."""
        off = _json.loads(self.to_json()).get("azimuth_offset")
        if not off:
            return None
        return np.array(off["m"], dtype=np.float64), np.array(off["n"], dtype=np.float64)

    @classmethod
    def create(cls, K: Any, b: Any) -> "Calibration":
        K = np.ascontiguousarray(K, dtype=np.float64).reshape(4)
        b = np.ascontiguousarray(b, dtype=np.float64).reshape(2)
        h = C.c_void_p()
        _check(_lib.magcal_calibration_create(_dptr(K), _dptr(b), C.byref(h)))
        return cls(h.value)

    @classmethod
    def from_json(cls, text: Union[str, bytes]) -> "Calibration":
        data = text.encode() if isinstance(text, str) else bytes(text)
        h = C.c_void_p()
        _check(_lib.magcal_calibration_from_json(data, len(data), C.byref(h)))
        return cls(h.value)

    def to_json(self) -> str:
        return _json_of(_lib.magcal_calibration_json, self._h)

    def apply(self, x: Any, y: Any = None, heading_deg: float = float("nan")) -> Tuple[np.ndarray, np.ndarray]:
        """(xy calibrated, shape (n, 2); roll in degrees, shape (n,)). x and
        y: arrays of raw samples (input units); or x a pandas DataFrame with
        columns x and y and y None."""
        if y is None:
            x, y = _frame_columns(x, ("x", "y"), "apply")
        xy = _interleave(x, y)
        n = xy.size // 2
        out, roll = np.empty(2 * n), np.empty(n)
        _check(_lib.magcal_apply(self._h, _dptr(xy), n, _dptr(out), _dptr(roll), float(heading_deg)))
        return out.reshape(n, 2), roll

    def tracker(self, **options: Any) -> "Tracker":
        return Tracker(self, **options)

    def corrected(self, verification: Any) -> "Calibration":
        """A new calibration: this one with the roll correction that
        `verification` fitted (verify(..., fit_correction=True)), applied by
        apply(), the tracker and to_json() (schema version 2). InvalidArgument
        naming why when none was fitted or this one has a correction already."""
        h = C.c_void_p()
        _check(_lib.magcal_calibration_corrected(self._h, verification._h, C.byref(h)))
        return Calibration(h.value)

    @property
    def correction(self) -> Optional[Dict[str, Any]]:
        """The roll correction (corrected roll = roll - (constant_deg + sum_k
        sin_deg[k-1] sin(k roll) + cos_deg[k-1] cos(k roll))), or None."""
        order, c0 = C.c_int(), C.c_double()
        sn, cs = (C.c_double * 8)(), (C.c_double * 8)()
        _check(_lib.magcal_calibration_correction(self._h, C.byref(order), C.byref(c0), sn, cs))
        if order.value == 0:
            return None
        k = order.value
        return {"order": k, "constant_deg": c0.value, "sin_deg": np.array(sn[:k]), "cos_deg": np.array(cs[:k])}

    def __repr__(self):
        return f"Calibration(K={self.K.tolist()}, b={self.b.tolist()}, grade={self.grade!r})"


def _json_of(fn, handle):
    need = C.c_size_t()
    fn(handle, None, 0, C.byref(need))
    buf = C.create_string_buffer(need.value + 1)
    _check(fn(handle, buf, need.value + 1, C.byref(need)))
    return buf.value.decode()


def _is_frame(a: Any) -> bool:
    return hasattr(a, "columns") and hasattr(a, "to_numpy") and hasattr(a, "__getitem__")


def _frame_columns(frame: Any, names: Sequence[str], where: str) -> List[np.ndarray]:
    """Columns of a pandas DataFrame (or anything with .columns and
    column access) as float64 arrays; a missing one is named."""
    if not _is_frame(frame):
        raise _ERRORS[1](f"{where}: give x and y arrays, or a DataFrame with columns {', '.join(names)}")
    missing = [n for n in names if n not in frame.columns]
    if missing:
        raise _ERRORS[1](f"{where}: the DataFrame has no column {', '.join(map(repr, missing))} "
                         f"(it has {', '.join(map(str, frame.columns))})")
    return [np.ascontiguousarray(frame[n].to_numpy(dtype=np.float64)) for n in names]


def _sets(sets: Any) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
    """[(azimuth, x, y)], {azimuth: (x, y)}, [{'azimuth_deg', 'x', 'y'}],
    a DataFrame with columns azimuth_deg, x, y, or SampleSets -> xy (n, 2),
    counts, azimuths."""
    if _is_frame(sets):
        az, x, y = _frame_columns(sets, ("azimuth_deg", "x", "y"), "calibrate")
        sets = _parse.group_sets(_lib, _check, {"x": x, "y": y, "azimuth_deg": az})
    if isinstance(sets, SampleSets):
        return np.ascontiguousarray(sets.xy, dtype=np.float64), sets.counts, sets.azimuth_deg
    if isinstance(sets, Mapping):
        sets = [(az, xy[0], xy[1]) for az, xy in sets.items()]
    az, xs, ys = [], [], []
    for s in sets:
        if isinstance(s, dict):
            s = (s["azimuth_deg"], s["x"], s["y"])
        a, x, y = s
        x, y = _f64(x, "x"), _f64(y, "y")
        if x.shape != y.shape:
            raise _BY_NAME["SIZE_MISMATCH"](f"azimuth {a}: x has {x.size} samples, y {y.size}")
        az.append(np.nan if isinstance(a, str) else float(a))  # a label: its angle is unknown
        xs.append(x), ys.append(y)
    counts = np.array([x.size for x in xs], dtype=np.uintp)
    xy, at = np.empty((int(counts.sum()), 2)), 0
    for x, y in zip(xs, ys):
        xy[at:at + x.size, 0], xy[at:at + x.size, 1] = x, y
        at += x.size
    return xy, counts, np.array(az, dtype=np.float64)


def calibrate(sets: Any, method: Optional[str] = None, fit: Optional[str] = None, document: bool = False,
              **options: Any) -> Calibration:
    """Multi-azimuth calibration; `sets` is [(azimuth_deg, x, y), ...],
    {azimuth_deg: (x, y)} with NumPy arrays (or anything np.asarray takes),
    or the SampleSets of group_by_azimuth (passed to the library as they are), or a
    pandas DataFrame with columns azimuth_deg, x and y (grouped by azimuth).
    A str key is a label: a set whose azimuth is unknown (NaN).

    Options by the library's names (magcal.options() lists them): choices by
    name (method="mse", fit="taubin", bias="harmonic"), flags as bools
    (reject_outliers=False), numbers (min_coverage_deg=180), on the library's
    defaults or, with document=True, the source document's configuration.
    An unknown name or a value out of range raises InvalidArgument."""
    xy, counts, az = _sets(sets)
    preset = _abi.OPTIONS_DOCUMENT if document else _abi.OPTIONS_DEFAULT
    rep = C.c_void_p()
    with _Options(preset, dict(options, method=method, fit=fit)) as o:
        _check(_lib.magcal_calibrate_with(_dptr(xy), xy.shape[0], counts.ctypes.data_as(_abi.c_size_p),
                                          _dptr(az), counts.size, o, C.byref(rep)))
    try:
        h = C.c_void_p()
        _check(_lib.magcal_calibration_from_report(rep, C.byref(h)))
        return Calibration(h.value, rep)
    finally:
        _lib.magcal_report_free(rep)


def calibrate_many(captures: Sequence[Any], jobs: Optional[int] = None, method: Optional[str] = None,
                   fit: Optional[str] = None, document: bool = False, **options: Any) -> List[Any]:
    """Calibrates many captures, one unit each, in one library call
    (magcal_calibrate_many) on `jobs` threads (default: the machine's
    cores): each capture as calibrate() takes it, the same options for all.
    Returns a list in the order of `captures` holding, per unit, its
    Calibration or the MagcalError it failed with, so one bad capture does
    not stop the others; each result is the one calibrate() gives for that
    capture alone, whatever `jobs`. The GIL is released during the call
    (ctypes). A capture that cannot be converted (a ragged array, x and y of
    different lengths) is that unit's error too; an option that is unknown or
    out of range raises InvalidArgument before any unit is calibrated."""
    if jobs is None:
        jobs = 0  # the library's: the machine's cores
    elif isinstance(jobs, bool) or not isinstance(jobs, int) or not 1 <= jobs <= 1024:
        raise _BY_NAME["INVALID_ARGUMENT"](f"calibrate_many: jobs takes an integer in [1, 1024], got {jobs!r}")
    preset = _abi.OPTIONS_DOCUMENT if document else _abi.OPTIONS_DEFAULT
    results, arrays, index = [], [], []
    for c in captures:
        try:
            arrays.append(_sets(c))
            index.append(len(results))
            results.append(None)
        except MagcalError as e:
            results.append(e)
    n = len(arrays)
    xy_p, az_p = (_abi.c_double_p * n)(), (_abi.c_double_p * n)()
    counts_p = (_abi.c_size_p * n)()
    n_points, n_sets = (C.c_size_t * n)(), (C.c_size_t * n)()
    for k, (xy, counts, az) in enumerate(arrays):
        xy_p[k], az_p[k] = _dptr(xy), _dptr(az)
        counts_p[k] = counts.ctypes.data_as(_abi.c_size_p)
        n_points[k], n_sets[k] = xy.shape[0], counts.size
    batch = C.c_void_p()
    with _Options(preset, dict(options, method=method, fit=fit)) as o:
        _check(_lib.magcal_calibrate_many(n, xy_p, n_points, counts_p, az_p, n_sets, o, jobs, C.byref(batch)))
    try:
        status, message = C.c_int(), C.c_char_p()
        for k in range(n):
            _check(_lib.magcal_batch_result(batch, k, C.byref(status), C.byref(message)))
            if status.value != 0:
                results[index[k]] = _ERRORS.get(status.value, _BY_NAME["INTERNAL"])(message.value.decode("utf-8", "replace"))
                continue
            rep = C.c_void_p()
            _check(_lib.magcal_batch_take_report(batch, k, C.byref(rep)))
            try:
                h = C.c_void_p()
                _check(_lib.magcal_calibration_from_report(rep, C.byref(h)))
                results[index[k]] = Calibration(h.value, rep)
            finally:
                _lib.magcal_report_free(rep)
    finally:
        _lib.magcal_batch_free(batch)
    return results


class Tracker(_Handle):
    """Run-time re-centring tracker (C API magcal_tracker_*); close() or `with`.

    Options by the library's names (magcal.options("tracker")), e.g.
    method="window", window_deg=360, predict_drift=False, smooth_lag_deg=180
    (then smoothed() gives the refined rolls)."""

    _free = "magcal_tracker_free"

    def __init__(self, calibration: Calibration, **options: Any) -> None:
        h = C.c_void_p()
        with _Options(_abi.OPTIONS_TRACKER, options) as o:
            _check(_lib.magcal_tracker_create_with(calibration._h, o, C.byref(h)))
        self._h = h

    def push(self, x: Any, y: Any) -> np.ndarray:
        xy = _interleave(x, y)
        n = xy.size // 2
        roll = np.empty(n)
        _check(_lib.magcal_tracker_push(self._h, _dptr(xy), n, _dptr(roll)))
        return roll

    @property
    def offset(self) -> np.ndarray:
        o = (C.c_double * 2)()
        _check(_lib.magcal_tracker_offset(self._h, o))
        return np.array(o[:])

    def smoothed(self) -> np.ndarray:
        """The refined rolls ready so far (smooth_lag_deg > 0), oldest first,
        one per pushed sample over the calls; empty with smoothing off."""
        out, got = np.empty(_lib.magcal_tracker_smoothed_available(self._h)), C.c_size_t()
        _check(_lib.magcal_tracker_smoothed(self._h, _dptr(out), out.size, C.byref(got)))
        return out[:got.value]

    def finish(self) -> None:
        """End of a log: every pushed sample's refined roll becomes available."""
        _check(_lib.magcal_tracker_finish(self._h))


def parse(data: Any, time: bool = True, line: bool = True, **parser_options: Any) -> Dict[str, Any]:
    """Parses capture text (bytes or any contiguous buffer, or str; columns
    detected as the CLI does) with the library's stream parser, in place.
    Returns a dict of NumPy arrays: xy (n, 2) and its column views x and y,
    azimuth_deg (NaN without an azimuth column or for a text label), label
    (index into labels, -1 for a numeric azimuth), t and line (unless
    time=False / line=False); labels (the text azimuths), lines, rejected
    (the counts) and errors [(line, status name, message)] of the rejected
    lines the parser kept.

    Parser options (each checked by the library): x, y, azimuth, time (a
    header name or a 0-based column index), delimiter (one character),
    format ('auto', 'csv', 'raw', 'keyvalue'), checksum ('auto',
    'required', 'ignored'), rows ((first, last) 1-based input lines,
    inclusive, None for an open end), time_range ((t_min, t_max) in the
    time column's unit). Untrusted input: any bytes; bad lines are counted
    and kept in errors, never raised."""
    return _parse.parse(_lib, _check, data, time, line, parser_options)


def read(source: Any, time: bool = True, line: bool = True, **parser_options: Any) -> Dict[str, Any]:
    """parse() for a file name or a binary file object, read in 64 KiB blocks
    (the file is never in memory as a whole); the same parser options."""
    if hasattr(source, "read") and not hasattr(source, "readinto"):
        raise _BY_NAME["INVALID_ARGUMENT"]("read() takes a file name or a binary file (open(path, 'rb')), not a text file")
    return _parse.read(_lib, _check, source, time, line, parser_options)


def group_by_azimuth(parsed: Dict[str, Any]) -> SampleSets:
    """Parsed samples -> SampleSets: one set per azimuth (NaN counts as 0) or
    label, in order of first appearance, without a Python loop per sample."""
    return _parse.group_sets(_lib, _check, parsed)


def split_turns(parsed: Any, y: Any = None, line: Any = None) -> SampleSets:
    """Sets by turns (the CLI's --sets turns): samples of a log without
    azimuths, in input order, split into complete roll turns where the
    turn's centre moves (magcal_sets, MAGCAL_SETS_BY_TURNS). `parsed` is parse()'s or
    read()'s dict (its x, y and line), or x with y (and optionally the
    source lines the error messages name). Returns SampleSets keyed
    "turn 1", "turn 2", ... (azimuth unknown: NaN); samples in no complete
    turn are left out. A log of several rotation planes raises NotEllipse
    naming the rows to select."""
    if y is None:
        if _is_frame(parsed):
            x, y = _frame_columns(parsed, ("x", "y"), "split_turns")
        else:
            x, y, line = parsed["x"], parsed["y"], parsed.get("line") if line is None else line
    else:
        x = parsed
    xy = _interleave(x, y)
    n = xy.size // 2
    # Lines 1 .. n unless given: the rows the error messages name.
    lines = np.arange(1, n + 1, dtype=np.uint64) if line is None else np.ascontiguousarray(line, dtype=np.uint64)
    if lines.size != n:
        raise _ERRORS[8](f"split_turns: {lines.size} lines for {n} samples")
    return _parse.group_sets(_lib, _check, {"xy": xy.reshape(n, 2), "azimuth_deg": np.full(n, np.nan), "line": lines},
                             by_turns=True)


from ._verify import Verification  # noqa: E402


def verify(calibration: Calibration, x: Any, y: Any, reference: Any, azimuth_deg: Any = None, t: Any = None,
           **options: Any) -> Any:
    """Compares the calibrated roll with a reference angle per sample (an
    encoder, a turntable, a gyro integral): error = roll - reference in
    (-180, 180] degrees, per azimuth and overall, a deviation card, the
    deviation coefficients and, with time stamps t (any unit) whose roll rate
    varies, the reference's lag behind the magnetometer. NumPy arrays (or
    sequences) in, one value per sample. Options: reference_scale (reference
    deg = scale * value + offset), reference_offset_deg, zero ('overall',
    'azimuth', 'none'), bins, heading_deg, fit_correction (a deviation correction:
    fields 'correction.*'). Returns a Verification (fields
    by name, to_dict(), report())."""
    from . import _verify
    return _verify.verify(_lib, _check, lambda code, msg: _ERRORS[code](msg), calibration, x, y, reference,
                          azimuth_deg, t, **options)


class Simulation(_Handle):
    """A simulated capture with its ground truth (magcal_simulate_with):
    `sets` (SampleSets: what calibrate() takes), `t_s` and `true_roll_deg`
    per sample in the order of sets.xy, `truth` {'S', 'K' (2x2), 'b', 'm',
    'n' (2,)}, `true_radius` per set. The arrays are copies: they outlive
    the handle, which is freed at once."""

    _free = "magcal_simulation_free"

    def __init__(self, handle: Any) -> None:
        self._h = C.c_void_p(handle)
        xy, counts, az, n = _abi.c_double_p(), _abi.c_size_p(), _abi.c_double_p(), C.c_size_t()
        _check(_lib.magcal_simulation_data(self._h, C.byref(xy), C.byref(counts), C.byref(az), C.byref(n)))
        c = np.ctypeslib.as_array(counts, shape=(n.value,)).astype(np.uintp) if n.value else np.empty(0, np.uintp)
        total = int(c.sum())
        xy_a = np.ctypeslib.as_array(xy, shape=(total, 2)).copy() if total else np.empty((0, 2))
        az_a = np.ctypeslib.as_array(az, shape=(n.value,)).copy() if n.value else np.empty(0)
        self.sets = SampleSets(xy_a, c, az_a, az_a.tolist())
        self.t_s = self.field("t_s")
        self.true_roll_deg = self.field("true_roll_deg")
        self.true_radius = self.field("true_radius")
        self.truth = {k: self.field("truth." + k) for k in ("S", "K", "b", "m", "n")}
        self.truth["S"], self.truth["K"] = self.truth["S"].reshape(2, 2), self.truth["K"].reshape(2, 2)
        self.close()

    def field(self, name: str) -> np.ndarray:
        n = C.c_size_t()
        _check(_lib.magcal_simulation_field(self._h, name.encode(), None, 0, C.byref(n)))
        out = np.empty(n.value)
        _check(_lib.magcal_simulation_field(self._h, name.encode(), _dptr(out), out.size, C.byref(n)))
        return out

    def __repr__(self) -> str:
        return f"Simulation({self.sets!r})"


def simulate(azimuths_deg: Optional[Sequence[float]] = None, **options: float) -> Simulation:
    """Simulated multi-azimuth capture with ground truth (the core's
    simulator, deterministic for given options on every platform). Options
    by the library's names: seed, turns_per_azimuth, samples_per_turn,
    sample_rate_hz, noise, hard_iron_x, ... (magcal.h: magcal_simulate_with);
    azimuths_deg default 0, 45, ..., 315. An unknown name or a value out of
    range raises InvalidArgument naming it."""
    names = (C.c_char_p * max(1, len(options)))(*[k.encode() for k in options])
    try:
        values = np.array([float(v) for v in options.values()], dtype=np.float64)
    except (TypeError, ValueError):
        raise _ERRORS[1](f"simulate: every option takes a number, got {options!r}") from None
    az = None if azimuths_deg is None else _f64(azimuths_deg, "azimuths_deg")
    h = C.c_void_p()
    _check(_lib.magcal_simulate_with(names, _dptr(values) if values.size else None, values.size,
                                     None if az is None else _dptr(az), 0 if az is None else az.size, C.byref(h)))
    return Simulation(h.value)


from . import _serial  # noqa: E402
from ._serial import CaptureResult, SendResult, read_session  # noqa: E402


def capture(port: Any, out: Union[str, "_os.PathLike[str]", None] = None, *,
            azimuths: Optional[Sequence[float]] = None, samples_per_azimuth: Optional[int] = None,
            ready: Optional[Callable[[float, int], bool]] = None, baudrate: int = 115200,
            idle_s: Optional[float] = None, duration_s: Optional[float] = None, max_samples: int = 1_000_000,
            calibrate: bool = False, calibrate_options: Optional[Dict[str, Any]] = None,
            **parser_options: Any) -> CaptureResult:
    """Records a capture from a serial port (a device path, opened with
    pyserial at `baudrate`, or an open port object with read() and write())
    into per-azimuth sample sets, and writes them to `out` as the Node CLI's
    `magcal capture --out` does (a "magcal.session" document, version 1,
    written atomically). The device's lines go through the library's stream
    parser with `parser_options` (as parse() takes them: x, y, azimuth,
    time, delimiter, format, checksum).

    Azimuths: from the data when the rig prints them (an azimuth column, by
    default or chosen with azimuth=...), else the list `azimuths`, one after
    another: the next one when `samples_per_azimuth` samples are in, or when
    ready(azimuth_deg, samples) returns True. It ends when the list is done,
    after idle_s seconds without data, after duration_s, at max_samples or
    when the port closes (CaptureResult.reason says which). A sample's t is
    its time column, else the receive time (seconds since the epoch).
    calibrate=True calibrates the capture (calibrate_options as calibrate()
    takes them) and stores the calibration in the session. Untrusted input:
    the device's bytes; lines the parser refuses are counted in
    CaptureResult.rejected. Not thread safe for one port."""
    def stream(**opts: Any) -> Any:
        return _parse.Stream(_lib, _check, opts)
    return _serial.capture(stream, _calibrate, port, out, azimuths=azimuths,
                           samples_per_azimuth=samples_per_azimuth, ready=ready, baudrate=baudrate, idle_s=idle_s,
                           duration_s=duration_s, max_samples=max_samples, calibrate=calibrate,
                           calibrate_options=calibrate_options, **parser_options)


def send(port: Any, calibration: Calibration, *, id: Optional[str] = None, encoding: str = "magcal",
         baudrate: int = 115200, timeout_s: float = 2.0, read_back: bool = True) -> SendResult:
    """Stores a calibration on a device over a serial port (a path, opened
    with pyserial, or an open port object) as the Node CLI's `magcal send`
    does: the SET line (magcal.device.encode_set), wait up to timeout_s for
    the ACK or NAK, then with read_back the GET line and the read-back
    compared with what was sent. encoding='motioncal' writes MotionCal's
    68-byte packet instead (no answer in that protocol). Lines that are not
    magcal messages (the device's sample output) are skipped. A Calibration
    with a roll correction goes out in protocol version 2
    (magcal.device.encode_calibration); a device that refuses it as a
    version-1 one gets it again in version 1 without the correction (the
    core's rule, magcal.device.fallback_after_nak), and SendResult.fallback
    says the correction stays on the host. A refusal,
    timeout or mismatch is a SendResult with ok False and its code, not an
    exception; a bad calibration or id raises InvalidArgument."""
    return _serial.send(port, calibration, id=id, encoding=encoding, baudrate=baudrate, timeout_s=timeout_s,
                        read_back=read_back)


_calibrate = calibrate  # capture()'s parameter `calibrate` shadows the function
