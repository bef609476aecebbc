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
    from importlib.metadata import version
    # The wheel is versioned as the library it carries; the distribution is
    # magcal-roll (magcal on PyPI is another project), the import name magcal.
    assert magcal.version() == version("magcal-roll") == magcal.__version__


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


# ---- the parse path: read/parse -> columns -> SampleSets -> calibrate ------
DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..", "examples", "data")
BUNDLED = ["capture.csv", "rig-session.csv", "labelled-keyvalue.txt", "motioncal-raw.txt"]
SAMPLE = np.dtype([("x", "f8"), ("y", "f8"), ("azimuth_deg", "f8"), ("t", "f8"), ("line", "u8")])


def previous_parse(data):
    """The package's earlier path, kept here as the reference: the 40-byte
    magcal_sample records through magcal_parser_take_labelled, split into
    columns by NumPy."""
    lib, C = magcal._lib, magcal._abi.C
    lib.magcal_parser_take_labelled.argtypes = [C.c_void_p, C.c_void_p, C.c_void_p, C.c_size_t,
                                                C.POINTER(C.c_size_t)]
    p = C.c_void_p()
    assert lib.magcal_parser_create(None, C.byref(p)) == 0
    parts, labels = [], []
    try:
        assert lib.magcal_parser_feed(p, data, len(data)) == 0
        assert lib.magcal_parser_finish(p) == 0
        n = lib.magcal_parser_pending(p)
        buf, lab, got = np.empty(n, dtype=SAMPLE), np.empty(n, dtype=np.int32), C.c_size_t()
        if n:
            assert lib.magcal_parser_take_labelled(p, buf.ctypes.data, lab.ctypes.data, n, C.byref(got)) == 0
        parts = buf[:got.value]
        labels = lab[:got.value]
    finally:
        lib.magcal_parser_free(p)
    return parts, labels


def loop_grouping(s, labels, names):
    """The CLI's grouping written as a Python loop over samples (the reference)."""
    groups = {}
    for x, y, az, lab in zip(s["x"], s["y"], s["azimuth_deg"], labels):
        key = names[lab] if lab >= 0 else (0.0 if np.isnan(az) else float(az))
        groups.setdefault(key, ([], []))
        groups[key][0].append(x), groups[key][1].append(y)
    return {k: (np.array(x), np.array(y)) for k, (x, y) in groups.items()}


@pytest.mark.parametrize("name", BUNDLED)
def test_new_path_equals_previous_path_to_the_last_digit(name):
    path = os.path.join(DATA, name)
    data = open(path, "rb").read()
    ref, ref_labels = previous_parse(data)
    for p in (magcal.read(path), magcal.parse(data), magcal.read(open(path, "rb"))):
        assert p["xy"].shape == (ref.size, 2) and p["xy"].flags.c_contiguous
        assert np.array_equal(p["x"], ref["x"]) and np.array_equal(p["y"], ref["y"])
        assert np.array_equal(p["azimuth_deg"], ref["azimuth_deg"], equal_nan=True)
        assert np.array_equal(p["t"], ref["t"], equal_nan=True)
        assert np.array_equal(p["line"], ref["line"]) and np.array_equal(p["label"], ref_labels)
    sets = magcal.group_by_azimuth(p)
    expected = loop_grouping(ref, ref_labels, p["labels"])
    assert list(sets) == list(expected)
    for k in expected:
        assert np.array_equal(sets[k][0], expected[k][0]) and np.array_equal(sets[k][1], expected[k][1])
    new, old = magcal.calibrate(sets), magcal.calibrate(expected)  # label keys: sets of unknown azimuth
    assert np.array_equal(new.K, old.K) and np.array_equal(new.b, old.b)
    assert new.report_json == old.report_json  # every digit of every figure in the report


def test_the_bundled_capture_gives_the_native_clis_calibration():
    cal = magcal.calibrate(magcal.group_by_azimuth(magcal.read(os.path.join(DATA, "capture.csv"))))
    # magcal calibrate examples/data/capture.csv --json (K and b as printed with 17 digits)
    assert cal.K.tolist() == [[0.9367103250187293, -0.11181964392316339], [-0.1118196439231634, 1.0809143507058687]]
    assert cal.b.tolist() == [1499.5636748034565, -899.3794698349446]


def test_grouping_interleaved_nan_and_labelled_azimuths():
    text = "azimuth_deg,x,y\n0,1,2\n90,3,4\n0,5,6\n90,9,10\n-0,11,12\n"
    sets = magcal.group_by_azimuth(magcal.parse(text))
    assert list(sets) == [0.0, 90.0]  # -0 joins azimuth 0; sets in order of first appearance
    assert sets[0.0][0].tolist() == [1, 5, 11] and sets[90.0][1].tolist() == [4, 10]
    assert sets.counts.tolist() == [3, 2] and sets.xy.flags.c_contiguous
    no_azimuth = magcal.parse("1,2\n3,4\n")
    assert np.isnan(no_azimuth["azimuth_deg"]).all()
    assert list(magcal.group_by_azimuth(no_azimuth)) == [0.0]  # unknown azimuth: one set at 0, as the CLI
    lab = magcal.parse("heading: north mx: 1 my: 2\nheading: east mx: 3 my: 4\nheading: north mx: 5 my: 6\n")
    assert lab["labels"] == ["north", "east"] and lab["label"].tolist() == [0, 1, 0]
    sets = magcal.group_by_azimuth(lab)
    assert list(sets) == ["north", "east"] and sets["north"][0].tolist() == [1, 5]
    assert np.isnan(sets.azimuth_deg).all()
    empty = magcal.group_by_azimuth(magcal.parse(b""))
    assert len(empty) == 0
    with pytest.raises(magcal.TooFewSamples):
        magcal.calibrate(empty)


def test_grouping_is_the_librarys_with_its_cap_and_message():
    n = 10_001  # one more distinct azimuth than the core's cap on sets
    text = "azimuth_deg,x,y\n" + "".join(f"{i},{i},1\n" for i in range(n))
    with pytest.raises(magcal.LimitExceeded,
                       match=r"line 10002: more than 10000 distinct azimuths \(the cap on sets\)"):
        magcal.group_by_azimuth(magcal.parse(text))
    assert len(magcal.group_by_azimuth(magcal.parse(text[:text.index("\n10000,")]))) == 10_000


def test_split_turns_gives_the_clis_turns_and_calibration():
    import json
    import subprocess
    path = os.path.join(DATA, "motioncal-raw.txt")
    sets = magcal.split_turns(magcal.read(path))
    assert list(sets)[:2] == ["turn 1", "turn 2"] and np.isnan(sets.azimuth_deg).all()
    cal = magcal.calibrate(sets)
    assert "method joint" in cal.report_text and "predicted" in cal.report_text
    cli = os.environ.get("MAGCAL_NATIVE_CLI")
    if not cli:
        pytest.skip("MAGCAL_NATIVE_CLI not set")
    out = subprocess.run([cli, "calibrate", path, "--sets", "turns", "--json"], capture_output=True, text=True,
                         check=True)
    doc = json.loads(out.stdout)
    assert [a["samples"] for a in doc["report"]["azimuths"]] == sets.counts.tolist()
    assert [a["label"] for a in doc["report"]["azimuths"]] == list(sets)
    assert cal.K.tolist() == doc["K"] and cal.b.tolist() == doc["b"]


def test_status_names_are_the_librarys():
    assert magcal.STATUS_NAMES[0] == "OK" and magcal.STATUS_NAMES[-1] == "INTERNAL"
    assert all(magcal._lib.magcal_status_string(i).decode() == name for i, name in enumerate(magcal.STATUS_NAMES))
    assert magcal._lib.magcal_status_string(len(magcal.STATUS_NAMES)).decode() == "UNKNOWN"
    assert magcal.TooFewSamples.code == "TOO_FEW_SAMPLES" and issubclass(magcal.Internal, magcal.MagcalError)


def test_a_stream_without_a_size_grows_its_columns_and_keeps_every_sample():
    import io
    n = 100_000  # more than the 65,536 samples a stream of unknown size starts with
    text = "".join(f"{i % 8 * 45},{i},{-i}\n" for i in range(n)).encode()
    p = magcal.read(io.BytesIO(text), time=False, line=False)
    assert "t" not in p and "line" not in p
    assert p["x"].size == n and p["x"][-1] == n - 1 and p["y"][12345] == -12345
    sets = magcal.group_by_azimuth(p)
    assert list(sets) == [float(a) for a in range(0, 360, 45)]
    assert sets[45.0][0][:3].tolist() == [1, 9, 17]


def test_rejected_lines_are_reported_with_their_status():
    p = magcal.parse("azimuth_deg,x,y\n0,1,2\n0,oops,3\n0,4,5\n")
    assert p["rejected"] == 1 and p["x"].tolist() == [1, 4]
    (line, code, message), = p["errors"]
    assert line == 3 and code == "PARSE_ERROR" and "'oops'" in message
    with pytest.raises(magcal.InvalidArgument, match="binary file"):
        magcal.read(open(os.path.join(DATA, "capture.csv")))  # text mode


def test_parse_group_calibrate_make_no_python_call_per_sample():
    import cProfile
    import pstats
    sets = simulate(n_per_set=25_000)  # 200,000 samples, 8.2 MB: 126 blocks of 64 KiB
    text = "".join(f"{az:g},{x!r},{y!r}\n" for az, xs, ys in sets for x, y in zip(xs, ys)).encode()
    blocks = len(text) // (1 << 16) + 1
    prof = cProfile.Profile()
    prof.enable()
    cal = magcal.calibrate(magcal.group_by_azimuth(magcal.parse(text)))
    prof.disable()
    calls = pstats.Stats(prof).total_calls
    # A few calls per 64 KiB block and per set; one per sample would be 200,000.
    assert calls < 30 * blocks + 400, (calls, blocks)  # 2,208 for 126 blocks when written
    assert np.abs(cal.b - B_TRUE).max() < 0.2


# ---- options by name, report fields by name (the ABI that grows) ---------
def capture_sets():
    return magcal.group_by_azimuth(magcal.read(os.path.join(DATA, "capture.csv")))


def test_options_by_name_reach_the_library():
    import json
    sets = simulate()
    cal = magcal.calibrate(sets, method="mse", fit="taubin", min_coverage_deg=180, reject_outliers=False,
                           max_iterations=7)
    o = json.loads(cal.report_json)["options"]  # what the library calibrated with
    assert (o["method"], o["fit"], o["min_coverage_deg"], o["reject_outliers"], o["max_iterations"]) == \
        ("mse", "taubin", 180, False, 7)
    assert o["k_form"] == "symmetric"  # the rest: the library's defaults
    doc = json.loads(magcal.calibrate(sets, document=True, bias="harmonic").report_json)["options"]
    assert (doc["method"], doc["fit"], doc["k_form"], doc["bias"]) == ("mse", "lsq", "document", "harmonic")
    # A choice by number and numpy scalars are taken as the library's numbers.
    again = magcal.calibrate(sets, method=0, fit="taubin", min_coverage_deg=np.float64(180),
                             reject_outliers=np.bool_(False), max_iterations=np.int64(7))
    assert again.report_json == cal.report_json
    listed = magcal.options()
    assert listed["method"] == ("joint", 0.0, 2.0, {"mse": 0, "traditional": 1, "joint": 2})
    assert listed["min_coverage_deg"][1:3] == (0.0, 360.0) and len(listed) == 16
    assert magcal.options("document")["k_form"][0] == "document"
    assert magcal.options("tracker")["method"][3] == {"kalman": 0, "window": 1}


def test_unknown_options_and_bad_values_name_the_option():
    sets = simulate(n_per_set=100)
    with pytest.raises(magcal.InvalidArgument, match=r"unknown calibration option 'min_coverage' \(the options: "
                                                     r"method, fit, k_form, .*compute_uncertainty, offset_model, centre_drift\)"):
        magcal.calibrate(sets, min_coverage=180)
    with pytest.raises(magcal.InvalidArgument, match="unknown calibration option 'smooth_lag_deg'"):
        magcal.calibrate(sets, smooth_lag_deg=180)  # a tracker option
    cal = magcal.calibrate(sets)
    with pytest.raises(magcal.InvalidArgument, match="unknown tracker option 'fit'"):
        cal.tracker(fit="lsq")
    with pytest.raises(magcal.InvalidArgument, match=r"option method: unknown value 'best' \(mse, traditional, joint\)$"):
        magcal.calibrate(sets, method="best")
    with pytest.raises(magcal.InvalidArgument, match=r"option min_coverage_deg: takes a number, not a name \('all'\)"):
        magcal.calibrate(sets, min_coverage_deg="all")


def test_out_of_range_values_raise_with_the_librarys_message():
    sets = simulate(n_per_set=100)
    for kwargs, words in [({"min_coverage_deg": 400}, ["min_coverage_deg", "[0, 360]", "400"]),
                          ({"max_iterations": 2.5}, ["max_iterations"]),
                          ({"method": 3}, ["method"])]:
        with pytest.raises(magcal.InvalidArgument) as e:
            magcal.calibrate(sets, **kwargs)
        assert e.value.message == magcal._lib.magcal_last_error().decode()  # the library's own words
        assert e.value.message.startswith("magcal_options_set")
        for w in words:
            assert w in e.value.message, (w, e.value.message)
    cal = magcal.calibrate(sets)
    with pytest.raises(magcal.InvalidArgument) as e:
        cal.tracker(smooth_lag_deg=4000)
    assert "smooth_lag_deg" in e.value.message and "[0, 3600]" in e.value.message and "4000" in e.value.message


def drifting_roll(turns=20):
    t = np.linspace(0, turns * 2 * np.pi, turns * 720)
    drift = np.stack([np.linspace(0, 30, t.size), np.zeros(t.size)])
    h = np.stack([np.cos(t), np.sin(t)]) * 500
    m = (np.linalg.solve(K_TRUE, h + drift)).T + B_TRUE
    return m[:, 0], m[:, 1], np.degrees(np.arctan2(np.sin(t), np.cos(t)))


def test_tracker_options_by_name():
    cal = magcal.calibrate(simulate())
    x, y, truth = drifting_roll()
    err = lambda r: np.abs((r - truth + 180) % 360 - 180)[-720:].max()
    with cal.tracker() as kalman, cal.tracker(method="window", window_deg=360, predict_drift=False) as window:
        rk, rw = kalman.push(x, y), window.push(x, y)
    assert not np.array_equal(rk, rw)  # the method reached the library
    fixed = err(cal.apply(x, y)[1])
    assert err(rk) < fixed / 3 and err(rw) < fixed / 3, (err(rk), err(rw), fixed)
    with cal.tracker(smooth_lag_deg=180) as t:
        immediate = np.concatenate([t.push(x[i:i + 1000], y[i:i + 1000]) for i in range(0, x.size, 1000)])
        early = t.smoothed()
        t.finish()
        refined = np.concatenate([early, t.smoothed()])
    assert np.array_equal(immediate, rk)  # the smoother leaves push's rolls as they were
    assert 0 < early.size < x.size and refined.size == x.size
    assert err(refined) < err(rk), (err(refined), err(rk))
    with cal.tracker() as t:
        t.push(x, y)
        assert t.smoothed().size == 0  # smoothing off


# The previous path, kept here as the reference: the 0.2 option structs
# (frozen by the header's ABI rule) filled field by field and passed to
# magcal_calibrate_checked / magcal_tracker_create. The package has no such
# mirror any more.
def _frozen_structs():
    C = magcal._abi.C

    class CalibrationOptions(C.Structure):
        _fields_ = [("method", C.c_int), ("fit", C.c_int), ("k_form", C.c_int), ("radius", C.c_int),
                    ("reference_radius", C.c_double), ("bias", C.c_int), ("min_coverage_deg", C.c_double),
                    ("reject_outliers", C.c_int), ("outlier_sigma", C.c_double), ("exclude_saturated", C.c_int),
                    ("saturation_low", C.c_double), ("saturation_high", C.c_double),
                    ("max_iterations", C.c_int), ("compute_uncertainty", C.c_int)]

    class TrackerOptions(C.Structure):
        _fields_ = [("max_window", C.c_size_t), ("refit_sweep_deg", C.c_double), ("min_arc_deg", C.c_double),
                    ("smoothing", C.c_double), ("window_deg", C.c_double), ("predict_drift", C.c_int),
                    ("method", C.c_int), ("drift_per_turn", C.c_double), ("noise", C.c_double),
                    ("gate_sigma", C.c_double), ("smooth_lag_deg", C.c_double), ("smooth_max_samples", C.c_size_t)]
    return CalibrationOptions, TrackerOptions


def previous_calibrate(sets, document=False, **fields):
    """(report JSON, K, b, predicted roll) by the struct path."""
    lib, C = magcal._lib, magcal._abi.C
    Opt, _ = _frozen_structs()
    fn = lib.magcal_document_options if document else lib.magcal_calibration_default_options
    fn.restype = Opt
    o = fn()
    for k, v in fields.items():
        setattr(o, k, v)
    lib.magcal_calibrate_checked.argtypes = [C.c_void_p, C.c_size_t, C.c_void_p, C.c_void_p, C.c_size_t,
                                             C.POINTER(Opt), C.POINTER(C.c_void_p)]
    xy, counts, az = np.ascontiguousarray(sets.xy), sets.counts, sets.azimuth_deg
    rep = C.c_void_p()
    assert lib.magcal_calibrate_checked(xy.ctypes.data, xy.shape[0], counts.ctypes.data, az.ctypes.data,
                                        counts.size, C.byref(o), C.byref(rep)) == 0
    try:
        K, b, rms = (C.c_double * 4)(), (C.c_double * 2)(), C.c_double()
        lib.magcal_report_K.argtypes = lib.magcal_report_b.argtypes = [C.c_void_p, C.c_void_p]
        lib.magcal_report_predicted_roll.argtypes = [C.c_void_p, C.c_void_p]
        assert lib.magcal_report_K(rep, K) == 0 and lib.magcal_report_b(rep, b) == 0
        assert lib.magcal_report_predicted_roll(rep, C.byref(rms)) == 0
        return magcal._json_of(lib.magcal_report_json, rep), list(K), list(b), rms.value
    finally:
        lib.magcal_report_free(rep)


@pytest.mark.parametrize("document, by_name, fields", [
    (False, {}, {}),
    (False, {"method": "mse", "fit": "taubin", "min_coverage_deg": 180, "reject_outliers": False},
     {"method": 0, "fit": 2, "min_coverage_deg": 180.0, "reject_outliers": 0}),
    (True, {"bias": "harmonic", "outlier_sigma": 3.5, "max_iterations": 50},
     {"bias": 1, "outlier_sigma": 3.5, "max_iterations": 50}),
])
def test_options_by_name_give_the_struct_paths_report_to_the_last_digit(document, by_name, fields):
    import json
    sets = capture_sets()
    ref_json, ref_K, ref_b, ref_rms = previous_calibrate(sets, document, **fields)
    cal = magcal.calibrate(sets, document=document, **by_name)
    assert cal.report_json == ref_json  # every digit of every figure, the options included
    doc = json.loads(ref_json)
    assert cal.K.reshape(4).tolist() == ref_K == sum(doc["K"], [])
    assert cal.b.tolist() == ref_b == doc["b"]
    assert cal.predicted_roll_rms_deg == ref_rms == doc["report"]["predicted_roll_rms_deg"]
    assert cal.grade == doc["report"]["quality"]["grade"]


def test_tracker_options_by_name_give_the_struct_paths_rolls():
    lib, C = magcal._lib, magcal._abi.C
    _, TOpt = _frozen_structs()
    lib.magcal_tracker_default_options.restype = TOpt
    lib.magcal_tracker_create.argtypes = [C.c_void_p, C.POINTER(TOpt), C.POINTER(C.c_void_p)]
    cal = magcal.calibrate(simulate())
    x, y, _ = drifting_roll(turns=6)
    xy = np.ascontiguousarray(np.stack([x, y], axis=1))
    for by_name, fields in [({}, {}), ({"method": "window", "window_deg": 360, "predict_drift": False,
                                        "max_window": 2000}, {"method": 1, "window_deg": 360.0, "predict_drift": 0,
                                                              "max_window": 2000}),
                            ({"gate_sigma": 3, "drift_per_turn": 0.05}, {"gate_sigma": 3.0, "drift_per_turn": 0.05})]:
        o = lib.magcal_tracker_default_options()
        for k, v in fields.items():
            setattr(o, k, v)
        h, ref = C.c_void_p(), np.empty(x.size)
        assert lib.magcal_tracker_create(cal._h, C.byref(o), C.byref(h)) == 0
        try:
            assert lib.magcal_tracker_push(h, xy.ctypes.data_as(magcal._abi.c_double_p), x.size,
                                           ref.ctypes.data_as(magcal._abi.c_double_p)) == 0
        finally:
            lib.magcal_tracker_free(h)
        with cal.tracker(**by_name) as t:
            assert np.array_equal(t.push(x, y), ref), by_name


def test_worker_threads_leave_the_result_unchanged():
    sets = simulate(n_per_set=6000, noise=2.0, seed=4)  # 48,000 samples: threads start
    assert magcal.set_worker_threads(1) == 1
    one = magcal.calibrate(sets)
    assert magcal.set_worker_threads(0) >= 1
    every = magcal.calibrate(sets)
    assert one.to_json() == every.to_json()
    with pytest.raises(magcal.MagcalError):
        magcal.set_worker_threads(-1)


def test_calibrate_many_gives_each_captures_own_calibration_and_isolates_failures():
    captures = [simulate(n_per_set=180, noise=2.0, seed=s) for s in range(1, 13)]
    bad = [(0.0, np.array([1.0, 2.0]), np.array([3.0, 4.0]))]  # too few samples
    units = captures[:5] + [bad] + captures[5:]
    many = magcal.calibrate_many(units, jobs=2, min_coverage_deg=180)
    assert len(many) == len(units)
    assert isinstance(many[5], magcal.MagcalError) and type(many[5]).__name__ == "TooFewSamples", repr(many[5])
    alone = [magcal.calibrate(c, min_coverage_deg=180).to_json() for c in captures]
    got = [c.to_json() for i, c in enumerate(many) if i != 5]
    assert got == alone  # to the last digit, in input order
    assert [c.to_json() for c in magcal.calibrate_many(captures, jobs=1, min_coverage_deg=180)] == alone
    ragged = [(0.0, np.zeros(3), np.zeros(4))]  # x and y of different lengths: that unit's error
    mixed = magcal.calibrate_many([captures[0], ragged, captures[1]], min_coverage_deg=180)
    assert type(mixed[1]).__name__ == "SizeMismatch" and [c.to_json() for c in (mixed[0], mixed[2])] == alone[:2]
    assert magcal.calibrate_many([]) == []
    with pytest.raises(magcal.MagcalError, match="min_coverage_deg"):
        magcal.calibrate_many(captures, min_coverage_deg=400)
    with pytest.raises(magcal.MagcalError, match="jobs"):
        magcal.calibrate_many(captures, jobs=0)


def _rig(distorted=False):
    """tests/data/verify-rig.csv: azimuth_deg,x,y,t_s,encoder; the encoder reads the true roll of t - 0.02 s.
    distorted: tests/data/verify-rig-distorted.csv, the same with the field bent by roll and heading
    (scripts/make-verify-rig.py)."""
    data = os.environ.get("MAGCAL_TEST_DATA")
    if not data:
        pytest.skip("MAGCAL_TEST_DATA not set (ctest sets it)")
    rig, cal = (("verify-rig-distorted.csv", "verify-cal-distorted.json") if distorted
                else ("verify-rig.csv", "verify-cal.json"))
    a = np.loadtxt(os.path.join(data, rig), delimiter=",", skiprows=1)
    with open(os.path.join(data, cal)) as f:
        cal = magcal.Calibration.from_json(f.read())
    return data, a, cal


def test_verify_matches_the_cli_and_finds_the_lag():
    import json
    import subprocess
    data, a, cal = _rig()
    v = magcal.verify(cal, a[:, 1], a[:, 2], a[:, 4], azimuth_deg=a[:, 0], t=a[:, 3])
    lag, se = v.lag
    print(f"python verify: lag {lag:.6g} +- {se:.3g} s (true 0.02)")
    assert abs(lag - 0.02) < 0.002 and 0 < se < 0.001
    assert v.field("lag.removed.rms_deg") < 0.5 * v.field("overall.rms_deg")
    assert v.field("samples") == 2880 and v.field("azimuths") == 8
    assert v.text("zero") == "overall" and v.text("lag.reason") == ""
    assert v.roll_deg.shape == (2880,) and np.isfinite(v.error_deg).all()
    cli = os.environ.get("MAGCAL_CLI")
    if not cli:
        pytest.skip("MAGCAL_CLI not set (ctest sets it)")
    rig, calp = os.path.join(data, "verify-rig.csv"), os.path.join(data, "verify-cal.json")
    out = subprocess.run([cli, "verify", "--calibration", calp, rig, "--reference", "encoder", "--json"],
                         check=True, capture_output=True, text=True).stdout
    doc, mine = json.loads(out), json.loads(v.report(json_=True, input=rig, reference="encoder"))
    assert v.to_dict()["lag"] == mine["lag"]

    def close(p, q, where):
        if isinstance(p, dict):
            assert p.keys() == q.keys(), where
            for k in p:
                close(p[k], q[k], f"{where}.{k}")
        elif isinstance(p, list):
            assert len(p) == len(q), where
            for i, (u, w) in enumerate(zip(p, q)):
                close(u, w, f"{where}[{i}]")
        elif isinstance(p, float):
            assert abs(p - q) <= 1e-12 * abs(q), f"{where}: {p} vs {q}"
        else:
            assert p == q, where
    close(mine, doc, "verification")
    assert doc["lag"]["lag"] == lag and doc["overall"]["rmsDeg"] == v.field("overall.rms_deg")
    text = subprocess.run([cli, "verify", "--calibration", calp, rig, "--reference", "encoder"],
                          check=True, capture_output=True, text=True).stdout
    assert v.report(input=rig, reference="encoder") == text


def test_verify_fits_no_correction_without_a_deviation():
    # No distortion: what is left after the lag is noise, which no harmonic
    # predicts on held-out azimuths better than none (order 0).
    _, a, cal = _rig()
    v = magcal.verify(cal, a[:, 1], a[:, 2], a[:, 4], azimuth_deg=a[:, 0], t=a[:, 3], fit_correction=True)
    d = v.to_dict()["correction"]
    assert not d["fitted"] and d["order"] == 0
    assert "no harmonic order predicts held-out samples better than none" in d["reason"]
    assert v.field("correction.held_out.order", 0) == 0
    with pytest.raises(magcal.InvalidArgument, match="no correction was fitted"):
        cal.corrected(v)


def test_verify_fits_a_correction():
    _, a, cal = _rig(distorted=True)
    v = magcal.verify(cal, a[:, 1], a[:, 2], a[:, 4], azimuth_deg=a[:, 0], t=a[:, 3], fit_correction=True)
    d = v.to_dict()["correction"]
    assert d["fitted"] and 2 <= d["order"] <= 8 and len(d["card"]) == 12 and len(d["terms"]) == d["order"]
    assert v.field("correction.order") == d["order"]
    assert magcal.verify(cal, a[:, 1], a[:, 2], a[:, 4]).to_dict()["correction"] is None
    # Stored: applied, written as schema version 2, the CLI's --out bytes.
    assert cal.correction is None
    fixed = cal.corrected(v)
    assert fixed.correction["order"] == d["order"] and fixed.correction["sin_deg"][0] == d["terms"][0]["sinDeg"]
    assert '"version": 2' in fixed.to_json()
    assert not np.array_equal(fixed.apply(a[:50, 1], a[:50, 2])[1], cal.apply(a[:50, 1], a[:50, 2])[1])
    assert magcal.Calibration.from_json(fixed.to_json()).correction["order"] == d["order"]
    with pytest.raises(magcal.InvalidArgument, match="already has a roll correction"):
        fixed.corrected(v)


def test_verify_says_why_and_names_bad_input():
    _, a, cal = _rig()
    v = magcal.verify(cal, a[:, 1], a[:, 2], a[:, 4], azimuth_deg=a[:, 0], zero="azimuth", bins=36)
    assert v.lag is None and v.text("lag.reason") == "no time column" and v.field("card") == 36
    assert np.isnan(v.field("lag.lag"))
    ref = a[:, 4].copy()
    ref[[3, 4]] = [np.nan, np.inf]
    v = magcal.verify(cal, a[:, 1], a[:, 2], ref, azimuth_deg=a[:, 0], t=a[:, 3])
    assert v.field("reference_not_finite") == 2 and v.field("skipped") == 2
    with pytest.raises(magcal.InvalidArgument, match="option bins"):
        magcal.verify(cal, a[:, 1], a[:, 2], a[:, 4], bins=0)
    with pytest.raises(magcal.SizeMismatch, match="same length"):
        magcal.verify(cal, a[:, 1], a[:, 2], a[:10, 4])
    with pytest.raises(magcal.InvalidArgument, match="zero must be"):
        magcal.verify(cal, a[:, 1], a[:, 2], a[:, 4], zero="median")
    with pytest.raises(magcal.TooFewSamples):
        magcal.verify(cal, a[:, 1], a[:, 2], np.full(len(a), np.nan))
    with pytest.raises(magcal.InvalidArgument, match="no verification field named 'lag.nothing'"):
        magcal.verify(cal, a[:, 1], a[:, 2], a[:, 4]).field("lag.nothing")
    v = magcal.verify(cal, a[:, 1], a[:, 2], a[:, 4], azimuth_deg=a[:, 0])
    assert v.field("azimuths.azimuth_deg", 7) == 315
    with pytest.raises(magcal.InvalidArgument, match="'samples' has one value: pass MAGCAL_WHOLE as entry, not 2"):
        v.field("samples", 2)
    with pytest.raises(magcal.InvalidArgument, match="is one per entry of 'azimuths': pass the entry's index"):
        v.field("azimuths.azimuth_deg")
