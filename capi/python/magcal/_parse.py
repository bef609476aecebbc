"""Capture text -> NumPy columns -> sample sets, with no Python work per sample.

The library's stream parser is fed in 64 KiB blocks straight from the
caller's buffer or a reused read buffer (no copies of the text), and
magcal_parser_take_columns writes each block's samples into preallocated
NumPy columns, x and y interleaved as the calibration takes them. Grouping
is the library's (magcal_sets, the core's SetGrouper, the CLI's), handed the
columns in place.
"""
import ctypes as C
import os
from collections.abc import Mapping

import numpy as np

# 64 KiB keeps the block and its ~5,000 parsed samples in cache (the native
# CLI reads the same size); larger blocks fall out of it (docs/performance.md).
BLOCK = 1 << 16
# A sample line holds at least "x,y" and its newline: 4 bytes per sample
# bounds the count. Columns that large cost address space only (pages never
# written are never mapped), up to _MAX_START samples; a larger input grows
# the columns by doubling.
_MIN_LINE = 4
_MAX_START = 1 << 24


def _start_cap(size):
    return min(size // _MIN_LINE + 2, _MAX_START)


class _Columns:
    """Growable output columns; untouched capacity costs address space only."""

    def __init__(self, cap, time, line):
        self.n = 0
        self._alloc(max(int(cap), 16), time, line)

    def _alloc(self, cap, time, line):
        self.cap = cap
        self.xy = np.empty((cap, 2))
        self.az = np.empty(cap)
        self.label = np.empty(cap, dtype=np.int32)
        self.t = np.empty(cap) if time else None
        self.line = np.empty(cap, dtype=np.uint64) if line else None

    def grow(self, need):
        old, n = self, self.n
        new = _Columns.__new__(_Columns)
        new._alloc(max(2 * self.cap, n + need), self.t is not None, self.line is not None)
        for name in ("xy", "az", "label", "t", "line"):
            a = getattr(old, name)
            if a is not None:
                getattr(new, name)[:n] = a[:n]
        self.__dict__.update(new.__dict__, n=n)

    def take(self, lib, check, p, got):
        """Moves every queued sample of parser p into the columns."""
        while True:
            pending = lib.magcal_parser_pending(p)
            if pending == 0:
                return
            if pending > self.cap - self.n:
                self.grow(pending)
            n, xy = self.n, self.xy.ctypes.data
            check(lib.magcal_parser_take_columns(
                p, xy + 16 * n, xy + 16 * n + 8, 2, self.az.ctypes.data + 8 * n,
                None if self.t is None else self.t.ctypes.data + 8 * n,
                None if self.line is None else self.line.ctypes.data + 8 * n,
                self.label.ctypes.data + 4 * n, self.cap - n, C.byref(got)))
            self.n += got.value


# magcal_parser_set ids and values (capi/include/magcal.h, pinned numbers).
_PARSER_CHECKSUM, _PARSER_FORMAT, _PARSER_FIRST_LINE, _PARSER_LAST_LINE = 0, 1, 2, 3
_FORMATS = {"auto": 0, "csv": 1, "raw": 2, "keyvalue": 3}
_CHECKSUMS = {"auto": 0, "required": 1, "ignored": 2}
# The package's InvalidArgument (set by magcal/__init__.py).
invalid = ValueError
OPTION_NAMES = ("x", "y", "azimuth", "time", "delimiter", "format", "checksum", "rows", "time_range")


def configure(lib, check, p, options):
    """Sets the parser options on a new parser handle p, each through the
    library (which checks it): x, y, azimuth, time (a header name or a
    0-based index), delimiter (one character), format ('auto', 'csv', 'raw',
    'keyvalue'), checksum ('auto', 'required', 'ignored'), rows ((first,
    last) 1-based input lines, inclusive; None or 0 for an open end),
    time_range ((t_min, t_max) in the time column's unit; None: open)."""
    for name, value in options.items():
        if value is None:
            continue
        if name in ("x", "y", "azimuth", "time"):
            if isinstance(value, (bool, np.bool_)) or not isinstance(value, (str, int, np.integer)):
                raise invalid(f"parser option {name} takes a column name (str) or a 0-based index (int), "
                                f"got {value!r}")
            if isinstance(value, str):
                check(lib.magcal_parser_set_column(p, name.encode(), value.encode(), -1))
            else:
                check(lib.magcal_parser_set_column(p, name.encode(), None, int(value)))
        elif name == "delimiter":
            if not isinstance(value, str) or len(value.encode()) != 1:
                raise invalid(f"parser option delimiter takes one ASCII character, got {value!r}")
            check(lib.magcal_parser_set_delimiter(p, ord(value)))
        elif name in ("format", "checksum"):
            table = _FORMATS if name == "format" else _CHECKSUMS
            if value not in table:
                raise invalid(f"parser option {name} must be one of {', '.join(table)}, got {value!r}")
            check(lib.magcal_parser_set(p, _PARSER_FORMAT if name == "format" else _PARSER_CHECKSUM, table[value]))
        elif name == "rows":
            first, last = value
            check(lib.magcal_parser_set(p, _PARSER_FIRST_LINE, int(first or 0)))
            check(lib.magcal_parser_set(p, _PARSER_LAST_LINE, int(last or 0)))
        elif name == "time_range":
            lo, hi = value
            check(lib.magcal_parser_select_time(p, -np.inf if lo is None else float(lo),
                                                np.inf if hi is None else float(hi)))
        else:
            raise invalid(f"unknown parser option {name!r} (the options: {', '.join(OPTION_NAMES)})")


def _new_parser(lib, check, options):
    p = C.c_void_p()
    check(lib.magcal_parser_create(None, C.byref(p)))
    try:
        configure(lib, check, p, options)
    except BaseException:
        lib.magcal_parser_free(p)
        raise
    return p


class Stream:
    """The library's stream parser fed chunk by chunk (a serial port's
    bytes): feed() returns the samples the chunk completed as columns x, y,
    azimuth_deg, t (NaN where absent) and label."""

    def __init__(self, lib, check, options):
        self._lib, self._check = lib, check
        self._p = _new_parser(lib, check, options)
        self._got = C.c_size_t()

    def _take(self):
        cols = _Columns(max(self._lib.magcal_parser_pending(self._p), 16), True, False)
        cols.take(self._lib, self._check, self._p, self._got)
        n = cols.n
        return {"x": cols.xy[:n, 0].copy(), "y": cols.xy[:n, 1].copy(), "azimuth_deg": cols.az[:n].copy(),
                "t": cols.t[:n].copy(), "label": cols.label[:n].copy()}

    def feed(self, data):
        buf = bytes(data)
        self._check(self._lib.magcal_parser_feed(self._p, buf, len(buf)))
        return self._take()

    def finish(self):
        self._check(self._lib.magcal_parser_finish(self._p))
        return self._take()

    def lines(self):
        return int(self._lib.magcal_parser_lines(self._p))

    def errors(self):
        return _rejected(self._lib, self._check, self._p)

    def close(self):
        if self._p:
            self._lib.magcal_parser_free(self._p)
            self._p = C.c_void_p()

    __del__ = close


def _run(lib, check, feed_blocks, cap, time, line, options=None):
    p = _new_parser(lib, check, options or {})
    cols, got = _Columns(cap, time, line), C.c_size_t()
    try:
        for addr, k in feed_blocks():
            check(lib.magcal_parser_feed(p, addr, k))
            cols.take(lib, check, p, got)
        check(lib.magcal_parser_finish(p))
        cols.take(lib, check, p, got)
        n = cols.n
        out = {"xy": cols.xy[:n], "x": cols.xy[:n, 0], "y": cols.xy[:n, 1], "azimuth_deg": cols.az[:n],
               "label": cols.label[:n]}
        if time:
            out["t"] = cols.t[:n]
        if line:
            out["line"] = cols.line[:n]
        out["labels"] = [lib.magcal_parser_label(p, i).decode("utf-8", "replace")
                         for i in range(lib.magcal_parser_info(p, 13))]  # MAGCAL_PARSER_LABELS
        out["lines"] = lib.magcal_parser_lines(p)
        out["rejected"] = lib.magcal_parser_rejected_count(p)
        out["errors"] = _rejected(lib, check, p)
        return out
    finally:
        lib.magcal_parser_free(p)


def _rejected(lib, check, p):
    """[(line, status name, message)] of the rejected lines the parser kept."""
    out = []
    line, reason, msg = C.c_uint64(), C.c_int(), C.c_char_p()
    for i in range(lib.magcal_parser_rejected_kept(p)):
        check(lib.magcal_parser_rejected(p, i, C.byref(line), C.byref(reason), C.byref(msg)))
        name = lib.magcal_status_string(reason.value).decode()
        out.append((line.value, name, msg.value.decode("utf-8", "replace")))
    return out


def parse(lib, check, data, time=True, line=True, options=None):
    if isinstance(data, str):
        data = data.encode()
    try:
        view = np.frombuffer(data, dtype=np.uint8)  # any contiguous buffer, read-only too: no copy
    except (TypeError, ValueError):
        view = np.frombuffer(bytes(data), dtype=np.uint8)
    base, size = view.ctypes.data, view.size

    def blocks():
        for at in range(0, size, BLOCK):
            yield base + at, min(BLOCK, size - at)
    return _run(lib, check, blocks, _start_cap(size), time, line, options)


def read(lib, check, source, time=True, line=True, options=None):
    own = not hasattr(source, "readinto")
    f = open(source, "rb", buffering=0) if own else source
    try:
        try:
            size = os.fstat(f.fileno()).st_size
        except (AttributeError, OSError, ValueError):
            size = 0
        buf = bytearray(BLOCK)
        mv, addr = memoryview(buf), C.addressof(C.c_char.from_buffer(buf))

        def blocks():
            while True:
                k = f.readinto(mv)
                if not k:
                    return
                yield addr, k
        return _run(lib, check, blocks, _start_cap(size) if size else BLOCK, time, line, options)
    finally:
        if own:
            f.close()


class SampleSets(Mapping):
    """Samples grouped by azimuth, in order of first appearance.

    `xy` (n, 2) holds every set's samples one set after another; `counts`
    and `azimuth_deg` have one entry per set (NaN for a labelled set, whose
    angle is unknown); `keys()` are the azimuths, or the label text for
    labelled sets. As a mapping, sets[key] is that set's (x, y) views, so a
    SampleSets is what calibrate() takes; it passes `xy` without copying.
    """

    def __init__(self, xy, counts, azimuth_deg, keys):
        self.xy = xy
        self.counts = np.asarray(counts, dtype=np.uintp)
        self.azimuth_deg = np.asarray(azimuth_deg, dtype=np.float64)
        self._keys = list(keys)
        ends = np.cumsum(self.counts)
        self._index = {k: (int(e - c), int(e)) for k, c, e in zip(self._keys, self.counts, ends)}

    def __getitem__(self, key):
        a, b = self._index[key]
        return self.xy[a:b, 0], self.xy[a:b, 1]

    def __iter__(self):
        return iter(self._keys)

    def __len__(self):
        return len(self._keys)

    def __repr__(self):
        return f"SampleSets({len(self)} sets, {self.xy.shape[0]} samples: " + \
            ", ".join(f"{k!r}: {c}" for k, c in zip(self._keys, self.counts)) + ")"


def group_sets(lib, check, parsed, by_turns=False):
    """The CLI's grouping through magcal_sets: by azimuth, the core's
    SetGrouper (one set per distinct azimuth, a NaN azimuth counting as 0, or
    azimuth label, in order of first appearance); by turns, split_turns (one
    set per complete roll turn, keys "turn N")."""
    xy = parsed["xy"] if "xy" in parsed else np.stack([parsed["x"], parsed["y"]], axis=1)
    xy = np.ascontiguousarray(xy, dtype=np.float64)
    n = xy.shape[0]
    az = np.ascontiguousarray(parsed["azimuth_deg"], dtype=np.float64)
    label = parsed.get("label")
    label = None if label is None else np.ascontiguousarray(label, dtype=np.int32)
    line = parsed.get("line")
    line = None if line is None else np.ascontiguousarray(line, dtype=np.uint64)
    if az.size != n or (label is not None and label.size != n) or (line is not None and line.size != n):
        raise ValueError("group_by_azimuth: the columns differ in length")
    s = C.c_void_p()
    check(lib.magcal_sets_create(1 if by_turns else 0, C.byref(s)))  # MAGCAL_SETS_BY_TURNS, _BY_AZIMUTH
    try:
        names = [t.encode() for t in parsed.get("labels", ())]
        check(lib.magcal_sets_name_labels(s, (C.c_char_p * max(len(names), 1))(*names), len(names)))
        base = xy.ctypes.data
        check(lib.magcal_sets_add(s, base, base + 8, 2, az.ctypes.data,
                                  None if line is None else line.ctypes.data,
                                  None if label is None else label.ctypes.data, n))
        check(lib.magcal_sets_finish(s))
        p_xy, p_counts, p_az, n_sets = C.POINTER(C.c_double)(), C.POINTER(C.c_size_t)(), C.POINTER(C.c_double)(), C.c_size_t()
        check(lib.magcal_sets_data(s, C.byref(p_xy), C.byref(p_counts), C.byref(p_az), None, C.byref(n_sets)))
        k = n_sets.value
        if k == 0:
            return SampleSets(np.empty((0, 2)), [], [], [])
        counts = np.ctypeslib.as_array(p_counts, (k,)).copy()
        set_az = np.ctypeslib.as_array(p_az, (k,)).copy()
        grouped = np.ctypeslib.as_array(p_xy, (int(counts.sum()), 2)).copy()
        keys, text = [], C.c_char_p()
        for i in range(k):
            check(lib.magcal_sets_info(s, i, C.byref(text), None, None))
            name = text.value.decode("utf-8", "replace")
            keys.append(name if name else float(set_az[i]))
        return SampleSets(grouped, counts, set_az, keys)
    finally:
        lib.magcal_sets_free(s)
