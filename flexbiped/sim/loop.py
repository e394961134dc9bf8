"""The closed loop at the control period: sensors → controller → motors → physics.

Per control period k: ``mj_step1`` (positions, sensors), the sensor suite fills a Measurement,
the controller returns torques, ``mj_step2`` integrates; further physics substeps (if
control_period > timestep) hold the torques. External forces (pushes) act on the pelvis.

Sensing-to-actuation delay (``sim.sensor_delay``, d periods): the torques computed from the
measurement of period k reach the motors at period k + d and act over [t_{k+d}, t_{k+d+1}).
A real driver reads the sensors on one tick, computes, and writes the motors on the next
(d = 1, the default); bus latency and amplifier filters add more. Before the first command
arrives the motors apply zero torque (d periods, ≤ a few ms: the robot sags by ≈ ½ g t², well
under 0.1 mm). A controller that runs a joint disturbance observer must feed it the torque that
was really applied — its own command of d periods earlier — not its latest command
(``control.command_history``).
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable

import mujoco
import numpy as np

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
        delay: sensing-to-actuation delay [control periods] (module note).
    """

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, controller,
                 sensors: SensorSuite, substeps: int = 1, delay: int = 0):
        self.model, self.data = model, data
        self.controller = controller
        self.sensors = sensors
        self.substeps = substeps
        if delay < 0:
            raise ValueError(f"delay must be >= 0 periods, got {delay}")
        self.delay = delay
        #: Commands on their way to the motors, oldest first (d of them).
        self._pipe: deque[np.ndarray] = deque(np.zeros(model.nu) for _ in range(delay))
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
        if self.delay:
            self._pipe.append(cmd.tau)
            d.ctrl[:] = self._pipe.popleft()
        else:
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
