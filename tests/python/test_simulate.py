"""acuav.simulate / simulate_batch: bit for bit the CSV that `acuav simulate` writes (read back
with float(): the CSV's 17 significant digits round-trip), the metrics of its metrics.json,
batch == loop, bad input."""
import csv
import json

import numpy as np
import pytest

import acuav
from conftest import REPO, requires_cli, run_cli

SCENARIOS = REPO / "examples" / "scenarios"


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], np.array([[float(v) for v in r] for r in rows[1:]])


def assert_equals_csv(res, path):
    header, data = read_csv(path)
    assert res.column_names == header
    assert np.array_equal(res.to_numpy(), data)
    for i, name in enumerate(header):
        assert np.array_equal(res.columns[name], data[:, i])


@requires_cli
def test_open_loop_equals_cli_csv(tmp_path):
    out = tmp_path / "o.csv"
    run_cli("simulate", "--scenario", "open-loop", "--set", "time.t_end=0.5", "--reactions",
            "--quiet", "--out", out)
    res = acuav.simulate("open-loop", reactions=True, time__t_end=0.5)
    assert_equals_csv(res, out)
    assert res.metrics is None and res.targets is None and res.passed is None
    assert res.t[0] == 0.0 and res.t[-1] == 0.5 and len(res) == len(res.t)
    assert res.stats["steps"] > 0 and res.stats["t_reached"] == 0.5


def scenario_doc(name):
    """examples/scenarios/NAME.json as a dict (its // comment lines removed)."""
    return json.loads("\n".join(l for l in (SCENARIOS / (name + ".json")).read_text().splitlines()
                                if not l.lstrip().startswith("//")))


@requires_cli
def test_closed_loop_equals_cli_csv_and_metrics(tmp_path):
    out = tmp_path / "m.csv"
    sets = {"time.t_end": 1.0, "params.m1": 0.65, "controller.params.m1": 0.6}
    args = [a for k, v in sets.items() for a in ("--set", f"{k}={v}")]
    run_cli("simulate", "--scenario", "mission", *args, "--quiet", "--out", out)
    res = acuav.simulate("mission", **sets)
    assert_equals_csv(res, out)
    ref = json.loads((tmp_path / "m.metrics.json").read_text())
    assert res.metrics == ref["metrics"]
    assert [(t["metric"], t["max"], t["value"], t["passed"]) for t in res.targets] == \
        [(t["metric"], t["max"], t["value"], t["passed"]) for t in ref["targets"]]
    assert res.passed == ref["all_passed"]
    assert res.closed_loop and "x_ref" in res.columns and res.t[-1] == 1.0
    # The same scenario as a path (str and pathlib) and as a dict.
    assert np.array_equal(acuav.simulate(SCENARIOS / "mission.json", **sets).to_numpy(), res.to_numpy())
    assert np.array_equal(acuav.simulate(scenario_doc("mission"), **sets).to_numpy(), res.to_numpy())


@requires_cli
def test_overrides_follow_the_plant_controller_rule():
    """params.NAME changes the plant only: the run equals the one that also writes the nominal
    value into controller.params.NAME (an identity of the rule, docs/scenarios.md "Plant and
    controller"); model.NAME changes both, so its controller tracks with the other mass."""
    t = {"time.t_end": 0.3}
    plant = acuav.simulate("altitude-yaw", **t, **{"params.m1": 0.6})
    pinned = acuav.simulate("altitude-yaw", **t, **{"params.m1": 0.6, "controller.params.m1": acuav.Model().m1})
    both = acuav.simulate("altitude-yaw", **t, **{"model.m1": 0.6})
    assert np.array_equal(plant.to_numpy(), pinned.to_numpy())
    assert not np.array_equal(plant.to_numpy(), both.to_numpy())
    # The same for a scenario given as a dict.
    doc = acuav.simulate(scenario_doc("altitude_yaw"), **t, **{"params.m1": 0.6})
    assert np.array_equal(doc.to_numpy(), plant.to_numpy())


def test_dict_with_rk4_equals_cli_on_the_same_file(tmp_path):
    doc = scenario_doc("xy")
    doc["integrator"] = {"method": "rk4", "rk4_step": 1e-3}
    doc["time"]["t_end"] = 0.5
    (tmp_path / "xy_rk4.json").write_text(json.dumps(doc))
    run_cli("simulate", "--scenario", tmp_path / "xy_rk4.json", "--quiet", "--out", tmp_path / "x.csv")
    res = acuav.simulate(doc)
    assert_equals_csv(res, tmp_path / "x.csv")
    assert res.stats["steps"] == 500  # RK4: 1 ms steps over 0.5 s


@requires_cli
def test_cvode_closed_loop_equals_cli(tmp_path):
    out = tmp_path / "a.csv"
    run_cli("simulate", "--scenario", "altitude-yaw", "--set", "time.t_end=0.3", "--quiet",
            "--out", out)
    assert_equals_csv(acuav.simulate("altitude-yaw", time__t_end=0.3), out)


def test_batch_equals_loop():
    # Reference: simulate() one by one (the batch runs the same code in threads).
    items = [("hover", {"time.t_end": 0.2}), ("mission", {"params.m1": 0.6}),
             ("mission", {"params.m1": 0.7}), ("free", {"time.t_end": 0.1})]
    common = {"time__t_end": 0.3}
    batch = acuav.simulate_batch(items, jobs=2, **common)
    assert len(batch) == 4
    for (sc, ov), b in zip(items, batch):
        one = acuav.simulate(sc, **{**common, **ov})
        assert one.column_names == b.column_names
        assert np.array_equal(one.to_numpy(), b.to_numpy())
        assert one.metrics == b.metrics
        assert {k: v for k, v in one.stats.items() if k != "wall_seconds"} == \
            {k: v for k, v in b.stats.items() if k != "wall_seconds"}
    assert batch[0].t[-1] == 0.2 and batch[1].t[-1] == 0.3  # the item's override wins
    assert batch[1].columns["z"][-1] != batch[2].columns["z"][-1]  # different masses


def test_simulate_bad_input(tmp_path):
    with pytest.raises(ValueError, match="unknown scenario 'no-such'"):
        acuav.simulate("no-such")
    with pytest.raises(ValueError, match="no such scenario file"):
        acuav.simulate(tmp_path / "missing.json")
    with pytest.raises(ValueError, match=r"overrides\['time.t_endd'\]|t_endd"):
        acuav.simulate("hover", time__t_endd=1.0)
    with pytest.raises(ValueError, match="finite"):
        acuav.simulate("hover", time__t_end=float("nan"))
    with pytest.raises(ValueError, match=r"expected a number, bool or str"):
        acuav.simulate("hover", time__t_end=[1.0])
    with pytest.raises(ValueError, match="integrator.method"):
        acuav.simulate("hover", integrator__method="euler")
    with pytest.raises(ValueError, match="time"):
        acuav.simulate({"schema": "acuav-scenario/1", "time": {"t0": 0, "t_end": -1, "dt_out": 0.1},
                        "initial": {"from": "hover"}})
    with pytest.raises(ValueError, match="scenario: expected a NAME"):
        acuav.simulate(3)
    with pytest.raises(ValueError, match=r"scenarios\[1\]"):
        acuav.simulate_batch(["hover", "no-such"])
    with pytest.raises(ValueError, match="jobs"):
        acuav.simulate_batch(["hover"], jobs=-1)
    with pytest.raises(ValueError, match="field 'initial.q': singular configuration"):
        acuav.simulate("free", **{"initial.q[4]": 1.5707963267948966})  # pitch +90 deg
    with pytest.raises(ValueError, match="only for the CVODE methods"):
        acuav.simulate("hover", integrator__method="rk4")  # the file has rtol, as for the CLI
    # A run that fails part-way raises (with the CLI's one-line cause) and returns nothing.
    with pytest.raises(acuav.IntegrationError, match="simulate 'free': CVODE failed with CV_TOO_MUCH_WORK"):
        acuav.simulate("free", **{"integrator.max_steps": 1, "time.t_end": 0.1})
