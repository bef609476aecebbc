"""magcal: dual-axis magnetometer calibration over libmagcal's C ABI.

    import magcal, numpy as np
    cal = magcal.calibrate([(0.0, x0, y0), (90.0, x1, y1), ...])   # or {az: (x, y)}
    xy, roll = cal.apply(x, y)
    with cal.tracker() as t: roll = t.push(x, y)
    parsed = magcal.read("capture.csv")                            # columns as arrays
    cal = magcal.calibrate(magcal.group_by_azimuth(parsed))
    cal = magcal.calibrate(sets, method="mse", min_coverage_deg=180)  # options by name
    magcal.options("tracker")                                      # names, defaults, ranges

Arrays go to the library as one contiguous float64 buffer each (no Python
loop per sample). Failures raise MagcalError subclasses named after the C
API's status (magcal.TooFewSamples, code 'TOO_FEW_SAMPLES', ...).
Options are set by name on the library's magcal_options handles and report
values read by their JSON names: no C struct is mirrored (see _abi.py).
"""
import ctypes as C
from collections.abc import Mapping

import numpy as np

from . import _abi, _parse
from ._parse import SampleSets
from ._handle import _Handle

__all__ = ["verify", "Verification", "calibrate", "calibrate_many", "options", "parse", "read", "group_by_azimuth", "split_turns", "SampleSets", "Calibration", "Tracker",
           "MagcalError", "STATUS_NAMES", "version", "set_worker_threads"]

_lib = _abi.load()
_Handle._lib = _lib
STATUS_NAMES = _abi.status_names(_lib)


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
_BY_NAME = {}
for _i, _name in enumerate(STATUS_NAMES[1:], start=1):
    _cls = type(_camel(_name), (MagcalError,), {"code": _name})
    _ERRORS[_i] = _BY_NAME[_name] = _cls
    globals()[_cls.__name__] = _cls
    __all__.append(_cls.__name__)


def _check(status):
    if status != 0:
        raise _ERRORS.get(status, _BY_NAME["INTERNAL"])(_lib.magcal_last_error().decode("utf-8", "replace"))


def version():
    return _lib.magcal_version().decode()


def set_worker_threads(n):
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

    def __init__(self, handle, report=None):
        self._h = C.c_void_p(handle)
        K, b = (C.c_double * 4)(), (C.c_double * 2)()
        _check(_lib.magcal_calibration_get(self._h, K, b, None))
        self.K = np.array(K[:]).reshape(2, 2)
        self.b = np.array(b[:])
        self.grade = None
        self.predicted_roll_rms_deg = None
        self.report_json = None
        self.report_text = None
        if report is not None:
            # By the report's JSON names (docs/calibration-json.md), as any later field would be read.
            self.grade = _report_text(report, "quality.grade")
            self.predicted_roll_rms_deg = _report_number(report, "predicted_roll_rms_deg")
            self.report_json = _json_of(_lib.magcal_report_json, report)
            # The CLI's text report without its title line (magcal_report_text).
            self.report_text = _json_of(lambda h, buf, cap, need: _lib.magcal_report_text(h, None, buf, cap, need),
                                        report)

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
            raise _BY_NAME["SIZE_MISMATCH"](f"azimuth {a}: x has {x.size} samples, y {y.size}")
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


def calibrate_many(captures, jobs=None, method=None, fit=None, document=False, **options):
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

    def __init__(self, calibration, **options):
        h = C.c_void_p()
        with _Options(_abi.OPTIONS_TRACKER, options) as o:
            _check(_lib.magcal_tracker_create_with(calibration._h, o, C.byref(h)))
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

    def smoothed(self):
        """The refined rolls ready so far (smooth_lag_deg > 0), oldest first,
        one per pushed sample over the calls; empty with smoothing off."""
        out, got = np.empty(_lib.magcal_tracker_smoothed_available(self._h)), C.c_size_t()
        _check(_lib.magcal_tracker_smoothed(self._h, _dptr(out), out.size, C.byref(got)))
        return out[:got.value]

    def finish(self):
        """End of a log: every pushed sample's refined roll becomes available."""
        _check(_lib.magcal_tracker_finish(self._h))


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
        raise _BY_NAME["INVALID_ARGUMENT"]("read() takes a file name or a binary file (open(path, 'rb')), not a text file")
    return _parse.read(_lib, _check, source, time, line)


def group_by_azimuth(parsed):
    """Parsed samples -> SampleSets: one set per azimuth (NaN counts as 0) or
    label, in order of first appearance, without a Python loop per sample."""
    return _parse.group_sets(_lib, _check, parsed)


def split_turns(parsed):
    """Parsed samples of an unlabelled log -> SampleSets of one set per
    complete roll turn ("turn 1", ...; azimuth unknown), the CLI's --sets
    turns (the core's split_turns): NotEllipse naming the rows for a log
    holding several rotation planes."""
    return _parse.group_sets(_lib, _check, parsed, by_turns=True)


from ._verify import Verification  # noqa: E402


def verify(calibration, x, y, reference, azimuth_deg=None, t=None, **options):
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
