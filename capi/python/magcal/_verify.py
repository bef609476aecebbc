"""magcal.verify(): a calibration against a reference angle, over the C ABI's
magcal_verify (the core's verify: the numbers, the rules and the field names
are the library's; this module converts arrays and reads fields by name)."""
import ctypes as C
import json

import numpy as np

from . import _abi
from ._handle import _Handle

# The header's pinned numbers of the "zero" option.
_ZERO = {"overall": 0, "azimuth": 1, "none": 2}


class Verification(_Handle):
    """The result: fields by their dotted names (field(), text()), the full
    document as the CLI's JSON (to_dict()), the text report (report()), and
    per sample roll_deg and error_deg (NumPy arrays, NaN where skipped)."""

    _free = "magcal_verification_free"

    def __init__(self, lib, check, handle):
        self._lib, self._check, self._h = lib, check, C.c_void_p(handle)
        roll, err, n = C.POINTER(C.c_double)(), C.POINTER(C.c_double)(), C.c_size_t()
        check(lib.magcal_verification_samples(self._h, C.byref(roll), C.byref(err), C.byref(n)))
        self.roll_deg = np.ctypeslib.as_array(roll, (n.value,)).copy() if n.value else np.empty(0)
        self.error_deg = np.ctypeslib.as_array(err, (n.value,)).copy() if n.value else np.empty(0)

    def field(self, name, entry=None):
        """A numeric field ("overall.rms_deg", "lag.lag"; "card.mean_deg" with
        the bin's index as entry); NaN where null; a list's name gives its
        length. An entry for a field of one value, or none for a list's
        member, raises InvalidArgument naming the way to ask."""
        v = C.c_double()
        which = _abi.WHOLE if entry is None else entry
        self._check(self._lib.magcal_verification_field(self._h, name.encode(), which, C.byref(v)))
        return v.value

    def text(self, name):
        """A text field ("zero", "lag.reason"); "" where null."""
        need = C.c_size_t()
        self._check(self._lib.magcal_verification_field_text(self._h, name.encode(), None, 0, C.byref(need)))
        buf = C.create_string_buffer(need.value + 1)
        self._check(self._lib.magcal_verification_field_text(self._h, name.encode(), buf, need.value + 1, C.byref(need)))
        return buf.value.decode()

    def report(self, json_=False, input="", reference=""):
        """`magcal verify`'s text report (or its JSON with json_=True), the CLI's bytes."""
        need = C.c_size_t()
        fn = self._lib.magcal_verification_report
        self._check(fn(self._h, int(json_), input.encode(), reference.encode(), None, 0, C.byref(need)))
        buf = C.create_string_buffer(need.value + 1)
        self._check(fn(self._h, int(json_), input.encode(), reference.encode(), buf, need.value + 1, C.byref(need)))
        return buf.value.decode()

    def to_dict(self):
        """The whole verification as the CLI's JSON document (camelCase keys, None for null)."""
        return json.loads(self.report(json_=True))

    @property
    def lag(self):
        """(lag, standard error) in the time stamps' unit, or None when not determined (see text("lag.reason"))."""
        return (self.field("lag.lag"), self.field("lag.standard_error")) if self.field("lag.determined") else None



def verify(lib, check, invalid, calibration, x, y, reference, azimuth_deg=None, t=None, *, reference_scale=1.0,
           reference_offset_deg=0.0, zero="overall", bins=12, heading_deg=float("nan"), fit_correction=False):
    f64 = lambda a, name: np.ascontiguousarray(a, dtype=np.float64).reshape(-1)  # noqa: E731
    x, y, ref = f64(x, "x"), f64(y, "y"), f64(reference, "reference")
    az = None if azimuth_deg is None else f64(azimuth_deg, "azimuth_deg")
    tt = None if t is None else f64(t, "t")
    n = x.size
    sizes = [a.size for a in (x, y, az, tt, ref) if a is not None]
    if any(s != n for s in sizes):
        raise invalid(8, f"x, y{', azimuth_deg' if az is not None else ''}{', t' if tt is not None else ''} and "
                         f"reference must have the same length ({', '.join(map(str, sizes))})")
    if zero not in _ZERO:
        raise invalid(1, f"zero must be 'overall', 'azimuth' or 'none', got {zero!r}")
    if not isinstance(bins, int):
        raise invalid(1, f"bins must be an integer, got {bins!r}")
    xy = np.empty(2 * n)
    xy[0::2], xy[1::2] = x, y
    names = ["reference_scale", "reference_offset_deg", "zero", "bins", "heading_deg", "fit_correction"]
    values = [float(reference_scale), float(reference_offset_deg), float(_ZERO[zero]), float(bins), float(heading_deg),
              1.0 if fit_correction else 0.0]
    c_names = (C.c_char_p * len(names))(*[s.encode() for s in names])
    c_values = (C.c_double * len(values))(*values)
    p = lambda a: None if a is None else a.ctypes.data_as(C.POINTER(C.c_double))  # noqa: E731
    h = C.c_void_p()
    check(lib.magcal_verify(calibration._h, p(xy), n, p(az), p(ref), p(tt), c_names, c_values, len(names),
                            C.byref(h)))
    return Verification(lib, check, h.value)
