"""Capture-point step adaptation: where the swing foot must land when the ZMP is not enough.

The ankle (the DCM law, δp = min((1 + k/ω) ξ_e, room)) brings the error back while it is
within the ZMP room r the sole allows (ξ_e ≤ r: at first the ZMP sits at the edge, ξ̇_e =
ω (ξ_e − r) < 0, then the law frees it and ξ_e decays at k). Beyond it the error grows, and at
touchdown, T_r from now,

    ξ_e(T) = r + (ξ_e − r) e^{ω T_r}.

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
        """ξ_e at touchdown [m] per axis under the ankle's DCM law δp = min(c ξ_e, room),
        c = 1 + k/ω, on ξ̇_e = ω (ξ_e − δp) (module docstring), in closed form.

        ``zmp_room`` (lo_x, hi_x, lo_y, hi_y): the ZMP offsets the sole allows [m]."""
        w, k = self.omega, self.p.dcm_gain
        c = 1.0 + k / w
        T = max(remaining, 0.0)
        out = []
        for i, e in enumerate(dcm_error):
            r = zmp_room[2 * i + 1] if e >= 0.0 else -zmp_room[2 * i]
            out.append(math.copysign(_ankle_law(abs(e), max(r, 0.0), c, w, k, T), e))
        return (out[0], out[1])

    def propose(self, remaining: float, dcm_error: tuple[float, float],
                zmp_room: tuple[float, float, float, float], base: tuple[float, float],
                landing: tuple[float, float], original: tuple[float, float],
                support: tuple[float, float], side: float, min_width: float | None = None
                ) -> tuple[float, float] | None:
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
            min_width: the narrowest step width allowed [m] (default ``min_step_width``).
        """
        p = self.p
        w_min = p.min_step_width if min_width is None else min_width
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
        y = support[1] + side * min(max(lateral, w_min), p.max_step_width)
        if max(abs(x - landing[0]), abs(y - landing[1])) < 0.5 * p.adaptation_threshold:
            return None
        return (x, y)


def _ankle_law(e: float, room: float, c: float, w: float, k: float, T: float) -> float:
    """|ξ_e|(T) from e ≥ 0 with δp = min(c ξ, room): below room/c the error decays at k;
    between room/c and room the ZMP sits at the edge and the error falls (ω (ξ − room) < 0)
    until the law frees the ZMP; above room it grows as room + (e − room) e^{ωT}."""
    if e <= room / c:
        return e * math.exp(-k * T)
    if e >= room:
        return room + (e - room) * math.exp(w * T)
    t_free = math.log((room - room / c) / (room - e)) / w  # when ξ reaches room/c
    if t_free >= T:
        return room + (e - room) * math.exp(w * T)
    return room / c * math.exp(-k * (T - t_free))
