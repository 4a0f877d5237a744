"""pw.speed_many and pw.speed honour the job's [scenarios]: each design's V is its worst scenario's,
every scenario's V_exact is over (design, scenario) with the scenario keys as coordinates, and the
values equal `pipewalker sweep` of the same designs bit for bit (and `pipewalker speed --json`)."""
import json

import numpy as np
import xarray as xr

from conftest import cli, cli_json

SCENARIOS = """
[scenarios]
axes = [ { key = "pipe.roll", values = [0.0, 0.7853981633974483] },
         { key = "pipe.radius", values = [0.33, 0.375, 0.4] } ]
"""


def test_speed_many_is_the_sweep_over_scenarios(pw, tmp_path):
    s = np.array([0.06, 0.14, 0.22, 0.30, 0.38])
    x2 = np.array([0.15, 0.05, -0.05, -0.15])
    l2 = np.array([0.15, 0.25])
    L2, S, X2 = (a.ravel() for a in np.meshgrid(l2, s, x2, indexing="ij"))
    job = pw.Job(text=SCENARIOS)
    ds = pw.speed_many(job, {"robot.l2": L2, "gait.s": S, "gait.x2": X2}, threads=2)
    assert ds.V_exact_scenario.dims == ("design", "scenario")
    assert ds.sizes["scenario"] == 6
    assert list(ds["pipe.radius"].values) == [0.33, 0.375, 0.4, 0.33, 0.375, 0.4]
    assert ds["pipe.roll"].attrs["units"] == "rad"
    # V_exact is the worst scenario's; a design infeasible in one scenario is infeasible.
    w = ds.worst_scenario.values
    picked = ds.V_exact_scenario.values[np.arange(ds.sizes["design"]), w]
    np.testing.assert_array_equal(np.isnan(picked), np.isnan(ds.V_exact.values))
    ok = ~np.isnan(ds.V_exact.values)
    assert (picked[ok] == ds.V_exact.values[ok]).all()
    assert (ds.V_exact.values[ok] == np.nanmin(ds.V_exact_scenario.values[ok], axis=1)).all()
    partly = np.isnan(ds.V_exact_scenario.values).any(axis=1) & ~np.isnan(ds.V_exact_scenario.values).all(axis=1)
    assert partly.any() and not ds.feasible.values[partly].any()
    # The CLI's sweep of the same grid: every field equal bit for bit.
    (tmp_path / "job.toml").write_text(SCENARIOS + """
[sweep]
axes = [ { key = "robot.l2", values = [0.15, 0.25] }, { key = "gait.s", values = [0.06, 0.14, 0.22, 0.30, 0.38] },
         { key = "gait.x2", values = [0.15, 0.05, -0.05, -0.15] } ]
""")
    cli("sweep", tmp_path / "job.toml", "-o", tmp_path / "s.h5", "--quiet")
    with xr.open_dataset(tmp_path / "s.h5", engine="h5netcdf") as f:
        for name in ("V", "V_exact", "status", "binding_leg", "V_exact_mean", "worst_scenario"):
            np.testing.assert_array_equal(f[name].values.ravel(), ds[name].values, err_msg=name)
        np.testing.assert_array_equal(f.V_exact_scenario.values.reshape(-1, 6), ds.V_exact_scenario.values)
        np.testing.assert_array_equal(f["pipe.radius"].values, ds["pipe.radius"].values)


def test_speed_gives_every_scenario(pw):
    job = pw.Job(text=SCENARIOS, set={"gait.s": 0.25, "gait.x2": 0.11})
    r = pw.speed(job)
    assert len(r["scenarios"]) == 6
    v = [e["V_exact"] for e in r["scenarios"]]
    infeasible = [j for j, e in enumerate(r["scenarios"]) if not e["feasible"]]
    worst = infeasible[0] if infeasible else v.index(min(v))  # the first infeasible, else the first slowest
    assert r["worst_scenario"] == worst
    assert r["V_exact"] == r["scenarios"][worst]["V_exact"] and r["status"] == r["scenarios"][worst]["status"]
    assert r["scenarios"][5]["point"] == {"pipe.roll": 0.7853981633974483, "pipe.radius": 0.4}


def test_without_scenarios_each_design_is_its_own_worst(pw):
    ds = pw.speed_many(pw.Job(), {"gait.s": np.array([0.1, 0.2, 0.3])})
    assert "V_exact_scenario" not in ds and "scenario" not in ds.dims
    np.testing.assert_array_equal(ds.V_exact_mean.values, ds.V_exact.values)
    assert (ds.worst_scenario.values == 0).all()


def test_scenarios_from_python_values(pw):
    job = pw.Job(set={"scenarios.axes": [{"key": "pipe.roll", "values": [0.0, 0.5]}],
                      "scenarios.zip": [{"key": "env.mu", "values": [0.5, 1.0]}, {"key": "mass.m", "values": [5, 6]}]})
    same = pw.Job(text="""[scenarios]
axes = [ { key = "pipe.roll", values = [0.0, 0.5] } ]
zip = [ { key = "env.mu", values = [0.5, 1.0] }, { key = "mass.m", values = [5, 6] } ]
""")
    assert job._job.fingerprint() == same._job.fingerprint()
    points = pw.Job(set={"scenarios.points": [{"pipe.radius": 0.35}, {"pipe.radius": 0.4}]})
    assert pw.speed(points)["scenarios"][1]["point"] == {"pipe.radius": 0.4}
