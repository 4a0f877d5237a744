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
"""
from __future__ import annotations

import argparse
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


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--designs", type=int, default=100_000, help="about this many designs (a 3-axis grid)")
    ap.add_argument("--threads", type=int, default=os.cpu_count() or 1, help="threads for both (default: all cores)")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--loop", type=int, default=2000, help="designs in the pw.speed loop")
    ap.add_argument("--exe", default=os.environ.get("PIPEWALKER_EXE", os.path.join(ROOT, "build", "bin", "pipewalker")))
    args = ap.parse_args()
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
