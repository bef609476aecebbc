"""magcal: dual-axis magnetometer calibration over libmagcal's C ABI.

    import magcal, numpy as np
    cal = magcal.calibrate([(0.0, x0, y0), (90.0, x1, y1), ...])   # or {az: (x, y)}
    xy, roll = cal.apply(x, y)
    with cal.tracker() as t: roll = t.push(x, y)
    parsed = magcal.read("capture.csv")                            # columns as arrays
    cal = magcal.calibrate(magcal.group_by_azimuth(parsed))

Arrays go to the library as one contiguous float64 buffer each (no Python
loop per sample). Failures raise MagcalError subclasses named after the C
API's status (magcal.TooFewSamples, code 'TOO_FEW_SAMPLES', ...).
"""
import ctypes as C
from collections.abc import Mapping

import numpy as np

from . import _abi, _parse
from ._parse import SampleSets

__all__ = ["calibrate", "parse", "read", "group_by_azimuth", "SampleSets", "Calibration", "Tracker", "MagcalError",
           "STATUS_NAMES", "version"]

_lib = _abi.load()
STATUS_NAMES = _abi.STATUS_NAMES


class MagcalError(Exception):
    """Any non-OK status; `code` is the status name, e.g. 'TOO_FEW_SAMPLES'."""

    code = "INTERNAL"

    def __init__(self, message):
        super().__init__(f"{self.code}: {message}")
        self.message = message


def _camel(name):
    return "".join(p.capitalize() for p in name.lower().split("_"))


# One exception class per status: magcal.TooFewSamples, magcal.NonFinite, ...
_ERRORS = {}
for _i, _name in enumerate(STATUS_NAMES[1:], start=1):
    _cls = type(_camel(_name), (MagcalError,), {"code": _name})
    _ERRORS[_i] = _cls
    globals()[_cls.__name__] = _cls
    __all__.append(_cls.__name__)


def _check(status):
    if status != 0:
        raise _ERRORS.get(status, _ERRORS[15])(_lib.magcal_last_error().decode("utf-8", "replace"))


def version():
    return _lib.magcal_version().decode()


def _f64(a, name):
    a = np.ascontiguousarray(a, dtype=np.float64)
    if a.ndim != 1:
        raise _ERRORS[1](f"{name} must be one-dimensional, got shape {a.shape}")
    return a


def _dptr(a):
    return a.ctypes.data_as(_abi.c_double_p)


def _interleave(x, y):
    x, y = _f64(x, "x"), _f64(y, "y")
    if x.shape != y.shape:
        raise _ERRORS[8](f"x has {x.size} samples, y {y.size}")
    xy = np.empty(2 * x.size)
    xy[0::2], xy[1::2] = x, y
    return xy


def _options(method=None, fit=None, document=False, **extra):
    o = _lib.magcal_document_options() if document else _lib.magcal_calibration_default_options()
    if method is not None:
        if method not in _abi.METHODS:
            raise _ERRORS[1](f"method must be one of {', '.join(_abi.METHODS)}, got {method!r}")
        o.method = _abi.METHODS[method]
    if fit is not None:
        if fit not in _abi.FITS:
            raise _ERRORS[1](f"fit must be one of {', '.join(_abi.FITS)}, got {fit!r}")
        o.fit = _abi.FITS[fit]
    names = {f for f, _ in _abi.CalibrationOptions._fields_}
    for k, v in extra.items():
        if k not in names:
            raise _ERRORS[1](f"unknown option {k!r}")
        setattr(o, k, v)
    return o


class _Handle:
    """Owns one library handle: close(), `with`, or the garbage collector frees it."""

    _h = C.c_void_p()
    _free = None  # the magcal_*_free function's name

    def close(self):
        if self._h:
            getattr(_lib, self._free)(self._h)
            self._h = C.c_void_p()

    __del__ = close

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


class Calibration(_Handle):
    """K (2x2) and b (2,), with the report when it came from calibrate()."""

    _free = "magcal_calibration_free"

    def __init__(self, handle, report=None):
        self._h = C.c_void_p(handle)
        K, b = (C.c_double * 4)(), (C.c_double * 2)()
        _check(_lib.magcal_calibration_get(self._h, K, b, None))
        self.K = np.array(K[:]).reshape(2, 2)
        self.b = np.array(b[:])
        self.grade = None
        self.predicted_roll_rms_deg = None
        self.report_json = None
        if report is not None:
            self.grade = _lib.magcal_report_quality_grade(report).decode()
            rms = C.c_double()
            if _lib.magcal_report_predicted_roll(report, C.byref(rms)) == 0:
                self.predicted_roll_rms_deg = rms.value
            self.report_json = _json_of(_lib.magcal_report_json, report)

    @classmethod
    def create(cls, K, b):
        K = np.ascontiguousarray(K, dtype=np.float64).reshape(4)
        b = np.ascontiguousarray(b, dtype=np.float64).reshape(2)
        h = C.c_void_p()
        _check(_lib.magcal_calibration_create(_dptr(K), _dptr(b), C.byref(h)))
        return cls(h.value)

    @classmethod
    def from_json(cls, text):
        data = text.encode() if isinstance(text, str) else bytes(text)
        h = C.c_void_p()
        _check(_lib.magcal_calibration_from_json(data, len(data), C.byref(h)))
        return cls(h.value)

    def to_json(self):
        return _json_of(_lib.magcal_calibration_json, self._h)

    def apply(self, x, y, heading_deg=float("nan")):
        """(xy calibrated, shape (n, 2); roll in degrees, shape (n,))."""
        xy = _interleave(x, y)
        n = xy.size // 2
        out, roll = np.empty(2 * n), np.empty(n)
        _check(_lib.magcal_apply(self._h, _dptr(xy), n, _dptr(out), _dptr(roll), float(heading_deg)))
        return out.reshape(n, 2), roll

    def tracker(self, **options):
        return Tracker(self, **options)

    def __repr__(self):
        return f"Calibration(K={self.K.tolist()}, b={self.b.tolist()}, grade={self.grade!r})"


def _json_of(fn, handle):
    need = C.c_size_t()
    fn(handle, None, 0, C.byref(need))
    buf = C.create_string_buffer(need.value + 1)
    _check(fn(handle, buf, need.value + 1, C.byref(need)))
    return buf.value.decode()


def _sets(sets):
    """[(azimuth, x, y)], {azimuth: (x, y)}, [{'azimuth_deg', 'x', 'y'}] or
    SampleSets -> xy (n, 2), counts, azimuths."""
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
            raise _ERRORS[8](f"azimuth {a}: x has {x.size} samples, y {y.size}")
        az.append(np.nan if isinstance(a, str) else float(a))  # a label: its angle is unknown
        xs.append(x), ys.append(y)
    counts = np.array([x.size for x in xs], dtype=np.uintp)
    xy, at = np.empty((int(counts.sum()), 2)), 0
    for x, y in zip(xs, ys):
        xy[at:at + x.size, 0], xy[at:at + x.size, 1] = x, y
        at += x.size
    return xy, counts, np.array(az, dtype=np.float64)


def calibrate(sets, method=None, fit=None, document=False, **options):
    """Multi-azimuth calibration; `sets` is [(azimuth_deg, x, y), ...],
    {azimuth_deg: (x, y)} with NumPy arrays (or anything np.asarray takes),
    or the SampleSets of group_by_azimuth (passed to the library as they are).
    A str key is a label: a set whose azimuth is unknown (NaN)."""
    xy, counts, az = _sets(sets)
    o = _options(method, fit, document, **options)
    rep = C.c_void_p()
    _check(_lib.magcal_calibrate_checked(_dptr(xy), xy.shape[0], counts.ctypes.data_as(_abi.c_size_p),
                                         _dptr(az), counts.size, C.byref(o), C.byref(rep)))
    try:
        h = C.c_void_p()
        _check(_lib.magcal_calibration_from_report(rep, C.byref(h)))
        return Calibration(h.value, rep)
    finally:
        _lib.magcal_report_free(rep)


class Tracker(_Handle):
    """Run-time re-centring tracker (C API magcal_tracker_*); close() or `with`."""

    _free = "magcal_tracker_free"

    def __init__(self, calibration, **options):
        o = _lib.magcal_tracker_default_options()
        names = {f for f, _ in _abi.TrackerOptions._fields_}
        for k, v in options.items():
            if k not in names:
                raise _ERRORS[1](f"unknown tracker option {k!r}")
            setattr(o, k, v)
        h = C.c_void_p()
        _check(_lib.magcal_tracker_create(calibration._h, C.byref(o), C.byref(h)))
        self._h = h

    def push(self, x, y):
        xy = _interleave(x, y)
        n = xy.size // 2
        roll = np.empty(n)
        _check(_lib.magcal_tracker_push(self._h, _dptr(xy), n, _dptr(roll)))
        return roll

    @property
    def offset(self):
        o = (C.c_double * 2)()
        _check(_lib.magcal_tracker_offset(self._h, o))
        return np.array(o[:])



def parse(data, time=True, line=True):
    """Parses capture text (bytes or any contiguous buffer, or str; columns
    detected as the CLI does) with the library's stream parser, in place.
    Returns a dict of NumPy arrays: xy (n, 2) and its column views x and y,
    azimuth_deg (NaN without an azimuth column or for a text label), label
    (index into labels, -1 for a numeric azimuth), t and line (unless
    time=False / line=False); labels (the text azimuths), lines, rejected
    (the counts) and errors [(line, status name, message)] of the rejected
    lines the parser kept."""
    return _parse.parse(_lib, _check, data, time, line)


def read(source, time=True, line=True):
    """parse() for a file name or a binary file object, read in 64 KiB blocks
    (the file is never in memory as a whole)."""
    if hasattr(source, "read") and not hasattr(source, "readinto"):
        raise _ERRORS[1]("read() takes a file name or a binary file (open(path, 'rb')), not a text file")
    return _parse.read(_lib, _check, source, time, line)


def group_by_azimuth(parsed):
    """Parsed samples -> SampleSets: one set per azimuth (NaN counts as 0) or
    label, in order of first appearance, without a Python loop per sample."""
    return _parse.group_by_azimuth(parsed)
