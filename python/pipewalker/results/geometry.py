"""What the plots need of the model, computed by pipewalker's C++ core through the Python
module `pipewalker`: leg positions in the body frame (1.1), (1.2), (1.4), the
drive envelope (5.5)-(5.6), how much of it a joint uses, and the binding point of a step.
Nothing here is a model formula: each function hands the step's design to the core."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import xarray as xr

__all__ = ["pipewalker", "step_job", "hip_positions", "leg_points", "Drive", "drive", "psi",
           "envelope_polygon", "limit_use", "binding_point", "CONDITION_NAMES"]


import pipewalker  # noqa: E402 (the package: results depend on the module, never the reverse)
CONDITION_NAMES = pipewalker.CONDITION_NAMES


def step_job(step):
    """The design a step was computed with (a pipewalker.Job from its design.<key> attributes)."""
    if isinstance(step, pipewalker.Job):
        return step
    return pipewalker.Job.from_step(step)


def leg_points(step: xr.Dataset, job=None) -> dict:
    """Hip (8, 3), knee and foot (sample, 8, 3) of every leg in the body frame S [m]."""
    return pipewalker.leg_points(step, job or step_job(step))


def hip_positions(step) -> np.ndarray:
    """Hips A1..A8 in S (1.2), shape (8, 3) [m]."""
    job = step_job(step)
    q = np.zeros((1, 8, 2))
    return pipewalker._core.leg_points(job._job, q)[0]


@dataclass(frozen=True)
class Drive:
    """The numbers of one joint's envelope (5.5)-(5.6), for labels: no-load speed w0 [rad/s],
    current limit Mc, braking limit Mb, motor line M0 [N m]; `joint` 0 hip, 1 knee."""
    joint: int
    w0: float
    Mc: float
    Mb: float
    M0: float


def drive(step, joint) -> Drive:
    """The drive of joint 0/"hip" or 1/"knee" as the step's design has it."""
    names = pipewalker.JOINT_NAMES  # ("hip", "knee"), from the core
    j = names.index(joint) if isinstance(joint, str) else int(joint)
    v = step_job(step).values()
    k = f"drives.{names[j]}."
    return Drive(j, v[k + "max_speed"], v[k + "current_torque"], v[k + "braking_torque"], v[k + "stall_torque"])


def envelope_polygon(step, joint) -> np.ndarray:
    """The admissible (q', M) region of a joint as a closed polygon (k, 2)."""
    return pipewalker.envelope_polygon(step_job(step), joint)


def psi(step, joint, w) -> np.ndarray:
    """Psi(w) of (5.6) of a joint, elementwise [N m]."""
    return pipewalker.envelope_psi(step_job(step), joint, w)


def limit_use(step, joint, qdot, M):
    """(use, condition code): how much of its envelope a joint uses at (q', M), 1 on the boundary."""
    return pipewalker.limit_use(step_job(step), joint, qdot, M)


def binding_point(step: xr.Dataset) -> dict:
    """The sample, leg (1..8) and joint where the step comes closest to its drive envelope:
    {leg, joint, sample, phase, t, qdot, torque, use, condition}. For a sweep trajectory the
    sweep's own binding leg/joint are searched (the point is that joint's closest sample)."""
    leg0 = int(step.attrs.get("binding_leg", 0))
    joint0 = int(step.attrs.get("binding_joint", -1))
    one = 1 <= leg0 <= 8 and joint0 in (0, 1)
    r = pipewalker.closest_limit(step, step_job(step), leg=leg0 if one else None, joint=joint0 if one else None)
    n, i, j = r["sample"], r["leg"] - 1, r["joint"]
    qdot = step["qdot"].transpose("sample", "leg", "joint").values
    M = step["torque"].transpose("sample", "leg", "joint").values
    return {"leg": r["leg"], "joint": j, "sample": n,
            "phase": float(step["phase"].values[n]) if "phase" in step.coords else float("nan"),
            "t": float(step["t"].values[n]), "qdot": float(qdot[n, i, j]), "torque": float(M[n, i, j]),
            "use": float(r["use"]), "condition": r["condition"]}
