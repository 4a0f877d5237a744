"""Design questions from Python: [define], objectives and constraints, fronts. pw.Job takes the
tables as Python values (dicts and lists of dicts), pw.speed_many varies define.* keys with
derived keys following, pw.optimize and pw.pareto give what `pipewalker optimize|pareto --json`
print, the front as xarray."""
import json
import os

import numpy as np
import pytest

from conftest import SOURCE_DIR, cli

MOTOR = {"motor": 1.0,
         "drives.hip.current_torque": "43 * define.motor", "drives.hip.stall_torque": "276 * define.motor",
         "drives.knee.current_torque": "22 * define.motor", "drives.knee.stall_torque": "138 * define.motor"}


def test_define_from_python_values(pw):
    job = pw.Job(set={"define": MOTOR, "define.motor": 0.5})
    assert job["drives.hip.current_torque"] == 43 * 0.5
    assert job["drives.knee.stall_torque"] == 138 * 0.5
    with pytest.raises(pw.InputError, match="derived by \\[define\\]"):
        pw.Job(set={"define": MOTOR, "drives.hip.current_torque": 40.0})
    with pytest.raises(pw.InputError, match="unknown name 'define.mtor'"):
        pw.Job(set={"define": {"motor": 1.0, "robot.a1": "define.mtor / 2"}})


def test_speed_many_over_a_define_key(pw):
    job = pw.Job(set={"define": MOTOR})
    motor = np.array([0.5, 1.0, 1.5])
    ds = pw.speed_many(job, {"define.motor": motor}, threads=2)
    by_hand = pw.speed_many(pw.Job(), {"drives.hip.current_torque": 43 * motor, "drives.hip.stall_torque": 276 * motor,
                                       "drives.knee.current_torque": 22 * motor, "drives.knee.stall_torque": 138 * motor})
    np.testing.assert_array_equal(ds["V_exact"].values, by_hand["V_exact"].values)
    with pytest.raises(pw.InputError, match="derived by \\[define\\]"):
        pw.speed_many(job, {"drives.hip.current_torque": motor})


def test_optimize_goal_from_python(pw, tmp_path):
    job = pw.Job(set={"define": MOTOR,
                      "optimize.objective": "define.motor", "optimize.sense": "minimize",
                      "optimize.constraints": [{"expr": "V_exact", "min": 0.07}],
                      "optimize.variables": [{"key": "define.motor", "lower": 0.2, "upper": 2.0},
                                             {"key": "gait.s", "lower": 0.02, "upper": 0.6}],
                      "optimize.starts": [[1.0, 0.3]]})
    ds = pw.optimize(job, output=tmp_path / "opt.h5")
    r = ds.attrs["result"]
    assert r["feasible"] and r["objective"]["expr"] == "define.motor"
    assert r["constraints"][0]["value"] >= 0.07
    assert ds.attrs["objective"] == "define.motor" and ds.attrs["feasible"] == 1
    # speed at the point, set by hand, gives the reported V_exact
    assert pw.speed(job.with_set(r["point"]))["V_exact"] == r["outputs"]["V_exact"]


def test_pareto_as_xarray_equals_the_cli(pw, tmp_path):
    path = os.path.join(SOURCE_DIR, "configs", "questions", "motor-tradeoff.toml")
    small = {"pareto.population": 16, "pareto.generations": 6}
    ds = pw.pareto(pw.Job(path, set=small), output=tmp_path / "py.h5", threads=2)
    sets = sum((["--set", f"{k}={v}"] for k, v in small.items()), [])
    ref = json.loads(cli("pareto", path, "-o", str(tmp_path / "cli.h5"), "-q", "--json", "-j", "1", *sets).stdout)
    assert ds.attrs["result"]["front"] == ref["front"]
    assert ds.sizes["evaluation"] == 16 * 7 and ds.sizes["generation"] == 7
    np.testing.assert_array_equal(ds["front_objectives"].sel(objective="V_exact").values,
                                  [f["objectives"]["V_exact"] for f in ref["front"]])
    assert list(ds["variable"].values) == ["define.motor", "robot.l2", "gait.s", "gait.x2"]
