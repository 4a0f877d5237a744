"""pipewalker_results: load pipewalker's HDF5 files and draw them.

    import sys; sys.path.insert(0, "scripts")        # from the repository root
    import pipewalker_results as pr
    ds = pr.open_sweep("results/paper/table2.h5")    # xarray over the sweep axes
    pr.list_designs(ds, feasible_only=True, sort_by="V", limit=5)
    pr.save(pr.heatmap(ds), "table2.png")
    step = pr.open_step("example1.h5")               # or pr.design_step(sweep_path, index)
    pr.save(pr.envelope(step), "envelope.png"); pr.animate(step, "robot.gif")

Data: open_sweep, open_step, open_optimum, open_any_step, list_designs, design_step,
sweep_axes, design_params, open_sensitivity. Geometry and drive envelope (computed by the C++ core through the
module `pipewalker`, build/python): leg_points, hip_positions, drive, psi, envelope_polygon,
limit_use, binding_point, step_job. Figures (each returns a matplotlib Figure): heatmap, best, envelope,
reactions, sensitivity, robot_frame; animate writes a GIF/MP4; save writes a figure. Layouts:
io/HDF5_LAYOUT.md; the model: docs/MODEL.md.
"""
from .data import (CODE_LABELS, as_step, design_params, design_step, file_kind, list_designs, open_any_step,
                   open_optimum, open_sensitivity, open_step, open_sweep, sweep_axes)
from .geometry import (Drive, binding_point, drive, envelope_polygon, hip_positions, leg_points, limit_use,
                       pipewalker, psi, step_job)
from .plots import axis_label, best, envelope, heatmap, reactions, save, sensitivity
from .animation import animate, robot_frame
from .pareto_plot import open_pareto, pareto

__all__ = [
    "open_sweep", "open_step", "as_step", "open_optimum", "open_any_step", "list_designs", "design_step",
    "sweep_axes", "design_params", "file_kind", "CODE_LABELS", "open_sensitivity",
    "Drive", "drive", "psi", "envelope_polygon", "limit_use", "binding_point", "hip_positions", "leg_points",
    "pipewalker", "step_job",
    "heatmap", "best", "envelope", "reactions", "sensitivity", "robot_frame", "animate", "save", "axis_label",
    "open_pareto", "pareto",
]
