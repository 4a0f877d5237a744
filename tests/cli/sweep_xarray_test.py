#!/usr/bin/python3
"""A sweep file opened with xarray (h5netcdf engine): dims, coordinate labels and values
against h5py. Usage: /usr/bin/python3 tests/cli/sweep_xarray_test.py FILE.h5"""
import sys
import tomllib

import h5py
import numpy as np
import xarray as xr


def job_values(job_text):
    """{key: value} of the design keys a job file sets (numbers only; arrays as lists)."""
    out = {}

    def walk(prefix, table):
        for k, v in table.items():
            key = f"{prefix}.{k}" if prefix else k
            if isinstance(v, dict):
                walk(key, v)
            elif isinstance(v, (int, float)) and not isinstance(v, bool):
                out[key] = float(v)
    job = tomllib.loads(job_text)
    walk("", {k: v for k, v in job.items() if k in ("robot", "mass", "pipe", "gait", "env", "drives")})
    return out


def check_design_values(f, t, axes, shape):
    """/trajectories/design_values: every stored design's axis keys equal the axis values at its
    grid index, the job's keys the job's values, every other key one value for all designs
    (the base design); NaN for the derived keys the job leaves unset; derived_values follow."""
    g = f["trajectories"]
    assert t.design_values.dims == ("design", "parameter"), t.design_values.dims
    assert t.derived_values.dims == ("design", "derived"), t.derived_values.dims
    assert t.design_values.attrs["units"] == "1" and t.design_values.attrs["long_name"]
    assert t.derived_values.attrs["units"] == "1" and t.derived_values.attrs["long_name"]
    assert t.design_values.values.tobytes() == g["design_values"][()].tobytes()
    assert t.derived_values.values.tobytes() == g["derived_values"][()].tobytes()
    keys = [str(k) for k in t.parameter.values]
    assert list(t.derived.values) == ["h", "lift", "a2", "b2", "I2"], t.derived.values
    assert len(t.design_values.attrs["parameter_units"].split("\n")) == len(keys)
    assert len(set(keys)) == len(keys) and "robot.l2" in keys and "gait.x2[3]" in keys, keys
    job = job_values(f.attrs["job_text"])
    assert job, "the job sets design keys"
    K = t.sizes["design"]
    assert K > 0
    for a in axes:  # an axis over a whole array sets every element
        assert a in keys, a
    for i in range(K):
        row = t.design_values.isel(design=i)
        value = {k: float(row.sel(parameter=k)) for k in keys}
        gi = t.grid_index.values[i]
        swept = {}
        for a, k in zip(axes, gi):
            v = float(f[a][k])
            swept[a] = v
            for e in range(4):
                if f"{a}[{e}]" in value:
                    swept[f"{a}[{e}]"] = v
        for k, v in swept.items():
            assert value[k] == v, (i, k, value[k], v)
        for k, v in job.items():
            if k not in swept and k in value:
                assert value[k] == v, (i, k, value[k], v)
        for k in ("robot.a2", "robot.b2", "mass.I2", "gait.lift"):
            if k not in job and k not in swept:
                assert np.isnan(value[k]), (k, value[k])
        first = t.design_values.isel(design=0)
        for k in keys:
            if k not in swept:
                assert np.array_equal(row.sel(parameter=k).values, first.sel(parameter=k).values,
                                      equal_nan=True), k
        d = {str(n): float(x) for n, x in zip(t.derived.values, t.derived_values.values[i])}
        h = value["pipe.radius"] - value["robot.d"]
        assert d["h"] == h, d
        assert abs(d["a2"] - value["robot.l2"] / 2) < 1e-15 and d["b2"] == 0.0, d
        assert abs(d["I2"] - value["mass.m2"] * value["robot.l2"] ** 2 / 3) < 1e-15, d
        assert abs(d["lift"] - 0.5 * min(h - value["robot.l1"], h - value["robot.l2"])) < 1e-15, d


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
        assert v.attrs["units"] == f[name].attrs["units"] and "long_name" in v.attrs, name
    for k in axes:
        assert k in ds.coords, k
        assert np.array_equal(ds[k].values, f[k][()]), k
        assert ds[k].attrs["units"] == "m", (k, ds[k].attrs)
    assert list(ds.status.attrs["flag_meanings"].split())[:4] == ["feasible", "infeasible", "at_rest", "capped"]
    # CF: Conventions, units and long_name on every variable; every dataset checksummed.
    assert f.attrs["Conventions"] == "CF-1.10"
    assert str(f.attrs["instruction_set"]).split()[0] in ("x86-64", "aarch64", "unknown")  # which build computed it
    for name, var in ds.variables.items():
        assert "units" in var.attrs and var.attrs.get("long_name"), name
    checked = []
    # every dataset checksummed but the labels: HDF5 cannot filter variable-length strings
    f.visititems(lambda n, o: checked.append((n, o.fletcher32 or h5py.check_string_dtype(o.dtype) is not None))
                 if isinstance(o, h5py.Dataset) else None)
    assert checked and all(c for _, c in checked), [n for n, c in checked if not c]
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
        assert [str(a) for a in t.axis_dim.values] == axes
        # String label coordinates and t as a coordinate of every step array.
        assert [str(j) for j in t.joint.values] == ["hip", "knee"]
        assert t.torque.sel(leg=1, joint="hip").dims == ("design", "sample")
        assert np.array_equal(t.reaction.sel(component="N").values, g["reaction"][()][..., 1])
        assert np.array_equal(t.foot.sel(axis="y").values, g["foot"][()][..., 1])
        for name in ["q", "qdot", "qddot", "torque", "foot", "reaction", "supporting"]:
            assert "t" in t[name].coords, name
        for name, var in t.variables.items():
            assert "units" in var.attrs and var.attrs.get("long_name"), name
        assert list(t.leg.values) == list(range(1, 9))
        for name in ["t", "q", "qdot", "qddot", "torque", "foot", "reaction", "supporting", "speed",
                     "grid_index", "design"]:
            assert t[name].values.tobytes() == g[name][()].tobytes(), name
        # Each stored design: its grid index, its V, V descending for "best".
        V = f["V"][()]
        for d, gi, sp in zip(t.design.values, t.grid_index.values, t.speed.values):
            assert np.ravel_multi_index(tuple(gi), shape) == d
            assert V[tuple(gi)] == sp
        check_design_values(f, t, axes, shape)
        if f.attrs["trajectories"] == "best":
            assert np.all(np.diff(t.speed.values) <= 0)
            assert t.speed.values[0] == np.nanmax(V)
    print("ok", path)


if __name__ == "__main__":
    main(sys.argv[1])
