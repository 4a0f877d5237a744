"""The robot's geometry and drive envelope, as far as the plots need them (docs/MODEL.md)."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import xarray as xr

from .data import design_params

__all__ = ["G", "hip_positions", "leg_points", "Drive", "drive", "psi", "envelope_polygon",
           "limit_use", "binding_point", "CONDITION_NAMES"]

# Rotations S -> leg frame (1.1): r_leg = G_i r_S.
_I = np.eye(3)
_G24 = np.diag([1.0, -1.0, -1.0])
_G57 = np.array([[1.0, 0, 0], [0, 0, -1.0], [0, 1.0, 0]])
_G68 = np.array([[1.0, 0, 0], [0, 0, 1.0], [0, -1.0, 0]])
G = np.array([_I, _G24, _I, _G24, _G57, _G68, _G57, _G68])

CONDITION_NAMES = {0: "none", 1: "speed_limit", 2: "current_limit", 3: "motor_line", 4: "braking_limit"}


def _p(design: dict, key: str) -> float:
    if key not in design:
        raise KeyError(f"the step does not carry design.{key}")
    return float(design[key])


def hip_positions(design: dict) -> np.ndarray:
    """Hips A1..A8 in the body frame S, (1.2): shape (8, 3) [m]."""
    a, b, d = _p(design, "robot.a"), _p(design, "robot.b"), _p(design, "robot.d")
    return np.array([[a, -d, 0], [a, d, 0], [b, -d, 0], [b, d, 0],
                     [a, 0, d], [a, 0, -d], [b, 0, d], [b, 0, -d]], dtype=float)


def leg_points(step: xr.Dataset) -> dict:
    """Hip, knee and foot of every leg in S at every sample [m]: hip (8, 3), knee and foot
    (sample, 8, 3). Knee from q by (1.4); foot from the file's `foot` (leg frame)."""
    design = design_params(step)
    l1 = _p(design, "robot.l1")
    q = step["q"].transpose("sample", "leg", "joint").values
    q1 = q[..., 0]
    knee_leg = np.stack([l1 * np.sin(q1), -l1 * np.cos(q1), np.zeros_like(q1)], axis=-1)
    foot2 = step["foot"].transpose("sample", "leg", "axis").values
    foot_leg = np.concatenate([foot2, np.zeros(foot2.shape[:-1] + (1,))], axis=-1)
    hips = hip_positions(design)
    # r_S = A_i + G_i^T r_leg
    to_s = lambda r: hips[None] + np.einsum("lji,nlj->nli", G, r)  # noqa: E731
    return {"hip": hips, "knee": to_s(knee_leg), "foot": to_s(foot_leg)}


@dataclass(frozen=True)
class Drive:
    """Envelope (5.5)-(5.6) of one joint: no-load speed w0 [rad/s], current limit Mc,
    braking limit Mb, motor line M0 [N m]."""
    w0: float
    Mc: float
    Mb: float
    M0: float

    @property
    def w_star(self) -> float:
        """Corner speed w* = w0 (1 - Mc/M0) [rad/s]."""
        return self.w0 * (1.0 - self.Mc / self.M0)


def drive(step_or_design, joint) -> Drive:
    """The drive envelope of joint 0/"hip" or 1/"knee" from a step's design attributes."""
    design = step_or_design if isinstance(step_or_design, dict) else design_params(step_or_design)
    name = {0: "hip", 1: "knee"}.get(joint, joint)
    k = f"drives.{name}."
    return Drive(_p(design, k + "max_speed"), _p(design, k + "current_torque"),
                 _p(design, k + "braking_torque"), _p(design, k + "stall_torque"))


def psi(dr: Drive, w):
    """Psi of (5.6): Mb for w < 0, Mc up to w*, M0 (1 - w/w0) above (clipped at 0 beyond w0)."""
    w = np.asarray(w, dtype=float)
    line = np.maximum(dr.M0 * (1.0 - w / dr.w0), 0.0)
    return np.where(w < 0, dr.Mb, np.where(w <= dr.w_star, dr.Mc, line))


def envelope_polygon(dr: Drive) -> np.ndarray:
    """The admissible (q', M) region of (5.5)-(5.6) as a closed polygon, (k, 2)."""
    w0, ws = dr.w0, dr.w_star
    return np.array([
        [-w0, dr.Mb], [0, dr.Mb], [0, dr.Mc], [ws, dr.Mc], [w0, 0.0],        # upper: Psi(q')
        [w0, -dr.Mb], [0, -dr.Mb], [0, -dr.Mc], [-ws, -dr.Mc], [-w0, 0.0],   # lower: -Psi(-q')
        [-w0, dr.Mb]])


def limit_use(dr: Drive, qdot, M):
    """How much of the envelope (5.5)-(5.6) a point (q', M) uses, 1 on the boundary, and which
    condition is nearest (1 speed, 2 current, 3 motor line, 4 braking). Per piece: |q'|/w0;
    |M|/Mb while braking, |M|/Mc up to w*, |M|/M0 + w/w0 on the motor line (w = q' for M >= 0,
    -q' for M < 0: the argument of Psi for the bound M presses against)."""
    qdot, M = np.broadcast_arrays(np.asarray(qdot, float), np.asarray(M, float))
    speed_use = np.abs(qdot) / dr.w0
    w = np.where(M >= 0, qdot, -qdot)
    m = np.abs(M)
    torque_use = np.where(w < 0, m / dr.Mb, np.where(w <= dr.w_star, m / dr.Mc, m / dr.M0 + w / dr.w0))
    torque_cond = np.where(w < 0, 4, np.where(w <= dr.w_star, 2, 3))
    use = np.maximum(speed_use, torque_use)
    cond = np.where(speed_use > torque_use, 1, torque_cond)
    return use, cond


def binding_point(step: xr.Dataset) -> dict:
    """The sample, leg (1..8) and joint where the step comes closest to its drive envelope:
    {leg, joint, sample, phase, t, qdot, torque, use, condition}. For a sweep trajectory the
    sweep's own binding leg/joint are preferred (the point is then the closest sample of that
    joint)."""
    qdot = step["qdot"].transpose("sample", "leg", "joint").values
    M = step["torque"].transpose("sample", "leg", "joint").values
    use = np.empty_like(qdot)
    cond = np.empty(qdot.shape, dtype=int)
    for j in range(qdot.shape[2]):
        use[..., j], cond[..., j] = limit_use(drive(step, j), qdot[..., j], M[..., j])
    leg0 = int(step.attrs.get("binding_leg", 0)) - 1
    joint0 = int(step.attrs.get("binding_joint", -1))
    if 0 <= leg0 < 8 and joint0 in (0, 1):
        n = int(np.argmax(use[:, leg0, joint0]))
        i, j = leg0, joint0
    else:
        n, i, j = np.unravel_index(int(np.argmax(use)), use.shape)
    return {"leg": int(i) + 1, "joint": int(j), "sample": int(n),
            "phase": float(step["phase"].values[n]) if "phase" in step.coords else float("nan"),
            "t": float(step["t"].values[n]), "qdot": float(qdot[n, i, j]), "torque": float(M[n, i, j]),
            "use": float(use[n, i, j]), "condition": CONDITION_NAMES[int(cond[n, i, j])]}
