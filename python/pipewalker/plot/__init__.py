"""pipewalker.plot: figures and animations of pipewalker's files (matplotlib, pillow).

    import pipewalker.plot as pp
    pp.save(pp.heatmap("results/paper/table2.h5"), "table2.png")
    step = pipewalker.results.open_step("example1.h5")   # or pipewalker.simulate(job, speed=V)
    pp.save(pp.envelope(step), "envelope.png"); pp.animate(step, "robot.gif")

Figures (each returns a matplotlib Figure, no pyplot state): heatmap, best, envelope, reactions,
sensitivity, uncertainty, pareto, robot_frame; animate writes a GIF/MP4; save writes a figure. From a shell:
`python3 -m pipewalker.plot {heatmap,best,envelope,reactions,frame,animate,sensitivity,uncertainty,pareto,all} ...`.
Plotting depends on the module and pipewalker.results, never the reverse.
"""
from ..results import (as_step, design_step, list_designs, open_any_step, open_optimum, open_sensitivity,
                       open_pareto, open_step, open_sweep, open_uncertainty, sweep_axes)
from .animation import RobotDrawing, animate, robot_frame
from .pareto import pareto
from .figures import CONDITION_LETTERS, LEG_COLORS, STYLE, axis_label, best, envelope, heatmap, reactions, save, sensitivity, uncertainty

__all__ = ["heatmap", "best", "envelope", "reactions", "sensitivity", "uncertainty", "pareto", "robot_frame", "animate", "save", "axis_label",
           "RobotDrawing", "STYLE", "CONDITION_LETTERS", "LEG_COLORS",
           "open_sweep", "open_step", "as_step", "open_optimum", "open_any_step", "open_sensitivity", "open_uncertainty", "open_pareto", "design_step",
           "list_designs", "sweep_axes"]
