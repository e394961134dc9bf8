"""What the agent observes: only what flexbiped's controller measures (``Measurement``) and
the time — no ground truth, no IMU (the paper's robot has none).

The observation (float32, 32 entries):

====== ====================================================================================
index  entry
====== ====================================================================================
0–11   encoder angles [rad], actuator order (``ACTUATED_JOINTS``), clipped to ±π
12–23  joint velocity estimate [rad/s]: the controller's filtered derivative of the
       encoders (``PseudoDifferentiator`` at ``controller.velocity_filter_cutoff``),
       clipped to ±``VELOCITY_LIMIT``
24–25  laser beam lengths d_l, d_r [m] (eq. 1); 0 where the reading is invalid
26–27  laser validity, 1 / 0
28     support foot of the reference: 1 left, 0 right
29     double support: 1, single: 0
30     time since the agent took over, as a fraction of the episode, in [0, 1]
31     fraction of the current walking-pattern phase elapsed, in [0, 1) (0 standing)
====== ====================================================================================
"""

from __future__ import annotations

import math

import numpy as np

from flexbiped.control.filters import PseudoDifferentiator

#: Clip of the velocity estimate [rad/s]: far above any joint speed of the walk (< 10 rad/s).
VELOCITY_LIMIT = 50.0
SIZE = 32


def observation_bounds(range_max: float) -> tuple[np.ndarray, np.ndarray]:
    """(low, high) of the observation space; ``range_max``: the lasers' range [m]."""
    low = np.zeros(SIZE, dtype=np.float32)
    high = np.ones(SIZE, dtype=np.float32)
    low[0:12], high[0:12] = -math.pi, math.pi
    low[12:24], high[12:24] = -VELOCITY_LIMIT, VELOCITY_LIMIT
    high[24:26] = range_max
    return low, high


class ObservationBuilder:
    """Keeps the velocity estimate (fed every control period) and assembles observations.

    Args:
        cutoff: the velocity filter's cut-off [rad/s]. dt: control period [s].
        range_max: the lasers' range [m] (the bound of entries 24–25).
    """

    def __init__(self, cutoff: float, dt: float, range_max: float):
        self.velocity = PseudoDifferentiator(cutoff, dt, 12)
        self.low, self.high = observation_bounds(range_max)
        self._started = False

    def reset(self) -> None:
        self._started = False

    def update(self, q: np.ndarray) -> None:
        """Feed one period's encoder angles (the first call only initialises the filter)."""
        if not self._started:
            self.velocity.reset(q)
            self._started = True
        else:
            self.velocity(q)

    def build(self, measurement, ref_sample, time_fraction: float,
              phase_progress: float) -> np.ndarray:
        """The observation from the last measurement and the reference sample in force."""
        obs = np.empty(SIZE, dtype=np.float64)
        obs[0:12] = measurement.q
        obs[12:24] = self.velocity.v
        valid = np.asarray(measurement.laser_valid, dtype=bool)
        obs[24:26] = np.where(valid, np.nan_to_num(measurement.laser, nan=0.0), 0.0)
        obs[26:28] = valid
        obs[28] = 1.0 if ref_sample.support == "left" else 0.0
        obs[29] = 1.0 if ref_sample.phase == "double" else 0.0
        obs[30] = time_fraction
        obs[31] = phase_progress
        obs = np.nan_to_num(obs, nan=0.0)
        return np.clip(obs, self.low, self.high).astype(np.float32)
