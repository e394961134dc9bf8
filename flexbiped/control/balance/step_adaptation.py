"""Capture-point step adaptation: where the swing foot must land when the ZMP is not enough.

The ankle (the DCM law, δp = (1 + k/ω) ξ_e) can hold the error while δp fits in the support
box; then ξ_e(T) = ξ_e e^{−k T_r}. Beyond it the ZMP offset is held at the sole edge, the DCM
error obeys ξ̇_e = ω (ξ_e − δp), and at touchdown, T_r from now,

    ξ_e(T) = δp + (ξ_e − δp) e^{ω T_r}.

Landing the foot ξ_e(T) further than planned puts the new support under the plan's DCM offset
again: the next step starts with the error it would have had on the plan (capture-point
stepping, Pratt et al. 2006; Englsberger et al. 2015). The error is the load's (lasers where
the gain set reads them), and the prediction assumes the ankle's best whether or not the DCM
feedback acts in this phase (``balance.dcm_phases``; the COG law supplies the ankle torque).

Limits (``params.balance``): the landing stays within ``max_step_length`` ahead of the
support foot and ``max_step_back`` behind it; laterally between ``min_step_width`` and
``max_step_width`` from the support foot's centre line on the swing foot's own side (no
crossover); at most ``max_adaptation`` from the original plan. No change in the last
``adaptation_min_remaining`` of the swing, none on an axis whose predicted error is below
``adaptation_threshold``, and none smaller than half the threshold (no chatter of the target).
The target is the landing planned at the step's start plus the predicted error measured
against that plan: proposals within one step replace, not add to, each other (measured:
adding up errors against the re-planned pattern moved a 6 N s push's step by 78 mm where
~30 mm were due; the next step then went back 0.25 m and the robot fell).
"""

from __future__ import annotations

import math

from flexbiped.params.balance import BalanceParams


class StepAdapter:
    """Proposes a new landing of the swing foot (world x, y) [m], or None.

    Args:
        params: the balance parameters. omega: LIPM ω [rad/s].
    """

    def __init__(self, params: BalanceParams, omega: float):
        self.p = params
        self.omega = omega

    def predicted_error(self, dcm_error: tuple[float, float],
                        zmp_room: tuple[float, float, float, float], remaining: float
                        ) -> tuple[float, float]:
        """ξ_e at touchdown [m] per axis (module docstring): the ankle asks δp = (1 + k/ω) ξ_e;
        within ``zmp_room`` (lo_x, hi_x, lo_y, hi_y: the support box minus the plan's ZMP)
        the error decays as e^{−k T_r}, beyond it the ZMP is held at the edge."""
        w, k = self.omega, self.p.dcm_gain
        cp = 1.0 + k / w
        out = []
        for i, e in enumerate(dcm_error):
            lo, hi = zmp_room[2 * i], zmp_room[2 * i + 1]
            dp = cp * e
            if lo <= dp <= hi:
                out.append(e * math.exp(-k * max(remaining, 0.0)))
            else:
                dp = min(max(dp, lo), hi) if lo <= hi else 0.0
                out.append(dp + (e - dp) * math.exp(w * max(remaining, 0.0)))
        return (out[0], out[1])

    def propose(self, remaining: float, dcm_error: tuple[float, float],
                zmp_room: tuple[float, float, float, float], base: tuple[float, float],
                landing: tuple[float, float], original: tuple[float, float],
                support: tuple[float, float], side: float) -> tuple[float, float] | None:
        """The adapted landing, or None (no change).

        Args:
            remaining: time to the planned touchdown [s].
            dcm_error: the measured ξ_e of the load [m] (x, y), relative to the plan as it
                stood at the step's start (``base``): the target is absolute, base + ξ_e(T),
                so that repeated proposals within a step do not add up.
            zmp_room: the support box minus the plan's ZMP (lo_x, hi_x, lo_y, hi_y) [m].
            base: the landing planned at the step's start; landing: the one planned now;
                original: the plan's before any adaptation.
            support: the support sole (x, y) [m]. side: +1 the swing foot is the left one,
                −1 the right one.
        """
        p = self.p
        if remaining < p.adaptation_min_remaining:
            return None
        if zmp_room[0] > zmp_room[1] or zmp_room[2] > zmp_room[3]:
            return None  # the plan's own ZMP outside the measured sole: no prediction
        err = self.predicted_error(dcm_error, zmp_room, remaining)
        # per axis: an axis moves only while its predicted error passes the threshold
        x, y = (b + e if abs(e) >= p.adaptation_threshold else cur
                for b, e, cur in zip(base, err, landing, strict=True))
        m = p.max_adaptation
        x = min(max(x, original[0] - m), original[0] + m)
        y = min(max(y, original[1] - m), original[1] + m)
        x = min(max(x, support[0] - p.max_step_back), support[0] + p.max_step_length)
        lateral = side * (y - support[1])  # the crossover constraint
        y = support[1] + side * min(max(lateral, p.min_step_width), p.max_step_width)
        if max(abs(x - landing[0]), abs(y - landing[1])) < 0.5 * p.adaptation_threshold:
            return None
        return (x, y)
