"""The swing ankle's level target with its rate: eq. (19) damping the velocity *error*
(``gait.swing_level_rate``).

Eq. (19) is φ̈ = K_p (q_cmd − q) − K_v q̇: it damps the joint's velocity, not its error. For
the swing ankle pitch, q_cmd is the angle that keeps the swing sole parallel to the support
sole (eq. 20, from the swing shank's orientation), which turns as fast as the swing leg: a
target moving at rate r is followed with the lag e = (K_v / K_p) r (K_v / K_p = 100 / 1600 =
62.5 ms, Table I). Measured (agile preset, 0.30 m steps at 0.533 s + 0.267 s, gravity-aware):
the target turned at up to 3.1 rad/s in the third swing, the ankle lagged it by 0.175 rad
(0.0625 × 3.1 = 0.19), the sole pitched toe-up by the same 0.17 rad (rigid kinematics and the
sim's truth agree), and 100 ms before the planned touchdown its heel, 0.09 m behind the sole
point, met the floor with the sole point still 12 mm up: the swing foot took the weight in
single support (the support foot unloaded for 60 ms), and the landing's impact started the
ankle loop's chatter. On the paper's gait (0.8 s + 0.4 s, 0.25 m, the same preset) the lag
reaches 0.147 rad.

With the target's rate r̂ and acceleration â (first-order pseudo-differentiators of the level
angle, cut-off ``cutoff``, restarted at each change of the root), the law becomes
K_p (q_cmd − q) + K_v (r̂ − q̇) + â — eq. (19) with q_cmd + (K_v r̂ + â) / K_p as its target.
That offset is what :meth:`offset` returns; the controller subtracts ``swing_pitch`` from its
level angle, so the walker hands it the negative. Measured on the same cell: the largest sole
pitch in single support 0.17 rad → 0.02 rad (0.037 rad without â: its error is q̈_cmd / K_p,
≈ 20 rad/s² / 1600).

In single support only (a 20 ms blend in and out). In double support the swing foot stands on
the floor and its level target turns with the leg over the foot; there eq. (19)'s damping of
q̇ resists that turn and the front ankle pushes the body back. Taking the rate there too was
measured and not kept: every cell of the cadence grid then walked without a fall, but on the
paper's gait (agile preset, 8 steps) the Δx_g band RMS rose from 3.34 to 11.96 mm (the robot
leaning forward by 28 mm in every single support, the stabilizer's offset at +30 mm), and with
the rate in double support alone the default options fell.
"""

from __future__ import annotations

import math

from flexbiped.control.posture_constraints import level_angles_from_row


class SwingAnkleRate:
    """The lead (K_v r̂ + â) / K_p [rad] on the swing ankle pitch's level target.

    Args:
        kp, kv: the swing ankle pitch's null-space gains K_p^null [1/s²], K_v^null [1/s].
        dt: the control period [s].
        cutoff: the pseudo-differentiator's cut-off [rad/s]; 100 rad/s (10 ms) is well
            below the lag it removes (62.5 ms) and above the posture loop's √K_p = 40 rad/s.
    """

    def __init__(self, kp: float, kv: float, dt: float, cutoff: float = 100.0):
        self.lead = kv / kp if kp > 0.0 else 0.0
        self.inv_kp = 1.0 / kp if kp > 0.0 else 0.0
        self.acc = 0.0
        self.weight = 0.0
        self._alpha_w = -math.expm1(-dt / 0.02)
        self.alpha = -math.expm1(-cutoff * dt)
        self.dt = dt
        self.rate = 0.0
        self._prev: float | None = None
        self._support: str | None = None

    def offset(self, vectors, support: str | None, swinging: bool = True) -> float:
        """(K_v / K_p) r̂ + â / K_p [rad] from the controller's kinematics of the last period
        (``SupportKinematics.vectors``, rows 6–8: the swing shank's axes), weighted by a
        20 ms blend that is 1 while ``swinging`` (single support) and 0 otherwise: on the
        floor the sole's pitch is the floor's, and the level target turns with the leg
        over the foot (module docstring)."""
        if support is None:
            return 0.0
        q, _ = level_angles_from_row(vectors.item(6, 2), vectors.item(7, 2),
                                     vectors.item(8, 2))
        if support != self._support or self._prev is None:
            self._support, self._prev, self.rate, self.acc = support, q, 0.0, 0.0
            return 0.0
        r0 = self.rate
        self.weight += self._alpha_w * ((1.0 if swinging else 0.0) - self.weight)
        self.rate += self.alpha * ((q - self._prev) / self.dt - self.rate)
        self.acc += self.alpha * ((self.rate - r0) / self.dt - self.acc)
        self._prev = q
        return self.weight * (self.lead * self.rate + self.inv_kp * self.acc)
