"""Parser options, the simulator by name and pandas input: each goes to the
C ABI by name and is checked there."""
import numpy as np
import pytest

import magcal

TEXT = b"# rig 7\nt;az;a;b\n0.0;0;1;2\n0.5;0;3;4\n1.0;90;5;6\n1.5;90;7;8\n"


def test_columns_delimiter_rows_and_time_range():
    d = magcal.parse(TEXT, x="b", y=2, azimuth="az", time="t", delimiter=";")
    assert d["x"].tolist() == [2, 4, 6, 8] and d["y"].tolist() == [1, 3, 5, 7]
    assert d["azimuth_deg"].tolist() == [0, 0, 90, 90] and d["t"].tolist() == [0, 0.5, 1, 1.5]
    rows = magcal.parse(TEXT, x="b", y="a", azimuth="az", rows=(4, 5))
    assert rows["x"].tolist() == [4, 6]  # input lines 4 and 5
    tr = magcal.parse(TEXT, x="b", y="a", azimuth="az", time="t", time_range=(0.4, 1.1))
    assert tr["t"].tolist() == [0.5, 1.0]
    open_end = magcal.parse(TEXT, x="b", y="a", azimuth="az", time="t", time_range=(1.0, None))
    assert open_end["t"].tolist() == [1.0, 1.5]


def test_format_and_bad_options_are_refused_by_name():
    raw = magcal.parse(b"Raw:0,0,0,0,0,0,10,20,30\nUni:1,2\nRaw:0,0,0,0,0,0,11,21,31\n", format="raw")
    assert raw["x"].tolist() == [10, 11] and raw["y"].tolist() == [20, 21]
    with pytest.raises(magcal.MagcalError, match="format must be one of auto, csv, raw, keyvalue"):
        magcal.parse(TEXT, format="xml")
    with pytest.raises(magcal.MagcalError, match="unknown parser option 'colums'"):
        magcal.parse(TEXT, colums=1)
    with pytest.raises(magcal.MagcalError, match="magcal_parser_set_delimiter: delimiter 46 cannot separate"):
        magcal.parse(TEXT, delimiter=".")
    with pytest.raises(magcal.MagcalError, match="magcal_parser_select_time"):
        magcal.parse(TEXT, time_range=(2.0, 1.0))


def test_simulate_by_name_with_truth():
    s = magcal.simulate([0, 120, 240], seed=5, samples_per_turn=100, noise=0, quantisation=0, hard_iron_x=10,
                        hard_iron_y=-20, axial_coupling_x=0, axial_coupling_y=0)
    assert s.sets.counts.tolist() == [100, 100, 100] and s.sets.azimuth_deg.tolist() == [0, 120, 240]
    assert s.truth["b"].tolist() == [10, -20] and s.truth["K"].shape == (2, 2)
    assert np.allclose(s.truth["K"] @ s.truth["S"], np.eye(2))
    assert s.t_s.size == s.true_roll_deg.size == 300 and s.true_radius.size == 3
    cal = magcal.calibrate(s.sets, method="mse")
    assert np.abs(cal.b - [10, -20]).max() < 1e-6  # noise-free, no coupling: exact
    again = magcal.simulate([0, 120, 240], seed=5, samples_per_turn=100, noise=0, quantisation=0, hard_iron_x=10,
                            hard_iron_y=-20, axial_coupling_x=0, axial_coupling_y=0)
    assert np.array_equal(again.sets.xy, s.sets.xy)  # deterministic
    with pytest.raises(magcal.MagcalError, match="unknown simulator option 'nosie'"):
        magcal.simulate(nosie=1)
    with pytest.raises(magcal.MagcalError, match="samples_per_turn"):
        magcal.simulate(samples_per_turn=2)


def test_pandas_frames_where_columns_are_expected():
    pd = pytest.importorskip("pandas", reason="pandas is absent (apt-get install python3-pandas)")
    s = magcal.simulate(seed=2)
    df = pd.DataFrame({"azimuth_deg": np.repeat(s.sets.azimuth_deg, s.sets.counts.astype(np.intp)),
                       "x": s.sets.xy[:, 0], "y": s.sets.xy[:, 1]})
    cal = magcal.calibrate(df)
    ref = magcal.calibrate(s.sets)
    assert np.array_equal(cal.K, ref.K) and np.array_equal(cal.b, ref.b)
    xy, roll = cal.apply(df)
    assert np.array_equal(roll, ref.apply(s.sets.xy[:, 0], s.sets.xy[:, 1])[1])
    with pytest.raises(magcal.MagcalError, match="the DataFrame has no column 'azimuth_deg'"):
        magcal.calibrate(df.rename(columns={"azimuth_deg": "heading"}))


def test_split_turns_equals_the_cli(tmp_path):
    import json
    import os
    import subprocess
    cli = os.environ.get("MAGCAL_CLI")
    s = magcal.simulate([0, 90, 180, 270], seed=4, turns_per_azimuth=2, samples_per_turn=200)
    text = "x,y\n" + "".join(f"{x!r},{y!r}\n" for x, y in s.sets.xy.tolist())
    parsed = magcal.parse(text.encode())
    turns = magcal.split_turns(parsed)
    assert list(turns)[:2] == ["turn 1", "turn 2"] and np.isnan(turns.azimuth_deg).all()
    assert 6 <= len(turns) <= 8 and int(turns.counts.sum()) <= 1600
    cal = magcal.calibrate(turns)
    assert np.abs(cal.b - s.truth["b"]).max() < 10
    if cli:
        path = tmp_path / "turns.csv"
        path.write_text(text)
        out = json.loads(subprocess.run([cli, "calibrate", str(path), "--sets", "turns", "--json"], check=True,
                                        capture_output=True).stdout)
        assert cal.K.tolist() == out["K"] and cal.b.tolist() == out["b"]
    with pytest.raises(magcal.MagcalError):
        magcal.split_turns(np.arange(10.0), np.arange(10.0))  # a line is no turn
