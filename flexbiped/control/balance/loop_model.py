"""The combined linear loop: the DCM stabilizer around the x-axis COG law on the pendulum plant,
per phase (poles) and over a whole step (Floquet multipliers of single + double support).

States (deviations from the plan, x axis; ``STATES``): motor side x_m, ẋ_m; load x_l, ẋ_l (the
flexible ankle, ``control.resonance_ratio``'s pendulum plant with D_g); the stabilizer's COG
reference offset δc, δċ; h, the laser deflection held through double support (ḣ = 0); the n
filter stages f1 … fn (cut-off ω_f) on the measured deviation; with a delay d > 0 one
first-order Padé state on the acceleration command. The measured deviation is (``measure``)
the load x_l = x_g + Δx_g (eq. 4), the motor side x_m (the encoders alone), or x_m + h (the
encoders plus the deflection held at touchdown, the walker's choice in double support). As
implemented (:class:`~.dcm_stabilizer.DcmStabilizer`, ZMP not clamped):

    ē = fn and its derivatives ē', ē'', … from the filter chain (no differentiation),
    ξ_e = ē + ē'/ω,   δp = (1 + k/ω) ξ_e,
    δc̈ = ω² (ē − δp) = −k ω ē − (ω + k) ē'                 (law "measured")

i.e. the reference moves as the LIPM would from the *measured* state of the load with its ZMP
at p_ref + δp. The reference handed to the COG law is (δc, δċ, δc̈, jerk, snap), the jerk and
snap the derivatives of δc̈ from the filter, passed through the pendulum inverse
x_m,cmd = (M s² + K_g)/(K_g + M g/ℓ) when the set feeds forward (single support), then eq.
(22) with the reaction force relative to the expected deflection:

    ẍ_m = ẍ_mc + k_gp (x_mc − x_m) + k_gv (ẋ_mc − ẋ_m) + K_r K_g ((x_l − x_m) − (δc − x_mc)),
    M ẍ_l = K_g (x_m − x_l) + D_g (ẋ_m − ẋ_l) + (M g/ℓ) x_m.

If the COG law tracked perfectly (x_l = δc) the DCM loop alone would be
s² + (ω + k) s + k ω = (s + k)(s + ω): poles −k and −ω. Other laws, for comparison: "offset"
(the first design: a free offset pendulum δc̈ = ω² (δc − δp), whose +ω pole only the robot's
tracking holds), "relax" (no feedback: the offset returns to 0 at 2 rad/s, critically damped,
as the stabilizer does when inactive) and "off" (δc ≡ 0).

Double support (``phase="double"``): the controller has no feed-forward and no reaction force
there (``reaction_in_double_support`` false), and the load may stand stiffer on two ankles
(``ds_stiffness_scale`` × K_g). The plant is bolted to the floor (no ZMP bound, no sole roll):
the poles say whether the stabilizer, the COG law and the spring together are stable and how
far apart they sit, not whether the feet hold.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.linalg import expm

from flexbiped.control.resonance_ratio import CogGains

STATES = ("x_m", "v_m", "x_l", "v_l", "dc", "dv", "h")
LAWS = ("measured", "offset", "relax", "off")
MEASURES = ("load", "motor", "held")


def filter_derivatives(stages: list, meas, cutoff: float) -> list:
    """ē = f_n and its derivatives up to the n-th, each a linear function of the filter
    stages and the raw measurement (rows of a state matrix, or floats).

    The chain f_i' = ω_f (f_{i−1} − f_i), f_0 = meas. Returns [ē, ē', …, ē⁽ⁿ⁾]."""
    f = [meas, *stages]
    n = len(stages)
    d = [f]  # d[j][i]: the j-th derivative of f_i, known for i ≥ j
    for j in range(1, n + 1):
        d.append([None] * j + [cutoff * (d[j - 1][i - 1] - d[j - 1][i])
                               for i in range(j, n + 1)])
    return [d[j][n] for j in range(n + 1)]


def _size(filter_order: int, delay: float) -> int:
    return len(STATES) + filter_order + (1 if delay > 0 else 0)


def _meas_row(E: np.ndarray, measure: str) -> np.ndarray:
    if measure == "load":
        return E[2]
    if measure == "motor":
        return E[0]
    if measure == "held":
        return E[0] + E[6]
    raise ValueError(f"measure {measure!r}: expected one of {MEASURES}")


def combined_loop_matrix(gains: CogGains, mass: float, stiffness: float, damping: float,
                         pendulum_length: float, z_g: float, dcm_gain: float,
                         filter_cutoff: float, gravity: float = 9.81, *,
                         feedforward: bool | None = None, measure: str | None = None,
                         law: str = "measured", phase: str = "single",
                         filter_order: int = 3, delay: float = 0.0,
                         ds_stiffness_scale: float = 1.0,
                         double_support_reaction: bool = False) -> np.ndarray:
    """The state matrix A of the combined loop (module docstring; ``STATES`` + filter).

    Args:
        gains: x COG gains. mass, stiffness, damping: M_g [kg], K_g [N/m], D_g [N s/m].
        pendulum_length: ℓ [m]. z_g: LIPM height [m]. dcm_gain: k [rad/s].
        filter_cutoff: ω_f [rad/s]. feedforward: the pendulum inverse in single support
            (default: K_r > 0). measure: "load", "motor" or "held" (default: "load" for
            K_r > 0, else "motor": the robust set reads no laser).
        law: one of ``LAWS``. phase: "single" or "double".
        filter_order: n filter stages (the snap needs n = 3).
        delay: sensing-to-actuation delay d [s] (first-order Padé on the command).
        ds_stiffness_scale: the plant's stiffness in double support, × K_g.
        double_support_reaction: the reaction force (22) acts in double support too
            (``balance.double_support_reaction``, on with the stabilizer); default off, as
            ``controller.reaction_in_double_support``.
    """
    if law not in LAWS:
        raise ValueError(f"law {law!r}: expected one of {LAWS}")
    M, D, ell, g = mass, damping, pendulum_length, gravity
    K = stiffness * (ds_stiffness_scale if phase == "double" else 1.0)
    Kb = stiffness  # the belief (the pendulum inverse, the reaction force)
    w = math.sqrt(g / z_g)
    n = _size(filter_order, delay)
    ff = gains.K_r > 0 if feedforward is None else feedforward
    measure = ("load" if gains.K_r > 0 else "motor") if measure is None else measure
    K_r = gains.K_r
    if phase == "double":
        ff, K_r = False, (K_r if double_support_reaction else 0.0)
    E = np.eye(n)
    xm, vm, xl, vl, xc, vc, _h = E[0:7]
    stages = [E[7 + i] for i in range(filter_order)]
    meas = _meas_row(E, measure)
    der = filter_derivatives(stages, meas, filter_cutoff)
    zero = np.zeros(n)

    def get(j: int) -> np.ndarray:
        return der[j] if j < len(der) else zero

    k = dcm_gain
    A = np.zeros((n, n))
    A[0], A[2], A[4] = vm, vl, vc
    prev = meas
    for i, s in enumerate(stages):
        A[7 + i] = filter_cutoff * (prev - s)
        prev = s
    if law == "measured":
        ac = -k * w * get(0) - (w + k) * get(1)
        jc = -k * w * get(1) - (w + k) * get(2)
        sc = -k * w * get(2) - (w + k) * get(3)
    elif law == "offset":
        cp = 1.0 + k / w
        dp = cp * (get(0) + get(1) / w)
        dp_dot = cp * (get(1) + get(2) / w)
        ac = w * w * (xc - dp)
        jc = w * w * (vc - dp_dot)
        sc = w * w * ac
    elif law == "relax":
        ac, jc, sc = -4.0 * xc - 4.0 * vc, zero, zero
    else:
        ac = jc = sc = zero
    A[5] = ac
    if ff:
        den = Kb + M * g / ell
        xmc, vmc, amc = (M * ac + Kb * xc) / den, (M * jc + Kb * vc) / den, \
            (M * sc + Kb * ac) / den
    else:
        xmc, vmc, amc = xc, vc, ac
    a_cmd = amc + gains.k_gp * (xmc - xm) + gains.k_gv * (vmc - vm) + \
        K_r * Kb * ((xl - xm) - (xc - xmc))
    if delay > 0:  # Padé: ẍ_m = −a_cmd + 2 z, ż = (2/d)(a_cmd − z)
        z = E[n - 1]
        A[1] = -a_cmd + 2.0 * z
        A[n - 1] = 2.0 / delay * (a_cmd - z)
    else:
        A[1] = a_cmd
    A[3] = (K * (xm - xl) + D * (vm - vl) + M * g / ell * xm) / M
    return A


def combined_loop_poles(*args, **kwargs) -> np.ndarray:
    """Poles [rad/s] of :func:`combined_loop_matrix` by python-control, sorted by real part
    (the held deflection h is a pole at 0 by construction)."""
    import control

    A = combined_loop_matrix(*args, **kwargs)
    n = A.shape[0]
    sys = control.ss(A, np.zeros((n, 1)), np.eye(n)[2:3], np.zeros((1, 1)))
    return np.array(sorted(control.poles(sys), key=lambda p: (p.real, p.imag)), dtype=complex)


def step_cycle_multipliers(gains: CogGains, mass: float, stiffness: float, damping: float,
                           pendulum_length: float, z_g: float, dcm_gain: float,
                           filter_cutoff: float, single_support: float,
                           double_support: float, gravity: float = 9.81, *,
                           single: dict | None = None, double: dict | None = None,
                           filter_order: int = 3) -> np.ndarray:
    """Floquet multipliers of one step (single support, then double support) of the switched
    linear loop: |λ| < 1 for every multiplier ⇔ deviations shrink from step to step.

    ``single``, ``double``: keyword arguments of :func:`combined_loop_matrix` per phase
    (e.g. ``{"measure": "held"}``, ``{"law": "relax"}``). At touchdown the held deflection
    takes the measured one, h = x_l − x_m (so a "held" measurement starts continuous); where
    the measurement changes definition the filter states move with it (as
    :meth:`~.dcm_stabilizer.DcmStabilizer.jump`: ē jumps, its rate does not).
    """
    single = {"measure": "load" if gains.K_r > 0 else "motor", **(single or {})}
    double = {"measure": "held" if gains.K_r > 0 else "motor", **(double or {})}
    args = (gains, mass, stiffness, damping, pendulum_length, z_g, dcm_gain, filter_cutoff,
            gravity)
    A_s = combined_loop_matrix(*args, phase="single", filter_order=filter_order, **single)
    A_d = combined_loop_matrix(*args, phase="double", filter_order=filter_order, **double)
    n = A_s.shape[0]
    if A_d.shape[0] != n:
        raise ValueError("both phases need the same delay")
    E = np.eye(n)
    filt = slice(7, 7 + filter_order)

    def switch(m_from: str, m_to: str, hold: bool) -> np.ndarray:
        J = np.eye(n)
        if hold:
            J[6] = E[2] - E[0]
        d = _meas_row(J, m_to) - _meas_row(E, m_from)  # measured jump, new h applied
        J[filt] += d
        return J

    to_double = switch(single["measure"], double["measure"], hold=True)
    to_single = switch(double["measure"], single["measure"], hold=False)
    mono = to_single @ expm(A_d * double_support) @ to_double @ expm(A_s * single_support)
    return np.linalg.eigvals(mono)


def cog_law_growth(gains: CogGains, mass: float, stiffness: float, damping: float,
                   pendulum_length: float, z_g: float, gravity: float = 9.81) -> float:
    """The largest real part [rad/s] of the COG law (22) alone (law "off": no DCM feedback)
    on the pendulum plant in single support, the held-deflection pole at 0 left out: < 0
    when the reaction-force loop is stable on the gravity-loaded plant (gravity-aware
    −3.7 rad/s, robust −0.5), > 0 for eq. (29) (the paper's +1.11: DESIGN.md's real pole).
    The walker applies the reaction force in double support only where it is < 0."""
    A = combined_loop_matrix(gains, mass, stiffness, damping, pendulum_length, z_g, 1.0,
                             25.0, gravity, law="off")
    ev = np.linalg.eigvals(A)
    return float(ev[np.abs(ev) > 1e-9].real.max())
