#!/usr/bin/env python3
"""magcal send over a pseudo-terminal: socat joins a pty to the firmware's
reference receiver (examples/firmware, test_receiver --pipe), the CLI sends
a calibration with a roll correction (tests/data/verify-cal-corrected.json)
and this script reads the device's calibration back itself.

  test_send.py CLI RECEIVER CALIBRATION v2|v1

v2: a version-2 receiver stores the correction; the read-back (GET, sent by
this script) holds every number of the JSON bit for bit (%.17g of a double).
v1: a version-1 receiver (MAGCAL_FW_PROTOCOL=1) answers NAK,VERSION to the
version-2 line; magcal send falls back to version 1 and says the correction
stays on the host; the device holds K, b and the offset, no correction.
Exit 0 when every check holds.
"""
import json
import os
import select
import shutil
import subprocess
import sys
import tempfile
import time
import zlib


def fail(msg):
    print(f"test_send: FAIL: {msg}", file=sys.stderr)
    sys.exit(1)


def frame(body):
    return f"${body}*{zlib.crc32(body.encode()):08X}\n"


def read_line(fd, timeout_s):
    """The next line starting with $MAGCAL from the pty, or None."""
    buf = b""
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        r, _, _ = select.select([fd], [], [], max(0.0, end - time.monotonic()))
        if not r:
            break
        buf += os.read(fd, 4096)
        while b"\n" in buf:
            line, buf = buf.split(b"\n", 1)
            if line.startswith(b"$MAGCAL,"):
                return line.decode()
    return None


def expected_numbers(cal, with_correction):
    K, b = cal["K"], cal["b"]
    off = cal.get("azimuth_offset")
    v = [K[0][0], K[0][1], K[1][0], K[1][1], b[0], b[1], 1 if off else 0]
    v += [off["m"][0], off["m"][1], off["n"][0], off["n"][1]] if off else [0, 0, 0, 0]
    c = cal.get("correction")
    if with_correction and c and c["order"] > 0:
        v += [c["order"], c["constant_deg"]]
        for s, co in zip(c["sin_deg"], c["cos_deg"]):
            v += [s, co]
    return v


def main():
    if len(sys.argv) != 5 or sys.argv[4] not in ("v1", "v2"):
        print(__doc__, file=sys.stderr)
        return 2
    cli, receiver, cal_path, mode = sys.argv[1:]
    if not shutil.which("socat"):
        print("test_send: socat not installed (apt-get install socat); skipped")
        return 77
    cal = json.load(open(cal_path))
    work = tempfile.mkdtemp(prefix="magcal-send-")
    link = os.path.join(work, "tty")
    socat = subprocess.Popen(["socat", f"pty,raw,echo=0,link={link}", f"EXEC:{receiver} --pipe"],
                             stderr=subprocess.DEVNULL)
    try:
        for _ in range(200):
            if os.path.exists(link):
                break
            time.sleep(0.05)
        else:
            fail("socat made no pty")
        r = subprocess.run([cli, "send", "--port", link, "--calibration", cal_path, "--timeout", "5000"],
                           capture_output=True, text=True, timeout=60)
        out = r.stdout + r.stderr
        if r.returncode != 0:
            fail(f"magcal send exited {r.returncode}: {out.strip()}")
        order = cal["correction"]["order"]
        if mode == "v2":
            want = f"read back equal ({11 + 2 + 2 * order} values"
            if want not in out or "version 1" in out:
                fail(f"expected '{want}' and no fallback: {out.strip()}")
        else:
            for want in ("speaks protocol version 1 only (NAK VERSION to version 2)", f"roll correction (order {order})",
                         "stays on the host", "read back equal (11 values"):
                if want not in out:
                    fail(f"expected '{want}': {out.strip()}")
        # The device's calibration, read back by this script, number for number.
        fd = os.open(link, os.O_RDWR | os.O_NOCTTY)
        os.write(fd, frame("MAGCAL,1,GET").encode())
        line = read_line(fd, 5)
        os.close(fd)
        if line is None:
            fail("no answer to GET")
        body = line[1:line.rindex("*")]
        if f"{zlib.crc32(body.encode()):08X}" != line[-8:]:
            fail(f"read-back CRC: {line}")
        parts = body.split(",")
        version = "2" if mode == "v2" else "1"
        if parts[1] != version or parts[2] != "CAL":
            fail(f"expected a version-{version} CAL: {line}")
        got = [float(x) for x in parts[5:]]
        want = [float(x) for x in expected_numbers(cal, mode == "v2")]
        if got != want:
            fail(f"read back {got}, the JSON holds {want}")
        print(f"test_send {mode}: {out.strip()}; read back {len(got)} numbers bit for bit")
        return 0
    finally:
        socat.terminate()
        socat.wait(timeout=10)
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
