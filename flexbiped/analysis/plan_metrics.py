"""How well a walk followed its footstep plan (issue 16): final pose, heading and path errors.

Ground truth only (the simulator's sole poses; the controller never sees them). The robot's
pose is the midpoint of its two sole points and the mean of their yaws (the plan's
``FootstepPlan.final_pose`` on the same definition); yaws are unwrapped over the walk so a
turn past ±180° stays continuous.

* ``final_pose_error``: true minus planned final pose, world x, y [m] and yaw [deg], at the
  end of the log (the robot at rest after the final double support, or where it fell).
* ``heading_error_deg``: its yaw part; ``lateral_error_m``: its position part across the
  planned final heading (−sin ψ Δx + cos ψ Δy, + to the left); ``along_error_m`` along it.
* ``footsteps_measured``: each step's landing as it stood at the end of the double support
  after it (x, y, yaw_deg), beside ``footsteps_planned``.
"""

from __future__ import annotations

import math

import numpy as np


def _wrap(a: float) -> float:
    return math.atan2(math.sin(a), math.cos(a))


def foot_tracks(cols: dict) -> dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """Per side (x, y, unwrapped yaw) arrays of the true sole poses [m, m, rad]."""
    return {s: (np.asarray(cols[f"{s}_x"]), np.asarray(cols[f"{s}_y"]),
                np.unwrap(np.asarray(cols[f"{s}_yaw"]))) for s in ("right", "left")}


def planned_final_pose(pattern) -> tuple[float, float, float]:
    """The pattern's pose at rest after the walk (x, y [m], yaw [rad]): a plan pattern's
    ``end_pose``; the straight pattern's footprint midpoint with yaw 0."""
    end = getattr(pattern, "end_pose", None)
    if end is not None:
        return tuple(float(v) for v in end)
    last = {side: (x, y) for side, x, y in pattern.footprints}
    (xa, ya), (xb, yb) = last["right"], last["left"]
    return 0.5 * (xa + xb), 0.5 * (ya + yb), 0.0


def plan_metrics(cols: dict, pattern, settle: float) -> dict:
    """The module docstring's keys, for a walk's columns and the pattern it walked (its
    times start ``settle`` seconds into the log)."""
    t = np.asarray(cols["t"])
    if not len(t):
        return {}
    tr = foot_tracks(cols)
    px, py, pyaw = planned_final_pose(pattern)
    (xr, yr, ar), (xl, yl, al) = tr["right"], tr["left"]
    x, y = 0.5 * (xr[-1] + xl[-1]), 0.5 * (yr[-1] + yl[-1])
    yaw = ar[-1] + 0.5 * _wrap(al[-1] - ar[-1])
    dx, dy, dyaw = x - px, y - py, _wrap(yaw - pyaw)
    c, s = math.cos(pyaw), math.sin(pyaw)
    yaws = getattr(pattern, "footprint_yaws", None) or [0.0] * len(pattern.footprints)
    planned = [[float(fx), float(fy), math.degrees(a)]
               for (_, fx, fy), a in zip(pattern.footprints[2:], yaws[2:], strict=True)]
    measured = []
    phases = pattern.phases
    for i, ph in enumerate(phases):
        if ph.kind != "single":
            continue
        t_at = settle + (phases[i + 1].t1 if i + 1 < len(phases) else ph.t1)
        k = min(int(np.searchsorted(t, t_at - 1e-9)), len(t) - 1)
        if t[-1] < settle + ph.t1:  # never landed (fell before)
            break
        fx, fy, fa = (v[k] for v in tr[ph.swing])
        measured.append([float(fx), float(fy), math.degrees(float(fa))])
    return {
        "final_pose": {"x": float(x), "y": float(y), "yaw_deg": math.degrees(yaw)},
        "final_pose_planned": {"x": px, "y": py, "yaw_deg": math.degrees(pyaw)},
        "final_pose_error": {"x": float(dx), "y": float(dy), "yaw_deg": math.degrees(dyaw)},
        "heading_error_deg": math.degrees(dyaw),
        "lateral_error_m": float(-s * dx + c * dy),
        "along_error_m": float(c * dx + s * dy),
        "footsteps_planned": planned,
        "footsteps_measured": measured,
    }
