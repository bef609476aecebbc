"""magcal.device against tests/data/device-protocol.golden: the Python
package sends the bytes the JS encoder and the C ABI send."""
import os

import numpy as np
import pytest

import magcal

GOLDEN = os.path.join(os.path.dirname(__file__), "..", "..", "..", "tests", "data", "device-protocol.golden")


def _cases():
    if not os.path.exists(GOLDEN):
        pytest.skip(f"{GOLDEN} is not here (an sdist without the repository's test data)")
    cases, cur = [], None
    with open(GOLDEN) as f:
        for line in f:
            tag, _, rest = line.rstrip("\n").partition(" ")
            if tag == "case":
                cur = {"name": rest}
                cases.append(cur)
            elif tag in ("values", "tx", "rx", "get", "motioncal", "fallback") and cur is not None:
                cur[tag] = rest
    return cases


@pytest.mark.parametrize("case", ["plain", "offset"])
def test_set_line_is_the_golden_one(case):
    c = next(c for c in _cases() if c["name"] == case)
    v = [float(t) for t in c["values"].split()]
    cal = magcal.Calibration.create(np.array(v[:4]).reshape(2, 2), v[4:6])
    gold_id = c["tx"].split(",")[3]
    off = (v[7:9], v[9:11]) if v[6] else None
    pkt = magcal.device.encode_set(cal, id=None if gold_id == "51C407BF" else gold_id, azimuth_offset=off)
    assert pkt.line == (c["tx"] + "\n").encode()
    assert pkt.id == gold_id and pkt.crc == c["tx"][-8:]
    ack = magcal.device.parse_line(c["rx"])
    assert ack.ok and ack.verb == "ACK" and ack.fields == (pkt.id, pkt.crc)
    assert magcal.device.encode_get() == (c["get"] + "\n").encode()
    if "motioncal" in c:
        strength, hexbytes = c["motioncal"].split()
        pkt68, rot = magcal.device.encode_motioncal(cal, float(strength))
        assert pkt68.hex() == hexbytes and abs(rot) < 90


def test_readback_mismatch_names_the_field():
    cal = magcal.Calibration.create([[1.0, 0.0], [0.0, 2.0]], [3.0, 4.0])
    pkt = magcal.device.encode_set(cal, id="x")
    body = f"MAGCAL,1,CAL,x,{pkt.crc},1,0,0,2,3,4.5,0,0,0,0,0"
    line = f"${body}*{magcal.device.crc32(body):08X}"
    rb = magcal.device.check_readback(pkt, line)
    assert not rb.ok and rb.problems == ("b1 read back 4.5, sent 4",)
    assert rb.values.tolist() == [1, 0, 0, 2, 3, 4.5, 0, 0, 0, 0, 0]
    good = magcal.device.check_readback(pkt, f"$MAGCAL,1,CAL,x,{pkt.crc},1,0,0,2,3,4,0,0,0,0,0*"
                                        f"{magcal.device.crc32(f'MAGCAL,1,CAL,x,{pkt.crc},1,0,0,2,3,4,0,0,0,0,0'):08X}")
    assert good.ok and good.problems == ()


def test_untrusted_lines_never_raise():
    for junk in (b"", b"$", b"$MAGCAL,", b"$MAGCAL,1,ACK*", b"\xff\xfe$MAGCAL", b"$MAGCAL," + b"9" * 5000,
                 b"$MAGCAL,1,ACK,a,b*ZZZZZZZZ"):
        m = magcal.device.parse_line(junk)
        assert not m.ok
    assert magcal.device.parse_line(b"$MAGCAL,3,ACK*" + f"{magcal.device.crc32('MAGCAL,3,ACK'):08X}".encode()).error \
        .endswith("protocol version 3, expected 1 or 2")
    assert magcal.device.parse_line(b"$MAGCAL,2,ACK*" + f"{magcal.device.crc32('MAGCAL,2,ACK'):08X}".encode()).ok
    assert magcal.device.nak_meaning("EMPTY") == "the device holds no calibration"
    assert magcal.device.nak_meaning("WHAT") is None


def test_bad_calibration_values_are_named():
    with pytest.raises(magcal.MagcalError, match="singular"):
        magcal.device.encode_set(magcal.Calibration.create([[1.0, 2.0], [2.0, 4.0 + 1e-300]], [0, 0]))


def test_version_2_line_and_the_fallback_rule_are_the_cores():
    c = next(c for c in _cases() if c["name"] == "correction")
    cal = magcal.Calibration.from_json(_json_of(c))
    gold_id = c["tx"].split(",")[3]
    pkt, version = magcal.device.encode_calibration(cal, id=gold_id)
    assert version == 2 and pkt.line == (c["tx"] + "\n").encode()
    v1, version = magcal.device.encode_calibration(cal, id=gold_id, version=1)
    assert version == 1 and v1.line == (c["fallback"] + "\n").encode()
    assert magcal.device.encode_calibration(cal, id=gold_id, device_version=1)[1] == 1
    retry, note = magcal.device.fallback_after_nak(2, 0, "VERSION", 3)
    assert retry and "stays on the host" in note
    assert magcal.device.fallback_after_nak(2, 2, "FORMAT", 3) == (False, "")
    assert magcal.device.fallback_after_nak(2, 0, "CRC", 3) == (False, "")


def _json_of(c):
    """The golden correction case as calibration JSON (schema v2)."""
    import json
    v = [float(t) for t in c["values"].split()]
    order = int(v[11])
    terms = v[13:]
    return json.dumps({"schema": "magcal.calibration", "version": 2, "K": [v[0:2], v[2:4]], "b": v[4:6],
                       "azimuth_offset": {"m": v[7:9], "n": v[9:11]},
                       "correction": {"order": order, "constant_deg": v[12], "sin_deg": terms[0::2],
                                      "cos_deg": terms[1::2]}})


class _V1Device:
    """A serial port whose device speaks protocol version 1 only (as the
    reference receiver built with MAGCAL_FW_PROTOCOL=1 answers)."""

    def __init__(self):
        self.written, self.out, self.stored = [], bytearray(), None
        self.timeout = 0.1

    def write(self, b):
        self.written.append(bytes(b))
        for line in bytes(b).splitlines():
            m = magcal.device.parse_line(line)
            if m.ok and not line.startswith(b"$MAGCAL,1,"):
                self._reply("MAGCAL,1,NAK,VERSION")
            elif m.ok and m.verb == "SET":
                self.stored = (m.fields, line[-8:].decode())
                self._reply(f"MAGCAL,1,ACK,{m.fields[0]},{self.stored[1]}")
            elif m.ok and m.verb == "GET":
                self._reply(f"MAGCAL,1,CAL,{self.stored[0][0]},{self.stored[1]}," + ",".join(self.stored[0][1:]))

    def _reply(self, body):
        self.out += f"${body}*{magcal.device.crc32(body.encode()):08X}\n".encode()

    def read(self, n=1):
        b, self.out = bytes(self.out[:n]), self.out[n:]
        return b

    @property
    def in_waiting(self):
        return len(self.out)

    def flush(self):
        pass


def test_send_falls_back_to_version_1_and_says_the_correction_stays_on_the_host():
    c = next(c for c in _cases() if c["name"] == "correction")
    cal = magcal.Calibration.from_json(_json_of(c))
    port = _V1Device()
    r = magcal.send(port, cal, id="rig-7.v2", timeout_s=2)
    assert r.ok, r.message
    assert r.version == 1 and "stays on the host" in r.fallback
    assert port.written[0] == (c["tx"] + "\n").encode() and port.written[1] == (c["fallback"] + "\n").encode()
    assert "read back equal (11 values" in r.message
