"""The magcal device protocol (docs/device-protocol.md) over libmagcal's
magcal_device_* functions: the bytes that store a calibration on a device,
and the reading of what it answers. Every rule (number format, id, CRC,
frame, read-back tolerance) is the library's, so Python, the C ABI, the
CLI and the firmware receiver agree byte for byte.

    pkt = magcal.device.encode_set(cal)              # SetPacket: line (bytes), id, crc
    msg = magcal.device.parse_line(b"$MAGCAL,1,ACK,...*...\\r\\n")
    rb = magcal.device.check_readback(pkt, cal_line)  # ReadBack: ok, problems, values

Pure functions: thread safe. Lines from a device are untrusted: parse_line
and check_readback accept any bytes and report what is wrong.
"""
from __future__ import annotations

import ctypes as C
from dataclasses import dataclass, field
from typing import Any, Callable, List, Optional, Sequence, Tuple, Union

import numpy as np

# Set by the package when it has loaded the library (magcal/__init__.py).
_lib: Any = None
_check: Callable[[int], None] = lambda status: None

#: Longest line (bytes, without the newline) a receiver accepts.
LINE_MAX = 400
# A version-2 line (the roll correction): magcal::device::max_line_v2.
LINE_MAX_V2 = 800
_ID_CAP, _CRC_CAP = 33, 9

Bytes = Union[bytes, bytearray, memoryview, str]


def _bytes(data: Bytes) -> bytes:
    return data.encode() if isinstance(data, str) else bytes(data)


@dataclass(frozen=True)
class SetPacket:
    """A SET line: `line` the bytes to send (with its newline), `id` the
    calibration id it carries, `crc` its CRC (8 hex digits), the one the
    device's ACK names."""

    line: bytes
    id: str
    crc: str


@dataclass(frozen=True)
class DeviceMessage:
    """One line a device sent: `verb` ('ACK', 'NAK', 'CAL', ...) and the
    fields after it when `ok`; `error` says what is wrong otherwise.
    `magcal` is False for a line that is not a magcal message at all (the
    device's own output), which is not an error."""

    ok: bool
    magcal: bool
    verb: str = ""
    fields: Tuple[str, ...] = ()
    error: str = ""
    line: bytes = b""


@dataclass(frozen=True)
class ReadBack:
    """A read-back compared with what was sent: `ok` when the id, the packet
    CRC and the 11 numbers agree within float precision; `problems` names
    each difference; `values` the 11 numbers read back (NaN where unreadable)."""

    ok: bool
    problems: Tuple[str, ...]
    values: np.ndarray = field(compare=False)


def crc32(data: Bytes) -> int:
    """CRC-32 (IEEE 802.3) of bytes or of a str's UTF-8 bytes."""
    b = _bytes(data)
    return int(_lib.magcal_device_crc32(b, len(b)))


def crc16(data: Bytes) -> int:
    """CRC-16 as Adafruit_Sensor_Calibration computes it (CRC-16/MODBUS)."""
    b = _bytes(data)
    return int(_lib.magcal_device_crc16(b, len(b)))


def _K_b(calibration: Any) -> Tuple[np.ndarray, np.ndarray]:
    K = np.ascontiguousarray(calibration.K, dtype=np.float64).reshape(4)
    b = np.ascontiguousarray(calibration.b, dtype=np.float64).reshape(2)
    return K, b


def _dp(a: Optional[np.ndarray]) -> Any:
    return None if a is None else a.ctypes.data_as(C.POINTER(C.c_double))


def encode_set(calibration: Any, id: Optional[str] = None,
               azimuth_offset: Optional[Tuple[Sequence[float], Sequence[float]]] = None) -> SetPacket:
    """The SET line that stores `calibration` (anything with K (2x2) and b
    (2,), a magcal.Calibration, whose azimuth offset model (m, n) is sent
    when it has one) on a device. id: 1 to 32 of [A-Za-z0-9._-], default the
    calibration's own (CRC-32 of its numbers). azimuth_offset (m, n)
    overrides the calibration's. InvalidArgument names a bad value or id."""
    K, b = _K_b(calibration)
    off = azimuth_offset if azimuth_offset is not None else getattr(calibration, "azimuth_offset", None)
    mn = None if off is None else np.ascontiguousarray([off[0][0], off[0][1], off[1][0], off[1][1]], dtype=np.float64)
    need = C.c_size_t()
    line = C.create_string_buffer(LINE_MAX + 2)
    id_out, crc_out = C.create_string_buffer(_ID_CAP), C.create_string_buffer(_CRC_CAP)
    _check(_lib.magcal_device_encode_set(_dp(K), _dp(b), _dp(mn), None if id is None else id.encode(), line,
                                         len(line), C.byref(need), id_out, crc_out))
    return SetPacket(line.value, id_out.value.decode(), crc_out.value.decode())


def encode_calibration(calibration: Any, id: Optional[str] = None, version: int = 0,
                       device_version: int = 0) -> Tuple[SetPacket, int]:
    """The SET line of a magcal.Calibration with its roll correction (protocol
    version 2 when it has one, docs/device-protocol.md), and the version
    written. version 0: the core's choice for a device that speaks
    device_version (0 not known, 1 or 2); 1 leaves the correction out.
    InvalidArgument names a bad value, term or id."""
    need = C.c_size_t()
    line = C.create_string_buffer(LINE_MAX_V2 + 2)
    id_out, crc_out = C.create_string_buffer(_ID_CAP), C.create_string_buffer(_CRC_CAP)
    written = C.c_int()
    _check(_lib.magcal_device_encode_calibration(calibration._h, None if id is None else id.encode(), version,
                                                 device_version, line, len(line), C.byref(need), id_out, crc_out,
                                                 C.byref(written)))
    return SetPacket(line.value, id_out.value.decode(), crc_out.value.decode()), written.value


def fallback_after_nak(sent_version: int, device_version: int, code: str, correction_order: int) -> Tuple[bool, str]:
    """The core's rule after a NAK to a SET: (send it again in version 1?,
    the sentence telling the user the correction stays on the host)."""
    retry, need = C.c_int(), C.c_size_t()
    note = C.create_string_buffer(512)
    _check(_lib.magcal_device_fallback_after_nak(sent_version, device_version, code.encode(), correction_order,
                                                 C.byref(retry), note, len(note), C.byref(need)))
    return bool(retry.value), note.value.decode()


def encode_get() -> bytes:
    """The GET line (read-back request), with its newline."""
    buf = C.create_string_buffer(64)
    _check(_lib.magcal_device_encode_get(buf, len(buf), None))
    return buf.value


def parse_line(line: Bytes) -> DeviceMessage:
    """Reads one line a device sent (with or without CR LF); never raises
    for what the line holds."""
    b = _bytes(line)
    cap = 32
    starts, lengths, n = (C.c_size_t * cap)(), (C.c_size_t * cap)(), C.c_size_t()
    status = _lib.magcal_device_parse_line(b, len(b), starts, lengths, cap, C.byref(n))
    if status == 9:  # MAGCAL_PARSE_ERROR: a magcal line that is broken
        return DeviceMessage(False, True, error=_lib.magcal_last_error().decode("utf-8", "replace"), line=b)
    _check(status)
    if n.value == 0:
        return DeviceMessage(False, False, error="not a magcal message", line=b)
    parts = tuple(b[starts[i]:starts[i] + lengths[i]].decode("utf-8", "replace") for i in range(min(n.value, cap)))
    if n.value > cap:
        return DeviceMessage(False, True, error=f"{n.value} fields, more than any magcal message has", line=b)
    return DeviceMessage(True, True, parts[0], parts[1:], line=b)


def nak_meaning(code: str) -> Optional[str]:
    """What a NAK code ('CRC', 'FORMAT', 'VALUE', ...) means; None if unknown."""
    r = _lib.magcal_device_nak_meaning(code.encode())
    return None if r is None else str(r.decode())


def check_readback(sent: SetPacket, reply: Bytes) -> ReadBack:
    """Compares a device's CAL line with the SET packet that was sent."""
    r = _bytes(reply)
    matches, values, need = C.c_int(), np.empty(11), C.c_size_t()
    _check(_lib.magcal_device_check_readback(sent.line, len(sent.line), r, len(r), C.byref(matches), _dp(values),
                                             None, 0, C.byref(need)))
    buf = C.create_string_buffer(need.value)
    _check(_lib.magcal_device_check_readback(sent.line, len(sent.line), r, len(r), C.byref(matches), _dp(values),
                                             buf, need.value, C.byref(need)))
    problems: List[str] = [p for p in buf.value.decode("utf-8", "replace").split("\n") if p]
    return ReadBack(bool(matches.value), tuple(problems), values)


def encode_motioncal(calibration: Any, field_strength: Optional[float] = None) -> Tuple[bytes, float]:
    """MotionCal's 68-byte calibration packet for a calibration without an
    azimuth offset, and the rotation (degrees) of K = R S it leaves out.
    field_strength: default the calibration's output radius when known, else 1."""
    K, b = _K_b(calibration)
    off = getattr(calibration, "azimuth_offset", None)
    mn = None if off is None else np.ascontiguousarray([off[0][0], off[0][1], off[1][0], off[1][1]], dtype=np.float64)
    if field_strength is None:
        field_strength = getattr(calibration, "output_radius", None) or 1.0
    out, rot = C.create_string_buffer(68), C.c_double()
    _check(_lib.magcal_device_encode_motioncal(_dp(K), _dp(b), _dp(mn), float(field_strength), out, C.byref(rot)))
    return out.raw[:68], float(rot.value)
