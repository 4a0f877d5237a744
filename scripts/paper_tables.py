#!/usr/bin/python3
"""Print pipewalker's Tables 1-3 beside the paper's and count the cells that agree.

Usage: /usr/bin/python3 scripts/paper_tables.py RESULTS_DIR [--data tests/data]
RESULTS_DIR holds table1.h5, table2.h5, table3.h5 written by `pipewalker sweep
configs/paper/tableN.toml`. Exit status 0 when every cell agrees as docs/MODEL.md#the-evidence
says it should (Table 3: same best s and x2, V within 0.001 m/s), 1 otherwise.
"""
import argparse
import csv
import math
import os
import sys

import h5py
import numpy as np


def read_csv(path):
    with open(path) as f:
        rows = [r for r in csv.reader(line for line in f if not line.startswith("#"))]
    return rows[0], [[float(c) if c else math.nan for c in r] for r in rows[1:]]


def sweep(path):
    with h5py.File(path, "r") as f:
        axes = f.attrs["axes"]
        axes = axes.decode() if isinstance(axes, bytes) else str(axes)
        keys = axes.split("\n")
        return keys, [f[k][()] for k in keys], f["V"][()]


def index_of(values, v):
    i = int(np.argmin(np.abs(values - v)))
    if abs(values[i] - v) > 1e-9:
        raise SystemExit(f"value {v} is not on the sweep's axis {values}")
    return i


def fmt(v):
    return "  -  " if math.isnan(v) else f"{v:.3f}"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("results")
    here = os.path.dirname(os.path.abspath(__file__))  # the repository's scripts/, or the installed examples/paper/
    reference = os.path.join(here, "reference")
    ap.add_argument("--data", default=reference if os.path.isdir(reference) else os.path.join(here, "..", "tests", "data"),
                    help="the paper's tables as CSV (default: tests/data, or reference/ beside an installed copy)")
    a = ap.parse_args()
    ok = True

    # Table 1: V against roll alpha (rows) and inclination delta (columns).
    _, rows = read_csv(os.path.join(a.data, "table1.csv"))
    keys, (roll, inc), V = sweep(os.path.join(a.results, "table1.h5"))
    agree = 0
    print("Table 1: V [m/s], ours / paper's; rows alpha, columns delta = -pi/2 .. pi/2")
    for al in sorted(set(r[0] for r in rows)):
        cells = []
        for r in (r for r in rows if r[0] == al):
            ours = V[index_of(roll, r[0]), index_of(inc, r[1])]
            same = round(ours * 1000) == round(r[2] * 1000)
            agree += same
            cells.append(f"{fmt(ours)}/{fmt(r[2])}{'' if same else ' *'}")
        print(f"  alpha={al:.4f}  " + "  ".join(cells))
    print(f"  {agree} of {len(rows)} cells agree")
    ok &= agree == len(rows)

    # Table 2: V against step length s (rows) and touchdown x2 (columns).
    _, rows = read_csv(os.path.join(a.data, "table2.csv"))
    keys, (s_ax, x_ax), V = sweep(os.path.join(a.results, "table2.h5"))
    agree = 0
    xs = sorted(set(r[1] for r in rows), reverse=True)
    print("\nTable 2: V [m/s], ours / paper's; rows s [m], columns x2 [m] =", " ".join(f"{x:.2f}" for x in xs))
    for s in sorted(set(r[0] for r in rows)):
        cells = []
        for x in xs:
            paper = next(r[2] for r in rows if r[0] == s and r[1] == x)
            ours = V[index_of(s_ax, s), index_of(x_ax, x)]
            same = (math.isnan(ours) and math.isnan(paper)) or (
                not math.isnan(ours) and not math.isnan(paper) and round(ours * 1000) == round(paper * 1000))
            agree += same
            cells.append(f"{fmt(ours)}/{fmt(paper)}{'' if same else '*'}")
        print(f"  s={s:.2f} " + " ".join(cells))
    print(f"  {agree} of {len(rows)} cells agree (values and '-' alike)")
    ok &= agree == len(rows)

    # Table 3: for each l2 the best (s, x2) and V over the grid.
    _, rows = read_csv(os.path.join(a.data, "table3.csv"))
    keys, (l2_ax, s_ax, x_ax), V = sweep(os.path.join(a.results, "table3.h5"))
    print("\nTable 3: best s, x2 [m] and V [m/s] per l2 [m]; ours | paper's")
    agree = 0
    for r in rows:
        i = index_of(l2_ax, r[0])
        plane = np.where(np.isnan(V[i]), -np.inf, np.round(V[i] * 1000))
        j, k = np.unravel_index(int(np.argmax(plane)), plane.shape)  # first of the best, as a scan
        same = abs(s_ax[j] - r[1]) < 1e-9 and abs(x_ax[k] - r[2]) < 1e-9 and abs(round(V[i, j, k] * 1000) - round(r[3] * 1000)) <= 1
        agree += same
        print(f"  l2={r[0]:.2f}  s={s_ax[j]:.2f} x2={x_ax[k]:.2f} V={V[i, j, k]:.3f}  |  "
              f"s={r[1]:.2f} x2={r[2]:.2f} V={r[3]:.3f}{'' if same else '  *'}")
    print(f"  {agree} of {len(rows)} rows agree (same s and x2, V within 0.001 m/s)")
    ok &= agree == len(rows)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
