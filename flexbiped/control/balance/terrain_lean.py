"""The COG lean over a tilted support sole (``balance.terrain_lean``; issue 16).

On a ramp the support sole, and the robot's rigid frame with it, is tilted to gravity; the
COG law holds the COG over the ankle along the sole's normal, not along gravity. The sole's
tilt comes from ``estimation.sole_tilt`` (gyro, encoders and ankle torque); the lean it asks
is z_g tan ψ [m] along the sole's x and z_g tan φ along its y. The walker moves its COG
reference by it (:meth:`TerrainLean.fill`) and its stabilizer measures the COG less it
(``Walker._measured``): both then hold the COG over the ankle along gravity.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from flexbiped.control.estimation.sole_tilt import SoleTilt

if TYPE_CHECKING:
    from flexbiped.control.controller import Controller
    from flexbiped.control.measurement import Measurement

#: The lean's dead band on the tilt [rad] (the estimate's ±13 mrad in double support on the
#: level floor) and the largest lean [m].
LEAN_DEADBAND = 0.015
LEAN_MAX = 0.08
#: The lean follows the sole's roll too (y, z_g tan φ).
LEAN_ROLL = True


class TerrainLean:
    """The support sole's tilt and the COG lean it asks, x and y [m] (support sole's axes).

    Args:
        dt: control period [s].
        calibrate: the standing window (t0, t1) [s] the tilt estimate calibrates over
            (``SoleTilt``).
        z_g: the belief's COG height [m].

    Attributes:
        tilt: the sole's tilt estimate (``estimation.sole_tilt.SoleTilt``).
        x, y: the COG lean [m] the last :meth:`update` asked (0 until then).
    """

    def __init__(self, dt: float, calibrate: tuple[float, float], z_g: float) -> None:
        self.tilt = SoleTilt(dt, calibrate)
        self._z_g = z_g
        self.x = self.y = 0.0

    def update(self, m: Measurement, c: Controller) -> None:
        """The support sole's tilt (``estimation.sole_tilt``, last period's kinematics and
        ankle torque of the controller ``c``) and the COG lean it asks
        (``balance.terrain_lean``): z_g tan ψ [m] along the sole's x and z_g tan φ along its
        y, from the tilt at rest (``SoleTilt.static``) less a dead band of ``LEAN_DEADBAND``
        (the estimate's ±13 mrad in double support on the level floor), bounded by
        ``LEAN_MAX``. The COG reference moves by it (:meth:`fill`) and the stabilizer
        measures the COG less it (``Walker._measured``): both then hold the COG over the
        ankle along gravity, not along the tilted sole's normal.

        Measured (``examples/terrain_cases.py --stabilizer --ground-estimator torque --set
        balance.terrain_swing=true --set balance.terrain_lean=true``, 8 steps, 1 ms delay):
        level, ±2 cm steps at 0.77 m walk as without it (level 98.5 %, Δx_g error 1.81 mm:
        the dead band and the rate gate keep the lean off), −5° walks 95.7 % (103.0 %);
        the +5° ramp from 0.4 m falls at 7.02 s (without: 7.05 s) with 26.7 % of the plan
        walked (8.0 %); from 0.77 m at 8.08 s (8.06 s). Not enough: what still fails there
        is the first landing on the ramp (``control.swing``'s notes)."""
        if c.support is None:
            return
        kappa = 1.0 / (c.ground.stiffness if c.ground is not None else c.k_theta)
        tl = self.tilt
        tl.update(m.t, m.gyro, m.gyro_valid, c.kin.vectors[4], kappa * c.support_ankle_torque())
        self.x = self._lean_of(tl.static[0])
        if LEAN_ROLL:
            self.y = self._lean_of(tl.static[1])

    def _lean_of(self, a: float) -> float:
        """z_g tan(a less the dead band) [m], bounded (:meth:`update`)."""
        a = math.copysign(max(abs(a) - LEAN_DEADBAND, 0.0), a)
        return min(max(self._z_g * math.tan(a), -LEAN_MAX), LEAN_MAX)

    def fill(self, buf: np.ndarray, heading) -> None:
        """The COG reference in ``buf`` (``LiveSample._buf``) moved by the lean (world frame:
        along the support sole's x, turned by ``heading.yaw`` when ``heading.active``;
        ``control.heading``)."""
        lx, ly = self.x, self.y
        if heading.active:
            cs, sn = math.cos(heading.yaw), math.sin(heading.yaw)
            lx, ly = cs * lx - sn * ly, sn * lx + cs * ly
        buf[3] += lx
        buf[4] += ly
