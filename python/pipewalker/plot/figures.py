"""Figures of sweeps and steps. Each function returns a matplotlib Figure (no pyplot state, so
it works the same in a notebook and on a headless machine); `save(fig, path)` writes it.

Artists carry gids, so what a figure shows can be read back (the tests do):
heatmap: image "V", patch "infeasible" (a unit square per cell); best: line "best-V", lines "best-<key>"; envelope: lines
"phase:<leg>:<joint>", "qdot:<leg>:<joint>", "torque:<leg>:<joint>", patches "envelope:<joint>",
marker "binding"; reactions: lines "reaction:<F|N|Phi>:<leg>", "friction:<leg>"; sensitivity:
bar containers "S1", "ST" (or "mu_star"), one bar per parameter in ranked order; uncertainty: patches
"histogram", lines "quantile:<p>", line "exceedance", error bars "threshold:<t>".
"""
from __future__ import annotations

import functools
import os

import matplotlib
import numpy as np
import xarray as xr
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch, PathPatch, Polygon
from matplotlib.path import Path

from ..results.data import as_step, design_params, open_any_step, open_sensitivity, open_sweep, open_uncertainty, sweep_axes
from ..results.geometry import binding_point, drive, envelope_polygon, psi

__all__ = ["heatmap", "best", "envelope", "reactions", "sensitivity", "uncertainty", "save", "axis_label", "STYLE",
           "CONDITION_LETTERS", "LEG_COLORS"]

STYLE = {"font.size": 11, "axes.titlesize": 12, "axes.labelsize": 11, "legend.fontsize": 9.5,
         "xtick.labelsize": 10, "ytick.labelsize": 10, "figure.dpi": 100, "savefig.dpi": 120,
         "axes.grid": False}
CONDITION_LETTERS = {"speed_limit": "S", "current_limit": "C", "motor_line": "M", "braking_limit": "B"}
CONDITION_TEXT = {"speed_limit": "speed limit |q'| = w0 (5.5)", "current_limit": "current limit Mc (5.6)",
                  "motor_line": "motor line M0(1 - q'/w0) (5.6)", "braking_limit": "braking limit Mb (5.6)"}
CONDITION_COLORS = {"speed_limit": "tab:blue", "current_limit": "tab:orange", "motor_line": "tab:red",
                    "braking_limit": "tab:purple", "none": "0.4"}
LEG_COLORS = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#17becf"]
JOINT_NAMES = ("hip", "knee")

_NICE = {"gait.s": "step length s", "gait.x2": "touchdown position x2", "robot.l2": "link length l2",
         "robot.l1": "link length l1", "pipe.roll": "roll α", "pipe.inclination": "inclination δ",
         "pipe.radius": "pipe radius ρ", "gait.tau_ratio": "safety interval τ/T", "env.mu": "friction μ",
         "mass.m": "body mass m"}


def save(fig: Figure, path, dpi=None) -> str:
    """Writes a figure (PNG through Agg, or any format matplotlib knows by the suffix)."""
    path = os.fspath(path)
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    fig.savefig(path, dpi=dpi or STYLE["savefig.dpi"])
    return path


def axis_label(ds: xr.Dataset, key: str) -> str:
    """'step length s (gait.s) [m]' for a sweep axis, from its attributes."""
    unit = ds[key].attrs.get("units", "") if key in ds.variables else ""
    base = key.split("[")[0]
    nice = _NICE.get(base)
    if nice and "[" in key:
        nice += " of pair " + key[key.index("["):]
    name = f"{nice} ({key})" if nice else key
    return f"{name} [{unit}]" if unit and unit != "1" else name


def _fmt(v: float) -> str:
    return f"{v:.4g}"


def _figure(**kw) -> Figure:
    return Figure(layout="constrained", **kw)


def styled(func):
    """Runs a figure function under STYLE (fonts are fixed when the artists are made)."""
    @functools.wraps(func)
    def wrapper(*args, **kwargs):
        with matplotlib.rc_context(STYLE):
            return func(*args, **kwargs)
    return wrapper


def _reduced(ds: xr.Dataset, keep: list[str], select: dict | None):
    """Fields over the axes `keep`, other axes fixed by `select` or reduced to the best V."""
    select = dict(select or {})
    sub = ds
    for key, value in select.items():
        sub = sub.sel({key: value}, method="nearest")
    rest = [a for a in sweep_axes(ds) if a not in keep and a not in select]
    fields = {n: sub[n] for n in ("V", "status", "binding_condition_label", "binding_joint_label",
                                  "binding_leg") if n in sub}
    fields = {n: f.transpose(*keep, *rest) for n, f in fields.items()}
    if not rest:
        return {n: f.values for n, f in fields.items()}, rest
    shape = tuple(sub.sizes[a] for a in keep)
    V = fields["V"].values.reshape(shape + (-1,))
    filled = np.where(np.isfinite(V), V, -np.inf)
    arg = np.argmax(filled, axis=-1)
    out = {}
    for n, f in fields.items():
        flat = f.values.reshape(shape + (-1,))
        out[n] = np.take_along_axis(flat, arg[..., None], axis=-1)[..., 0]
    return out, rest


def _index_ticks(set_ticks, values, most):
    """Ticks at cell indices labelled with the axis values, at most `most` of them."""
    step = max(1, int(np.ceil(len(values) / most)))
    idx = list(range(0, len(values), step))
    set_ticks(idx, [_fmt(values[i]) for i in idx])


def _text_color(cmap, norm, v):
    r, g, b, _ = cmap(norm(v))
    return "black" if 0.299 * r + 0.587 * g + 0.114 * b > 0.5 else "white"


@styled
def heatmap(ds, x=None, y=None, select=None, annotate=None, cmap="viridis", title=None) -> Figure:
    """V over two sweep axes (Table 2 as a picture): rows `y` (default the first axis), columns
    `x` (default the second). Other axes: fixed by `select` {key: value}, else the best V over
    them. Infeasible cells hatched grey; each feasible cell shows the binding limit as a code
    (letter = condition, h/k = hip/knee, digit = leg) and, for small grids, V."""
    ds = ds if isinstance(ds, xr.Dataset) else open_sweep(ds)
    axes = sweep_axes(ds)
    if len(axes) < 2 and (x is None or y is None):
        raise ValueError(f"a heat map needs two axes; this sweep has {axes}: use best()")
    y = y or axes[0]
    x = x or next(a for a in axes if a != y)
    f, rest = _reduced(ds, [y, x], select)
    V = f["V"]
    ny, nx = V.shape
    annotate = (nx * ny <= 150) if annotate is None else annotate
    codes = nx * ny <= 400
    width = min(16.0, 3.2 + 0.95 * nx) if codes else 9.0
    height = min(14.0, 2.6 + 0.62 * ny) if codes else 7.0
    fig = _figure(figsize=(max(width, 7.5), max(height, 5.5)))
    ax = fig.add_subplot()
    cm = matplotlib.colormaps[cmap].copy()
    cm.set_bad(alpha=0.0)
    Vm = np.ma.masked_invalid(V)
    finite = V[np.isfinite(V)]
    vmin, vmax = (float(finite.min()), float(finite.max())) if finite.size else (0.0, 1.0)
    if vmin == vmax:
        vmin, vmax = vmin - 0.5e-3, vmax + 0.5e-3
    im = ax.imshow(Vm, cmap=cm, vmin=vmin, vmax=vmax, origin="upper", aspect="auto",
                   interpolation="nearest")
    im.set_gid("V")
    infeasible = ~np.isfinite(V)
    if infeasible.any():  # one compound path of unit squares: hatched once, fast for big grids
        ii, jj = np.nonzero(infeasible)
        square = np.array([[-0.5, -0.5], [0.5, -0.5], [0.5, 0.5], [-0.5, 0.5], [-0.5, -0.5]])
        verts = (square[None] + np.stack([jj, ii], axis=1)[:, None, :]).reshape(-1, 2)
        kinds = np.tile([Path.MOVETO, Path.LINETO, Path.LINETO, Path.LINETO, Path.CLOSEPOLY], len(ii))
        cells = PathPatch(Path(verts, kinds), facecolor="0.88", edgecolor="0.55", hatch="///", linewidth=0.0,
                          zorder=1)
        cells.set_gid("infeasible")
        ax.add_patch(cells)
    status = f.get("status")
    cond = f.get("binding_condition_label")
    joint = f.get("binding_joint_label")
    leg = f.get("binding_leg")
    used = set()
    if codes or annotate:
        fs = 9 if nx <= 12 else 7
        for i in range(ny):
            for j in range(nx):
                if infeasible[i, j]:
                    continue
                lines = []
                if annotate:
                    lines.append(f"{V[i, j]:.3f}")
                if codes and cond is not None:
                    c = str(cond[i, j])
                    st = int(status[i, j]) if status is not None else 0
                    if st == 3:
                        lines.append("cap"); used.add("cap")
                    elif st == 2:
                        lines.append("rest"); used.add("rest")
                    elif c in CONDITION_LETTERS:
                        code = CONDITION_LETTERS[c]
                        if joint is not None and str(joint[i, j]) in JOINT_NAMES:
                            code += str(joint[i, j])[0]
                        if leg is not None and int(leg[i, j]) > 0:
                            code += str(int(leg[i, j]))
                        lines.append(code)
                        used.add(c)
                if lines:
                    ax.text(j, i, "\n".join(lines), ha="center", va="center", fontsize=fs,
                            color=_text_color(cm, im.norm, V[i, j]), linespacing=1.15)
    _index_ticks(ax.set_xticks, ds[x].values, 12)
    _index_ticks(ax.set_yticks, ds[y].values, 20)
    ax.set_xlabel(axis_label(ds, x))
    ax.set_ylabel(axis_label(ds, y))
    ax.set_xlim(-0.5, nx - 0.5)
    ax.set_ylim(ny - 0.5, -0.5)
    cb = fig.colorbar(im, ax=ax, shrink=0.9, pad=0.02)
    cb.set_label("maximum admissible speed V [m/s]")
    if title is None:
        title = f"Maximum speed V over {y} (rows) and {x} (columns)"
        if rest:
            title += f" (best over {', '.join(rest)})"
        if select:
            title += " at " + ", ".join(f"{k} = {_fmt(v)}" for k, v in select.items())
        src = ds.encoding.get("source")
        if src:
            title += f"\n{os.path.basename(src)}"
    ax.set_title(title)
    handles = [Patch(facecolor="0.88", edgecolor="0.55", hatch="///",
                     label="infeasible gait: (3.12)-(3.17), (5.7)-(5.8) or reach")]
    for c in ("speed_limit", "current_limit", "motor_line", "braking_limit"):
        if c in used:
            handles.append(Line2D([], [], linestyle="", marker=f"${CONDITION_LETTERS[c]}$", markersize=9,
                                  color="black", label=CONDITION_TEXT[c]))
    if used & set(CONDITION_LETTERS):
        handles.append(Line2D([], [], linestyle="", label="after the letter: h/k = hip/knee, digit = leg 1..8"))
    if "cap" in used:
        handles.append(Line2D([], [], linestyle="", label="cap: no limit below solver.v_max"))
    if "rest" in used:
        handles.append(Line2D([], [], linestyle="", label="rest: limits broken even at v = 0"))
    ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.09 if nx <= 12 else -0.14),
              ncol=1 if len(handles) <= 3 else 2, frameon=False, handlelength=1.2)
    return fig


def _best_along(ds: xr.Dataset, axis: str):
    others = [a for a in sweep_axes(ds) if a != axis]
    V = ds["V"].transpose(axis, *others).values
    n = V.shape[0]
    flat = V.reshape(n, -1)
    best = np.full(n, np.nan)
    where = {a: np.full(n, np.nan) for a in others}
    conds = np.full(n, "none", dtype=object)
    cond_flat = (ds["binding_condition_label"].transpose(axis, *others).values.reshape(n, -1)
                 if "binding_condition_label" in ds else None)
    for i in range(n):
        if not np.isfinite(flat[i]).any():
            continue
        k = int(np.nanargmax(flat[i]))
        best[i] = flat[i, k]
        multi = np.unravel_index(k, V.shape[1:])
        for a, m in zip(others, multi):
            where[a][i] = ds[a].values[m]
        if cond_flat is not None:
            conds[i] = cond_flat[i, k]
    return best, where, conds


def _read_reference(reference, axis):
    if reference is None or isinstance(reference, dict):
        return reference
    import csv
    with open(reference) as fh:
        rows = [r for r in csv.reader(line for line in fh if not line.startswith("#")) if r]
    head, body = rows[0], rows[1:]
    short = axis.split(".")[-1]
    if short not in head or "V" not in head:
        raise ValueError(f"{reference}: needs columns {short!r} and 'V' (has {head})")
    cols = {h: k for k, h in enumerate(head)}
    pts = [(float(r[cols[short]]), float(r[cols["V"]])) for r in body if r[cols["V"]].strip()]
    return {"x": np.array([p[0] for p in pts]), "V": np.array([p[1] for p in pts]), "label": os.path.basename(reference)}


@styled
def best(ds, axis=None, reference=None, title=None) -> Figure:
    """The best V against one axis (default the first; Table 3): for each of its values the
    largest V over all other axes, coloured by the binding limit, and below it the other axes'
    values that reach it. `reference`: a CSV (columns: the axis' last name part, e.g. "l2", and
    "V"; like tests/data/table3.csv) or {"x", "V", "label"}, drawn as crosses."""
    ds = ds if isinstance(ds, xr.Dataset) else open_sweep(ds)
    axis = axis or sweep_axes(ds)[0]
    bestV, where, conds = _best_along(ds, axis)
    xs = ds[axis].values
    others = list(where)
    fig = _figure(figsize=(9.0, 4.8 + 2.4 * len(others)))
    gs = fig.add_gridspec(1 + len(others), 1, height_ratios=[2.0] + [1.0] * len(others))
    ax = fig.add_subplot(gs[0])
    line, = ax.plot(xs, bestV, "-", color="0.35", lw=1.6, label="best V over " + (", ".join(others) or "—"))
    line.set_gid("best-V")
    for c in ("speed_limit", "current_limit", "motor_line", "braking_limit", "none"):
        sel = (conds == c) & np.isfinite(bestV)
        if sel.any():
            ax.plot(xs[sel], bestV[sel], "o", ms=7, color=CONDITION_COLORS[c],
                    label=f"binding: {CONDITION_TEXT.get(c, c)}")
    for xv, v in zip(xs, bestV):
        if np.isfinite(v) and len(xs) <= 20:
            ax.annotate(f"{v:.3f}", (xv, v), textcoords="offset points", xytext=(0, 8), ha="center", fontsize=9)
    ref = _read_reference(reference, axis)
    if ref is not None:
        ax.plot(ref["x"], ref["V"], "x", color="black", ms=9, mew=2, label=ref.get("label", "reference"))
    ax.set_ylabel("best V [m/s]")
    ax.set_xlabel(axis_label(ds, axis))
    ax.grid(alpha=0.3)
    top = np.nanmax(bestV) if np.isfinite(bestV).any() else 1.0
    ax.set_ylim(0, top * 1.2)
    ax.legend(loc="lower right")
    ax.set_title(title or f"Best V against {axis}" + (f"\n{os.path.basename(ds.encoding['source'])}"
                                                     if ds.encoding.get("source") else ""))
    for k, a in enumerate(others):
        axk = fig.add_subplot(gs[1 + k], sharex=ax)
        ln, = axk.plot(xs, where[a], "s-", color="tab:green", ms=6)
        ln.set_gid(f"best-{a}")
        axk.set_ylabel(axis_label(ds, a).replace(f" ({a})", "\n(" + a + ")"))
        axk.set_xlabel(axis_label(ds, axis))
        axk.grid(alpha=0.3)
        axk.set_title(f"{a} at the best V", fontsize=11)
        vals = ds[a].values
        pad = 0.05 * (vals.max() - vals.min() or 1.0)
        axk.set_ylim(vals.min() - pad, vals.max() + pad)
    return fig


def _support_shading(ax, step, label=True):
    T = float(step.attrs.get("period", step["t"].values[-1]))
    t0 = float(step["t"].values[0])
    ax.axvspan(t0, t0 + T / 2, color="0.93", zorder=0, label="legs 1-4 support" if label else None)


def _step_title(step, what):
    v = step.attrs.get("speed", float("nan"))
    T = step.attrs.get("period", float("nan"))
    src = step.encoding.get("source")
    extra = f", design {step.attrs['index']}" if "index" in step.attrs else ""
    extra += "".join(f", {k[len('axis.'):]} = {v:.4g}" for k, v in step.attrs.items()
                     if k.startswith("axis.") and k != "axis.gait.s")
    l2 = design_params(step).get("robot.l2")
    extra = (f", l2 = {l2:.4g} m" if l2 is not None else "") + extra
    return (f"{what}: v = {v:.4g} m/s, T = {T:.4g} s, s = {step.attrs.get('step_length', v * T):.4g} m{extra}"
            + (f"\n{os.path.basename(src)}" if src else ""))


def _zoom(axp, dr, polygon, qdot, M, legs, bind):
    """Inset of the phase plane around the step's own (q', M) path, with the envelope's edges."""
    x, y = qdot.ravel(), M.ravel()
    xr_, yr_ = np.ptp(x) or 0.1, np.ptp(y) or 1.0
    if yr_ > 0.4 * max(dr.Mb, dr.Mc):  # the path fills the plane already
        return None
    ins = axp.inset_axes([0.56, 0.05, 0.42, 0.36])
    ins.add_patch(Polygon(polygon, closed=True, facecolor="#e8f1fa", edgecolor="#1f4e79", lw=1.6,
                          zorder=0))
    for leg in legs:
        ins.plot(qdot[:, leg - 1], M[:, leg - 1], "-" if leg <= 4 else "--", color=LEG_COLORS[leg - 1], lw=1.2)
    if bind is not None:
        ins.plot([bind["qdot"]], [bind["torque"]], marker="*", ms=13, color="gold", mec="black", mew=1.0, ls="")
    ins.set_xlim(x.min() - 0.12 * xr_, min(x.max() + 0.12 * xr_, 1.08 * dr.w0) if x.max() < dr.w0 else 1.05 * dr.w0)
    ins.set_ylim(y.min() - 0.2 * yr_, y.max() + 0.2 * yr_)
    ins.tick_params(labelsize=8)
    ins.set_title("zoom", fontsize=8.5, pad=2)
    ins.grid(alpha=0.25)
    axp.indicate_inset_zoom(ins, edgecolor="0.4")
    return ins


@styled
def envelope(step, legs=None, title=None) -> Figure:
    """Joint speeds and drive torques over one step against the drive envelope (5.5)-(5.6), as in
    the paper's Fig. 4: per joint type the (q', M) path of every leg inside the envelope polygon
    (with a zoom on the path), and q'(t), M(t) with the limits; the point nearest to the envelope
    (the binding one) starred. `step`: a Dataset from open_step/design_step, or a path (any
    file, see open_any_step)."""
    step = as_step(step)
    legs = list(legs or range(1, 9))
    qdot = step["qdot"].transpose("sample", "leg", "joint").values
    M = step["torque"].transpose("sample", "leg", "joint").values
    t = step["t"].values
    bind = binding_point(step)
    star_kw = dict(marker="*", ms=17, color="gold", mec="black", mew=1.2, ls="", zorder=5)
    fig = _figure(figsize=(13.5, 12.5))
    gs = fig.add_gridspec(3, 2, height_ratios=[1.5, 1.0, 1.0])
    for j, jname in enumerate(JOINT_NAMES):
        dr = drive(step, j)
        here = bind if j == bind["joint"] else None
        # phase plane (Fig. 4)
        axp = fig.add_subplot(gs[0, j])
        polygon = envelope_polygon(step, j)
        poly = Polygon(polygon, closed=True, facecolor="#e8f1fa", edgecolor="#1f4e79",
                       lw=1.8, zorder=0, label="admissible region (5.5)-(5.6)")
        poly.set_gid(f"envelope:{j}")
        axp.add_patch(poly)
        for leg in legs:
            ln, = axp.plot(qdot[:, leg - 1, j], M[:, leg - 1, j], "-" if leg <= 4 else "--",
                           color=LEG_COLORS[leg - 1], lw=1.4, label=f"leg {leg}")
            ln.set_gid(f"phase:{leg}:{j}")
        axp.axhline(0, color="0.6", lw=0.6)
        axp.axvline(0, color="0.6", lw=0.6)
        axp.set_xlim(-1.12 * dr.w0, 1.12 * dr.w0)
        mmax = max(dr.Mb, dr.Mc, np.abs(M[..., j]).max())
        axp.set_ylim(-1.15 * mmax, 1.15 * mmax)
        axp.set_xlabel(f"{jname} joint speed q{j + 1}' [rad/s]")
        axp.set_ylabel(f"{jname} drive torque M{j + 1} [N m]")
        axp.set_title(f"{jname} drive: w0 = {dr.w0:g} rad/s; Mc = {dr.Mc:g}, Mb = {dr.Mb:g}, M0 = {dr.M0:g} N m")
        axp.grid(alpha=0.25)
        if here is not None:
            star, = axp.plot([here["qdot"]], [here["torque"]], label="binding point", **star_kw)
            star.set_gid("binding")
            axp.annotate(f"binding: leg {here['leg']} {jname}, {here['condition'].replace('_', ' ')}\n"
                         f"t/T = {here['phase']:.2f}, {100 * here['use']:.1f}% of the limit",
                         (here["qdot"], here["torque"]), xycoords="data", textcoords="axes fraction",
                         xytext=(0.98, 0.97), ha="right", va="top", fontsize=9.5,
                         arrowprops=dict(arrowstyle="->", color="0.3", lw=1.0),
                         bbox=dict(boxstyle="round", fc="white", ec="0.5", alpha=0.9))
        _zoom(axp, dr, polygon, qdot[..., j], M[..., j], legs, here)
        axp.legend(loc="upper left", ncol=2, fontsize=8.5, framealpha=0.9)
        # time series
        axv = fig.add_subplot(gs[1, j])
        axm = fig.add_subplot(gs[2, j], sharex=axv)
        _support_shading(axv, step)
        _support_shading(axm, step, label=False)
        for leg in legs:
            ls = "-" if leg <= 4 else "--"
            a, = axv.plot(t, qdot[:, leg - 1, j], ls, color=LEG_COLORS[leg - 1], lw=1.2)
            a.set_gid(f"qdot:{leg}:{j}")
            b, = axm.plot(t, M[:, leg - 1, j], ls, color=LEG_COLORS[leg - 1], lw=1.2)
            b.set_gid(f"torque:{leg}:{j}")
        for sgn in (1, -1):
            axv.axhline(sgn * dr.w0, color="#1f4e79", lw=1.4, ls=":", label="±w0 (5.5)" if sgn > 0 else None)
        # torque axis: the data, and the limits when they are near
        lo, hi = M[..., j].min(), M[..., j].max()
        pad = 0.15 * ((hi - lo) or 1.0)
        bl = bind["leg"] - 1
        upper, lower = psi(step, j, qdot[:, bl, j]), -psi(step, j, -qdot[:, bl, j])
        axm.plot(t, upper, color="black", lw=1.0, ls="-.", label=f"limits Ψ(q'), -Ψ(-q') of leg {bind['leg']}")
        axm.plot(t, lower, color="black", lw=1.0, ls="-.")
        near_top, near_bottom = upper.min(), lower.max()  # show a limit when it is near the data
        top = max(hi + pad, near_top + pad) if near_top <= hi + 6 * pad else hi + pad
        bottom = min(lo - pad, near_bottom - pad) if near_bottom >= lo - 6 * pad else lo - pad
        axm.set_ylim(bottom, top)
        if here is not None:
            axv.plot([here["t"]], [here["qdot"]], **star_kw)
            axm.plot([here["t"]], [here["torque"]], **star_kw)
        axv.set_ylabel(f"q{j + 1}' [rad/s]")
        axm.set_ylabel(f"M{j + 1} [N m]")
        axm.set_xlabel("time t [s]")
        axv.set_title(f"{jname} joint speed and torque over one step")
        axv.grid(alpha=0.25)
        axm.grid(alpha=0.25)
        axv.legend(loc="best", fontsize=8.5)
        axm.legend(loc="best", fontsize=8.5)
    fig.suptitle(title or _step_title(step, "Drive envelope (Fig. 4)"))
    return fig


@styled
def reactions(step, legs=None, title=None) -> Figure:
    """Wall reactions on the feet over one step, leg frames: along the pipe F, normal N, across
    Phi, and the friction use sqrt(F^2 + Phi^2) / (mu N) of the supporting legs (<= 1)."""
    step = as_step(step)
    legs = list(legs or range(1, 9))
    R = step["reaction"].transpose("sample", "leg", "component").values
    sup = step["supporting"].transpose("sample", "leg").values.astype(bool)
    t = step["t"].values
    mu = float(design_params(step).get("env.mu", 1.0))
    fig = _figure(figsize=(11.5, 12.0))
    names = [("N", 1, "normal force N [N]"), ("F", 0, "along the pipe F [N]"), ("Phi", 2, "across the leg plane Φ [N]")]
    axes = [fig.add_subplot(4, 1, k + 1) for k in range(4)]
    for ax in axes[1:]:
        ax.sharex(axes[0])
    for ax, (key, c, lab) in zip(axes, names):
        _support_shading(ax, step, label=ax is axes[0])
        for leg in legs:
            ln, = ax.plot(t, R[:, leg - 1, c], "-" if leg <= 4 else "--", color=LEG_COLORS[leg - 1], lw=1.3,
                          label=f"leg {leg}")
            ln.set_gid(f"reaction:{key}:{leg}")
        ax.set_ylabel(lab)
        ax.grid(alpha=0.25)
    ax = axes[3]
    _support_shading(ax, step, label=False)
    with np.errstate(divide="ignore", invalid="ignore"):
        use = np.hypot(R[..., 0], R[..., 2]) / (mu * R[..., 1])
    use = np.where(sup & (R[..., 1] > 0), use, np.nan)
    for leg in legs:
        ln, = ax.plot(t, use[:, leg - 1], "-" if leg <= 4 else "--", color=LEG_COLORS[leg - 1], lw=1.3)
        ln.set_gid(f"friction:{leg}")
    ax.axhline(1.0, color="black", ls=":", lw=1.2, label="friction limit (μ N)", zorder=1.5)
    ax.set_ylim(0, 1.15)
    ax.set_ylabel(f"friction use\n√(F²+Φ²)/(μN), μ = {mu:g}")
    ax.set_xlabel("time t [s]")
    ax.grid(alpha=0.25)
    ax.legend(loc="upper right")
    axes[0].legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=9)
    for ax in axes[:3]:
        ax.tick_params(labelbottom=False)
    fig.suptitle(title or _step_title(step, "Support reactions (4.9)-(4.22), leg frames"))
    return fig


@styled
def sensitivity(ds, title=None) -> Figure:
    """Sensitivity indices with their confidence intervals as bars, parameters ranked by the
    total index ST (Sobol: S1 and ST side by side) or by mu* (Morris, with sigma as a second
    bar). `ds`: open_sensitivity's Dataset or a file path."""
    ds = ds if isinstance(ds, xr.Dataset) else open_sensitivity(ds)
    method = str(ds.attrs.get("method", "sobol"))
    keys = [str(k) for k in ds["parameter"].values]
    first, second = (("S1", "ST") if method == "sobol" else ("mu_star", "sigma"))
    order = np.argsort(-np.nan_to_num(ds[second if method == "sobol" else first].values, nan=-np.inf),
                       kind="stable")
    x = np.arange(len(keys))
    fig = _figure(figsize=(max(6.0, 1.3 * len(keys) + 2.5), 4.6))
    ax = fig.add_subplot()
    width = 0.38
    conf = (lambda n: np.nan_to_num(ds[n + "_conf"].values[order], nan=0.0) if n + "_conf" in ds else None)
    labels = {"S1": "first order S1", "ST": "total ST", "mu_star": "mu*", "sigma": "sigma"}
    for k, (name, color) in enumerate(((first, "tab:blue"), (second, "tab:orange"))):
        bars = ax.bar(x + (k - 0.5) * width, ds[name].values[order], width, yerr=conf(name), capsize=4,
                      color=color, label=labels[name] + (" (± CI)" if conf(name) is not None else ""))
        for patch in bars:
            patch.set_gid(name)
    ax.set_xticks(x, [axis_label(ds, keys[i]) if keys[i] in ds.variables else _NICE.get(keys[i].split("[")[0], keys[i])
                      for i in order], rotation=15, ha="right")
    ax.axhline(0, color="0.3", lw=0.8)
    ax.grid(axis="y", alpha=0.3)
    out = ds.attrs.get("output", "V")
    level = ds.attrs.get("confidence", 0.95)
    ax.set_ylabel("Sobol index" if method == "sobol" else f"elementary effect of {out} (unit-scaled)")
    ax.legend(loc="upper right")
    n_eval = ds.attrs.get("evaluations", "?")
    ax.set_title(title or f"{'Sobol indices' if method == 'sobol' else 'Morris effects'} of {out} "
                 f"({n_eval} evaluations, {100 * float(level):.0f} % intervals)")
    if method == "sobol":
        ax.set_ylim(min(0.0, float(np.nanmin(ds[first].values)) - 0.05), 1.05)
    return fig


@styled
def uncertainty(ds, title=None, bins=60) -> Figure:
    """How sure is the output: its histogram over the sampled designs with each quantile (line)
    and its interval (band), and the exceedance curve P(output >= t) with each threshold's
    estimate and Wilson interval. `ds`: open_uncertainty's Dataset or a file path."""
    ds = ds if isinstance(ds, xr.Dataset) else open_uncertainty(ds)
    out = str(ds.attrs.get("output", "V_exact"))
    units = str(ds.attrs.get("output_units", "m/s"))
    y = ds["y"].values
    y = np.sort(y[np.isfinite(y)])
    stat = {str(k): (float(v), float(lo), float(hi)) for k, v, lo, hi in
            zip(ds["statistic"].values, ds["statistic_value"].values, ds["statistic_lower"].values,
                ds["statistic_upper"].values)}
    walking = int(ds.attrs.get("walking", 0))
    n = int(ds.attrs.get("evaluations", len(y)))
    level = 100 * float(ds.attrs.get("confidence", 0.95))
    fig = _figure(figsize=(11.5, 4.6))
    ax, ax2 = fig.subplots(1, 2)
    shown = y[y > 0] if out != "feasible" and np.any(y > 0) else y  # designs that cannot walk sit at 0: counted apart
    _, _, patches = ax.hist(shown, bins=bins, color="0.65", edgecolor="0.45", linewidth=0.4)
    for patch in patches:
        patch.set_gid("histogram")
    colors = matplotlib.colormaps["viridis"](np.linspace(0.05, 0.85, max(1, ds.sizes.get("quantile", 0))))
    for k, p in enumerate(ds["quantile"].values if "quantile" in ds.coords else []):
        v = float(ds["quantile_value"].values[k])
        lo, hi = float(ds["quantile_lower"].values[k]), float(ds["quantile_upper"].values[k])
        ax.axvspan(lo, hi, color=colors[k], alpha=0.25, lw=0)
        line = ax.axvline(v, color=colors[k], lw=1.6, label=f"{p:g}-quantile {v:.6g} [{lo:.6g}, {hi:.6g}]")
        line.set_gid(f"quantile:{p:g}")
    ax.set_xlabel(f"{out} [{units}]")
    ax.set_ylabel("designs")
    failing = n - walking
    note = f"; {failing} cannot walk ({out} = 0, not drawn)" if failing and np.any(y > 0) and out != "feasible" else ""
    ax.set_title(f"{out} over {n} designs{note}", fontsize=10)
    ax.legend(loc="upper left", fontsize=8)
    ax.grid(alpha=0.3)
    # Exceedance: P(y >= t) = 1 - (number below t) / n, a step down at each value.
    exceed = 1.0 - np.arange(len(y)) / max(len(y), 1)
    line = ax2.step(y, exceed, where="post", color="tab:blue", lw=1.4, label=f"P({out} >= t)")[0]
    line.set_gid("exceedance")
    for k, t in enumerate(ds["threshold"].values if "threshold" in ds.coords else []):
        v = float(ds["exceedance"].values[k])
        lo, hi = float(ds["exceedance_lower"].values[k]), float(ds["exceedance_upper"].values[k])
        bars = ax2.errorbar([t], [v], yerr=[[v - lo], [hi - v]], fmt="o", color="tab:red", capsize=4,
                            label=f"P({out} >= {t:g}) = {v:.4g} [{lo:.4g}, {hi:.4g}]")
        bars.lines[0].set_gid(f"threshold:{t:g}")
        ax2.axvline(t, color="tab:red", lw=0.8, ls=":")
    if len(shown):
        pad = 0.05 * (shown[-1] - shown[0] if shown[-1] > shown[0] else abs(shown[0]) or 1.0)
        ax2.set_xlim(shown[0] - pad, shown[-1] + pad)
    ax2.set_ylim(-0.02, 1.02)
    ax2.set_xlabel(f"t [{units}]")
    ax2.set_ylabel(f"P({out} >= t)")
    ax2.grid(alpha=0.3)
    ax2.legend(loc="lower left", fontsize=8)
    pw = stat.get("P_walk", (np.nan,) * 3)
    ax2.set_title(f"P(walks) = {pw[0]:.4g} [{pw[1]:.4g}, {pw[2]:.4g}]", fontsize=10)
    fig.suptitle(title or f"How sure is {out}? ({level:.0f} % intervals)")
    return fig
