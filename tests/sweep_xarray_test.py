#!/usr/bin/python3
"""A sweep file opened with xarray (h5netcdf engine): dims, coordinate labels and values
against h5py. Usage: /usr/bin/python3 tests/sweep_xarray_test.py FILE.h5"""
import sys

import h5py
import numpy as np
import xarray as xr


def main(path):
    f = h5py.File(path, "r")
    assert f.attrs["kind"] == "sweep", f.attrs["kind"]
    axes = f.attrs["axes"].split("\n")
    shape = tuple(f[k].shape[0] for k in axes)

    ds = xr.open_dataset(path, engine="h5netcdf")
    for name in ["V", "V_exact", "feasible", "status", "binding_leg", "binding_joint",
                 "binding_condition", "binding_phase"]:
        v = ds[name]
        assert v.dims == tuple(axes), (name, v.dims, axes)
        assert v.shape == shape, (name, v.shape)
        a, b = v.values, f[name][()]
        assert a.dtype == b.dtype, (name, a.dtype, b.dtype)
        assert a.tobytes() == b.tobytes(), name
        assert v.attrs["units"] == f[name].attrs["units"] and "description" in v.attrs, name
    for k in axes:
        assert k in ds.coords, k
        assert np.array_equal(ds[k].values, f[k][()]), k
        assert ds[k].attrs["units"] == "m", (k, ds[k].attrs)
    assert list(ds.status.attrs["flag_meanings"].split()) == ["feasible", "infeasible", "at_rest", "capped"]
    # Label-based selection works: V at s = 0.06, x2 = 0.08 is Table 2's 0.030.
    assert abs(float(ds.V.sel({"gait.s": 0.06, "gait.x2": 0.08})) - 0.030) < 1e-12
    assert np.isnan(float(ds.V.sel({"gait.s": 0.46, "gait.x2": 0.14})))

    if "trajectories" in f:
        t = xr.open_dataset(path, engine="h5netcdf", group="trajectories")
        g = f["trajectories"]
        k = g["design"].shape[0]
        assert t.sizes["design"] == k and t.sizes["sample"] == g["sample"].shape[0]
        assert t.q.dims == ("design", "sample", "leg", "joint"), t.q.dims
        assert t.reaction.dims == ("design", "sample", "leg", "component")
        assert t.foot.dims == ("design", "sample", "leg", "axis")
        assert t.grid_index.dims == ("design", "axis_dim")
        assert t.axis_dim.attrs["labels"].split("\n") == axes
        assert list(t.leg.values) == list(range(1, 9))
        for name in ["t", "q", "qdot", "qddot", "torque", "foot", "reaction", "supporting", "speed",
                     "grid_index", "design"]:
            assert t[name].values.tobytes() == g[name][()].tobytes(), name
        # Each stored design: its grid index, its V, V descending for "best".
        V = f["V"][()]
        for d, gi, sp in zip(t.design.values, t.grid_index.values, t.speed.values):
            assert np.ravel_multi_index(tuple(gi), shape) == d
            assert V[tuple(gi)] == sp
        if f.attrs["trajectories"] == "best":
            assert np.all(np.diff(t.speed.values) <= 0)
            assert t.speed.values[0] == np.nanmax(V)
    print("ok", path)


if __name__ == "__main__":
    main(sys.argv[1])
