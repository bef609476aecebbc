"""A consumer that `mypy --strict` must accept against the installed
package (test_typing.py runs it): the package's public API is typed."""
import numpy as np

import magcal


def calibrate_and_send(port: str) -> bool:
    sim: magcal.Simulation = magcal.simulate(seed=1, noise=2.0)
    cal: magcal.Calibration = magcal.calibrate(sim.sets, method="joint")
    xy, roll = cal.apply(sim.sets.xy[:, 0], sim.sets.xy[:, 1])
    rms: float = float(np.sqrt(np.mean(np.square(roll))))
    pkt: magcal.device.SetPacket = magcal.device.encode_set(cal)
    msg: magcal.device.DeviceMessage = magcal.device.parse_line(pkt.line)
    parsed = magcal.parse(b"x,y\n1,2\n", delimiter=",")
    res: magcal.SendResult = magcal.send(port, cal, timeout_s=1.0)
    cap: magcal.CaptureResult = magcal.capture(port, None, idle_s=1.0, x="mx")
    return res.ok and msg.magcal and rms >= 0 and len(parsed) > 0 and cap.reason != "" and magcal.version() != ""
