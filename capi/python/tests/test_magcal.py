"""pytest suite of the installed magcal wheel (run by capi/python/build_and_test.sh)."""
import os
import time

import numpy as np
import pytest

import magcal

K_TRUE = np.array([[1.05, 0.03], [0.03, 0.95]])
B_TRUE = np.array([120.0, -40.0])


def simulate(n_per_set=720, noise=1.0, seed=1, azimuths=range(0, 360, 45)):
    """Samples m = K^-1 h + b of a circle of radius 500 (same ellipse at every azimuth)."""
    rng = np.random.default_rng(seed)
    sets = []
    for az in azimuths:
        t = np.linspace(0, 2 * np.pi, n_per_set, endpoint=False)
        h = np.stack([np.cos(t), np.sin(t)]) * 500
        m = np.linalg.solve(K_TRUE, h).T + B_TRUE + rng.normal(0, noise, (n_per_set, 2))
        sets.append((float(az), m[:, 0], m[:, 1]))
    return sets


def test_the_wheel_carries_its_library():
    assert os.path.exists(os.path.join(os.path.dirname(magcal.__file__), "libmagcal.so"))
    assert "site-packages" in magcal.__file__
    assert magcal.version() == "0.2.0"


def test_calibrate_recovers_b_and_the_shape_of_K():
    cal = magcal.calibrate(simulate())
    assert np.abs(cal.b - B_TRUE).max() < 0.2
    # K up to the output radius: the same shape as K_TRUE.
    ratio = cal.K / K_TRUE
    assert np.abs(ratio - ratio.mean()).max() < 2e-3
    assert cal.grade == "A"
    xy, roll = cal.apply(*simulate(n_per_set=360, noise=0.0, azimuths=[0])[0][1:])
    r = np.hypot(xy[:, 0], xy[:, 1])
    assert r.std() / r.mean() < 1e-3
    assert roll.shape == (360,) and np.all(np.abs(roll) <= 180)


def test_dict_and_list_inputs_agree_and_json_round_trips():
    sets = simulate()
    a = magcal.calibrate(sets)
    b = magcal.calibrate({az: (x, y) for az, x, y in sets})
    assert np.array_equal(a.K, b.K) and np.array_equal(a.b, b.b)
    back = magcal.Calibration.from_json(a.to_json())
    assert np.array_equal(back.K, a.K) and np.array_equal(back.b, a.b)
    assert '"schema": "magcal.calibration"' in a.report_json


def test_status_names_as_exceptions():
    with pytest.raises(magcal.TooFewSamples) as e:
        magcal.calibrate([])
    assert e.value.code == "TOO_FEW_SAMPLES" and isinstance(e.value, magcal.MagcalError)
    x = np.full(100, np.nan)
    with pytest.raises(magcal.NonFinite):
        magcal.calibrate([(0, x, x)])
    with pytest.raises(magcal.SizeMismatch):
        magcal.calibrate([(0, np.zeros(10), np.zeros(11))])
    with pytest.raises(magcal.InvalidArgument):
        magcal.calibrate(simulate(), method="best")
    with pytest.raises(magcal.SchemaError):
        magcal.Calibration.from_json('{"schema": "other"}')
    with pytest.raises(magcal.Singular):
        magcal.Calibration.create([[1, 2], [2, 4]], [0, 0])


def test_parser_reads_text_and_groups_by_azimuth():
    sets = simulate(n_per_set=200)
    lines = ["azimuth_deg,x,y"] + [f"{az:g},{x!r},{y!r}" for az, xs, ys in sets for x, y in zip(xs, ys)]
    lines.insert(5, "not,a,number")
    p = magcal.parse(("\n".join(lines) + "\n").encode())
    assert p["x"].size == 8 * 200 and p["rejected"] == 1 and p["lines"] == len(lines)
    grouped = magcal.group_by_azimuth(p)
    assert list(grouped) == [float(s[0]) for s in sets]
    assert np.array_equal(grouped[45.0][0], sets[1][1])  # repr() digits parse back exactly
    assert np.array_equal(magcal.calibrate(grouped).K, magcal.calibrate(sets).K)


def test_tracker_follows_a_drifting_centre():
    cal = magcal.calibrate(simulate())
    t = np.linspace(0, 40 * np.pi, 20 * 720)  # 20 turns
    drift = np.stack([np.linspace(0, 30, t.size), np.zeros(t.size)])
    h = np.stack([np.cos(t), np.sin(t)]) * 500
    m = (np.linalg.solve(K_TRUE, h + drift)).T + B_TRUE
    truth = np.degrees(np.arctan2(np.sin(t), np.cos(t)))
    fixed = cal.apply(m[:, 0], m[:, 1])[1]
    with cal.tracker() as tr:
        tracked = tr.push(m[:, 0], m[:, 1])
    err = lambda r: np.abs((r - truth + 180) % 360 - 180)[-720:].max()
    assert err(tracked) < err(fixed) / 3, (err(tracked), err(fixed))


def test_one_million_samples_without_python_loops():
    sets = simulate(n_per_set=125_000, noise=2.0)  # 8 x 125,000 = 1 M samples
    t0 = time.perf_counter()
    cal = magcal.calibrate(sets)
    dt = time.perf_counter() - t0
    print(f"\ncalibrate 1,000,000 samples: {dt:.3f} s")
    assert np.abs(cal.b - B_TRUE).max() < 0.1
