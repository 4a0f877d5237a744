"""The trade-off front of `pipewalker pareto` (io/HDF5_LAYOUT.md, "A front") as a picture."""
from __future__ import annotations

import numpy as np
import xarray as xr
from matplotlib.figure import Figure

from ..results.data import open_pareto
from .figures import _figure


def _column(ds: xr.Dataset, name: str) -> tuple[np.ndarray, str]:
    """Values of a variable key, an objective or an output over `evaluation`, with a label."""
    if name in [str(v) for v in ds["variable"].values]:
        return ds["points"].sel(variable=name).values, name
    if name in [str(v) for v in ds["objective"].values]:
        return ds["objective_values"].sel(objective=name).values, name
    if name in [str(v) for v in ds["output"].values]:
        return ds["output_values"].sel(output=name).values, name
    raise KeyError(f"{name}: not a variable, objective or output of this front (variables: "
                   f"{', '.join(map(str, ds['variable'].values))}; objectives: {', '.join(map(str, ds['objective'].values))})")


def pareto(ds, color: str | None = None, x: str | None = None, y: str | None = None, all_designs: bool = True) -> Figure:
    """The front of two objectives (x: the first, y: the second unless given), every feasible
    design evaluated in grey behind it, the front's designs coloured by `color` (any variable key,
    objective or output; default the first variable) and joined in order."""
    ds = ds if isinstance(ds, xr.Dataset) else open_pareto(ds)
    objectives = [str(o) for o in ds["objective"].values]
    x = x or objectives[0]
    y = y or objectives[1]
    color = color or str(ds["variable"].values[0])
    xs, xl = _column(ds, x)
    ys, yl = _column(ds, y)
    cs, cl = _column(ds, color)
    front = ds["front_evaluation"].values.astype(int)
    feasible = ds["violation"].values == 0
    fig = _figure(figsize=(7.0, 5.0))
    ax = fig.add_subplot()
    if all_designs:
        ax.scatter(xs[feasible], ys[feasible], s=6, c="0.82", label="every feasible design evaluated", zorder=1)
    order = front[np.argsort(xs[front], kind="stable")]
    ax.plot(xs[order], ys[order], color="0.35", lw=0.8, zorder=2)
    sc = ax.scatter(xs[order], ys[order], c=cs[order], s=22, cmap="viridis", zorder=3, label="front")
    fig.colorbar(sc, ax=ax, label=cl)
    ax.set_xlabel(xl)
    ax.set_ylabel(yl)
    senses = str(ds.attrs.get("senses", "")).split("\n")
    sense = dict(zip(objectives, senses))
    ax.set_title(f"trade-off front: {x} ({sense.get(x, '')}) against {y} ({sense.get(y, '')}), "
                 f"{int(ds.attrs.get('evaluations', len(xs)))} designs", fontsize=9)
    ax.legend(loc="best", fontsize=8)
    return fig
