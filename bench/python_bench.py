#!/usr/bin/python3
"""The Python module's cost per design, side by side in one run:

  1. `pipewalker sweep` of N designs as a process (wall time: start, evaluation, HDF5 file;
     trajectories "none"),
  2. `pw.speed_many` of the same N designs in this process (wall time, result as an
     xarray.Dataset), checked bit for bit against the sweep's file,
  3. a Python loop of `pw.speed` calls (a sample of the designs; `speed` also computes every
     joint's margin, as `pipewalker speed` does).

    PYTHONPATH=build/python /usr/bin/python3 bench/python_bench.py [--designs 100000] [--threads N] [--repeat 3]

Each measurement is repeated (interleaved) and the median reported; the ratios are what to read
on a shared machine. Target: speed_many within 1.3x of the sweep process.

Call times (what an optimisation loop pays per call), with --calls, for this module and, with
--old DIR (another build's python/ directory), that one too, alternately in child processes:
  4. `pw.speed_many` of 10 designs whose first design differs every call: target at most 1 ms,
  5. `pw.simulate` of Example 1 at its V: target at most 10 ms; and the xarray Dataset of a
     step built from the core's arrays (its part of the call): under 1 ms.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_bench.py --calls [--old /tmp/old/build/python]
"""
from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np
import xarray as xr

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


CALLS_CHILD = r"""
import json, os, statistics, sys, time, warnings
import numpy as np
import pipewalker as pw
job = pw.Job(sys.argv[1])
rounds = int(sys.argv[2])
rng = np.random.default_rng(1)
many, sim, build = [], [], []
for k in range(rounds):
    s = rng.uniform(0.05, 0.45, 10)  # a new first design every call
    x2 = rng.uniform(-0.1, 0.15, 10)
    t0 = time.perf_counter()
    pw.speed_many(job, {"gait.s": s, "gait.x2": x2}, threads=1)
    many.append(time.perf_counter() - t0)
    if k % 5 == 0:
        t0 = time.perf_counter()
        step = pw.simulate(job, speed=0.079)
        sim.append(time.perf_counter() - t0)
        if hasattr(pw._core, "simulate"):  # this module: the Dataset's part of the call
            raw = pw._core.simulate(job._job, 0.079)
            t0 = time.perf_counter()
            pw._step_dataset(raw)
            build.append(time.perf_counter() - t0)
json.dump({"speed_many": statistics.median(many), "simulate": statistics.median(sim),
           "dataset": statistics.median(build) if build else None, "where": os.path.dirname(pw.__file__)}, sys.stdout)
"""


def call_times(args) -> int:
    """Call times of this module (PYTHONPATH as given) and of --old, alternately, in child processes."""
    example1 = os.path.join(ROOT, "configs", "paper", "example1.toml")
    new_path = os.environ.get("PYTHONPATH", os.path.join(ROOT, "build", "python"))
    modules = [("new", new_path)] + ([("old", args.old)] if args.old else [])
    got = {name: [] for name, _ in modules}
    for _ in range(args.repeat):
        for name, path in modules:
            env = dict(os.environ, PYTHONPATH=path)
            proc = subprocess.run([sys.executable, "-c", CALLS_CHILD, example1, str(args.rounds)], env=env,
                                  capture_output=True, text=True, check=True)
            got[name].append(json.loads(proc.stdout))
    med = {name: {k: statistics.median(r[k] for r in runs) if runs[0][k] is not None else None
                  for k in ("speed_many", "simulate", "dataset")} for name, runs in got.items()}
    print(f"call times, median of {args.repeat} runs x {args.rounds} calls (1 thread), modules alternately:")
    print(f"  {'':44s}" + "".join(f"{name:>14s}" for name, _ in modules) + ("        old/new" if args.old else ""))
    rows = (("speed_many, 10 designs, a new first design", "speed_many"), ("simulate, Example 1 at V", "simulate"),
            ("  of which the step's xarray Dataset", "dataset"))
    for label, key in rows:
        cells = "".join(f"{med[n][key] * 1e3:11.3f} ms" if med[n][key] is not None else f"{'-':>14s}" for n, _ in modules)
        ratio = (f"{med['old'][key] / med['new'][key]:14.1f}x" if args.old and med["old"][key] and med["new"][key] else "")
        print(f"  {label:44s}{cells}{ratio}")
    ok = med["new"]["speed_many"] <= 1e-3 and med["new"]["simulate"] <= 10e-3 and med["new"]["dataset"] < 1e-3
    print(f"  targets (speed_many <= 1 ms, simulate <= 10 ms, Dataset < 1 ms): {'met' if ok else 'NOT met'}")
    for name, path in modules:
        print(f"  {name}: {got[name][0]['where']}")
    return 0


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--calls", action="store_true", help="measure the call times (4, 5) instead")
    ap.add_argument("--old", help="with --calls: another build's python/ directory, measured alternately")
    ap.add_argument("--rounds", type=int, default=200, help="with --calls: calls of speed_many per run")
    ap.add_argument("--designs", type=int, default=100_000, help="about this many designs (a 3-axis grid)")
    ap.add_argument("--threads", type=int, default=os.cpu_count() or 1, help="threads for both (default: all cores)")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--loop", type=int, default=2000, help="designs in the pw.speed loop")
    ap.add_argument("--exe", default=os.environ.get("PIPEWALKER_EXE", os.path.join(ROOT, "build", "bin", "pipewalker")))
    args = ap.parse_args()
    if args.calls:
        return call_times(args)
    import pipewalker as pw

    # robot.l2 x gait.s x gait.x2, ~ designs in all (10 x n x n)
    n = max(2, int(round((args.designs / 10) ** 0.5)))
    l2 = np.round(np.linspace(0.13, 0.25, 10), 12)
    s = np.linspace(0.02, 0.46, n)
    x2 = np.linspace(-0.15, 0.18, n)
    fmt = lambda a: ", ".join(repr(float(v)) for v in a)  # noqa: E731
    job_text = (f'[sweep]\naxes = [ {{ key = "robot.l2", values = [{fmt(l2)}] }},\n'
                f'  {{ key = "gait.s", values = [{fmt(s)}] }},\n  {{ key = "gait.x2", values = [{fmt(x2)}] }} ]\n')
    mesh = np.meshgrid(l2, s, x2, indexing="ij")
    values = {"robot.l2": mesh[0].ravel(), "gait.s": mesh[1].ravel(), "gait.x2": mesh[2].ravel()}
    N = values["gait.s"].size
    job = pw.Job()

    cli_t, many_t, loop_t = [], [], []
    with tempfile.TemporaryDirectory(prefix="pw-python-bench-") as tmp:
        job_path = os.path.join(tmp, "grid.toml")
        with open(job_path, "w") as f:
            f.write(job_text)
        out = os.path.join(tmp, "grid.h5")
        rng = np.random.default_rng(0)
        sample = rng.choice(N, min(args.loop, N), replace=False)
        for _ in range(args.repeat):
            t0 = time.perf_counter()
            subprocess.run([args.exe, "sweep", job_path, "-o", out, "-j", str(args.threads), "--force", "--quiet"],
                           check=True, stdout=subprocess.DEVNULL)
            cli_t.append(time.perf_counter() - t0)

            t0 = time.perf_counter()
            ds = pw.speed_many(job, values, threads=args.threads)
            many_t.append(time.perf_counter() - t0)

            t0 = time.perf_counter()
            for i in sample:
                pw.speed(job.with_set({k: float(v[i]) for k, v in values.items()}))
            loop_t.append((time.perf_counter() - t0) / len(sample) * N)
        with xr.open_dataset(out, engine="h5netcdf") as ref:
            for name in ("V", "V_exact", "status", "binding_leg", "binding_joint", "binding_condition", "binding_phase"):
                a = ref[name].transpose("robot.l2", "gait.s", "gait.x2").values.ravel()
                if not np.array_equal(a.view(np.uint8), np.ascontiguousarray(ds[name].values).view(np.uint8)):
                    print(f"MISMATCH in {name}", file=sys.stderr)
                    return 1

    med = {k: statistics.median(v) for k, v in (("cli", cli_t), ("many", many_t), ("loop", loop_t))}
    us = {k: 1e6 * v / N for k, v in med.items()}
    print(f"{N} designs (robot.l2 x gait.s x gait.x2), {args.threads} thread(s), median of {args.repeat}; "
          f"speed_many equals the sweep file bit for bit")
    print(f"  pipewalker sweep (process, trajectories none): {med['cli']:.3f} s  {us['cli']:.2f} us/design")
    print(f"  pw.speed_many (in process, xarray result):     {med['many']:.3f} s  {us['many']:.2f} us/design"
          f"  ({med['many'] / med['cli']:.2f}x the sweep)")
    print(f"  Python loop of pw.speed ({len(sample)} designs):     {med['loop']:.3f} s  {us['loop']:.2f} us/design"
          f"  ({med['loop'] / med['cli']:.1f}x the sweep, one thread)")
    ok = med["many"] <= 1.3 * med["cli"]
    print(f"  target speed_many <= 1.3x the sweep: {'met' if ok else 'NOT met'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
