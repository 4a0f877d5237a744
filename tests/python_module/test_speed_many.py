"""pw.speed_many equals a `pipewalker sweep` of the same designs bit for bit (1 and 2 threads),
with the sweep file's attributes and codes; bad input raises ValueError naming the key."""
import os

import numpy as np
import pytest
import xarray as xr

from conftest import cli, same_attrs

JOB = """title = "speed_many against sweep"
[robot]
l2 = 0.17
[sweep]
axes = [
  { key = "robot.l2", values = [0.13, 0.17, 0.21] },
  { key = "gait.s", from = 0.04, to = 0.44, step = 0.05 },
  { key = "gait.x2[2]", values = [0.15, 0.08, 0.01, -0.06] },
  { key = "pipe.roll", values = [0.0, 0.3] },
]
"""
FIELDS = ("V", "V_exact", "feasible", "status", "binding_leg", "binding_joint", "binding_condition", "binding_phase")


def bits(a):
    a = np.ascontiguousarray(a)
    return a.view(np.uint64) if a.dtype == np.float64 else a


@pytest.fixture(scope="module")
def swept(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("speed_many")
    job = tmp / "grid.toml"
    job.write_text(JOB)
    files = {}
    for threads in (1, 2):
        out = tmp / f"grid-j{threads}.h5"
        cli("sweep", job, "-o", out, "-j", threads, "--quiet")
        with xr.open_dataset(out, engine="h5netcdf") as ds:
            files[threads] = ds.load()
    return job, files


def grid_values(ds):
    axes = ds.attrs["axes"].splitlines()
    mesh = np.meshgrid(*[ds[a].values for a in axes], indexing="ij")  # C order: last fastest
    return axes, {a: m.ravel() for a, m in zip(axes, mesh)}


@pytest.mark.parametrize("threads", [1, 2])
def test_bit_identical_to_the_sweep(pw, swept, threads):
    job_path, files = swept
    ref = files[1]
    axes, values = grid_values(ref)
    ds = pw.speed_many(pw.Job(job_path), values, threads=threads)
    assert ds.sizes["design"] == ref["V"].size == 3 * 9 * 4 * 2
    for name in FIELDS:
        want = ref[name].transpose(*axes).values.ravel()
        got = ds[name].values
        assert got.dtype == want.dtype, name
        np.testing.assert_array_equal(bits(got), bits(want), err_msg=name)
        np.testing.assert_array_equal(bits(files[2][name].transpose(*axes).values.ravel()), bits(want))
    assert np.isfinite(ds["V"].values).sum() > 20 and np.isnan(ds["V"].values).sum() > 5  # both kinds


def test_attributes_and_coordinates_from_the_sweep_file(pw, swept):
    job_path, files = swept
    ref = files[1]
    axes, values = grid_values(ref)
    ds = pw.speed_many(pw.Job(job_path), values)
    assert set(FIELDS) <= set(ds.data_vars)
    for name in ds.data_vars:
        assert ds[name].dims == ("design",)
        assert same_attrs(ds[name].attrs, ref[name].attrs), name
    assert "flag_values" in ds["status"].attrs and "flag_meanings" in ds["binding_condition"].attrs
    for a in axes:
        assert a in ds.coords and ds[a].dims == ("design",)
        np.testing.assert_array_equal(ds[a].values, values[a])
        assert same_attrs(ds[a].attrs, ref[a].attrs), a
        assert ds[a].attrs["units"] == ref[a].attrs["units"]
    assert ds.attrs["pipewalker_version"] == pw.__version__


def test_any_thread_count_and_whole_array_keys(pw):
    rng = np.random.default_rng(7)
    n = 3000
    values = {"gait.s": rng.uniform(0.02, 0.5, n), "gait.x2": rng.uniform(-0.1, 0.16, n),
              "mass.m": rng.uniform(3, 8, n)}
    one = pw.speed_many(pw.Job(), values, threads=1)
    for threads in (2, 3, 8):
        many = pw.speed_many(pw.Job(), values, threads=threads)
        for name in FIELDS:
            np.testing.assert_array_equal(bits(many[name].values), bits(one[name].values), err_msg=name)
    # each design equals pw.speed of the same design
    for i in rng.choice(n, 8, replace=False):
        d = pw.speed(pw.Job(set={k: float(v[i]) for k, v in values.items()}))
        if d["V"] is None:
            assert np.isnan(one["V"].values[i])
        else:
            assert d["V"] == one["V"].values[i] and d["V_exact"] == one["V_exact"].values[i]


def test_bad_input_raises_value_error(pw):
    with pytest.raises(ValueError, match=r"robot\.nope: unknown parameter"):
        pw.speed_many(pw.Job(), {"robot.nope": [0.1]})
    with pytest.raises(ValueError, match=r"gait\.s\[design 1\] = -0\.2: must be > 0"):
        pw.speed_many(pw.Job(), {"gait.s": [0.2, -0.2]})
    with pytest.raises(ValueError, match=r"gait\.x2: expected 2 values"):
        pw.speed_many(pw.Job(), {"gait.s": [0.2, 0.3], "gait.x2": [0.1]})
    with pytest.raises(ValueError, match=r"gait\.x2\[1\]: overlaps 'gait\.x2'"):
        pw.speed_many(pw.Job(), {"gait.x2": [0.1], "gait.x2[1]": [0.1]})
    with pytest.raises(ValueError, match="solver.kappa: unknown parameter"):
        pw.speed_many(pw.Job(), {"solver.kappa": [1.0]})


def test_gil_released(pw):
    """Another Python thread runs while speed_many computes."""
    import threading
    import time
    ticks = []
    stop = threading.Event()

    def tick():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    t = threading.Thread(target=tick)
    n = 40000
    values = {"gait.s": np.linspace(0.05, 0.45, n)}
    t.start()
    try:
        t0 = time.perf_counter()
        pw.speed_many(pw.Job(), values, threads=1)
        t1 = time.perf_counter()
    finally:
        stop.set()
        t.join()
    during = [x for x in ticks if t0 < x < t1]
    assert t1 - t0 > 0.05
    assert len(during) >= 5, (len(during), t1 - t0)
