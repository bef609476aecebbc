"""capture() and send(): a serial port (pyserial, optional) to a capture
session, and a calibration to a device, as the Node CLI's `magcal capture`
and `magcal send` do. The samples are read by the library's stream parser
and the device lines by magcal_device_*; this file only moves bytes and
writes the "magcal.session" document (js/src/capture/serialise.js, version 1)."""
from __future__ import annotations

import base64
import datetime as _dt
import json
import os
import time as _time
from dataclasses import dataclass, field
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np

from . import device as _device

SESSION_SCHEMA = "magcal.session"
SESSION_VERSION = 1
DEFAULT_AZIMUTHS = (0.0, 45.0, 90.0, 135.0, 180.0, 225.0, 270.0, 315.0)
# The JS session's defaults (js/src/capture/session.js SESSION_DEFAULTS), so
# a session written here reads back there with the same limits.
_SESSION_OPTIONS: Dict[str, Any] = {
    "maxSamplesPerAzimuth": 200_000, "maxTotalSamples": 1_000_000, "refitEvery": 1, "coverageEvery": 25,
    "coverageIntervalMs": 100, "liveFitMethod": "taubin", "turnSelection": "all", "calibrateOptions": {},
}

Port = Union[str, Any]  # a device path, or an open pyserial-like object (read, write)


def _serial_module() -> Any:
    try:
        import serial  # type: ignore[import-untyped]
    except ImportError:
        raise ImportError("magcal.capture and magcal.send need pyserial for a port given by name: "
                          "pip install pyserial (or apt-get install python3-serial), or pass an open port object") from None
    return serial


def _open(port: Port, baudrate: int) -> Tuple[Any, bool]:
    if not isinstance(port, (str, os.PathLike)):
        if not (hasattr(port, "read") and hasattr(port, "write")):
            raise TypeError(f"port must be a device path or an object with read() and write(), got {type(port).__name__}")
        return port, False
    serial = _serial_module()
    try:
        return serial.Serial(os.fspath(port), baudrate=baudrate, timeout=0.05), True
    except (OSError, serial.SerialException) as e:
        raise OSError(f"{os.fspath(port)}: cannot open: {e}") from e


def _iso(t: float) -> str:
    return _dt.datetime.fromtimestamp(t, _dt.timezone.utc).strftime("%Y-%m-%dT%H:%M:%S.") + \
        f"{int((t % 1) * 1000):03d}Z"


def _b64(a: np.ndarray) -> str:
    return base64.b64encode(np.ascontiguousarray(a, dtype="<f8").tobytes()).decode("ascii")


def session_document(sets: Dict[float, Tuple[np.ndarray, np.ndarray, np.ndarray]], order: Sequence[float],
                     current: float, created_at: float, calibration: Any = None) -> Dict[str, Any]:
    """The "magcal.session" document (version 1) the Node CLI's `magcal
    capture` writes: per azimuth (degrees, in `order`) the x, y and t
    columns as base64 of little-endian doubles (bit for bit), t in seconds;
    `calibration` a magcal.Calibration or None."""
    azimuths = []
    for a in order:
        x, y, t = sets[a]
        azimuths.append({"azimuthDeg": a, "count": int(x.size), "selection": "all", "x": _b64(x), "y": _b64(y),
                         "t": _b64(t)})
    return {
        "schema": SESSION_SCHEMA, "version": SESSION_VERSION, "createdAt": _iso(created_at),
        "savedAt": _iso(_time.time()), "options": {"azimuthsDeg": list(order), **_SESSION_OPTIONS},
        "currentAzimuthDeg": current, "sourceFormat": None,
        "totalSamples": int(sum(sets[a][0].size for a in order)), "azimuths": azimuths,
        "calibration": None if calibration is None else json.loads(calibration.to_json()),
        "calibrationCurrent": calibration is not None,
    }


def read_session(path: Union[str, os.PathLike[str]]) -> Dict[float, Tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """{azimuth_deg: (x, y, t)} of a "magcal.session" document (this
    package's capture() or the Node CLI's), in the document's order. A
    document that is not one raises ValueError naming the field."""
    with open(path, "rb") as f:
        doc = json.loads(f.read())
    if not isinstance(doc, dict) or doc.get("schema") != SESSION_SCHEMA:
        raise ValueError(f"{os.fspath(path)}: field \"schema\" must be \"{SESSION_SCHEMA}\"")
    if not isinstance(doc.get("version"), int) or not 1 <= doc["version"] <= SESSION_VERSION:
        raise ValueError(f"{os.fspath(path)}: field \"version\" must be 1..{SESSION_VERSION}, got {doc.get('version')!r}")
    out: Dict[float, Tuple[np.ndarray, np.ndarray, np.ndarray]] = {}
    for i, a in enumerate(doc.get("azimuths") or []):
        count = a.get("count")
        if not isinstance(count, int) or count < 0:
            raise ValueError(f"{os.fspath(path)}: field \"azimuths[{i}].count\" must be a non-negative integer")
        cols = []
        for k in ("x", "y", "t"):
            raw = base64.b64decode(a.get(k, ""), validate=True)
            if len(raw) != 8 * count:
                raise ValueError(f"{os.fspath(path)}: field \"azimuths[{i}].{k}\" holds {len(raw) // 8} samples, "
                                 f"count says {count}")
            cols.append(np.frombuffer(raw, dtype="<f8").astype(np.float64))
        out[float(a["azimuthDeg"])] = (cols[0], cols[1], cols[2])
    return out


@dataclass
class CaptureResult:
    """What capture() recorded: `sets` {azimuth_deg: (x, y, t)} in capture
    order, the session `document` (written to `path` when one was given),
    `reason` it ended ('complete', 'idle', 'duration', 'closed', 'limit'),
    `rejected` [(line, status, message)] lines the parser refused, and the
    `calibration` with calibrate=True."""

    sets: Dict[float, Tuple[np.ndarray, np.ndarray, np.ndarray]]
    document: Dict[str, Any]
    reason: str
    path: Optional[str] = None
    rejected: List[Tuple[int, str, str]] = field(default_factory=list)
    calibration: Any = None
    lines: int = 0


def capture(lib_parse: Callable[..., Any], calibrate_fn: Callable[..., Any], port: Port,
            out: Optional[Union[str, os.PathLike[str]]] = None, *, azimuths: Optional[Sequence[float]] = None,
            samples_per_azimuth: Optional[int] = None, ready: Optional[Callable[[float, int], bool]] = None,
            baudrate: int = 115200, idle_s: Optional[float] = None, duration_s: Optional[float] = None,
            max_samples: int = 1_000_000, calibrate: bool = False,
            calibrate_options: Optional[Dict[str, Any]] = None, **parser_options: Any) -> CaptureResult:
    if azimuths is not None and parser_options.get("azimuth") is not None:
        raise ValueError("give azimuths or an azimuth column, not both")
    if samples_per_azimuth is not None and (not isinstance(samples_per_azimuth, int) or samples_per_azimuth < 1):
        raise ValueError(f"samples_per_azimuth must be a positive integer, got {samples_per_azimuth!r}")
    for name, v in (("idle_s", idle_s), ("duration_s", duration_s)):
        if v is not None and not v > 0:
            raise ValueError(f"{name} must be > 0, got {v!r}")
    if idle_s is None and duration_s is None and samples_per_azimuth is None and ready is None:
        raise ValueError("capture needs an end: idle_s, duration_s, samples_per_azimuth or ready")
    order: List[float] = [float(a) for a in (azimuths if azimuths is not None else ())]
    if len(set(order)) != len(order):
        raise ValueError(f"azimuths {list(order)} has duplicates")
    column_mode = azimuths is None
    if not column_mode and not order:
        raise ValueError("azimuths is empty")
    cols: Dict[float, List[List[np.ndarray]]] = {a: [[], [], []] for a in order}
    counts: Dict[float, int] = {a: 0 for a in order}
    index = 0  # the current azimuth in list mode
    stream = lib_parse(**parser_options)
    ser, own = _open(port, baudrate)
    started = last_data = _time.time()
    reason = "closed"
    total = 0

    def add(batch: Dict[str, np.ndarray]) -> None:
        nonlocal total, index
        n = batch["x"].size
        if n == 0:
            return
        now = _time.time()
        t = np.where(np.isnan(batch["t"]), now, batch["t"])
        if column_mode:
            az = batch["azimuth_deg"]
            cur = order[-1] if order else 0.0
            # A labelled or missing azimuth belongs to the azimuth before it.
            az = np.where(np.isnan(az), cur, az)
            for a in dict.fromkeys(az.tolist()):
                if a not in cols:
                    order.append(a)
                    cols[a], counts[a] = [[], [], []], 0
                sel = az == a
                for k, col in enumerate((batch["x"], batch["y"], t)):
                    cols[a][k].append(col[sel])
                counts[a] += int(sel.sum())
        else:
            # With samples_per_azimuth a batch is split where the quota ends:
            # the rest belongs to the next azimuth (the last one keeps it).
            at = 0
            while at < n:
                a = order[index]
                take = n - at
                if samples_per_azimuth is not None and index + 1 < len(order):
                    take = min(take, max(0, samples_per_azimuth - counts[a]))
                    if take == 0:
                        index += 1
                        continue
                for k, col in enumerate((batch["x"], batch["y"], t)):
                    cols[a][k].append(col[at:at + take])
                counts[a] += take
                at += take
        total += n

    try:
        while True:
            try:
                chunk = ser.read(max(1, getattr(ser, "in_waiting", 0) or 0))
            except Exception as e:  # a lost port (pyserial's SerialException, OSError) ends the capture
                if "SerialException" in type(e).__name__ or isinstance(e, OSError):
                    reason = "closed"
                    break
                raise
            now = _time.time()
            if chunk:
                last_data = now
                add(stream.feed(bytes(chunk)))
            if total >= max_samples:
                reason = "limit"
                break
            if not column_mode:
                a = order[index]
                done = (samples_per_azimuth is not None and counts[a] >= samples_per_azimuth) or \
                       (ready is not None and ready(a, counts[a]))
                if done:
                    if index + 1 >= len(order):
                        reason = "complete"
                        break
                    index += 1
            if duration_s is not None and now - started >= duration_s:
                reason = "duration"
                break
            if idle_s is not None and now - last_data >= idle_s:
                reason = "idle"
                break
            if not chunk and getattr(ser, "closed", False):
                break  # a port object the caller closed
        add(stream.finish())
    finally:
        if own:
            ser.close()
    sets: Dict[float, Tuple[np.ndarray, np.ndarray, np.ndarray]] = {}
    for a in order:
        if counts[a] == 0 and len(order) > 1:
            continue  # an azimuth never reached is not saved (as the Node CLI)
        sets[a] = tuple(np.concatenate(c) if c else np.empty(0) for c in cols[a])  # type: ignore[assignment]
    kept = [a for a in order if a in sets]
    cal = None
    if calibrate:
        cal = calibrate_fn([(a, sets[a][0], sets[a][1]) for a in kept], **(calibrate_options or {}))
    doc = session_document(sets, kept, kept[-1] if kept else 0.0, started, cal)
    path = None
    if out is not None:
        path = os.fspath(out)
        tmp = path + ".tmp"
        with open(tmp, "w", encoding="utf-8") as f:
            json.dump(doc, f, separators=(",", ":"))
        os.replace(tmp, path)  # atomically, as the Node CLI: an interrupted write leaves the old file
    return CaptureResult(sets, doc, reason, path, stream.errors(), cal, stream.lines())


@dataclass
class SendResult:
    """What send() did: `ok` stored (and, with read_back, read back equal);
    `stage` where it ended ('sent', 'ack', 'readback'); `code` the NAK
    code, 'TIMEOUT', 'BAD_REPLY' or 'MISMATCH' when not ok; `sent` the bytes
    written; `readback` the comparison; `message` for people."""

    ok: bool
    stage: str
    message: str
    sent: bytes
    id: Optional[str] = None
    crc: Optional[str] = None
    code: Optional[str] = None
    readback: Optional[_device.ReadBack] = None
    dropped_rotation_deg: Optional[float] = None
    version: int = 1
    fallback: Optional[str] = None  # sent again in version 1: why, and that the correction stays on the host


class _Lines:
    """Lines from a port, each without its CR LF; a line longer than
    max_line bytes is cut there (the device protocol's lines are <= 400)."""

    def __init__(self, ser: Any, max_line: int = 4096) -> None:
        self.ser, self.buf, self.max_line = ser, bytearray(), max_line

    def next(self, deadline: float) -> Optional[bytes]:
        while True:
            nl = self.buf.find(b"\n")
            if nl >= 0 or len(self.buf) > self.max_line:
                cut = nl if 0 <= nl <= self.max_line else self.max_line
                line = bytes(self.buf[:cut])
                del self.buf[:cut + 1 if cut == nl else cut]
                return line.rstrip(b"\r")
            if _time.time() >= deadline:
                return None
            chunk = self.ser.read(max(1, getattr(self.ser, "in_waiting", 0) or 0))
            if chunk:
                self.buf += chunk

    def message(self, timeout_s: float) -> Optional[_device.DeviceMessage]:
        """The next magcal message within timeout_s (the device's other output skipped)."""
        deadline = _time.time() + timeout_s
        while True:
            line = self.next(deadline)
            if line is None:
                return None
            m = _device.parse_line(line)
            if m.ok or m.magcal:
                return m


def send(port: Port, calibration: Any, *, id: Optional[str] = None, encoding: str = "magcal",
         baudrate: int = 115200, timeout_s: float = 2.0, read_back: bool = True) -> SendResult:
    if encoding not in ("magcal", "motioncal"):
        raise ValueError(f"encoding must be 'magcal' or 'motioncal', got {encoding!r}")
    if not 0 < timeout_s <= 600:
        raise ValueError(f"timeout_s must be in (0, 600], got {timeout_s!r}")
    ser, own = _open(port, baudrate)
    try:
        if encoding == "motioncal":
            pkt, rot = _device.encode_motioncal(calibration)
            ser.write(pkt)
            _flush(ser)
            # Adafruit's receiver answers nothing the protocol defines: sent is all there is to know.
            return SendResult(True, "sent", "sent the 68-byte MotionCal packet (no acknowledgement in that "
                              f"protocol; a rotation of {rot:.4f} deg was left out)", pkt, dropped_rotation_deg=rot)
        lines = _Lines(ser)
        if hasattr(calibration, "_h"):  # a magcal.Calibration: its correction goes in version 2
            p, version = _device.encode_calibration(calibration, id=id)
        else:
            p, version = _device.encode_set(calibration, id=id), 1
        r = _send_set(ser, lines, p, version, timeout_s, read_back)
        if r.ok or r.stage != "ack" or r.code is None:
            return r
        order = int(calibration.correction["order"]) if getattr(calibration, "correction", None) else 0
        retry, note = _device.fallback_after_nak(version, 0, r.code, order)
        if not retry:
            return r
        p1, _ = _device.encode_calibration(calibration, id=p.id, version=1)
        r = _send_set(ser, lines, p1, 1, timeout_s, read_back)
        r.message, r.fallback = f"{r.message}; {note}", note
        return r
    finally:
        if own:
            ser.close()


def _send_set(ser: Any, lines: "_Lines", p: Any, version: int, timeout_s: float, read_back: bool) -> SendResult:
    """One SET line and the device's answers to it (and GET with read_back)."""
    ser.write(p.line)
    _flush(ser)
    base: Dict[str, Any] = dict(sent=p.line, id=p.id, crc=p.crc, version=version)
    ack = lines.message(timeout_s)
    if ack is None:
        return SendResult(False, "sent", f"no answer from the device within {timeout_s} s (is it running a "
                          "magcal receiver?)", code="TIMEOUT", **base)
    if not ack.ok:
        return SendResult(False, "sent", f"the device's answer is unreadable: {ack.error}", code="BAD_REPLY",
                          **base)
    if ack.verb == "NAK":
        code = ack.fields[0] if ack.fields else "?"
        meaning = _device.nak_meaning(code) or "a code this host does not know"
        return SendResult(False, "ack", f"the device refused the calibration: NAK {code}, {meaning}; nothing "
                          "was stored", code=code, **base)
    if ack.verb != "ACK" or ack.fields[:2] != (p.id, p.crc):
        return SendResult(False, "ack", f"the device acknowledged something else: {ack.line!r}", code="MISMATCH",
                          **base)
    if not read_back:
        return SendResult(True, "ack", f"stored on the device as {p.id} (acknowledged)", **base)
    ser.write(_device.encode_get())
    _flush(ser)
    cal = lines.message(timeout_s)
    if cal is None:
        return SendResult(False, "ack", f"acknowledged, but no read-back within {timeout_s} s", code="TIMEOUT",
                          **base)
    if not cal.ok:
        return SendResult(False, "ack", f"acknowledged, but the read-back is unreadable: {cal.error}",
                          code="BAD_REPLY", **base)
    rb = _device.check_readback(p, cal.line)
    if not rb.ok:
        return SendResult(False, "readback", "the read-back differs from what was sent: " + "; ".join(rb.problems),
                          code="MISMATCH", readback=rb, **base)
    numbers = len(p.line.split(b"*")[0].split(b",")) - 4  # after MAGCAL,<version>,SET,<id>
    return SendResult(True, "readback", f"stored on the device as {p.id} and read back equal "
                      f"({numbers} values within float precision)", readback=rb, **base)


def _flush(ser: Any) -> None:
    f = getattr(ser, "flush", None)
    if f is not None:
        f()
