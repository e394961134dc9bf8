"""The two action modes of the environments.

* ``torque``: the action is the 12 motor torques, normalised: ``a ∈ [−1, 1]¹²`` (actuator
  order, ``flexbiped.model.names.ACTUATED_JOINTS``) → ``τ = a · τ_max`` [N m] with the
  robot's torque limits; held over the env step. flexbiped's controller is out of the loop
  once the agent takes over (:class:`AgentTorques` replaces it in ``ClosedLoop``).
* ``residual``: flexbiped's controller runs underneath at 1 kHz; the action ``a ∈ [−1, 1]²``
  is an offset ``a · residual_limit`` [m] added to the commanded COG x and y (world frame;
  the feet do not yaw, so also the support frame's) through :class:`ResidualReference`.
  Each new offset is reached by a linear ramp over the env step (with the matching reference
  velocity), so the COG law (22) never sees a step in its reference.
"""

from __future__ import annotations

import numpy as np

from flexbiped.control.measurement import Command, Measurement

ACTION_MODES: tuple[str, ...] = ("torque", "residual")


class AgentTorques:
    """Stands in for the controller in ``ClosedLoop``: returns the agent's held torques."""

    def __init__(self, tau_max: np.ndarray):
        self.tau_max = np.asarray(tau_max, dtype=float)
        self.tau = np.zeros(12)

    def set_action(self, action: np.ndarray) -> None:
        """``action`` ∈ [−1, 1]¹² (clipped) → torques [N m]."""
        self.tau = np.clip(np.asarray(action, dtype=float), -1.0, 1.0) * self.tau_max

    def step(self, m: Measurement) -> Command:
        return Command(tau=self.tau.copy())


class _Sample:
    """A reference sample with a shifted COG row (what ``Controller.step`` reads)."""

    __slots__ = ("t", "phase", "support", "task", "support_pos")

    def __init__(self, s, task: np.ndarray):
        self.t, self.phase, self.support = s.t, s.phase, s.support
        self.task, self.support_pos = task, s.support_pos


class ResidualReference:
    """A task reference (``sample(t)``) whose COG x, y command is the base's plus an offset.

    The offset ramps linearly from its value at :meth:`set_target` to the new target over
    ``ramp`` seconds; the COG velocity command gets the ramp's slope (task rows 3, 4
    position, 9, 10 velocity; ``control.reference`` has the layout).

    Args:
        base: the reference without residual (``GridReference``, ``StanceReference`` …).
        ramp: duration of each ramp [s] (the env step).
    """

    def __init__(self, base, ramp: float):
        self.base = base
        self.ramp = float(ramp)
        self._from = np.zeros(2)
        self._to = np.zeros(2)
        self._t0 = 0.0

    def offset(self, t: float) -> np.ndarray:
        """The offset (x, y) [m] at time t."""
        s = min(max((t - self._t0) / self.ramp, 0.0), 1.0)
        return self._from + s * (self._to - self._from)

    def set_target(self, target: np.ndarray, t: float) -> None:
        """Ramp from the offset at ``t`` [s] to ``target`` (x, y) [m] over ``ramp``."""
        self._from = self.offset(t)
        self._to = np.asarray(target, dtype=float).copy()
        self._t0 = t

    def sample(self, t: float) -> _Sample:
        s = self.base.sample(t)
        task = np.array(s.task, dtype=float)  # a copy: the base's rows stay as they are
        task[3:5] += self.offset(t)
        if self._t0 <= t < self._t0 + self.ramp:
            task[9:11] += (self._to - self._from) / self.ramp
        return _Sample(s, task)
