"""A test rig's day over the C ABI: a fake device on a pseudo-terminal
streams a simulated capture, magcal.capture() records it with pyserial,
the calibration equals the native CLI's on the same capture, verify()
measures it against the true roll, and magcal.send() stores it on the
firmware's reference receiver (examples/firmware, on another
pseudo-terminal) and reads it back bit for bit.

Environment (ctest sets them; a test that needs one is skipped without it):
  MAGCAL_CLI       the native CLI (build/bin/magcal)
  MAGCAL_RECEIVER  the receiver in --pipe mode (build/tests/test_fw_receiver_double)
"""
import json
import os
import subprocess
import termios
import threading
import time

import numpy as np
import pytest

import magcal

serial = pytest.importorskip("serial", reason="pyserial is absent (apt-get install python3-serial): "
                                              "capture() and send() over a port are not tested")

CLI = os.environ.get("MAGCAL_CLI")
RECEIVER = os.environ.get("MAGCAL_RECEIVER")


def _raw(fd):
    import tty
    tty.setraw(fd)


class FakeDevice:
    """Writes `text` to the master side of a pty in chunks (a rig at a
    high baud rate), then keeps the port open without data."""

    def __init__(self, text, chunk=4096, baud=115200):
        self.master, self.slave = os.openpty()
        _raw(self.slave)
        self.path = os.ttyname(self.slave)
        self.text, self.chunk = text, chunk
        self.speed = getattr(termios, f"B{baud}")
        self.thread = threading.Thread(target=self._run, daemon=True)

    def _run(self):
        # pyserial flushes the input when it opens the port, just after it
        # sets the baud rate: write once that rate shows on the pty (and a
        # moment more), or bytes written earlier are lost.
        end = time.time() + 20
        while termios.tcgetattr(self.slave)[5] != self.speed and time.time() < end:
            time.sleep(0.01)
        time.sleep(0.3)
        for i in range(0, len(self.text), self.chunk):
            os.write(self.master, self.text[i:i + self.chunk])
            time.sleep(0.002)

    def __enter__(self):
        self.thread.start()
        return self

    def __exit__(self, *exc):
        self.thread.join(5)
        os.close(self.master)
        os.close(self.slave)


def _device_text(sim):
    """What the rig prints: a header, then azimuth,x,y per sample (repr:
    the shortest text that reads back as the same double)."""
    az = np.repeat(sim.sets.azimuth_deg, sim.sets.counts.astype(np.intp))
    rows = "".join(f"{a!r},{x!r},{y!r}\n" for a, (x, y) in zip(az.tolist(), sim.sets.xy.tolist()))
    return ("azimuth_deg,x,y\n" + rows).encode()


@pytest.fixture(scope="module")
def sim():
    return magcal.simulate(seed=11, noise=3, turns_per_azimuth=2)


@pytest.fixture(scope="module")
def captured(sim, tmp_path_factory):
    out = tmp_path_factory.mktemp("rig") / "session.json"
    text = _device_text(sim)
    with FakeDevice(text, baud=921600) as dev:
        res = magcal.capture(dev.path, out, idle_s=1.0, baudrate=921600)
    csv = out.with_suffix(".csv")
    csv.write_bytes(text)
    return res, out, csv


def test_capture_records_every_sample_bit_for_bit(sim, captured):
    res, out, _ = captured
    assert res.reason == "idle"
    assert res.rejected == []
    assert list(res.sets) == sim.sets.azimuth_deg.tolist()
    xy = np.concatenate([np.stack(res.sets[a][:2], axis=1) for a in res.sets])
    assert xy.shape == sim.sets.xy.shape == (8 * 2 * 360, 2)
    assert np.array_equal(xy, sim.sets.xy)
    # The session file is the Node CLI's format and reads back bit for bit.
    doc = json.loads(out.read_text())
    assert doc["schema"] == "magcal.session" and doc["version"] == 1
    assert doc["totalSamples"] == 5760 and [a["count"] for a in doc["azimuths"]] == [720] * 8
    assert doc["options"]["azimuthsDeg"] == sim.sets.azimuth_deg.tolist()
    assert doc["currentAzimuthDeg"] == 315.0 and doc["calibration"] is None
    back = magcal.read_session(out)
    for a, (x, y, t) in res.sets.items():
        assert np.array_equal(back[a][0], x) and np.array_equal(back[a][1], y) and np.array_equal(back[a][2], t)
        # No time column: the receive time, seconds since the epoch, non-decreasing.
        assert np.all(np.diff(t) >= 0) and abs(t[0] - time.time()) < 120


@pytest.mark.skipif(not CLI, reason="MAGCAL_CLI (build/bin/magcal) is not set")
def test_calibration_equals_the_cli_on_the_same_capture(captured):
    res, _, csv = captured
    cal = magcal.calibrate([(a, x, y) for a, (x, y, _) in res.sets.items()])
    cli = json.loads(subprocess.run([CLI, "calibrate", str(csv), "--json"], check=True, capture_output=True).stdout)
    assert cal.K.tolist() == cli["K"]
    assert cal.b.tolist() == cli["b"]
    assert cal.azimuth_offset is not None
    assert cal.azimuth_offset[0].tolist() == cli["azimuth_offset"]["m"]
    # And the session read back calibrates to the same numbers.
    back = magcal.read_session(captured[1])
    again = magcal.calibrate([(a, x, y) for a, (x, y, _) in back.items()])
    assert again.K.tolist() == cli["K"] and again.b.tolist() == cli["b"]


def test_calibration_is_close_to_the_truth_and_verifies(sim, captured):
    res = captured[0]
    cal = magcal.calibrate([(a, x, y) for a, (x, y, _) in res.sets.items()])
    assert np.abs(cal.b - sim.truth["b"]).max() < 5  # counts, on a field of 2000
    x = np.concatenate([res.sets[a][0] for a in res.sets])
    y = np.concatenate([res.sets[a][1] for a in res.sets])
    az = np.repeat(list(res.sets), [res.sets[a][0].size for a in res.sets])
    v = magcal.verify(cal, x, y, sim.true_roll_deg, azimuth_deg=az)
    assert v.field("samples") == 5760
    assert v.field("overall.rms_deg") < 0.5  # degrees: the calibrated roll against the carrier's
    assert v.field("azimuths") == 8


def test_capture_by_azimuth_list_and_calibrate(sim, tmp_path):
    # A device without an azimuth column: the host steps through its list.
    rows = "".join(f"{x!r},{y!r}\n" for x, y in sim.sets.xy.tolist()).encode()
    with FakeDevice(rows) as dev:
        res = magcal.capture(dev.path, tmp_path / "s.json", azimuths=sim.sets.azimuth_deg.tolist(),
                             samples_per_azimuth=720, idle_s=5.0, calibrate=True)
    assert res.reason == "complete"
    assert [res.sets[a][0].size for a in res.sets] == [720] * 8
    ref = magcal.calibrate(sim.sets)
    assert res.calibration is not None and np.array_equal(res.calibration.K, ref.K)
    doc = json.loads((tmp_path / "s.json").read_text())
    assert doc["calibration"]["K"] == ref.K.tolist() and doc["calibrationCurrent"] is True


def test_capture_parser_options_pick_columns(tmp_path):
    text = b"t_s;mx;my;heading\n" + b"".join(f"{i * 0.01!r};{1000 + i};{-5 - i};90\n".encode() for i in range(50))
    with FakeDevice(text) as dev:
        res = magcal.capture(dev.path, x="mx", y="my", azimuth="heading", time="t_s", delimiter=";", idle_s=0.8)
    x, y, t = res.sets[90.0]
    assert x.tolist() == [1000.0 + i for i in range(50)] and y[-1] == -54.0
    assert t.tolist() == [i * 0.01 for i in range(50)]  # the time column, not the receive time


class Receiver:
    """The firmware's reference receiver behind a pty (its stdin/stdout on
    the master side), as a device on a serial port."""

    def __init__(self, path):
        self.master, self.slave = os.openpty()
        _raw(self.slave)
        self.path = os.ttyname(self.slave)
        self.proc = subprocess.Popen([path, "--pipe"], stdin=self.master, stdout=self.master)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.proc.kill()
        self.proc.wait()
        os.close(self.master)
        os.close(self.slave)


@pytest.mark.skipif(not RECEIVER, reason="MAGCAL_RECEIVER (test_fw_receiver_double) is not set")
def test_send_to_the_firmware_receiver_and_read_back_bit_for_bit(captured):
    res = captured[0]
    cal = magcal.calibrate([(a, x, y) for a, (x, y, _) in res.sets.items()])
    with Receiver(RECEIVER) as rx:
        r = magcal.send(rx.path, cal, timeout_s=5)
    assert r.ok, r.message
    assert r.stage == "readback" and r.code is None
    pkt = magcal.device.encode_set(cal)
    assert r.sent == pkt.line and r.id == pkt.id == magcal.device.encode_set(cal).id and r.crc == pkt.crc
    m, n = cal.azimuth_offset
    want = np.concatenate([cal.K.ravel(), cal.b, [1.0], m, n])
    assert r.readback is not None and np.array_equal(r.readback.values, want)  # a double receiver: every bit


@pytest.mark.skipif(not RECEIVER, reason="MAGCAL_RECEIVER (test_fw_receiver_double) is not set")
def test_the_receiver_refuses_a_changed_line_with_nak_crc():
    cal = magcal.Calibration.create([[1.0, 0.0], [0.0, 1.25]], [10.0, -20.0])
    line = magcal.device.encode_set(cal, id="rig-7").line.replace(b"1.25", b"1.26")
    with Receiver(RECEIVER) as rx, serial.Serial(rx.path, 115200, timeout=2) as port:
        port.write(line)
        reply = port.readline()
        nak = magcal.device.parse_line(reply)
        port.write(magcal.device.encode_get())
        empty = magcal.device.parse_line(port.readline())
    assert nak.ok and nak.verb == "NAK" and nak.fields == ("CRC",)
    assert empty.verb == "NAK" and empty.fields == ("EMPTY",)  # nothing was stored


def test_send_to_a_silent_device_times_out():
    master, slave = os.openpty()
    _raw(slave)
    try:
        cal = magcal.Calibration.create([[1.0, 0.0], [0.0, 1.0]], [0.0, 0.0])
        t0 = time.time()
        r = magcal.send(os.ttyname(slave), cal, timeout_s=0.3)
        assert not r.ok and r.code == "TIMEOUT" and r.stage == "sent"
        assert 0.25 < time.time() - t0 < 3
        assert os.read(master, 4096) == r.sent  # what the device got: the SET line
    finally:
        os.close(master)
        os.close(slave)


def test_send_refuses_a_bad_id_before_writing():
    cal = magcal.Calibration.create([[1.0, 0.0], [0.0, 1.0]], [0.0, 0.0])
    with pytest.raises(magcal.MagcalError, match="calibration id must be 1 to 32"):
        magcal.device.encode_set(cal, id="bad id!")
