"""Reading pipewalker's HDF5 files (layouts in io/HDF5_LAYOUT.md) into xarray Datasets.

Everything here returns data loaded into memory; the files are closed again.
"""
from __future__ import annotations

import os
import warnings

import h5py
import numpy as np
import xarray as xr

import pipewalker

__all__ = [
    "open_sweep", "open_step", "as_step", "open_optimum", "open_any_step", "list_designs", "design_step",
    "sweep_axes", "design_params", "file_kind", "CODE_LABELS", "LEG_PLANE", "open_sensitivity", "open_uncertainty",
    "study_output",
]

# Words of the integer code datasets (the C++ writers' flag_values/flag_meanings, through the
# module), used when a file lacks them.
CODE_LABELS = pipewalker.codes()
STRINGS_CHECKSUM = pipewalker._core.STRINGS_CHECKSUM  # an attribute of the file, dropped on reading
LEG_PLANE = np.array([1, 1, 1, 1, 2, 2, 2, 2])  # legs 1-4 in plane pi1 (xy), 5-8 in pi2 (xz)


def _clean_attrs(attrs) -> dict:
    out = {}
    for k, v in dict(attrs).items():
        if isinstance(v, (bytes, np.bytes_)):
            v = v.decode("utf-8", "replace")
        elif isinstance(v, np.ndarray) and v.dtype.kind in "SO" and v.ndim == 1:
            v = [x.decode() if isinstance(x, bytes) else x for x in v]
        if k in ("DIMENSION_LIST", "REFERENCE_LIST", "CLASS", "NAME", "_Netcdf4Dimid"):
            continue
        out[k] = v
    return out


def _read_h5py(path, group):
    """Fallback reader (h5py) for groups h5netcdf refuses (e.g. a dataset with some dimensions
    labelled by scales and others not). Dimensions are named after their scales."""
    with h5py.File(path, "r") as f:
        g = f[group] if group else f
        coords, data = {}, {}
        for name, obj in g.items():
            if not isinstance(obj, h5py.Dataset):
                continue
            dims = []
            for k, dim in enumerate(obj.dims):
                dims.append(dim[0].name.rsplit("/", 1)[-1] if len(dim) else f"{name}_dim{k}")
            var = xr.Variable(dims, obj[()], attrs=_clean_attrs(obj.attrs))
            if obj.is_scale or name in dims:
                coords[name] = var
            else:
                data[name] = var
        return xr.Dataset(data, coords=coords, attrs=_clean_attrs(g.attrs))


def _open(path, group=None, isel=None) -> xr.Dataset:
    """A group of a file as a Dataset in memory; `isel` ({dim: index}) reads only that part."""
    path = os.fspath(path)
    if not os.path.exists(path):
        raise FileNotFoundError(path)
    group = None if group in (None, "", "/") else group.strip("/")
    try:
        with xr.open_dataset(path, engine="h5netcdf", group=group, phony_dims="access") as ds:
            ds = (ds.isel(isel) if isel else ds).load()
    except (ValueError, TypeError) as exc:  # h5netcdf is strict about dimension scales
        warnings.warn(f"{path}: h5netcdf could not read {group or '/'} ({exc}); read with h5py instead")
        ds = _read_h5py(path, group)
        ds = ds.isel(isel) if isel else ds
    ds.attrs = _clean_attrs(ds.attrs)
    for var in ds.variables.values():  # the words' checksum (io/hdf5.hpp) is the file's, not the data's
        var.attrs.pop(STRINGS_CHECKSUM, None)
    ds.encoding["source"] = path
    return ds


def file_kind(path) -> str:
    """The root attribute `kind` of a pipewalker file: "step", "sweep" or "optimize"."""
    with h5py.File(path, "r") as f:
        kind = f.attrs.get("kind", "")
    return kind.decode() if isinstance(kind, bytes) else str(kind)


def _labels(codes: xr.DataArray, name: str) -> xr.DataArray:
    table = dict(CODE_LABELS.get(name, {}))
    values, meanings = codes.attrs.get("flag_values"), codes.attrs.get("flag_meanings")
    if values is not None and meanings:
        table = dict(zip(np.atleast_1d(values).tolist(), str(meanings).split()))
    lookup = np.vectorize(lambda c: table.get(int(c), f"code_{int(c)}"), otypes=[object])
    labels = lookup(codes.values).astype(str) if codes.size else codes.values.astype(str)
    return xr.DataArray(labels, dims=codes.dims, coords=codes.coords,
                        attrs={"units": "1", "description": f"{name} as a word ({', '.join(table.values())})"})


def sweep_axes(ds: xr.Dataset) -> list[str]:
    """The sweep's axis keys, in job order (first axis slowest)."""
    axes = ds.attrs.get("axes")
    if isinstance(axes, str) and axes.strip():
        return [a for a in axes.splitlines() if a.strip()]
    return list(ds["V"].dims)


def open_sweep(path) -> xr.Dataset:
    """A sweep file's root as an xarray Dataset over the sweep axes (V, V_exact, status,
    binding_*), plus the string variables `status_label`, `binding_joint_label` and
    `binding_condition_label` decoded from the integer codes."""
    ds = _open(path)
    if ds.attrs.get("kind") != "sweep":
        raise ValueError(f"{path}: kind is {ds.attrs.get('kind')!r}, not a sweep file")
    for name in ("status", "binding_joint", "binding_condition"):
        if name in ds:
            ds[name + "_label"] = _labels(ds[name], name)
    return ds


def open_step(path, group="/") -> xr.Dataset:
    """A step (`pipewalker simulate`, or the group /optimum/step) as a Dataset over
    (sample, leg, joint | axis | component), with the coordinate `phase` = t/T on `sample`.
    For an optimize file the root is not a step: group "/" then means /optimum/step."""
    with h5py.File(path, "r") as f:
        g = f[group] if group not in (None, "", "/") else f
        if "q" not in g and "optimum/step" in f and group in (None, "", "/"):
            group = "optimum/step"
        elif "q" not in g:
            kind = f.attrs.get("kind", "")
            hint = " (a sweep: use design_step(path, index))" if kind in ("sweep", b"sweep") else ""
            raise ValueError(f"{path}: group {group!r} holds no step{hint}")
    ds = _open(path, group)
    return _with_phase(ds)


def _with_phase(ds: xr.Dataset) -> xr.Dataset:
    t = ds["t"].values
    period = float(ds.attrs.get("period", t[-1] - t[0]))
    ds = ds.assign_coords(phase=("sample", (t - t[0]) / period,
                                 {"units": "1", "description": "phase t/T of the step"}))
    if "joint" in ds.coords and "joint_name" not in ds.coords:
        labels = str(ds["joint"].attrs.get("labels", "hip knee")).split()
        ds = ds.assign_coords(joint_name=("joint", labels[: ds.sizes["joint"]]))
    return ds


def as_step(step) -> xr.Dataset:
    """A step Dataset as open_step gives it (coordinate `phase`, `joint_name`), from a path (any
    file, see open_any_step) or a Dataset, e.g. pipewalker.simulate's."""
    if not isinstance(step, xr.Dataset):
        return open_any_step(step)
    return step if "phase" in step.coords else _with_phase(step)


def open_optimum(path) -> xr.Dataset:
    """The /optimum group of an optimize file (start/end points, history; attributes
    `V_exact`, `V`, `point.<key>`, binding_*). Attribute `variables` becomes a list. The
    step at the optimum: open_step(path) (= the group /optimum/step)."""
    ds = _open(path, "optimum")
    if isinstance(ds.attrs.get("variables"), str):
        ds.attrs["variables"] = [v for v in ds.attrs["variables"].splitlines() if v.strip()]
    root = _open_root_attrs(path)
    ds.attrs.setdefault("job_text", root.get("job_text", ""))
    ds.attrs.setdefault("kind", root.get("kind", "optimize"))
    return ds


def _open_root_attrs(path) -> dict:
    with h5py.File(path, "r") as f:
        return _clean_attrs(f.attrs)


def design_params(ds: xr.Dataset) -> dict:
    """The design numbers a step carries (`design.<key>` attributes) as {key: value}: for a
    sweep trajectory from design_step, the stored /trajectories/design_values and
    derived_values of that design."""
    return {k[len("design."):]: v for k, v in ds.attrs.items() if k.startswith("design.")}


def _as_sweep(ds_or_path) -> xr.Dataset:
    return ds_or_path if isinstance(ds_or_path, xr.Dataset) else open_sweep(ds_or_path)


def list_designs(ds, feasible_only=False, sort_by=None, limit=None) -> list[dict]:
    """The sweep's designs as a list of dicts: `index` (linear C-order grid index), one entry per
    axis key, `V`, `V_exact`, `status`, `binding_leg` (1..8, 0 none), `binding_joint`,
    `binding_condition` (words), `binding_phase`. `sort_by`: a key to sort on, descending
    (e.g. "V"; NaN last). `ds`: a Dataset from open_sweep or a path."""
    ds = _as_sweep(ds)
    axes = sweep_axes(ds)
    shape = tuple(ds.sizes[a] for a in axes)
    V = ds["V"].transpose(*axes).values.ravel()
    columns = {name: ds[name].transpose(*axes).values.ravel()
               for name in ("V_exact", "binding_leg", "binding_phase") if name in ds}
    for name in ("status", "binding_joint", "binding_condition"):
        if name + "_label" in ds:
            columns[name] = ds[name + "_label"].transpose(*axes).values.ravel()
    grid = np.unravel_index(np.arange(V.size), shape)
    axis_values = [ds[a].values for a in axes]
    rows = []
    for i in range(V.size):
        if feasible_only and not np.isfinite(V[i]):
            continue
        row = {"index": i}
        for k, a in enumerate(axes):
            row[a] = float(axis_values[k][grid[k][i]])
        row["V"] = float(V[i])
        for name, col in columns.items():
            value = col[i]
            row[name] = str(value) if name in ("status", "binding_joint", "binding_condition") \
                else (int(value) if name == "binding_leg" else float(value))
        rows.append(row)
    if sort_by is not None:
        def key(row):
            v = row[sort_by]
            missing = isinstance(v, float) and np.isnan(v)
            return (not missing, 0.0 if missing else v)
        rows.sort(key=key, reverse=True)
    return rows[:limit] if limit is not None else rows


def _grid_index(ds: xr.Dataset, which) -> int:
    axes = sweep_axes(ds)
    return _grid_index_of(axes, {a: ds[a].values for a in axes}, which)


def _grid_index_of(axes: list[str], axis_values: dict, which) -> int:
    """The linear grid index of `which` on the grid of `axes` (values per axis, job order)."""
    shape = tuple(len(axis_values[a]) for a in axes)
    if isinstance(which, (int, np.integer)):
        if not 0 <= which < int(np.prod(shape)):
            raise IndexError(f"design index {which} outside 0..{int(np.prod(shape)) - 1}")
        return int(which)
    if isinstance(which, (tuple, list)):
        return int(np.ravel_multi_index(tuple(int(i) for i in which), shape))
    if isinstance(which, dict):
        unknown = set(which) - set(axes)
        if unknown:
            raise KeyError(f"not sweep axes: {sorted(unknown)} (axes: {axes})")
        if set(which) != set(axes):
            raise KeyError(f"give a value for every axis: {axes}")
        multi = []
        for a in axes:
            values = np.asarray(axis_values[a])
            k = int(np.argmin(np.abs(values - which[a])))
            tol = 1e-9 + 1e-6 * max(1.0, float(np.max(np.abs(values))))
            if abs(values[k] - which[a]) > tol:
                raise KeyError(f"{a} = {which[a]} is not on the grid {values.tolist()}")
            multi.append(k)
        return int(np.ravel_multi_index(tuple(multi), shape))
    raise TypeError("which: a linear index, a tuple of per-axis indices, or a dict of axis values")


def _stored_design(group, row: int) -> dict | None:
    """The values stored for trajectory `row` of a sweep's /trajectories (h5py group):
    {key: value} for every parameter key (NaN: derived, not set; whole-array keys such as
    "gait.x2" as arrays of their elements, as in a step's design.* attributes) and the derived
    values h, lift, a2, b2, I2. None when the file does not carry them."""
    if "design_values" not in group or "parameter" not in group:
        return None
    keys = [k.decode() if isinstance(k, bytes) else str(k) for k in group["parameter"][()]]
    row_values = group["design_values"][row, :]
    values = {k: float(v) for k, v in zip(keys, row_values)}
    for key in keys:
        if f"{key}[0]" in values:
            values[key] = np.array([values[f"{key}[{k}]"] for k in range(4) if f"{key}[{k}]" in values])
    if "derived_values" in group and "derived" in group:
        names = [k.decode() if isinstance(k, bytes) else str(k) for k in group["derived"][()]]
        values.update({k: float(v) for k, v in zip(names, group["derived_values"][row, :])})
    return values


def design_step(path, which=None) -> xr.Dataset:
    """One stored trajectory of a sweep file (/trajectories) as a step Dataset, like open_step.
    `which`: None (the first stored: the best for trajectories = "best"), a linear grid index,
    a tuple of per-axis indices, or a dict {axis key: value}. Attributes: speed (= V), period,
    step_length, index, the design's axis values and binding_* from the sweep, and
    `design.<key>`: the values the design was evaluated with (/trajectories/design_values: every
    parameter key, NaN where derived and not set) and the derived `design.h`, `design.lift`,
    `design.a2`, `design.b2`, `design.I2` (/trajectories/derived_values). Files written before
    those datasets existed are refused (ValueError): re-run the sweep."""
    # Only what this design needs is read (h5py, no labelled sweep): the time does not grow with
    # the grid beyond reading the `design` index of the stored steps.
    with h5py.File(path, "r") as f:
        root_attrs = _clean_attrs(f.attrs)
        if root_attrs.get("kind") != "sweep":
            raise ValueError(f"{path}: kind is {root_attrs.get('kind')!r}, not a sweep file")
        if "trajectories" not in f:
            raise LookupError(f"{path} holds no trajectories (job: [output] trajectories = \"best\" or \"all\")")
        axes = [a for a in str(root_attrs.get("axes", "")).splitlines() if a.strip()] or \
            [d[0].name.rsplit("/", 1)[-1] for d in f["V"].dims]
        grid = {a: f[a][()] for a in axes}
        stored = f["trajectories/design"][()].astype(np.int64)
        index = int(stored[0]) if which is None else _grid_index_of(axes, grid, which)
        # `design` ascends for "all" (binary search); "best" holds a few, by V
        k = int(np.searchsorted(stored, index)) if np.all(stored[1:] >= stored[:-1]) else -1
        hits = [k] if 0 <= k < stored.size and stored[k] == index else np.flatnonzero(stored == index).tolist()
        if not hits:
            raise LookupError(f"design {index} is not among the stored trajectories {stored.tolist()[:20]}")
        row = int(hits[0])
        speed = float(f["trajectories/speed"][row])
        design = _stored_design(f["trajectories"], row)
        multi = np.unravel_index(index, tuple(len(grid[a]) for a in axes))
        per_design = {}
        for name in ("V", "V_exact", "binding_leg", "binding_joint", "binding_condition", "binding_phase", "status"):
            if name in f:
                v = f[name][tuple(int(m) for m in multi)]
                per_design[name] = float(v) if np.issubdtype(np.asarray(v).dtype, np.floating) else int(v)
    step = _open(path, "trajectories", isel={"design": row})  # reads this design only
    step = step.drop_vars([v for v in ("grid_index", "speed", "design") if v in step.variables])
    step = step.drop_dims([d for d in step.dims if d not in ("sample", "leg", "joint", "axis", "component")])
    axis_values = {a: float(grid[a][k]) for a, k in zip(axes, multi)}
    t = step["t"].values
    period = float(t[-1] - t[0])
    attrs = {k: v for k, v in root_attrs.items() if k.startswith("job") or k in ("pipewalker_version", "created_utc")}
    attrs.update(kind="step", source="sweep trajectory", index=index, speed=speed, period=period,
                 step_length=speed * period)
    for a, v in axis_values.items():
        attrs[f"axis.{a}"] = v
    attrs.update(per_design)
    if design is None:
        raise ValueError(f"{path}: written by an older pipewalker (its /trajectories lack design_values): "
                         "re-run the sweep with this version to plot its trajectories")
    for key, v in design.items():
        attrs[f"design.{key}"] = v
    step.attrs = attrs
    step.encoding["source"] = os.fspath(path)
    return _with_phase(step)


def open_any_step(path, group=None, design=None) -> xr.Dataset:
    """A step from any pipewalker file: a simulate file (root or `group`), an optimize file
    (/optimum/step) or a sweep with trajectories (`design` as for design_step; default the first
    stored)."""
    kind = file_kind(path)
    if kind == "sweep":
        return design_step(path, design)
    return open_step(path, group or "/")


def open_sensitivity(path) -> xr.Dataset:
    """The /sensitivity group of a `pipewalker sensitivity` file (io/HDF5_LAYOUT.md) over the
    dimension `parameter` (the keys): S1, S1_conf, ST, ST_conf (method "sobol") or mu, mu_star,
    mu_star_conf, sigma ("morris"), lower, upper; `y`, the analysed output of every design, over
    `design`; attributes method, output, n, evaluations, feasible_fraction, ..."""
    path = os.fspath(path)
    if not os.path.exists(path):
        raise FileNotFoundError(path)
    with h5py.File(path, "r") as f:
        if "sensitivity" not in f:
            raise LookupError(f"{path}: no /sensitivity group (not a `pipewalker sensitivity` file)")
        g = f["sensitivity"]
        keys = [k.decode() if isinstance(k, bytes) else str(k) for k in g["parameter"][()]]
        # every column over `parameter`; `y` (each design's output, pipewalker 0.3) over `design`
        data = {name: xr.Variable(("design",) if name == "y" else ("parameter",), obj[()], attrs=_clean_attrs(obj.attrs))
                for name, obj in g.items() if isinstance(obj, h5py.Dataset) and name != "parameter"}
        return xr.Dataset(data, coords={"parameter": keys}, attrs=_clean_attrs(g.attrs))


def study_output(ds: xr.Dataset, output: str) -> xr.DataArray:
    """The analysed output of each design of a study file (sweep/study_output.hpp): V_exact or V
    of a design that walks (status feasible or capped, V > 0), 0 for one that cannot; the
    *_feasible outputs NaN for it; feasible 1 or 0. An output given as an expression of outputs
    and keys is evaluated by the C++ side only: ValueError (files of `pipewalker sensitivity` and
    `uncertainty` store every design's output as the group's `y`, expressions included)."""
    if output not in ("V", "V_exact", "V_feasible", "V_exact_feasible", "feasible"):
        raise ValueError(f"output {output!r} is an expression: its per-design values are not stored "
                         "(the file holds its statistics); evaluate it from the designs' fields")
    status = ds["status"].values
    words = CODE_LABELS.get("status", {})
    walking_codes = [c for c, w in words.items() if w in ("feasible", "capped")]
    V = ds["V"].values
    walks = np.isin(status, walking_codes) & np.isfinite(V) & (V > 0)
    if output == "feasible":
        y = walks.astype(float)
    else:
        base = ds["V_exact" if output.startswith("V_exact") else "V"].values
        y = np.where(walks, base, np.nan if output.endswith("_feasible") else 0.0)
    return xr.DataArray(y, dims=ds["V"].dims, name=output,
                        attrs={"units": "1" if output == "feasible" else "m/s", "long_name": f"analysed output {output}"})


def open_uncertainty(path) -> xr.Dataset:
    """The /uncertainty group of a `pipewalker uncertainty` file (io/HDF5_LAYOUT.md):
    statistic_value/_lower/_upper over `statistic` (P_walk, mean, std), quantile_value/_lower/_upper
    over `quantile`, exceedance/_lower/_upper over `threshold`, failing_* over `parameter`, the
    group's attributes; with `y`, the analysed output of every design, over `design`."""
    path = os.fspath(path)
    if not os.path.exists(path):
        raise FileNotFoundError(path)
    with h5py.File(path, "r") as f:
        if "uncertainty" not in f:
            raise LookupError(f"{path}: no /uncertainty group (not a `pipewalker uncertainty` file)")
    group = _open(path, "uncertainty")
    out = group.copy()
    if "y" in out:  # stored by the analysis (pipewalker 0.3): any output, expressions too
        return out
    try:  # a file of an older pipewalker: the named outputs recomputed from the fields
        out["y"] = study_output(_open(path), str(group.attrs.get("output", "V_exact")))
    except ValueError as exc:  # an expression output: the statistics only
        out.attrs["y"] = str(exc)
    return out


def open_pareto(path) -> xr.Dataset:
    """The /pareto group of a `pipewalker pareto` file, loaded (io/HDF5_LAYOUT.md, "A front")."""
    return _open(path, group="pareto")
