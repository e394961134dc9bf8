"""The combined linear loop: the DCM stabilizer around the x-axis COG law on the pendulum plant.

States (deviations from the plan, x axis): motor side x_m, ẋ_m; load x_l, ẋ_l (the flexible
ankle, ``control.resonance_ratio``'s pendulum plant with D_g); the stabilizer's COG reference
offset δc, δċ; its n filter stages f1 … fn (cut-off ω_f) on the measured deviation (the load
x_l = x_g + Δx_g of eq. 4 when the set reads the lasers, the motor side x_m otherwise); with a
delay d > 0, one first-order Padé state on the acceleration command. As implemented
(:class:`~.dcm_stabilizer.DcmStabilizer`, ZMP not clamped):

    ē = fn and its derivatives ē', ē'', … from the filter chain (no differentiation),
    ξ_e = ē + ē'/ω,   δp = (1 + k/ω) ξ_e,
    δc̈ = ω² (ē − δp) = −k ω ē − (ω + k) ē'                       (the "measured-state" LIPM)

i.e. the reference moves as the LIPM would, *from the measured state of the load*, with the
ZMP at p_ref + δp. The reference handed to the COG law is (δc, δċ, δc̈, jerk, snap) with the
jerk and snap the derivatives of δc̈ (from the filter), passed through the pendulum inverse
x_m,cmd = (M s² + K_g)/(K_g + M g/ℓ) when the set feeds forward (single support), then eq.
(22) with the reaction force relative to the expected deflection:

    ẍ_m = ẍ_mc + k_gp (x_mc − x_m) + k_gv (ẋ_mc − ẋ_m) + K_r K_g ((x_l − x_m) − (δc − x_mc)),
    M ẍ_l = K_g (x_m − x_l) + D_g (ẋ_m − ẋ_l) + (M g/ℓ) x_m.

If the COG law tracked perfectly (x_l = δc) the DCM loop alone would be
s² + (ω + k) s + k ω = (s + k)(s + ω): poles −k and −ω. The earlier design integrated a free
offset pendulum δc̈ = ω² (δc − δp) instead (``law="offset"``, kept for comparison): its
+ω pole is stable only if the robot follows δc quickly, and in the walk it oscillated and
grew at ≈ 0.75 Hz.

Double support (``phase="double"``): the controller has no feed-forward and no reaction force
there (``reaction_in_double_support`` false), and the load stands on two ankles (stiffness
``ds_stiffness_scale`` × K_g). The plant is bolted to the floor (no ZMP bound), so the DCM
loop is a reference modification; its poles say whether the stabilizer, the COG law and the
spring together are stable and how far apart they sit.
"""

from __future__ import annotations

import math

import numpy as np

from flexbiped.control.resonance_ratio import CogGains

PLANT_STATES = ("x_m", "v_m", "x_l", "v_l", "dc", "dv")


def filter_derivatives(stages: list[np.ndarray], meas: np.ndarray, cutoff: float
                       ) -> list[np.ndarray]:
    """ē = f_n and its derivatives up to the n-th, each a linear function of the filter
    stages and the raw measurement (any vector space: rows of a state matrix, or floats).

    The chain f_i' = ω_f (f_{i−1} − f_i), f_0 = meas. Returns [ē, ē', …, ē⁽ⁿ⁾]."""
    f = [meas, *stages]
    n = len(stages)
    # d[j][i] = j-th derivative of f_i, known for i ≥ j
    d = [f]
    for j in range(1, n + 1):
        d.append([None] * j + [cutoff * (d[j - 1][i - 1] - d[j - 1][i])
                               for i in range(j, n + 1)])
    return [d[j][n] for j in range(n + 1)]


def combined_loop_matrix(gains: CogGains, mass: float, stiffness: float, damping: float,
                         pendulum_length: float, z_g: float, dcm_gain: float,
                         filter_cutoff: float, gravity: float = 9.81,
                         feedforward: bool | None = None, load: bool | None = None,
                         law: str = "measured", phase: str = "single",
                         filter_order: int = 3, delay: float = 0.0,
                         ds_stiffness_scale: float = 2.0) -> np.ndarray:
    """The state matrix A of the combined loop (module docstring).

    Args:
        gains: x COG gains. mass, stiffness, damping: M_g [kg], K_g [N/m], D_g [N s/m].
        pendulum_length: ℓ [m]. z_g: LIPM height [m]. dcm_gain: k [rad/s] (0: no feedback).
        filter_cutoff: ω_f [rad/s]. feedforward: the pendulum inverse (default: K_r > 0).
        load: the stabilizer measures the load x_l (default for K_r > 0) or the motor side.
        law: "measured" (this stabilizer), "offset" (the free offset pendulum) or "off"
            (no DCM feedback: the COG law alone).
        phase: "single" or "double" (no feed-forward, no reaction force, stiffer plant).
        filter_order: n filter stages (the snap needs n = 3).
        delay: sensing-to-actuation delay d [s] (first-order Padé on the command).
        ds_stiffness_scale: the plant's stiffness in double support, × K_g.
    """
    M, D, ell, g = mass, damping, pendulum_length, gravity
    K = stiffness * (ds_stiffness_scale if phase == "double" else 1.0)
    Kb = stiffness  # the belief (the pendulum inverse)
    w = math.sqrt(g / z_g)
    n = 6 + filter_order + (1 if delay > 0 else 0)
    ff = gains.K_r > 0 if feedforward is None else feedforward
    load = gains.K_r > 0 if load is None else load
    K_r = gains.K_r
    if phase == "double":
        ff, K_r = False, 0.0
    E = np.eye(n)
    xm, vm, xl, vl, xc, vc = E[0:6]
    stages = [E[6 + i] for i in range(filter_order)]
    meas = xl if load else xm
    der = filter_derivatives(stages, meas, filter_cutoff)
    k = dcm_gain
    A = np.zeros((n, n))
    A[0], A[2], A[4] = vm, vl, vc
    prev = meas
    for i, s in enumerate(stages):
        A[6 + i] = filter_cutoff * (prev - s)
        prev = s
    zero = np.zeros(n)
    get = (lambda j: der[j] if j < len(der) else zero)
    if law == "measured":
        ac = -k * w * get(0) - (w + k) * get(1)
        jc = -k * w * get(1) - (w + k) * get(2)
        sc = -k * w * get(2) - (w + k) * get(3)
    elif law == "off":
        ac = jc = sc = zero
    elif law == "offset":
        cp = 1.0 + k / w
        dp = cp * (get(0) + get(1) / w)
        dp_dot = cp * (get(1) + get(2) / w)
        ac = w * w * (xc - dp)
        jc = w * w * (vc - dp_dot)
        sc = w * w * ac
    else:
        raise ValueError(f"law {law!r}: expected 'measured', 'offset' or 'off'")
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
    """Poles [rad/s] of :func:`combined_loop_matrix` by python-control, sorted by real part."""
    import control

    A = combined_loop_matrix(*args, **kwargs)
    n = A.shape[0]
    sys = control.ss(A, np.zeros((n, 1)), np.eye(n)[2:3], np.zeros((1, 1)))
    return np.array(sorted(control.poles(sys), key=lambda p: (p.real, p.imag)), dtype=complex)
