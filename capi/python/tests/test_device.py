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
            elif tag in ("values", "tx", "rx", "get", "motioncal") and cur is not None:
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
    assert magcal.device.parse_line(b"$MAGCAL,2,ACK*" + f"{magcal.device.crc32('MAGCAL,2,ACK'):08X}".encode()).error \
        .endswith("protocol version 2, expected 1")
    assert magcal.device.nak_meaning("EMPTY") == "the device holds no calibration"
    assert magcal.device.nak_meaning("WHAT") is None


def test_bad_calibration_values_are_named():
    with pytest.raises(magcal.MagcalError, match="singular"):
        magcal.device.encode_set(magcal.Calibration.create([[1.0, 2.0], [2.0, 4.0 + 1e-300]], [0, 0]))
