"""The dense part of one control period, compiled (numba): observers, eqs. (22)–(23) with the
reaction force, eq. (19)–(20), eq. (18), torques and saturation — one call instead of ~40
small NumPy operations.

It computes what the NumPy classes compute, step for step, to rounding — its sums run in
another order than BLAS's (``VelocityDisturbanceObserver.update``, the task law of
``Controller``, ``PostureLaw``, ``TaskSpaceSolver``, the DOB torque and the clip);
``tests/test_compiled_step.py`` runs both on a recorded walk (|Δτ| ~ 1e-10 N m) and against
the equations written out. The Cholesky solve of eq. (18) is written out for the
6×6 system, with the same singular fallback (least squares, by NumPy, when a pivot falls
below 1e-12 of the largest). Nothing is allocated: every intermediate lives in the caller's
``work`` buffer (:data:`WORK_SIZE` floats).

The first call in a process loads the machine code from numba's cache (``cache=True``; about
0.1 s), or compiles it once (about 2 s) where no cache exists yet.
"""

from __future__ import annotations

import numpy as np
from numba import njit

Array = np.ndarray

#: Floats of scratch space :func:`dense_step` needs: a6 6, φ̈ 12, q 12, q̇ 12, JW⁻¹ 72,
#: A 36, b 6, L 36, z 6, y 6, q̈ 12, the joint channels of d̂ 12.
WORK_SIZE = 228
SATURATED, SINGULAR = 1, 2  # bits of dense_step's status


@njit(cache=True)
def _cholesky_solve(A: Array, b: Array, L: Array, z: Array, y: Array
                    ) -> bool:  # pragma: no cover - compiled
    """y = A⁻¹ b by Cholesky for the 6×6 SPD ``A``; False if a pivot is not positive or
    below 1e-12 of the largest (then the caller takes least squares)."""
    n = 6
    for i in range(n):
        for k in range(i + 1):
            s = A[i, k]
            for j in range(k):
                s -= L[i, j] * L[k, j]
            if i == k:
                if not s > 0.0:
                    return False
                L[i, i] = np.sqrt(s)
            else:
                L[i, k] = s / L[k, k]
    dmax, dmin = L[0, 0], L[0, 0]
    for i in range(1, n):
        dmax = max(dmax, L[i, i])
        dmin = min(dmin, L[i, i])
    if not dmin > 1e-6 * dmax:  # the factor's diagonal: square roots of the pivots
        return False
    for i in range(n):
        s = b[i]
        for j in range(i):
            s -= L[i, j] * z[j]
        z[i] = s / L[i, i]
    for i in range(n - 1, -1, -1):
        s = z[i]
        for j in range(i + 1, n):
            s -= L[j, i] * y[j]
        y[i] = s / L[i, i]
    return True


@njit(cache=True)
def dense_step(J: Array, p6: Array, q_act: Array, qd_act: Array, perm: Array, task: Array,
               K12: Array, reaction: float, obs_y: Array, obs_alpha: Array, obs_c: Array,
               u18: Array, v18: Array, est: Array, G: Array, Kv: Array, kp_pitch: float,
               kp_roll: float, q_pitch: float, q_roll: float, w_inv: Array, damping: float,
               J_n: Array, J_inv: Array, ankle: int, ff: float, tau_max: Array, tau_in: Array,
               tau: Array, work: Array) -> int:  # pragma: no cover - compiled
    """One period's dense computation; writes ``tau`` (12,) [N m] and the states in place.

    Args (controller order = support leg first; actuator order = the robot's):
        J (6, 12), p6 (6,): [J_f; J_g] and [p_f; p_g] of ``SupportKinematics``.
        q_act, qd_act (12,): encoder angles and velocities, actuator order.
        perm (12,) int: controller index → actuator index.
        task (18,): [pos6; vel6; acc6] commanded, support frame (eqs. 22–23).
        K12 (12,): [K_fp, K_gp, K_fv, K_gv]. reaction: the reaction-force term of (22) added
            to the x COG acceleration [m/s²].
        obs_y, obs_alpha, obs_c (18,): the stacked observer's low-pass state, step and c;
            u18 (18,): last period's inputs [τ/J_n (its first 12 are written here); a6];
            v18 (18,): [q̇ (written); J q̇ (written)]; est (18,): d̂ (written).
        G (12, 12), Kv (12,), kp_pitch, kp_roll: ``PostureLaw``; q_pitch, q_roll: the
            swing-ankle angles [rad].
        w_inv (12,), damping: eq. (18)'s W⁻¹ and λ².
        J_n (12, 12): the joint DOBs' nominal inertia matrix [kg m²], actuator order (a
            diagonal one for per-joint nominal inertias); J_inv (12, 12): its inverse.
            ankle: actuator index of the support ankle pitch; ff: its spring feed-forward
            torque [N m].
        tau_max (12,): torque limits. tau_in (12,): written, the torque the DOB will see.
        tau (12,): written. work (WORK_SIZE,): scratch.
    Returns:
        status bits: SATURATED (the torque was clipped, or not finite); or SINGULAR alone:
        JW⁻¹Jᵀ + λ²I is singular, ``tau`` is not written yet — solve
        :func:`singular_system` by least squares and pass y to :func:`finish_step`.
    """
    a6 = work[0:6]
    phi = work[6:18]
    q = work[18:30]
    qd = work[30:42]
    JW = work[42:114].reshape((6, 12))
    A = work[114:150].reshape((6, 6))
    b = work[150:156]
    L = work[156:192].reshape((6, 6))
    z = work[192:198]
    yv = work[198:204]
    for j in range(12):
        q[j] = q_act[perm[j]]
        qd[j] = qd_act[perm[j]]
        v18[j] = qd_act[j]
        s = 0.0
        for k in range(12):  # u = J_n⁻¹ τ_applied
            s += J_inv[j, k] * tau_in[k]
        u18[j] = s
    for i in range(6):  # v6 = J q̇
        s = 0.0
        for j in range(12):
            s += J[i, j] * qd[j]
        v18[12 + i] = s
    for i in range(18):  # VelocityDisturbanceObserver.update
        cv = obs_c[i] * v18[i]
        w = u18[i] + cv
        w -= obs_y[i]
        w *= obs_alpha[i]
        obs_y[i] += w
        est[i] = obs_y[i] - cv
    work[216:228] = est[0:12]  # the joint channels, for finish_step
    for i in range(6):  # eqs. (23), (22) with the workspace observers
        ep = (task[i] - p6[i]) * K12[i]
        ev = (task[6 + i] - v18[12 + i]) * K12[6 + i]
        a6[i] = task[12 + i] + ep + ev + est[12 + i]
    a6[3] += reaction
    u18[12:18] = a6  # the workspace observers' input of the next period
    for i in range(12):  # PostureLaw
        s = 0.0
        for j in range(12):
            s += G[i, j] * q[j]
        phi[i] = s - Kv[i] * qd[i]
    phi[10] += kp_pitch * q_pitch
    phi[11] += kp_roll * q_roll
    for i in range(6):  # TaskSpaceSolver: A = JW⁻¹Jᵀ + λ²I, b = a − J φ̈
        s = 0.0
        for j in range(12):
            JW[i, j] = J[i, j] * w_inv[j]
            s += J[i, j] * phi[j]
        b[i] = a6[i] - s
    for i in range(6):
        for k in range(i + 1):
            s = 0.0
            for j in range(12):
                s += JW[i, j] * J[k, j]
            A[i, k] = s
            A[k, i] = s
        A[i, i] += damping
    if not _cholesky_solve(A, b, L, z, yv):
        return SINGULAR  # the caller solves by least squares, then calls finish_step
    return finish_step(yv, perm, J_n, ankle, ff, tau_max, tau_in, tau, work)


@njit(cache=True)
def finish_step(y: Array, perm: Array, J_n: Array, ankle: int, ff: float, tau_max: Array,
                tau_in: Array, tau: Array, work: Array) -> int:  # pragma: no cover
    """The rest of :func:`dense_step` from eq. (18)'s y = (JW⁻¹Jᵀ + λ²I)⁻¹ (a − J φ̈): q̈, the
    torques and the clip. For the singular case the caller computes y by least squares from
    :func:`singular_system`'s A and b (NumPy; no SciPy needed in the compiled code).

    Returns:
        status bits (SATURATED).
    """
    phi = work[6:18]
    JW = work[42:114].reshape((6, 12))
    est = work[216:228]
    qdd = work[204:216]
    status = 0
    for j in range(12):  # q̈ = φ̈ + W⁻¹Jᵀ y, back to actuator order
        s = phi[j]
        for i in range(6):
            s += JW[i, j] * y[i]
        qdd[perm[j]] = s
    for j in range(12):  # q̈ + d̂, into q̈'s buffer
        qdd[j] += est[j]
    for j in range(12):  # τ = J_n (q̈ + d̂) (+ the spring feed-forward), clipped
        t = 0.0
        for k in range(12):
            t += J_n[j, k] * qdd[k]
        if j == ankle:
            t += ff
        lim = tau_max[j]
        if not -lim <= t <= lim:
            status |= SATURATED
            t = 0.0 if t != t else min(lim, max(-lim, t))
        tau[j] = t
        tau_in[j] = t - ff if j == ankle else t
    return status


@njit(cache=True)
def encoder_step(q: Array, t: float, q_good: Array, q_good_t: Array, differentiate: bool,
                 y: Array, alpha: float, gain: float, v: Array, step: Array, qd: Array,
                 qpos_r: Array, qpos_l: Array) -> bool:  # pragma: no cover - compiled
    """The encoder part of a period in one call, when every angle is finite: the last good
    angles and their times, the filtered derivative and the angles into the rigid model's
    qpos — what ``Controller.step`` did with five NumPy operations and a reduction
    (≈ 3 µs; issue 14: controller step median ≤ 25 µs).

    Args:
        q (12,): this period's encoder angles [rad], actuator order (the controller's own
            float64 buffer). t: time [s].
        q_good, q_good_t (12,): written, the last finite angles and their times.
        differentiate: run ``PseudoDifferentiator``'s step on y, v, step (α, gain = α/dt)
            and copy v into qd (12,); False (the first period): its reset (y = q, v = qd = 0).
        qpos_r, qpos_l (6,): the right and left leg's angles in the rigid model's qpos
            (``SupportKinematics``), written.
    Returns:
        False, with nothing written, if an angle is not finite (the caller holds it).
    """
    for i in range(12):
        if not np.isfinite(q[i]):
            return False
    for i in range(12):
        x = q[i]
        q_good[i] = x
        q_good_t[i] = t
        if differentiate:  # as PseudoDifferentiator.__call__, element by element
            d = x - y[i]
            s = d * alpha
            step[i] = s
            y[i] += s
            v[i] = d * gain
        else:  # PseudoDifferentiator.reset
            y[i] = x
            v[i] = 0.0
        qd[i] = v[i]
    for i in range(6):
        qpos_r[i] = q[i]
        qpos_l[i] = q[6 + i]
    return True


def singular_system(work: Array) -> tuple[Array, Array]:
    """(A (6, 6), b (6,)) of the last :func:`dense_step` that returned SINGULAR (views)."""
    return work[114:150].reshape((6, 6)), work[150:156]
