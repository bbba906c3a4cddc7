"""acuav.sweep: the rows of `acuav sweep` to the last bit, for a grid and for a seeded
Monte-Carlo sweep, and bad input.

References:
  - the `acuav sweep` CLI on the same inputs (another front end, another process, its own
    parse of the options; it writes 17 significant digits, so each number of its CSV reads back
    to the double it wrote): every column compared exactly, floats by float.hex();
  - identities: to_numpy() is the numeric columns stacked; jobs=1 and jobs=3 give the same
    rows (the sweep's determinism); the grid's closed form a + (b - a) k / (n - 1).
"""
import numpy as np
import pytest

import acuav
from conftest import REPO, requires_cli, run_cli

OPEN_LOOP = REPO / "examples" / "scenarios" / "open_loop.json"
ALTITUDE_YAW = REPO / "examples" / "scenarios" / "altitude_yaw.json"
AMPLITUDE = "torques.T1c3.points[1][1]"  # the held value of the T1c3 ramp [N m]


def read_cli_sweep(path):
    """The CLI's file: (first line, header names, rows as lists of field texts)."""
    lines = path.read_text().splitlines()
    return lines[0], lines[1].split(","), [ln.split(",") for ln in lines[2:]]


def assert_equals_cli_file(res, path):
    first, header, rows = read_cli_sweep(path)
    assert res.first_line == first
    assert list(res.columns) == header == res.column_names
    assert len(res) == len(rows)
    for c, name in enumerate(header):
        col = res.columns[name]
        for r, row in enumerate(rows):
            text = row[c]
            if name in ("status", "reason"):
                assert col[r] == text, (name, r)
            elif col.dtype == np.int64:
                assert int(col[r]) == int(text), (name, r)
            elif text == "":  # a metric the run does not have
                assert np.isnan(col[r]), (name, r)
            else:
                assert float(col[r]).hex() == float(text).hex(), (name, r, col[r], text)


@requires_cli
def test_vary_grid_equals_cli_bit_for_bit(tmp_path):
    out = tmp_path / "vary.csv"
    run_cli("sweep", "--scenario", OPEN_LOOP, "--t-end", "0.4", "--vary", f"{AMPLITUDE}=0:1e-4:4",
            "--vary", "params.m1*=0.9,1,1.1", "--jobs", "2", "--quiet", "--out", out)
    res = acuav.sweep(OPEN_LOOP, vary={AMPLITUDE: "0:1e-4:4", "params.m1*": [0.9, 1, 1.1]},
                      t_end=0.4, jobs=2)
    assert len(res) == 12 and not res.closed_loop
    assert_equals_cli_file(res, out)
    # The grid's closed form: the first axis varies slowest, a + (b - a) k / (n - 1).
    k = res.columns["run"] // 3
    expected = np.where(k == 3, 1e-4, 0 + (1e-4 - 0) * k / 3)
    assert np.array_equal(res.columns[AMPLITUDE], expected)


@requires_cli
def test_seeded_sample_on_a_grid_equals_cli_bit_for_bit(tmp_path):
    out = tmp_path / "mc.csv"
    run_cli("sweep", "--scenario", ALTITUDE_YAW, "--t-end", "0.3", "--vary", "model.m2=0.25,0.26",
            "--sample", "params.m1*=uniform(0.9,1.1)", "--sample", "initial.q.x+=normal(0,1e-3)",
            "--runs", "3", "--seed", "12345678901234567890", "--quiet", "--out", out)
    res = acuav.sweep(str(ALTITUDE_YAW), vary={"model.m2": [0.25, 0.26]},
                      sample={"params.m1*": "uniform(0.9,1.1)", "initial.q.x+": "normal(0,1e-3)"},
                      runs=3, seed=12345678901234567890, t_end=0.3, jobs=3)
    assert len(res) == 6 and res.closed_loop
    assert "x_rms" in res.columns and "all_passed" in res.columns
    assert_equals_cli_file(res, out)


def test_to_numpy_and_jobs_identities():
    args = dict(sample={"params.m1*": "uniform(0.9,1.1)"}, runs=4, seed=2, t_end=0.2)
    one = acuav.sweep("open-loop", jobs=1, **args)
    three = acuav.sweep("open-loop", jobs=3, **args)
    for name in one.column_names:
        assert np.array_equal(one.columns[name], three.columns[name]), name
    a = one.to_numpy()
    assert one.numeric_names == [n for n in one.column_names if n not in ("status", "reason")]
    assert a.shape == (4, len(one.numeric_names)) and a.dtype == np.float64
    for j, name in enumerate(one.numeric_names):
        assert np.array_equal(a[:, j], one.columns[name].astype(float)), name
    assert one.columns["status"].dtype.kind == "U"


def test_overrides_change_the_document_before_the_sweep():
    # An override is the value in the file: the swept rows with time.t_end=0.2 equal those of
    # t_end=0.2 (the CLI's --t-end), with the scenario's own end time in the first line.
    a = acuav.sweep("open-loop", vary={AMPLITUDE: [0.0, 5e-5]}, time__t_end=0.2)
    b = acuav.sweep("open-loop", vary={AMPLITUDE: [0.0, 5e-5]}, t_end=0.2)
    for name in ("t_final", "x", "z", "phi1p", "steps"):
        assert np.array_equal(a.columns[name], b.columns[name]), name
    assert "t_end=scenario" in a.first_line and "t_end=0.2" in b.first_line


def test_sweep_bad_input():
    with pytest.raises(ValueError, match=r"vary 'params.nope=1': .*nope"):
        acuav.sweep("hover", vary={"params.nope": [1]})
    with pytest.raises(ValueError, match=r"vary\['params.m1'\]: expected at least one value"):
        acuav.sweep("hover", vary={"params.m1": []})
    with pytest.raises(TypeError, match=r"vary\['params.m1'\]: value 2: expected a real number"):
        acuav.sweep("hover", vary={"params.m1": [1.0, "x"]})
    with pytest.raises(ValueError, match="expected a finite number"):
        acuav.sweep("hover", vary={"params.m1": [float("nan")]})
    with pytest.raises(ValueError, match="runs 5: no sample PATH=SPEC to draw"):
        acuav.sweep("hover", runs=5)
    with pytest.raises(ValueError, match="sample: give the number of samples with runs N"):
        acuav.sweep("hover", sample={"params.m1": "uniform(0.5,0.7)"})
    with pytest.raises(ValueError, match="sigma must be > 0"):
        acuav.sweep("hover", sample={"params.m1": "normal(0.6,0)"}, runs=2)
    with pytest.raises(TypeError, match=r"sample\['params.m1'\]: expected a DIST str"):
        acuav.sweep("hover", sample={"params.m1": 0.6}, runs=2)
    with pytest.raises(ValueError, match="seed: expected a whole number"):
        acuav.sweep("hover", sample={"params.m1": "uniform(0.5,0.7)"}, runs=2, seed=-1)
    with pytest.raises(ValueError, match="is also a vary axis"):
        acuav.sweep("hover", vary={"params.m1": [0.6]}, sample={"params.m1": "uniform(0.5,0.7)"}, runs=2)
    with pytest.raises(ValueError, match=r"sweep run 1 \(time.t_end = -1\)"):
        acuav.sweep("hover", vary={"time.t_end": [0.01, -1]})
    with pytest.raises(ValueError, match="t_end: expected a time >= t0"):
        acuav.sweep("hover", t_end=-1.0)
    with pytest.raises(ValueError, match="jobs: expected >= 0"):
        acuav.sweep("hover", jobs=-1)
    with pytest.raises(TypeError, match="vary: expected a dict"):
        acuav.sweep("hover", vary=[("params.m1", [1])])
