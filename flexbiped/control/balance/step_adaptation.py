"""Capture-point step adaptation: where the swing foot must land when the ZMP is not enough.

While the stabilizer's ZMP offset δp is held (clamped at the sole edge), the DCM error obeys
ξ̇_e = ω (ξ_e − δp), so at touchdown, T_r from now,

    ξ_e(T) = δp + (ξ_e − δp) e^{ω T_r}.

Landing the foot ξ_e(T) further than planned puts the new support under the plan's DCM offset
again: the next step starts with the error it would have had on the plan (capture-point
stepping, Pratt et al. 2006; Englsberger et al. 2015). With the ZMP free (δp = (1 + k/ω) ξ_e)
the prediction is ξ_e e^{−k T_r}: the feedback alone suffices and nothing moves.

Limits (``params.balance``): the landing stays within ``max_step_length`` fore/aft of the
support foot; laterally between ``min_step_width`` and ``max_step_width`` from the support
foot's centre line on the swing foot's own side (no crossover); at most ``max_adaptation`` from
the original plan. No change in the last ``adaptation_min_remaining`` of the swing, and none
smaller than half the threshold (no chatter of the target).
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

    def predicted_error(self, dcm_error: tuple[float, float], zmp_offset: tuple[float, float],
                        remaining: float) -> tuple[float, float]:
        """ξ_e at touchdown [m] per axis with the current ZMP offset held (module docstring)."""
        g = math.exp(self.omega * max(remaining, 0.0))
        return tuple(dp + (e - dp) * g for e, dp in zip(dcm_error, zmp_offset, strict=True))

    def propose(self, remaining: float, dcm_error: tuple[float, float],
                zmp_offset: tuple[float, float], landing: tuple[float, float],
                original: tuple[float, float], support: tuple[float, float], side: float
                ) -> tuple[float, float] | None:
        """The adapted landing, or None (no change).

        Args:
            remaining: time to the planned touchdown [s].
            dcm_error, zmp_offset: the stabilizer's ξ_e and δp [m] (x, y).
            landing: the landing now planned; original: the plan's before any adaptation.
            support: the support sole (x, y) [m]. side: +1 the swing foot is the left one,
                −1 the right one.
        """
        p = self.p
        if remaining < p.adaptation_min_remaining:
            return None
        ex, ey = self.predicted_error(dcm_error, zmp_offset, remaining)
        if max(abs(ex), abs(ey)) < p.adaptation_threshold:
            return None
        x = landing[0] + ex
        y = landing[1] + ey
        m = p.max_adaptation
        x = min(max(x, original[0] - m), original[0] + m)
        y = min(max(y, original[1] - m), original[1] + m)
        x = min(max(x, support[0] - p.max_step_length), support[0] + p.max_step_length)
        lateral = side * (y - support[1])  # the crossover constraint
        y = support[1] + side * min(max(lateral, p.min_step_width), p.max_step_width)
        if max(abs(x - landing[0]), abs(y - landing[1])) < 0.5 * p.adaptation_threshold:
            return None
        return (x, y)
