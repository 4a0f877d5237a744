"""pipewalker from Python: the model of the C++ core, in memory.

    import pipewalker as pw                      # installed, or PYTHONPATH=build/python
    job = pw.Job("configs/paper/example1.toml", set={"robot.l2": 0.2})
    pw.speed(job)                                # dict, as `pipewalker speed --json`
    ds = pw.speed_many(job, {"gait.s": s, "gait.x2": x2})   # xarray over `design`
    step = pw.simulate(job, speed=0.079)         # xarray, as `pipewalker simulate` writes
    pw.sweep(job, output="out.h5"); pw.optimize(job, start_from="sweep.h5")
    pw.sensitivity(job, output="s.h5"); pw.uncertainty(job, output="u.h5")   # xarray
    pw.keys()                                    # every job key: unit, default, description

Everything is computed by the same C++ libraries as the `pipewalker` executable (the compiled
module `pipewalker._core`); this file only converts arguments and wraps results in xarray, from
memory (the arrays and the attributes the files would carry, io/file_attributes.hpp). The files
open with pipewalker.results; pipewalker.plot draws them (neither is imported here). A Job
pickles (multiprocessing, Dask, Ray). Bad input raises `pipewalker.InputError`, a ValueError,
with the executable's words.
"""
from __future__ import annotations

import functools
import json
import math
import numbers
import os
import sys
import warnings
from collections.abc import Mapping

import numpy as np

from . import _core

__version__ = _core.__version__
InputError = _core.InputError

__all__ = ["Job", "speed", "speed_many", "simulate", "sweep", "optimize", "pareto", "sensitivity", "uncertainty", "keys", "InputError",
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
    if isinstance(value, Mapping):  # an inline table: [define], a constraint, an objective, ...
        return _toml_table(value, key)
    if isinstance(value, (list, tuple)) and any(isinstance(v, (Mapping, list, tuple)) for v in value):
        return "[" + ", ".join(_toml(v, key) for v in value) + "]"
    if isinstance(value, (list, tuple, np.ndarray)):
        return "[" + ", ".join(_toml(v, key) for v in np.asarray(value, dtype=object).ravel()) + "]"
    raise InputError(f"--set {key}: expected a number, a string, an array or a table, got {type(value).__name__}")


def _toml_table(value: Mapping, key) -> str:
    """{"motor": 1.0, "drives.hip.current_torque": "43 * define.motor"} as a TOML inline table
    (keys with dots quoted: one key each, as [define] writes them)."""
    def name(k):
        k = str(k)
        return k if k and all(c.isalnum() or c in "_-" for c in k) else json.dumps(k)
    return "{ " + ", ".join(f"{name(k)} = {_toml(v, key)}" for k, v in value.items()) + " }"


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

    def __reduce__(self):
        return (_job_from_state, (_job_state(self),))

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


# ---- pickling: what a worker needs to rebuild the same job --------------------------------------
# The resolved job (every value after defaults and overrides, a points CSV inline: a job file that
# parses back to the same job, job/keys.hpp), so a worker needs neither the job file nor the CSV;
# with the original text and overrides the job's outputs record, and its fingerprint to check.

def _job_state(job: Job) -> dict:
    return {"resolved": _core.resolved_text(job._job), "path": job.path, "text": job.text,
            "overrides": job.overrides, "set": job._set, "given_path": job._path, "given_text": job._text,
            "fingerprint": job._job.fingerprint()}


def _job_from_state(state: dict) -> Job:
    job = Job.__new__(Job)
    job._set, job._path, job._text = dict(state["set"]), state["given_path"], state["given_text"]
    job._job = _core.job_from_resolved(state["resolved"], state["path"], state["text"], state["overrides"])
    if job._job.fingerprint() != state["fingerprint"]:
        raise InputError(f"{state['path']}: the job rebuilt from its pickle differs from the pickled one "
                         "(fingerprints differ): was pipewalker changed in between?")
    return job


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


@functools.lru_cache(maxsize=1)
def _field_attrs() -> dict:
    """{field: attrs} of the per-design datasets of a sweep file (io/file_attributes.hpp)."""
    return {name: dict(attrs) for name, attrs in _core.field_attributes().items()}


@functools.lru_cache(maxsize=256)
def _key_attrs(key: str) -> dict:
    """The attributes of a parameter key's coordinate (units, long_name), as the sweep files'."""
    return dict(_core.key_attributes(key))


def _variable(dims, values, attrs):
    """An xarray Variable with its attributes; _FillValue goes into encoding, as xarray reads a file."""
    import xarray as xr
    attrs = dict(attrs)
    encoding = {"_FillValue": attrs.pop("_FillValue")} if "_FillValue" in attrs else {}
    if "coordinates" in attrs:
        encoding["coordinates"] = attrs.pop("coordinates")
    return xr.Variable(dims, values, attrs, encoding=encoding)


def codes() -> dict:
    """The integer codes of the sweep files' datasets, {dataset: {code: word}} (status,
    binding_leg, binding_joint, binding_condition), from their flag_values/flag_meanings."""
    out = {}
    for name, attrs in _field_attrs().items():
        if "flag_values" in attrs and "flag_meanings" in attrs:
            values = np.atleast_1d(attrs["flag_values"]).tolist()
            out[name] = dict(zip((int(v) for v in values), str(attrs["flag_meanings"]).split()))
    return out


_MARGIN_ATTRS = {
    "speed_margin": {"units": "rad/s", "long_name": "no-load speed w0 minus |q'|, at V_exact (5.5); NaN where infeasible"},
    "torque_margin": {"units": "N m", "long_name": "torque slack to the nearest drive limit, at V_exact (5.6); "
                                                   "NaN where infeasible"},
}


def speed_many(job, values: Mapping, threads: int | None = None, margins: bool = False):
    """V of len(array) designs: design i is `job` with values[key][i] set on every key (numeric
    keys of pipewalker.keys(), e.g. "gait.s", "gait.x2", "gait.x2[2]", "gait.gamma",
    "solver.samples"; arrays of equal length), evaluated by the sweep's code on `threads` TBB
    threads (default all cores, at most 4096; the GIL is released, Ctrl-C raises
    KeyboardInterrupt). Returns an xarray.Dataset over `design`: V, V_exact, feasible, status,
    binding_* with the sweep file's attributes and codes, the inputs as coordinates.
    Bit-identical to a `pipewalker sweep` of the same designs for any thread count.
    `margins=True` adds, per design, leg and joint, the core's margins at V_exact (what
    `speed --json` prints; motor sizing): speed_margin (w0 - |q'|, rad/s), torque_margin (N m);
    V is the same. With the job's [scenarios] each design is evaluated in every scenario (V,
    V_exact, status, binding_* and the margins its worst's; V_exact_mean, worst_scenario beside
    them) and V_exact_scenario is over (design, scenario), the scenario keys coordinates over
    `scenario`."""
    import xarray as xr
    job = _as_job(job)
    if not values:
        raise InputError("speed_many: expected at least one key with an array of values")
    names = [str(k) for k in values]
    arrays = [np.ascontiguousarray(np.atleast_1d(np.asarray(values[k], dtype=float))) for k in values]
    for k, a in zip(names, arrays):
        if a.ndim != 1:
            raise InputError(f"{k}: expected a 1-D array of values, got shape {a.shape}")
    fields = _core.speed_many(job._job, names, arrays, 0 if threads is None else _threads(threads), bool(margins))
    templ = _field_attrs()
    data = {}
    for name, v in fields.items():
        if name == _core.SCENARIO_FIELD:
            continue  # over (design, scenario): below
        if name in _MARGIN_ATTRS:
            data[name] = xr.Variable(("design", "leg", "joint"), v, _MARGIN_ATTRS[name])
        else:
            data[name] = _variable(("design",), v, templ.get(name, {}))
    coords = {k: xr.Variable(("design",), a, _key_attrs(k)) for k, a in zip(names, arrays)}
    if margins:
        coords["leg"] = ("leg", np.arange(1, 9, dtype=np.int32), {"units": "1", "long_name": "leg number 1..8"})
        coords["joint"] = ("joint", np.array(JOINT_NAMES, dtype=object), {"units": "1", "long_name": "joint: hip (q1), knee (q2)"})
    if _core.SCENARIO_FIELD in fields:  # [scenarios]: every scenario's V_exact, its keys over `scenario`
        data[_core.SCENARIO_FIELD] = xr.Variable(("design", "scenario"), fields[_core.SCENARIO_FIELD],
                                                 {"units": "m/s", "long_name": _core.SCENARIO_FIELD_LONG_NAME})
        coords["scenario"] = ("scenario", np.arange(fields[_core.SCENARIO_FIELD].shape[1], dtype=np.int64),
                              {"units": "1", "long_name": "index of the scenario"})
        for key, v in _core.scenarios(job._job).items():
            coords[key] = xr.Variable(("scenario",), v, _key_attrs(key))
    ds = xr.Dataset(data, coords=coords)
    ds.attrs.update(pipewalker_version=__version__, kind="speed_many", job_path=job.path,
                    job_fingerprint=f"{job._job.fingerprint():016x}")
    return ds


def _threads(threads) -> int:
    if isinstance(threads, bool) or not isinstance(threads, numbers.Integral):
        raise InputError(f"threads: expected a whole number of threads (0 or None: all cores), got {threads!r}")
    return int(threads)


def simulate(job=None, speed: float = None):  # noqa: A002 (the CLI's option name)
    """One step at `speed` [m/s]: an xarray.Dataset with the variables, coordinates and
    attributes `pipewalker simulate` writes, built in memory from the same lists (no file).
    An infeasible gait or a broken drive limit gives a warning, as the executable does."""
    import xarray as xr
    if speed is None:
        raise InputError("--speed: expected a positive, finite speed in m/s, got none")
    job = _as_job(job)
    _core.set_invocation(_call("simulate", job, speed=speed))
    out = _core.simulate(job._job, float(speed))
    for note in out["warnings"]:
        warnings.warn(note, stacklevel=2)
    return _step_dataset(out)


def _step_dataset(out: dict):
    """The xarray Dataset of a step from the core's arrays and attributes (simulate's output): `t`
    a coordinate (every array's `coordinates` names it, as xarray reads the file), labels as str
    objects. The index coordinates are the same for every step of a sample count: built once, and
    the Dataset assembled directly from checked parts (xarray's merge would cost more than the
    step's computation); where that is not available, by the public constructor."""
    import xarray as xr
    arrays = {name: _variable(dims, a, attrs) for name, (dims, a, attrs) in out["arrays"].items()}
    t = arrays.pop("t")
    template = _step_coordinates(tuple((name, _frozen(v), _frozen(attrs)) for name, (v, attrs) in out["coords"].items()))
    try:
        variables = {k: v.copy(deep=True) for k, v in template._variables.items()}
        variables.update(arrays)
        variables["t"] = t
        return xr.Dataset._construct_direct(variables, set(template._coord_names) | {"t"}, dict(template.sizes),
                                            dict(out["attrs"]), dict(template.xindexes))
    except (AttributeError, TypeError):  # another xarray
        return xr.Dataset(arrays, coords={**template.coords, "t": t}, attrs=dict(out["attrs"]))


def _frozen(x):
    if isinstance(x, dict):
        return tuple((k, _frozen(v)) for k, v in x.items())
    if isinstance(x, (list, np.ndarray)):
        return tuple(np.asarray(x).tolist())
    return x


@functools.lru_cache(maxsize=16)
def _step_coordinates(coords: tuple):
    import xarray as xr
    variables = {}
    for name, values, attrs in coords:
        labels = values and isinstance(values[0], str)
        variables[name] = xr.Variable((name,), np.array(values, dtype=object if labels else np.int32), dict(attrs))
    return xr.Dataset(coords=variables)


def _call(name, job, **args) -> str:
    """The call recorded in the files' `history`: pipewalker.NAME(job, args) in python3 ARGV."""
    where = job._path if job._path is not None else ("<text>" if job._text is not None else "<defaults>")
    shown = ", ".join([repr(where)] + [f"{k}={v!r}" for k, v in args.items() if v is not None])
    argv = " ".join(sys.argv) if sys.argv and sys.argv[0] else "(interactive)"
    return f"pipewalker.{name}({shown}) in python3 {argv}"


def sweep(job, output=None, resume: bool = False, threads: int | None = None, force: bool = False,
          quiet: bool = True, shard: str | None = None):
    """Runs the job's [sweep] as `pipewalker sweep` does (same chunks, resume, shards, file) and
    returns the file opened with pipewalker.results.open_sweep. `output`: default the job's
    [output] file or results/<job stem>.h5 (with a shard: .shard-K-of-N before .h5); `shard`:
    "K/N" computes shard K of N (`pipewalker merge` assembles them)."""
    job = _as_job(job)
    if output is not None and os.fspath(output) == "":
        raise InputError("output: expected a non-empty value, got an empty string")
    if shard is not None and str(shard) == "":
        raise InputError("shard: expected a non-empty value, got an empty string")
    if output is None and job.path.startswith("<"):
        raise InputError("output: expected a file name (the job has no file to name it after)")
    _core.set_invocation(_call("sweep", job, output=None if output is None else os.fspath(output), shard=shard,
                               resume=resume or None, force=force or None))
    summary = _core.sweep(job._job, "" if output is None else os.fspath(output), bool(resume), bool(force),
                          0 if threads is None else _threads(threads), bool(quiet), "" if shard is None else str(shard))
    if summary["interrupted"]:
        raise KeyboardInterrupt(f"sweep interrupted: {summary['chunks_done']} of {summary['chunks_total']} chunks "
                                f"done, kept in {summary['chunk_directory']}; continue with resume=True")
    from . import results
    ds = results.open_sweep(summary["output"]) if not shard else results.data._open(summary["output"])
    ds.attrs["run_summary"] = summary["summary"]
    return ds


def optimize(job, start_from=None, output=None, force: bool = False):
    """Runs the job's [optimize] as `pipewalker optimize` does (starts: the best designs of the
    sweep file `start_from`, else the job's starts) and returns the /optimum group opened, with
    the command's JSON summary as attribute `result` (a dict). `output`: the file to write
    (default the job's [output] file or results/<job stem>.h5 for a job file); False, or None
    for a job without a file: no file, the group built in memory from the lists its writer
    writes (the step at the optimum: pw.simulate of the point at V)."""
    job = _as_job(job)
    if output is not None and output is not False and os.fspath(output) == "":
        raise InputError("output: expected a non-empty value, got an empty string")
    keep = not (output is False or (output is None and job.path.startswith("<")))
    _core.set_invocation(_call("optimize", job, start_from=None if start_from is None else os.fspath(start_from),
                               output=os.fspath(output) if keep and output is not None else None))
    start = "" if start_from is None else os.fspath(start_from)
    if keep:
        from . import results
        run = _core.optimize(job._job, start, "" if output is None else os.fspath(output), bool(force))
        ds = results.open_optimum(run["output"])
    else:  # the /optimum group from the lists its writer writes (io/optimize_file.hpp), no file
        run = _core.optimize_in_memory(job._job, start)
        ds = _optimum_dataset(run, job)
    for note in run["warnings"]:
        warnings.warn(note, stacklevel=2)
    ds.attrs["result"] = json.loads(run["json"])
    return ds


def pareto(job, output=None, resume: bool = False, threads: int | None = None, force: bool = False):
    """Runs the job's [pareto] as `pipewalker pareto` does (pagmo2's NSGA-II, MOEA/D or NSPSO,
    each population evaluated on all cores; `resume` continues an interrupted run from its
    checkpoint) and returns the /pareto group opened (xarray: points, objective_values,
    output_values over `evaluation`, the front over `front`, hypervolume over `generation`), with
    the command's JSON (front as [{point, objectives}]) as attribute `result` (a dict)."""
    job = _as_job(job)
    if output is None and job.path.startswith("<"):
        raise InputError("output: expected a file name (the job has no file to name it after)")
    if output is not None and os.fspath(output) == "":
        raise InputError("output: expected a non-empty value, got an empty string")
    _core.set_invocation(_call("pareto", job, output=None if output is None else os.fspath(output),
                               resume=resume or None, force=force or None))
    run = _core.pareto(job._job, "" if output is None else os.fspath(output), bool(resume), bool(force),
                       0 if threads is None else _threads(threads))
    from . import results
    ds = results.data._open(run["output"], group="pareto")
    ds.attrs["result"] = json.loads(run["json"])
    return ds


def _study(kind, job, output, resume, threads, force, quiet, shard):
    """Runs the job's [sensitivity] or [uncertainty] study as the executable's command does and
    opens the file: the study's group as an xarray.Dataset (its attributes the group's), with
    the designs' samples and results over `design` beside it. With `shard`: that shard's file,
    as pw.sweep gives it (a shard holds no analysis: `pipewalker merge` computes it)."""
    import xarray as xr
    from . import results
    job = _as_job(job)
    if output is not None and os.fspath(output) == "":
        raise InputError("output: expected a non-empty value, got an empty string")
    if shard is not None and str(shard) == "":
        raise InputError("shard: expected a non-empty value, got an empty string")
    if output is None and job.path.startswith("<"):
        raise InputError("output: expected a file name (the job has no file to name it after)")
    _core.set_invocation(_call(kind, job, output=None if output is None else os.fspath(output), shard=shard,
                               resume=resume or None, force=force or None))
    summary = _core.study(job._job, kind, "" if output is None else os.fspath(output), bool(resume), bool(force),
                          0 if threads is None else _threads(threads), bool(quiet), "" if shard is None else str(shard))
    if summary["interrupted"]:
        raise KeyboardInterrupt(f"{kind} interrupted: {summary['chunks_done']} of {summary['chunks_total']} chunks "
                                f"done, kept in {summary['chunk_directory']}; continue with resume=True")
    path = summary["output"]
    if shard is not None:
        ds = results.data._open(path)
        ds.attrs["run_summary"] = summary["summary"]
        return ds
    group, designs = results.data._open(path, group=kind), results.data._open(path)
    ds = xr.merge([designs, group], combine_attrs="override")
    ds.attrs = dict(group.attrs)
    ds.attrs["file"] = path
    ds.attrs["run_summary"] = summary["summary"]
    return ds


def sensitivity(job, output=None, resume: bool = False, threads: int | None = None, force: bool = False,
                quiet: bool = True, shard: str | None = None):
    """Runs the job's [sensitivity] as `pipewalker sensitivity` does (same chunks, resume, file)
    and returns an xarray.Dataset: the indices over `parameter` (S1, S1_conf, ST, ST_conf for
    sobol; mu, mu_star, mu_star_conf, sigma for morris; lower, upper), the group's attributes
    (method, output, evaluations, feasible_fraction, notes, ...), and every design's parameter
    values and results (V, V_exact, status, ...) over `design`. `shard="K/N"` computes one shard
    (as --shard K/N) and returns that shard's file opened; `pipewalker merge` joins the shards."""
    return _study("sensitivity", job, output, resume, threads, force, quiet, shard)


def uncertainty(job, output=None, resume: bool = False, threads: int | None = None, force: bool = False,
                quiet: bool = True, shard: str | None = None):
    """Runs the job's [uncertainty] as `pipewalker uncertainty` does and returns an
    xarray.Dataset: statistic_value/_lower/_upper over `statistic` (P_walk, mean, std),
    quantile_value/_lower/_upper over `quantile` (the levels), exceedance/_lower/_upper over
    `threshold`, failing_* over `parameter` (how the designs that cannot walk differ), the
    group's attributes (output, confidence, walking, notes, ...), and every design's sampled
    values and results over `design`. `shard="K/N"`: one shard, as for sensitivity."""
    return _study("uncertainty", job, output, resume, threads, force, quiet, shard)


def _optimum_dataset(run: dict, job: Job):
    """/optimum as pipewalker.results.open_optimum gives it, from optimize_in_memory's data."""
    import xarray as xr
    coords, data = {}, {}
    for name, (dims, values, attrs) in run["variables"].items():
        values = np.array(values, dtype=object) if isinstance(values, list) else values
        var = _variable(tuple(dims), values, attrs)
        (coords if tuple(dims) == (name,) else data)[name] = var
    ds = xr.Dataset(data, coords=coords, attrs=dict(run["attrs"]))
    ds.attrs["variables"] = [v for v in str(ds.attrs["variables"]).splitlines() if v.strip()]
    ds.attrs.setdefault("job_text", job.text)
    ds.attrs.setdefault("kind", "optimize")
    return ds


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
