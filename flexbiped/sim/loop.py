"""The closed loop at the control period: sensors → controller → motors → physics.

Per control period: ``mj_step1`` (positions, sensors), the sensor suite fills a Measurement,
the controller returns torques, ``mj_step2`` integrates; further physics substeps (if
control_period > timestep) hold the torques. External forces (pushes) act on the pelvis.
"""

from __future__ import annotations

from collections.abc import Callable

import mujoco

from flexbiped.model.names import PELVIS
from flexbiped.sim.sensors import SensorSuite

_BLOW_UP = tuple(int(w) for w in (mujoco.mjtWarning.mjWARN_BADQPOS,
                                   mujoco.mjtWarning.mjWARN_BADQVEL,
                                   mujoco.mjtWarning.mjWARN_BADQACC))


class ClosedLoop:
    """One simulated robot driven by one controller.

    Args:
        model, data: the simulated robot and its state (initialised by the caller).
        controller: anything with ``step(measurement) -> Command``.
        sensors: the sensor suite. substeps: physics steps per control period.
    """

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, controller,
                 sensors: SensorSuite, substeps: int = 1):
        self.model, self.data = model, data
        self.controller = controller
        self.sensors = sensors
        self.substeps = substeps
        self._pelvis = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, PELVIS)
        self.measurement = None
        # Live views of MuJoCo's blow-up warning counters (see blown_up).
        self._blow_up = [data.warning[i] for i in _BLOW_UP]

    def set_push(self, force_x: float, axis: int = 0) -> None:
        """Horizontal force on the pelvis (applied at its COM), world x (``axis`` 0) or
        y (1) [N]."""
        self.data.xfrc_applied[self._pelvis, axis] = force_x

    def step(self) -> None:
        """Advance one control period."""
        m, d = self.model, self.data
        mujoco.mj_step1(m, d)
        self.measurement = self.sensors.measure(d)
        cmd = self.controller.step(self.measurement)
        d.ctrl[:] = cmd.tau
        mujoco.mj_step2(m, d)
        for _ in range(self.substeps - 1):
            mujoco.mj_step(m, d)

    def blown_up(self) -> bool:
        """True once the physics has blown up (:func:`blown_up`, on cached views)."""
        a, b, c = self._blow_up
        return bool(a.number or b.number or c.number)

    def run(self, n_periods: int, on_period: Callable[[int], bool] | None = None) -> int:
        """Run ``n_periods``; ``on_period(k)`` after each may return True to stop early.

        Returns the number of periods run.
        """
        for k in range(n_periods):
            self.step()
            if on_period is not None and on_period(k):
                return k + 1
        return n_periods


def blown_up(data: mujoco.MjData) -> bool:
    """True once the physics has blown up. MuJoCo then leaves no NaNs behind: it warns (bad
    qpos, qvel or qacc) and resets the state to the model's reference pose itself, so a test
    for a finite state would see a teleported robot; its warning counters tell instead."""
    w = data.warning
    return any(w[i].number for i in _BLOW_UP)
