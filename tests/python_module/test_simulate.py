"""pw.simulate gives what `pipewalker simulate` writes: the same variables, coordinates,
attributes and values, bit for bit."""
import os
import warnings

import numpy as np
import pytest
import xarray as xr

from conftest import CONFIGS, cli, set_args

EXAMPLE1 = os.path.join(CONFIGS, "example1.toml")


def same_dataset(mine, ref):
    assert set(mine.variables) == set(ref.variables)
    assert set(mine.coords) == set(ref.coords)
    assert dict(mine.sizes) == dict(ref.sizes)
    for name in ref.variables:
        assert mine[name].dims == ref[name].dims, name
        assert mine[name].dtype == ref[name].dtype, name
        np.testing.assert_array_equal(mine[name].values, ref[name].values, err_msg=name)
        assert mine[name].attrs.keys() == ref[name].attrs.keys(), name
        for k in ref[name].attrs:
            np.testing.assert_array_equal(mine[name].attrs[k], ref[name].attrs[k], err_msg=f"{name}.{k}")
    keys = set(ref.attrs) - {"created_utc", "history"}  # when and by which command (the CLI's, the call)
    assert set(mine.attrs) - {"created_utc", "history"} == keys
    assert mine.attrs["history"].endswith(" in python3 " + " ".join(__import__("sys").argv)), mine.attrs["history"]
    for k in keys:
        np.testing.assert_array_equal(mine.attrs[k], ref.attrs[k], err_msg=k)


@pytest.mark.parametrize("values", [{}, {"robot.l2": 0.19, "gait.x2": [0.1, 0.08, 0.06, 0.04], "solver.samples": 64}])
def test_equals_the_cli_file(pw, tmp_path, values):
    speed = 0.05
    out = tmp_path / "step.h5"
    cli("simulate", EXAMPLE1, "--speed", speed, "-o", out, *set_args(values))
    with xr.open_dataset(out, engine="h5netcdf") as ds:
        ref = ds.load()
    for var in ref.variables.values():  # the words' checksum belongs to the file, not to the data
        var.attrs.pop(pw._core.STRINGS_CHECKSUM, None)
    mine = pw.simulate(pw.Job(EXAMPLE1, set=values), speed=speed)
    same_dataset(mine, ref)
    assert mine.attrs["kind"] == "step" and mine.attrs["speed"] == speed
    assert mine.sizes["sample"] == (values.get("solver.samples", 100) + 1)


def test_warnings_as_the_cli(pw, tmp_path):
    """Beyond V a drive limit breaks: the executable warns, and so does the module."""
    out = tmp_path / "fast.h5"
    proc = cli("simulate", EXAMPLE1, "--speed", 0.2, "-o", out)
    cli_warning = proc.stderr.strip().removeprefix("pipewalker: warning: ")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        pw.simulate(pw.Job(EXAMPLE1), speed=0.2)
    assert [str(w.message) for w in caught] == [cli_warning]
    assert "drive limits broken" in cli_warning


def test_binding_point_from_the_core(pw):
    """At V the closest approach to the envelope is the binding limit `speed` reports."""
    job = pw.Job(EXAMPLE1)
    sp = pw.speed(job)
    step = pw.simulate(job, speed=sp["V"])
    c = pw.closest_limit(step)
    assert (c["leg"], ["hip", "knee"][c["joint"]], c["condition"]) == (
        sp["binding"]["leg"], sp["binding"]["joint"], sp["binding"]["condition"])
    assert 0.99 < c["use"] <= 1.0
    assert abs(c["sample"] / 100 - sp["binding"]["phase"]) <= 0.011
    # Job.from_step rebuilds the same design from the step's attributes
    assert pw.speed(pw.Job.from_step(step))["V_exact"] == sp["V_exact"]


def test_leg_points_on_the_wall(pw):
    job = pw.Job(EXAMPLE1)
    step = pw.simulate(job, speed=0.079)
    pts = pw.leg_points(step)
    v = job.values()
    sup = step["supporting"].transpose("sample", "leg").values.astype(bool)
    radial = np.hypot(pts["foot"][..., 1], pts["foot"][..., 2])
    np.testing.assert_allclose(radial[sup], v["pipe.radius"], atol=1e-9)
    np.testing.assert_allclose(np.linalg.norm(pts["knee"] - pts["hip"][None], axis=-1), v["robot.l1"], atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(pts["foot"] - pts["knee"], axis=-1), v["robot.l2"], atol=1e-12)
