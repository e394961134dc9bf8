"""The combined linear loop: the DCM stabilizer around the x-axis COG law on the pendulum plant.

States (deviations from the plan, x axis): motor side x_m, ẋ_m; load x_l, ẋ_l (the flexible
ankle, ``control.resonance_ratio``'s pendulum plant with D_g); the stabilizer's offset δc, δċ;
its two filter stages f1, f2 (cut-off ω_f) on the load deviation x_l. As implemented
(:class:`~.dcm_stabilizer.DcmStabilizer`, ZMP not clamped):

    ē = f2, ē' = ω_f (f1 − f2), ē'' = ω_f (ω_f (x_l − f1) − ē'),  ξ_e = ē + ē'/ω,
    δp = (1 + k/ω) ξ_e,  δṗ = (1 + k/ω)(ē' + ē''/ω),  δc̈ = ω² (δc − δp),

the reference handed to the COG law is (δc, δċ, δc̈, jerk ω²(δċ − δṗ), snap ω² δc̈), passed
through the pendulum inverse x_m,cmd = (M s² + K_g)/(K_g + M g/ℓ) when the set feeds forward,
then eq. (22) with the reaction force relative to the expected deflection:

    ẍ_m = ẍ_mc + k_gp (x_mc − x_m) + k_gv (ẋ_mc − ẋ_m) + K_r K_g ((x_l − x_m) − (δc − x_mc)),
    M ẍ_l = K_g (x_m − x_l) + D_g (ẋ_m − ẋ_l) + (M g/ℓ) x_m.

The plant is bolted to the floor here (no ZMP bound), so the DCM loop is a reference
modification; its poles say whether the stabilizer, the COG law and the spring together are
stable and how far apart they sit. Measured in the simulation (issue 15 note), the loop
nevertheless oscillated and grew at ≈ 0.75 Hz for k ≥ 1 rad/s: the model leaves out the double
support (no feed-forward and no reaction force there), the ZMP bound and the sole's roll.
"""

from __future__ import annotations

import math

import numpy as np

from flexbiped.control.resonance_ratio import CogGains

STATES = ("x_m", "v_m", "x_l", "v_l", "dc", "dv", "f1", "f2")


def combined_loop_matrix(gains: CogGains, mass: float, stiffness: float, damping: float,
                         pendulum_length: float, z_g: float, dcm_gain: float,
                         filter_cutoff: float, gravity: float = 9.81,
                         feedforward: bool | None = None, load: bool | None = None
                         ) -> np.ndarray:
    """The (8, 8) state matrix A of the combined loop (module docstring; ``STATES``).

    Args:
        gains: x COG gains. mass, stiffness, damping: M_g [kg], K_g [N/m], D_g [N s/m].
        pendulum_length: ℓ [m]. z_g: LIPM height [m]. dcm_gain: k [rad/s].
        filter_cutoff: ω_f [rad/s]. feedforward: the pendulum inverse (default: K_r > 0).
        load: the stabilizer measures the load x_l (x_g + Δx_g, default for K_r > 0) or the
            motor side x_m (the robust set reads no laser).
    """
    M, K, D, ell, g = mass, stiffness, damping, pendulum_length, gravity
    w = math.sqrt(g / z_g)
    wf = filter_cutoff
    ff = gains.K_r > 0 if feedforward is None else feedforward
    load = gains.K_r > 0 if load is None else load
    E = np.eye(8)
    xm, vm, xl, vl, xc, vc, f1, f2 = E
    cp = 1.0 + dcm_gain / w
    d1 = wf * (f1 - f2)
    meas = E[2] if load else E[0]
    d2 = wf * (wf * (meas - f1) - d1)
    dp = cp * (f2 + d1 / w)
    dp_dot = cp * (d1 + d2 / w)
    ac = w * w * (xc - dp)
    A = np.zeros((8, 8))
    A[0], A[2], A[4], A[5] = vm, vl, vc, ac
    A[6], A[7] = wf * (meas - f1), wf * (f1 - f2)
    if ff:
        den = K + M * g / ell
        jc, sc = w * w * (vc - dp_dot), w * w * ac
        xmc, vmc, amc = (M * ac + K * xc) / den, (M * jc + K * vc) / den, (M * sc + K * ac) / den
    else:
        xmc, vmc, amc = xc, vc, ac
    KrKg = gains.K_r * K
    A[1] = amc + gains.k_gp * (xmc - xm) + gains.k_gv * (vmc - vm) + \
        KrKg * ((xl - xm) - (xc - xmc))
    A[3] = (K * (xm - xl) + D * (vm - vl) + M * g / ell * xm) / M
    return A


def combined_loop_poles(*args, **kwargs) -> np.ndarray:
    """Poles [rad/s] of :func:`combined_loop_matrix` by python-control, sorted by real part."""
    import control

    A = combined_loop_matrix(*args, **kwargs)
    sys = control.ss(A, np.zeros((8, 1)), np.eye(8)[2:3], np.zeros((1, 1)))
    return np.array(sorted(control.poles(sys), key=lambda p: (p.real, p.imag)), dtype=complex)
