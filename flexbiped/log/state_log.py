"""The simulated state per control period, for ``flexbiped replay``.

The walk and push CSVs hold what the analysis needs (COG, COP, estimates), not the robot's
pose; a :class:`StateLog` — the ``observer(rig, k)`` of ``run_walk``/``run_push`` — copies
MuJoCo's ``qpos`` after every period into ``<run>_state.csv``: ``t`` [s] (MuJoCo's clock: the
time this ``qpos`` belongs to, the end of the period — the run's CSV row of the next period,
whose true COG is computed from it) and one column per position coordinate, named
``<joint>`` for hinges and slides, ``<joint>_{x,y,z,qw,qx,qy,qz}`` for a free joint,
``<joint>_{qw,qx,qy,qz}`` for a ball joint [m, rad, quaternion components]. Replaying sets
each row's ``qpos`` and runs ``mj_forward``: what was seen, not a new simulation.
"""

from __future__ import annotations

from typing import Any

import numpy as np

_FREE = ("x", "y", "z", "qw", "qx", "qy", "qz")
_BALL = ("qw", "qx", "qy", "qz")


def qpos_names(model: Any) -> list[str]:
    """Column names of ``qpos`` for a compiled ``mujoco.MjModel``, in qpos order."""
    import mujoco

    names = [""] * model.nq
    for j in range(model.njnt):
        name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, j) or f"joint{j}"
        adr, kind = int(model.jnt_qposadr[j]), int(model.jnt_type[j])
        if kind == mujoco.mjtJoint.mjJNT_FREE:
            parts = [f"{name}_{s}" for s in _FREE]
        elif kind == mujoco.mjtJoint.mjJNT_BALL:
            parts = [f"{name}_{s}" for s in _BALL]
        else:
            parts = [name]
        names[adr:adr + len(parts)] = parts
    return names


class StateLog:
    """Observer that logs ``qpos`` each period (preallocated, grows by doubling)."""

    def __init__(self, dt: float, capacity: int = 1024):
        self.dt = dt
        self.k = 0
        self._rows: np.ndarray | None = None
        self._capacity = capacity
        self.names: list[str] = []

    def __call__(self, rig: Any, k: int) -> None:
        """Log period ``k`` of ``rig`` (call after the period ran)."""
        q = rig.data.qpos
        if self._rows is None:
            self.names = qpos_names(rig.model)
            self._rows = np.full((self._capacity, 1 + len(q)), np.nan)
        if self.k == len(self._rows):
            self._rows = np.concatenate((self._rows, np.full_like(self._rows, np.nan)))
        self._rows[self.k, 0] = rig.data.time
        self._rows[self.k, 1:] = q
        self.k += 1

    def columns(self) -> dict[str, np.ndarray]:
        """The log as CSV-ready columns (``t`` then the qpos names)."""
        rows = self._rows[: self.k] if self._rows is not None else np.zeros((0, 1))
        return {"t": rows[:, 0], **{n: rows[:, i + 1] for i, n in enumerate(self.names)}}
