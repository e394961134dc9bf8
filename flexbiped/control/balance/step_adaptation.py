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

**The swing leg's momentum** (``balance.adaptation_swing_momentum``, off by default; issue 15).
Moving the landing moves the swing foot, and the swing leg's angular
momentum moves the ZMP the COG feels by d = A_x ẍ_f / (M g) (``pattern.swing_momentum``; A_x
= −1.78 kg m on this robot). With the ZMP at the sole's edge (where adaptation acts) that
shifts the DCM at touchdown by

    δξ(T) = −ω (A_x/(M g)) ∫_t^T e^{ω(T−s)} δẍ_f(s) ds,

δx_f the swing's departure from the plan at the step's start. The walker moves the foot from
its state now to the new landing X by a quintic (``Walker._swing_to``), so δx_f = δ₀(s) +
(X − X_b) φ(s): δ₀ the quintic from the swing's present departure (δ, δ̇, δ̈) to rest at zero,
φ the rest-to-rest quintic from 0 to 1 over the remaining τ. δξ(T) = c₀ + κ (X − X_b) is
linear in X, and the landing that puts the new sole under the predicted DCM error solves
X − X_b = e(T) + c₀ + κ (X − X_b): X − X_b = (e(T) + c₀)/(1 − κ) (:func:`swing_terms`).
κ = −ω (A_x/(M g)) J_φ(τ) runs from ω² |A_x|/(M g) = 0.09 (τ → 0) to 0.26 (τ = 0.47 s):
shortening a step by 10 cm brakes the foot and moves the DCM back by another 1–2.6 cm
(0.59 at τ = 0.8 s; at κ ≥ 1, τ ≳ 0.9 s, no landing pays for its own braking and the term
is left out). The closed form loses digits below τ ≈ 0.01 s (adaptation stops 0.12 s before
touchdown). Left
out, each re-plan under-shoots: measured on a 10 N s backward push early in single support
of the agile preset, three re-plans within 100 ms shortened step 2 from 0.375 to 0.213 m,
and the braking of the foot alone (from the logged reference) moved the DCM at touchdown by
−56 mm. Only x: the lateral counterpart is ≈ 2 mm (``pattern.swing_momentum``).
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
                support: tuple[float, float], side: float, min_width: float | None = None,
                swing: tuple[float, float] | None = None) -> tuple[float, float] | None:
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
            swing: (c₀ [m], κ) of the swing leg's momentum (:func:`swing_terms`), or None
                (left out): x then moves by (e(T) + c₀)/(1 − κ).
        """
        p = self.p
        w_min = p.min_step_width if min_width is None else min_width
        if remaining < p.adaptation_min_remaining:
            return None
        if zmp_room[0] > zmp_room[1] or zmp_room[2] > zmp_room[3]:
            return None  # the plan's own ZMP outside the measured sole: no prediction
        err = self.predicted_error(dcm_error, zmp_room, remaining)
        if swing is not None and swing[1] < 1.0:  # κ ≥ 1: no landing pays for its braking
            err = ((float(err[0]) + swing[0]) / (1.0 - swing[1]), err[1])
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


def swing_terms(a: float, omega: float, tau: float, dev: tuple[float, float, float]
                ) -> tuple[float, float]:
    """(c₀ [m], κ) of the swing leg's momentum in the touchdown DCM (module docstring).

    Args:
        a: A_x / (M g) [s²] (``pattern.swing_momentum.SwingMomentum``; negative).
        omega: LIPM ω [rad/s]. tau: time to touchdown [s].
        dev: the commanded swing's departure from the plan at the step's start now (x, ẋ,
            ẍ) [m, m/s, m/s²].
    """
    if tau <= 1e-6:
        return 0.0, 0.0
    T2, T3 = tau * tau, tau * tau * tau
    T4, T5 = T3 * tau, T3 * T2
    # φ: rest-to-rest 0 → 1; its 2nd…5th derivatives at 0 and at τ
    phi0 = (0.0, 60.0 / T3, -360.0 / T4, 720.0 / T5)
    phi1 = (0.0, 60.0 / T3, 360.0 / T4, 720.0 / T5)
    # δ₀: from (p, v, acc) to rest at 0 (the quintic's closed-form coefficients c3…c5)
    p, v, acc = dev
    c3 = (-20.0 * p - 12.0 * v * tau - 3.0 * acc * T2) / (2.0 * T3)
    c4 = (30.0 * p + 16.0 * v * tau + 3.0 * acc * T2) / (2.0 * T4)
    c5 = (-12.0 * p - 6.0 * v * tau - acc * T2) / (2.0 * T5)
    d0 = (acc, 6.0 * c3, 24.0 * c4, 120.0 * c5)
    d1 = (0.0, 6.0 * c3 + 24.0 * c4 * tau + 60.0 * c5 * T2, 24.0 * c4 + 120.0 * c5 * tau,
          120.0 * c5)
    scale = -omega * a
    return (scale * exp_weighted(d0, d1, omega, tau), scale * exp_weighted(phi0, phi1, omega, tau))


def exp_weighted(at0: tuple[float, ...], at1: tuple[float, ...], omega: float, tau: float
                 ) -> float:
    """∫₀^τ e^{ω(τ−s)} g(s) ds for a polynomial g from its derivatives g, ġ, g̈, … at 0
    (``at0``) and at τ (``at1``): Σ_k (e^{ωτ} g⁽ᵏ⁾(0) − g⁽ᵏ⁾(τ)) / ω^{k+1} (repeated integration
    by parts; exact once the derivatives run out)."""
    e = math.exp(omega * tau)
    out, w = 0.0, 1.0
    for g0, g1 in zip(at0, at1, strict=True):
        w /= omega
        out += (e * g0 - g1) * w
    return out
