"""pipewalker.results: pipewalker's HDF5 files as xarray Datasets, and what the plots need.

    import pipewalker.results as pr
    ds = pr.open_sweep("results/paper/table2.h5")    # xarray over the sweep axes
    pr.list_designs(ds, feasible_only=True, sort_by="V", limit=5)
    step = pr.open_step("example1.h5")               # or pr.design_step(sweep_path, index)

Data: open_sweep, open_step, open_optimum, open_any_step, list_designs, design_step,
sweep_axes, design_params, open_sensitivity, open_uncertainty, open_pareto, study_output. Geometry and drive envelope (computed by the C++
core through the module): leg_points, hip_positions, drive, psi, envelope_polygon, limit_use,
binding_point, step_job. The figures and the animation: pipewalker.plot (matplotlib). Layouts:
io/HDF5_LAYOUT.md; the model: docs/MODEL.md.
"""
from .data import (CODE_LABELS, as_step, design_params, design_step, file_kind, list_designs, open_any_step,
                   open_optimum, open_pareto, open_sensitivity, open_step, open_sweep, open_uncertainty, study_output,
                   sweep_axes)
from .geometry import (Drive, binding_point, drive, envelope_polygon, hip_positions, leg_points, limit_use,
                       pipewalker, psi, step_job)

__all__ = [
    "open_sweep", "open_step", "as_step", "open_optimum", "open_any_step", "list_designs", "design_step",
    "sweep_axes", "design_params", "file_kind", "CODE_LABELS", "open_sensitivity", "open_uncertainty", "study_output",
    "Drive", "drive", "psi", "envelope_polygon", "limit_use", "binding_point", "hip_positions", "leg_points",
    "pipewalker", "step_job", "open_pareto",
]
