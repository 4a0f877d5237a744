"""pipewalker from Python: the model of the C++ core, in memory.

    import pipewalker as pw                      # PYTHONPATH=build/python
    job = pw.Job("configs/paper/example1.toml", set={"robot.l2": 0.2})
    pw.speed(job)                                # dict, as `pipewalker speed --json`
    ds = pw.speed_many(job, {"gait.s": s, "gait.x2": x2})   # xarray over `design`
    step = pw.simulate(job, speed=0.079)         # xarray, as `pipewalker simulate` writes
    pw.sweep(job, output="out.h5"); pw.optimize(job, start_from="sweep.h5")
    pw.keys()                                    # every job key: unit, default, description

Everything is computed by the same C++ libraries as the `pipewalker` executable (the compiled
module `pipewalker._core`); this file only converts arguments and wraps results in xarray.
Bad input raises `pipewalker.InputError`, a ValueError, with the executable's words.
"""
from __future__ import annotations

import functools
import io
import json
import math
import numbers
import os
import tempfile
import warnings
from collections.abc import Mapping

import numpy as np

from . import _core

__version__ = _core.__version__
InputError = _core.InputError

__all__ = ["Job", "speed", "speed_many", "simulate", "sweep", "optimize", "keys", "InputError",
           "leg_points", "limit_use", "envelope_polygon", "envelope_psi", "closest_limit", "CONDITION_NAMES", "JOINT_NAMES", "codes",
           "__version__"]

CONDITION_NAMES = dict(_core.condition_names())  # {0: "none", 1: "speed_limit", ...}
JOINT_NAMES = tuple(_core.joint_names())  # by joint index: ("hip", "knee")


def _joint_index(joint) -> int:
    """A joint given by index (0, 1) or by its name in JOINT_NAMES."""
    return JOINT_NAMES.index(joint) if isinstance(joint, str) else int(joint)


def _toml(value, key) -> str:
    """A Python value as TOML text (what `--set KEY=VALUE` takes)."""
    if isinstance(value, (bool, np.bool_)):
        return "true" if value else "false"
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        v = float(value)
        return repr(v) if math.isfinite(v) else ("nan" if v != v else ("inf" if v > 0 else "-inf"))
    if isinstance(value, str):
        return json.dumps(value)
    if isinstance(value, Mapping):  # an inline table: {"key": "pipe.roll", "values": [0, 0.5]}
        return "{ " + ", ".join(f"{json.dumps(str(k))} = {_toml(v, key)}" for k, v in value.items()) + " }"
    if isinstance(value, (list, tuple)) and any(isinstance(v, Mapping) for v in value):  # a list of tables
        return "[" + ", ".join(_toml(v, key) for v in value) + "]"
    if isinstance(value, (list, tuple, np.ndarray)):
        return "[" + ", ".join(_toml(v, key) for v in np.asarray(value, dtype=object).ravel()) + "]"
    raise InputError(f"--set {key}: expected a number, a string, an array or a table, got {type(value).__name__}")


class Job:
    """A job: the defaults, or a job file, with overrides `set` ({key: value}, the keys of
    `pipewalker keys`), read and checked by the executable's job reader (same messages: a bad
    key or value raises InputError, a ValueError, naming the key and what was expected).
    `text`: the job file's content instead of a path."""

    def __init__(self, path=None, set: Mapping | None = None, *, text: str | None = None):  # noqa: A002
        overrides = [f"{k}={_toml(v, k)}" for k, v in (set or {}).items()]
        if path is not None and text is not None:
            raise ValueError("Job: give a path or a text, not both")
        if path is not None:
            self._job = _core.load_job(os.fspath(path), overrides)
        else:
            self._job = _core.parse_job(text or "", "<job text>" if text is not None else "<defaults>", overrides)
        self._set = dict(set or {})
        self._path = None if path is None else os.fspath(path)
        self._text = text

    def with_set(self, set: Mapping) -> "Job":  # noqa: A002
        """The same job with more overrides (applied after this job's)."""
        merged = {**self._set, **dict(set)}
        return Job(self._path, merged, text=self._text)

    @classmethod
    def from_step(cls, step) -> "Job":
        """The design a step was computed with, from its `design.<key>` attributes (an
        xarray.Dataset from simulate, a simulate file, or a sweep's stored trajectory)."""
        attrs = step.attrs if hasattr(step, "attrs") else dict(step)
        numeric = {k["key"] for k in _keys() if k["numeric"]}
        values = {}
        for name, v in attrs.items():
            if not name.startswith("design."):
                continue
            key = name[len("design."):]
            if key in numeric:
                arr = np.atleast_1d(np.asarray(v, dtype=float))
                if arr.size == 1 and math.isfinite(float(arr[0])):
                    values[key] = float(arr[0])
                elif arr.size > 1 and np.all(np.isfinite(arr)):
                    values[key] = [float(x) for x in arr]
        if not values:
            raise ValueError("this step carries no design.<key> attributes (written by an older pipewalker?): "
                             "re-run `pipewalker simulate` or the sweep with this version")
        for k in ("gait.gamma",):
            if k in values:
                values[k] = [int(round(x)) for x in np.atleast_1d(values[k])]
        for k in list(values):
            if k.startswith("gait.gamma[") or k == "solver.samples":
                values[k] = int(round(values[k]))
        for key in ("solver.kappa", "solver.mode"):
            if f"design.{key}" in attrs:
                values[key] = str(attrs[f"design.{key}"])
        rule = str(attrs.get("design.gait.lift_rule", ""))
        if "gait.lift" not in values and rule in ("min", "max"):
            values["gait.lift"] = rule
        # whole-array keys first so that element keys (if any) refine them
        ordered = dict(sorted(values.items(), key=lambda kv: "[" in kv[0]))
        return cls(set=ordered)

    @property
    def path(self) -> str:
        return self._job.path

    @property
    def text(self) -> str:
        return self._job.text

    @property
    def overrides(self) -> list[str]:
        return list(self._job.overrides)

    def values(self) -> dict:
        """Every numeric parameter's value (NaN where derived and not set)."""
        return dict(_core.parameter_values(self._job))

    def __getitem__(self, key):
        values = self.values()
        if key not in values:
            raise KeyError(f"{key}: not a numeric job key (see pipewalker.keys())")
        return values[key]

    def __repr__(self):
        where = self._path or ("<text>" if self._text is not None else "<defaults>")
        return f"pipewalker.Job({where!r}, set={self._set!r})"


def _as_job(job) -> Job:
    if job is None:
        return Job()
    if isinstance(job, Job):
        return job
    if isinstance(job, (str, os.PathLike)):
        return Job(job)
    raise TypeError("job: a pipewalker.Job, a job file path or None (the defaults)")


def speed(job=None) -> dict:
    """V of one design: the object `pipewalker speed --json` prints, as a dict (V None where
    infeasible)."""
    return json.loads(_core.speed_json(_as_job(job)._job))


@functools.lru_cache(maxsize=1)
def _keys():
    return tuple(dict(k) for k in _core.keys())


def keys() -> list[dict]:
    """Every job key: {key, unit, default (TOML text, "" when derived), description, table,
    numeric} (the table `pipewalker keys` prints)."""
    return [dict(k) for k in _keys()]


def _sweep_field_attrs() -> dict:
    """The attributes of every per-design dataset of a sweep file: {name: attrs}."""
    return _sweep_template(("gait.s",), (0.3,))[0]


@functools.lru_cache(maxsize=64)
def _sweep_template(keys: tuple, values: tuple):
    """({field: attrs}, {key: attrs}) of a one-design sweep over `keys` (at `values`) that the
    C++ writes: the attributes follow the sweep file layout, whatever it is."""
    import xarray as xr
    axes = ", ".join(f"{{ key = {json.dumps(k)}, values = [{_toml(v, k)}] }}" for k, v in zip(keys, values))
    job = Job(text=f"[sweep]\naxes = [{axes}]\n")
    with tempfile.TemporaryDirectory(prefix="pipewalker-py-") as tmp:
        out = os.path.join(tmp, "template.h5")
        _core.sweep(job._job, out, False, False, 1, True)
        with xr.open_dataset(out, engine="h5netcdf") as ds:
            fields = {name: dict(var.attrs) for name, var in ds.data_vars.items() if var.dims == tuple(keys)}
            coords = {k: dict(ds[k].attrs) for k in keys}
    return fields, coords


def codes() -> dict:
    """The integer codes of the sweep files' datasets, {dataset: {code: word}} (status,
    binding_leg, binding_joint, binding_condition), from their flag_values/flag_meanings."""
    out = {}
    for name, attrs in _sweep_field_attrs().items():
        if "flag_values" in attrs and "flag_meanings" in attrs:
            values = np.atleast_1d(attrs["flag_values"]).tolist()
            out[name] = dict(zip((int(v) for v in values), str(attrs["flag_meanings"]).split()))
    return out


def speed_many(job, values: Mapping, threads: int | None = None):
    """V of len(array) designs: design i is `job` with values[key][i] set on every key (numeric
    keys of pipewalker.keys(), e.g. "gait.s", "gait.x2", "gait.x2[2]"; arrays of equal length),
    evaluated by the sweep's code on `threads` TBB threads (default all cores; the GIL is
    released). Returns an xarray.Dataset over `design`: V, V_exact, feasible, status, binding_*,
    V_exact_mean, worst_scenario with the sweep file's attributes and codes, the inputs as
    coordinates. With the job's [scenarios] each design is evaluated in every scenario (V, V_exact,
    status, binding_* its worst's) and V_exact_scenario is over (design, scenario), the scenario
    keys coordinates over `scenario`. Bit-identical to a `pipewalker sweep` of the same designs for
    any thread count."""
    import xarray as xr
    job = _as_job(job)
    if not values:
        raise InputError("speed_many: expected at least one key with an array of values")
    names = [str(k) for k in values]
    arrays = [np.ascontiguousarray(np.atleast_1d(np.asarray(values[k], dtype=float))) for k in values]
    for k, a in zip(names, arrays):
        if a.ndim != 1:
            raise InputError(f"{k}: expected a 1-D array of values, got shape {a.shape}")
    fields = _core.speed_many(job._job, names, arrays, 0 if threads is None else int(threads))
    n = arrays[0].size if arrays else 0
    if n:
        templ, coord_attrs = _sweep_template(tuple(names), tuple(float(a[0]) for a in arrays))
    else:
        templ, coord_attrs = _sweep_field_attrs(), {}
    per_scenario = fields.pop("V_exact_scenario", None)
    data = {name: ("design", fields[name], templ.get(name, {})) for name in fields}
    coords = {k: ("design", a, coord_attrs.get(k, {})) for k, a in zip(names, arrays)}
    if per_scenario is not None:  # [scenarios]: every scenario's V_exact, its keys over `scenario`
        scenario_keys = _core.scenarios(job._job)
        units = {k["key"]: k for k in _keys()}
        data["V_exact_scenario"] = (("design", "scenario"), per_scenario, {
            "units": "m/s", "long_name": "V_exact of the design in each scenario; NaN where infeasible in that "
                                         "scenario or in scan mode"})
        coords["scenario"] = ("scenario", np.arange(per_scenario.shape[1], dtype=np.int64),
                              {"units": "1", "long_name": "index of the scenario"})
        for key, v in scenario_keys.items():
            coords[key] = ("scenario", v, {"units": units.get(key, {}).get("unit", "1"),
                                           "long_name": units.get(key, {}).get("description", key)})
    ds = xr.Dataset(data, coords=coords)
    ds.attrs.update(pipewalker_version=__version__, kind="speed_many", job_path=job.path,
                    job_fingerprint=f"{job._job.fingerprint():016x}")
    return ds


def simulate(job=None, speed: float = None):  # noqa: A002 (the CLI's option name)
    """One step at `speed` [m/s]: an xarray.Dataset with the variables, coordinates and
    attributes `pipewalker simulate` writes (the same writer, read back from its bytes).
    An infeasible gait or a broken drive limit gives a warning, as the executable does."""
    import xarray as xr
    if speed is None:
        raise InputError("--speed: expected a positive, finite speed in m/s, got none")
    data, notes = _core.simulate_file(_as_job(job)._job, float(speed))
    for note in notes:
        warnings.warn(note, stacklevel=2)
    with xr.open_dataset(io.BytesIO(data), engine="h5netcdf") as ds:
        return ds.load()


def sweep(job, output=None, resume: bool = False, threads: int | None = None, force: bool = False,
          quiet: bool = True):
    """Runs the job's [sweep] as `pipewalker sweep` does (same chunks, resume, file) and returns
    the file opened (pipewalker_results.open_sweep if importable, else xarray). `output`:
    default the job's [output] file or results/<job stem>.h5."""
    job = _as_job(job)
    if output is None and job.path.startswith("<"):
        raise InputError("output: expected a file name (the job has no file to name it after)")
    summary = _core.sweep(job._job, "" if output is None else os.fspath(output), bool(resume), bool(force),
                          0 if threads is None else int(threads), bool(quiet))
    if summary["interrupted"]:
        raise KeyboardInterrupt(f"sweep interrupted: {summary['chunks_done']} of {summary['chunks_total']} chunks "
                                f"done, kept in {summary['chunk_directory']}; continue with resume=True")
    ds = _open_result(summary["output"], "sweep")
    ds.attrs["run_summary"] = summary["summary"]
    return ds


def optimize(job, start_from=None, output=None, force: bool = False):
    """Runs the job's [optimize] as `pipewalker optimize` does (starts: the best designs of the
    sweep file `start_from`, else the job's starts) and returns the /optimum group opened, with
    the command's JSON summary as attribute `result` (a dict)."""
    job = _as_job(job)
    if output is None and job.path.startswith("<"):
        raise InputError("output: expected a file name (the job has no file to name it after)")
    run = _core.optimize(job._job, "" if start_from is None else os.fspath(start_from),
                         "" if output is None else os.fspath(output), bool(force))
    for note in run["warnings"]:
        warnings.warn(note, stacklevel=2)
    ds = _open_result(run["output"], "optimize")
    ds.attrs["result"] = json.loads(run["json"])
    return ds


def _open_result(path, kind):
    try:
        import pipewalker_results as pr  # scripts/ on sys.path: labels, list_designs, ...
    except ImportError:
        pr = None
    if pr is not None:
        return pr.open_sweep(path) if kind == "sweep" else pr.open_optimum(path)
    import xarray as xr
    with xr.open_dataset(path, engine="h5netcdf", group=None if kind == "sweep" else "optimum") as ds:
        return ds.load()


# ---- geometry and envelope use, for drawing (core/body_frame.hpp, core/limit_use.hpp) -------------

def _step_job(step_or_job) -> Job:
    return step_or_job if isinstance(step_or_job, Job) else Job.from_step(step_or_job)


def leg_points(step, job: Job | None = None) -> dict:
    """Hip (8, 3), knee and foot (sample, 8, 3) of every leg in the body frame S [m], from the
    step's joint angles q (1.4), (1.1), (1.2). `job`: the design (default: the step's own)."""
    job = job or _step_job(step)
    q = np.ascontiguousarray(step["q"].transpose("sample", "leg", "joint").values, dtype=float)
    hip, knee, foot = _core.leg_points(job._job, q)
    return {"hip": hip, "knee": knee, "foot": foot}


def limit_use(job: Job, joint, qdot, torque):
    """How much of the drive envelope (5.5)-(5.6) points (q', M) of joint 0/"hip" or 1/"knee"
    use (1 on the boundary), and the nearest condition's code (CONDITION_NAMES)."""
    j = _joint_index(joint)
    qdot = np.ascontiguousarray(qdot, dtype=float)
    torque = np.ascontiguousarray(np.broadcast_to(torque, qdot.shape), dtype=float)
    return _core.limit_use(_as_job(job)._job, j, qdot, torque)


def envelope_polygon(job: Job, joint) -> np.ndarray:
    """The admissible (q', M) region of joint 0/"hip" or 1/"knee" as a closed polygon (k, 2)."""
    j = _joint_index(joint)
    return _core.envelope_polygon(_as_job(job)._job, j)


def envelope_psi(job: Job, joint, w) -> np.ndarray:
    """Psi(w) of (5.6) for joint 0/"hip" or 1/"knee": the torque bound at joint speed w
    (M <= Psi(q'), M >= -Psi(-q')), elementwise [N m]."""
    j = _joint_index(joint)
    return _core.envelope_psi(_as_job(job)._job, j, np.ascontiguousarray(w, dtype=float))


def closest_limit(step, job: Job | None = None, leg: int | None = None, joint: int | None = None) -> dict:
    """Where a step comes closest to its drive envelope: {leg (1..8), joint (0/1), sample, use,
    condition}. With `leg` (1..8) and `joint`, only that joint is searched."""
    job = job or _step_job(step)
    qdot = np.ascontiguousarray(step["qdot"].transpose("sample", "leg", "joint").values, dtype=float)
    torque = np.ascontiguousarray(step["torque"].transpose("sample", "leg", "joint").values, dtype=float)
    r = _core.closest_limit(job._job, qdot, torque, -1 if leg is None else int(leg) - 1,
                            -1 if joint is None else int(joint))
    r["leg"] += 1
    return dict(r)
