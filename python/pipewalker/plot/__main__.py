"""Plots and animations of pipewalker results (HDF5 files of `pipewalker sweep|simulate|optimize`).

  python3 -m pipewalker.plot heatmap results/paper/table2.h5 -o table2.png
  python3 -m pipewalker.plot best results/paper/table3.h5 --reference tests/data/table3.csv
  python3 -m pipewalker.plot envelope step.h5    # a simulate file, an optimize file, or a sweep
  python3 -m pipewalker.plot animate step.h5 -o robot.gif
  python3 -m pipewalker.plot all results/paper/table2.h5 --outdir plots/
  python3 -m pipewalker.plot sensitivity results/sensitivity.h5 -o sensitivity.png
  python3 -m pipewalker.plot uncertainty results/paper/how-sure.uncertainty.h5 -o how-sure.png
  python3 -m pipewalker.plot pareto results/pareto.h5 --color robot.l2 -o front.png

A STEP argument may be a `pipewalker simulate` file, an optimize file (its /optimum/step) or a
sweep file with stored trajectories (--design picks one; default the first stored, i.e. the
best for trajectories = "best").
"""
from __future__ import annotations

import argparse
import os
import sys

pr = None  # pipewalker.plot, imported after parsing (--help stays quick)


def _design(text):
    """--design: a linear index, or KEY=VALUE[,KEY=VALUE...] of axis values."""
    if text is None:
        return None
    try:
        return int(text)
    except ValueError:
        pass
    out = {}
    for part in text.split(","):
        key, _, value = part.partition("=")
        if not _:
            raise argparse.ArgumentTypeError(f"--design {text!r}: a linear index or KEY=VALUE,...")
        out[key.strip()] = float(value)
    return out


def _select(items):
    out = {}
    for item in items or []:
        key, eq, value = item.partition("=")
        if not eq:
            raise argparse.ArgumentTypeError(f"--select {item!r}: KEY=VALUE")
        out[key.strip()] = float(value)
    return out


def _default_output(src, what, ext="png"):
    stem = os.path.splitext(os.path.basename(src))[0]
    return os.path.join(os.path.dirname(os.path.abspath(src)), f"{stem}.{what}.{ext}")


def _step(args):
    return pr.open_any_step(args.file, group=args.group, design=args.design)


def _wrote(path):
    print(f"wrote {path}")
    return path


def cmd_heatmap(args):
    fig = pr.heatmap(args.file, x=args.x, y=args.y, select=_select(args.select),
                     annotate=False if args.no_values else None)
    _wrote(pr.save(fig, args.output or _default_output(args.file, "heatmap"), dpi=args.dpi))


def cmd_best(args):
    fig = pr.best(args.file, axis=args.axis, reference=args.reference)
    _wrote(pr.save(fig, args.output or _default_output(args.file, "best"), dpi=args.dpi))


def cmd_envelope(args):
    _wrote(pr.save(pr.envelope(_step(args)), args.output or _default_output(args.file, "envelope"), dpi=args.dpi))


def cmd_reactions(args):
    _wrote(pr.save(pr.reactions(_step(args)), args.output or _default_output(args.file, "reactions"), dpi=args.dpi))


def cmd_frame(args):
    fig = pr.robot_frame(_step(args), args.sample)
    _wrote(pr.save(fig, args.output or _default_output(args.file, f"frame{args.sample}"), dpi=args.dpi))


def cmd_animate(args):
    out = args.output or _default_output(args.file, "robot", "gif")
    _wrote(pr.animate(_step(args), out, stride=args.stride, fps=args.fps, dpi=args.dpi or 90))


def cmd_sensitivity(args):
    fig = pr.sensitivity(args.file)
    _wrote(pr.save(fig, args.output or _default_output(args.file, "sensitivity"), dpi=args.dpi))


def cmd_uncertainty(args):
    fig = pr.uncertainty(args.file, bins=args.bins)
    _wrote(pr.save(fig, args.output or _default_output(args.file, "uncertainty"), dpi=args.dpi))


def cmd_pareto(args):
    fig = pr.pareto(args.file, color=args.color, x=args.x, y=args.y)
    _wrote(pr.save(fig, args.output or _default_output(args.file, "pareto"), dpi=args.dpi))


def cmd_all(args):
    os.makedirs(args.outdir, exist_ok=True)
    out = lambda name: os.path.join(args.outdir, name)  # noqa: E731
    ds = pr.open_sweep(args.file)
    if len(pr.sweep_axes(ds)) >= 2:
        _wrote(pr.save(pr.heatmap(ds), out("heatmap.png"), dpi=args.dpi))
    _wrote(pr.save(pr.best(ds, reference=args.reference), out("best.png"), dpi=args.dpi))
    steps = []
    if args.step:
        steps.append(("", pr.open_any_step(args.step)))
    try:
        steps.append(("best_design_" if args.step else "", pr.design_step(args.file)))
    except LookupError as exc:
        if not args.step:
            print(f"note: {exc}; no step plots (give --step STEP.h5 from `pipewalker simulate`)", file=sys.stderr)
    for prefix, step in steps:
        _wrote(pr.save(pr.envelope(step), out(prefix + "envelope.png"), dpi=args.dpi))
        _wrote(pr.save(pr.reactions(step), out(prefix + "reactions.png"), dpi=args.dpi))
        if not args.no_animation:
            _wrote(pr.animate(step, out(prefix + "robot.gif"), stride=args.stride, dpi=args.dpi or 90))


def parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python3 -m pipewalker.plot", description=__doc__.split("\n\n")[0],
                                epilog=__doc__.split("\n", 1)[1], formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")

    def add(name, func, help_, file_help):
        c = sub.add_parser(name, help=help_, description=help_)
        c.add_argument("file", metavar=file_help.split()[0], help=file_help)
        c.add_argument("--dpi", type=float, default=None, help="resolution (default 120 for PNG, 90 for GIF)")
        c.set_defaults(func=func)
        return c

    def step_options(c):
        c.add_argument("--group", default=None, help="HDF5 group holding the step (default: root, or /optimum/step)")
        c.add_argument("--design", type=_design, default=None,
                       help="for a sweep file: linear grid index or KEY=VALUE,... of a stored trajectory")

    c = add("heatmap", cmd_heatmap, "V over two sweep axes (Table 2 as a picture)", "SWEEP.h5 sweep file")
    c.add_argument("-o", "--output", help="PNG to write (default: next to the input, NAME.heatmap.png)")
    c.add_argument("--x", help="axis for the columns (default: the second axis)")
    c.add_argument("--y", help="axis for the rows (default: the first axis)")
    c.add_argument("--select", action="append", metavar="KEY=VALUE",
                   help="fix another axis at a value (repeatable); unfixed other axes: best V over them")
    c.add_argument("--no-values", action="store_true", help="do not print V in the cells")

    c = add("best", cmd_best, "best V against one axis, over all others (Table 3)", "SWEEP.h5 sweep file")
    c.add_argument("-o", "--output", help="PNG to write (default NAME.best.png)")
    c.add_argument("--axis", help="the axis (default: the first)")
    c.add_argument("--reference", help="CSV with the axis' short name (e.g. l2) and V columns to overlay")

    c = add("envelope", cmd_envelope, "joint speeds and torques over one step against the drive envelope (Fig. 4)",
            "STEP.h5 step file (or optimize / sweep file)")
    c.add_argument("-o", "--output", help="PNG to write (default NAME.envelope.png)")
    step_options(c)

    c = add("reactions", cmd_reactions, "wall reactions F, N, Phi and friction use over one step",
            "STEP.h5 step file (or optimize / sweep file)")
    c.add_argument("-o", "--output", help="PNG to write (default NAME.reactions.png)")
    step_options(c)

    c = add("frame", cmd_frame, "one picture of the robot in the pipe at a sample", "STEP.h5 step file")
    c.add_argument("-o", "--output", help="PNG to write (default NAME.frameN.png)")
    c.add_argument("--sample", type=int, default=0, help="sample index n (t = n T / samples)")
    step_options(c)

    c = add("animate", cmd_animate, "the robot walking in the pipe, one period, looped (GIF, or MP4 by suffix)",
            "STEP.h5 step file (or optimize / sweep file)")
    c.add_argument("-o", "--output", help="GIF or MP4 to write (default NAME.robot.gif)")
    c.add_argument("--stride", type=int, default=1, help="every N-th sample as a frame (default 1)")
    c.add_argument("--fps", type=float, default=None, help="frames per second (default: real time, 5..30)")
    step_options(c)

    c = add("sensitivity", cmd_sensitivity, "sensitivity indices with their confidence intervals as a bar chart",
            "OUT.h5 file of `pipewalker sensitivity`")
    c.add_argument("-o", "--output", help="PNG to write (default NAME.sensitivity.png)")

    c = add("uncertainty", cmd_uncertainty, "the output's histogram with its quantiles and the exceedance curve "
            "P(output >= t) with the thresholds' intervals", "OUT.h5 file of `pipewalker uncertainty`")
    c.add_argument("-o", "--output", help="PNG to write (default NAME.uncertainty.png)")
    c.add_argument("--bins", type=int, default=60, help="histogram bins (default 60)")

    c = add("pareto", cmd_pareto, "the trade-off front of two objectives, coloured by any key",
            "OUT.h5 file of `pipewalker pareto`")
    c.add_argument("-o", "--output", help="PNG to write (default NAME.pareto.png)")
    c.add_argument("--color", help="variable key, objective or output to colour by (default: the first variable)")
    c.add_argument("--x", help="objective (or key) along x (default: the first objective)")
    c.add_argument("--y", help="objective (or key) along y (default: the second objective)")

    c = add("all", cmd_all, "heatmap, best and, for the stored best design (and --step), envelope, "
            "reactions and animation", "SWEEP.h5 sweep file")
    c.add_argument("--outdir", required=True, help="directory for the files")
    c.add_argument("--step", help="also plot this step file (e.g. from pipewalker simulate)")
    c.add_argument("--reference", help="CSV to overlay on the best plot (see best)")
    c.add_argument("--stride", type=int, default=2, help="animation: every N-th sample (default 2)")
    c.add_argument("--no-animation", action="store_true", help="skip the GIF")
    return p


def main(argv=None) -> int:
    args = parser().parse_args(argv)
    global pr
    import matplotlib
    matplotlib.use("Agg")
    import pipewalker.plot as pr
    try:
        args.func(args)
    except (FileNotFoundError, KeyError, LookupError, ValueError, OSError) as exc:
        msg = exc.args[0] if isinstance(exc, KeyError) and exc.args else exc
        print(f"pipewalker.plot: error: {msg}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
