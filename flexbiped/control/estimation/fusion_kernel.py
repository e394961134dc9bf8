"""The compiled period of :class:`~flexbiped.control.estimation.fusion.DeflectionFusion`.

The equations are the fusion module's (read them there); this is the same arithmetic on one
state vector and one parameter vector, compiled with numba so that the fused estimate costs
the 1 kHz step about as much as the paper's laser-only eqs. (1)–(4) did (issue 14: controller
step median ≤ 25 µs). ``tests/test_fusion_estimator.py`` checks it against known signals.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

# -- state vector S -----------------------------------------------------------------------
P_TH, P_B, P_RATE, P_00, P_01, P_11 = 0, 1, 2, 3, 4, 5  # pitch filter (Θ, b, rate, P)
R_TH = 6  # roll filter: the same six from here
GATE = 12  # per beam i: GATE + 6 i + (last, t_last, same, same_t, same_pred, stuck)
LAST_OK = 24  # two: last accepted time per beam
GYRO_T, ACC_OFF = 26, 27  # ACC_OFF: two (pitch, roll)
THETA_R, SUPPORT = 29, 30
OFFSET = 31  # two
CAL_N, CAL_SUM, CAL_T0, CAL_ATA, CAL_ATB = 33, 34, 36, 37, 46  # ATA 9, ATB 6 (3×2)
INT_P, INT_R, COUNT = 52, 53, 54  # gyro-integrated pitch, roll [rad]; periods run
INNOV = 55  # two: the lasers' mean innovation of pitch and roll (bias-step monitor)
RAW_P, RAW_R, N_OK = 57, 58, 59  # raw gyro integrals [rad] (no bias removed); gyro periods
SWITCH_T = 60  # the last support switch [s]
STATE_SIZE = 61
#: Time constant of the innovation mean [s] and its threshold in σ of that mean: a gyro bias
#: step (the ``imu-bias`` fault, or a knock) makes the laser innovations one-signed; the
#: bias's covariance is then re-opened to its start-up value, and the lasers re-learn it.
INNOV_TAU, INNOV_SIGMAS = 0.1, 20.0
#: The bias-step monitor may rest ``Pm[MON_HOLD]`` [s] after a support switch
#: (``DeflectionFusion(monitor_hold=...)``, default 0: no rest): the new root is not yet flat
#: (measured on the gravity-aware walk: the landed foot still pivots on its toe bushes, heel
#: up ≈ 1.2 mm, COP on the toe line, for ≈ 0.1 s), so the beams' reading jumps by ≈ 5–7 mrad
#: against the gyro at every switch — a step in the laser model, not in the gyro. Without
#: the rest the monitor fires at every switch (20 times in the 8-step walk) and the re-opened
#: bias absorbs the jump (the pitch bias estimate reached 1.46 rad/s). A 0.3 s rest halved
#: the error of the IMU-only rung (``--fault lasers@5`` 3.0 → 1.0 mm RMS) but made the −5°
#: ramp fall at 11.5 s in the hand-written driver (``examples/run_controller_loop.py``,
#: 2 of 5 IMU seeds; 0.1 s too), so it is off until the switch is modelled properly.
#: A beam whose reading has repeated for ``STUCK_FUSED_T`` [s] while the lasers pulled the
#: roll estimate more than ``STUCK_ROLL`` [rad] away from the gyro's integral is stuck (a
#: frozen beam shows up as a roll the gyro does not see): with the gyro it is found in tens of
#: milliseconds instead of the rigid-motion test's 0.15 s.
STUCK_FUSED_T, STUCK_ROLL = 0.02, 5e-4
#: History, one row per period (a ring): (Θ − ∫, Φ − ∫) for the stuck test (∫ the
#: bias-corrected gyro integral, so their change is the sum of the lasers' pulls), then the
#: filters' whole state after that period — b_pitch, b_roll, Θ, Φ, the *raw* gyro integrals
#: and the count of gyro periods, both filters' covariances (:data:`H_P`). When a beam is
#: found stuck, the filters rewind to the period its reading froze and re-predict with the
#: raw gyro readings since and the bias of that period (:func:`_rewind`), so neither the
#: frozen beam's pull nor what it taught the bias (through the bias-step monitor) survives.
HISTORY = 512
(H_P, H_R, H_BP, H_BR, H_TH, H_PH, H_RAWP, H_RAWR, H_NOK) = range(9)
H_COV = 9  # six: pitch (p00, p01, p11), roll (p00, p01, p11)
H_WIDTH = 15
# -- parameter vector Pm ------------------------------------------------------------------
(DT, SPACING, ELL, RHO, LOAD_PITCH, WEIGHT, HINGE_H, MG, K_THETA, M_TOT, M_FOOT, X_FOOT,
 VAR_D, HOLD, MIN_LEVER, GATE_W, V_MAX, STUCK_T, STUCK_M, Q_TH, Q_B, Q_FREE, ACC_A, CAL_S1,
 CAL_WD1, CAL_S2, CAL_WD2, ACC_VAR, BIAS_VAR0, MON_HOLD) = range(30)
PARAM_SIZE = 30


def initial_state(bias_sigma: float) -> np.ndarray:
    """A fresh state: filters at zero with P = diag(1e-4, σ_b²); nothing accepted yet."""
    S = np.zeros(STATE_SIZE)
    for base in (P_TH, R_TH):
        S[base + 3], S[base + 5] = 1e-4, bias_sigma ** 2
    for i in (0, 1):
        g = GATE + 6 * i
        S[g], S[g + 1], S[g + 2] = math.nan, -math.inf, math.nan
        S[LAST_OK + i] = -math.inf
    S[GYRO_T] = S[SWITCH_T] = -math.inf
    S[THETA_R], S[SUPPORT], S[CAL_T0] = math.nan, -1.0, math.nan
    return S


@njit(cache=True)
def _predict(S, b, u, ok, Pm):  # pragma: no cover - compiled
    dt = Pm[DT]
    if not ok:
        S[b + 2] = 0.0
        S[b + 3] += Pm[Q_FREE]
        S[b + 5] += Pm[Q_B]
        return
    rate = u - S[b + 1]
    S[b + 2] = rate
    S[b] += dt * rate
    p00, p01, p11 = S[b + 3], S[b + 4], S[b + 5]
    S[b + 3] = p00 - 2.0 * dt * p01 + dt * dt * p11 + Pm[Q_TH]
    S[b + 4] = p01 - dt * p11
    S[b + 5] = p11 + Pm[Q_B]


@njit(cache=True)
def _correct(S, b, z, r):  # pragma: no cover - compiled
    p00, p01, p11 = S[b + 3], S[b + 4], S[b + 5]
    s = p00 + r
    k0, k1 = p00 / s, p01 / s
    e = z - S[b]
    S[b] += k0 * e
    S[b + 1] += k1 * e
    S[b + 3] = (1.0 - k0) * p00
    S[b + 4] = (1.0 - k0) * p01
    S[b + 5] = p11 - k1 * p01


@njit(cache=True)
def _correct_angle(S, b, z, r):  # pragma: no cover - compiled
    """A reading of the angle that leaves the bias alone (a Schmidt "consider" update):
    the accelerometer's tilt is too coarse to teach the gyro's bias."""
    p00 = S[b + 3]
    k0 = p00 / (p00 + r)
    S[b] += k0 * (z - S[b])
    S[b + 3] = (1.0 - k0) * p00
    S[b + 4] = (1.0 - k0) * S[b + 4]


@njit(cache=True)
def _laser_correct(S, b, z, r, Pm, monitor):  # pragma: no cover - compiled
    """:func:`_correct` by a laser reading, with the bias-step monitor (:data:`INNOV`) if
    ``monitor`` (a gyro, and not just after a support switch: ``Pm[MON_HOLD]``)."""
    s = S[b + 3] + r
    e = z - S[b]
    _correct(S, b, z, r)
    if not monitor:
        return
    i = INNOV + (0 if b == P_TH else 1)
    a = Pm[DT] / INNOV_TAU
    S[i] += a * (e - S[i])
    if abs(S[i]) > INNOV_SIGMAS * math.sqrt(s * a * 0.5):
        S[b + 5] = max(S[b + 5], Pm[BIAS_VAR0])
        S[b + 4] = 0.0
        S[i] = 0.0


@njit(cache=True)
def _gate(S, Hst, i, t, d, pred, gyro_alive, Pm):  # pragma: no cover - compiled
    """``control.deflection.LaserGate.accept`` for one beam, plus the fused stuck test; on
    the period a beam is found stuck, rewinds the filters (:data:`HISTORY`)."""
    g = GATE + 6 * i
    if d != S[g + 2]:
        S[g + 2], S[g + 3], S[g + 5] = d, t, 0.0
        S[g + 4] = pred
        return _jump(S, g, t, d, Pm)
    if S[g + 5] > 0.0:
        return False
    ago = int(round((t - S[g + 3]) / Pm[DT])) + 1
    j = int(S[COUNT] - ago) % HISTORY if ago < HISTORY and ago <= S[COUNT] else -1
    stuck = t - S[g + 3] >= Pm[STUCK_T] and abs(pred - S[g + 4]) > Pm[STUCK_M]
    if not stuck and gyro_alive and j >= 0 and t - S[g + 3] >= STUCK_FUSED_T:
        # the lasers pulled the roll away from the gyro's while this reading stood still
        stuck = abs(S[R_TH] - S[INT_R] - Hst[j, H_R]) > STUCK_ROLL
    if stuck:
        S[g + 5] = 1.0
        if j >= 0:
            _rewind(S, Hst, j, ago, Pm)
        return False
    return _jump(S, g, t, d, Pm)


@njit(cache=True)
def _rewind(S, Hst, j, ago, Pm):  # pragma: no cover - compiled
    """Both filters back to their state after period j (``ago`` periods before this one),
    then predicted forward on the raw gyro readings since with the bias of period j:

        Θ = Θ_j + (R_now − R_j) − b_j dt n,   n the gyro periods since (R the raw integral)
        P = Fⁿ P_j Fⁿᵀ + Σ_{i<n} Fⁱ Q Fⁱᵀ,    F = [[1, −dt], [0, 1]], Q = diag(q_θ, q_b):
        p00 += −2 n dt p01 + n² dt² p11 + n q_θ + dt² q_b n(n−1)(2n−1)/6,
        p01 += −n dt p11 − dt q_b n(n−1)/2,   p11 += n q_b

    (periods without a gyro add ``Q_FREE`` to p00 instead). The rate and the bias-step
    monitor's means restart."""
    dt = Pm[DT]
    n = S[N_OK] - Hst[j, H_NOK]
    free = max(0.0, ago - n)
    qt, qb = Pm[Q_TH], Pm[Q_B]
    for b, hb, hth, hraw, hc in ((P_TH, H_BP, H_TH, H_RAWP, H_COV),
                                 (R_TH, H_BR, H_PH, H_RAWR, H_COV + 3)):
        bias = Hst[j, hb]
        p00, p01, p11 = Hst[j, hc], Hst[j, hc + 1], Hst[j, hc + 2]
        raw = S[RAW_P] if b == P_TH else S[RAW_R]
        S[b] = Hst[j, hth] + (raw - Hst[j, hraw]) - bias * dt * n
        S[b + 1] = bias
        S[b + 3] = (p00 - 2.0 * n * dt * p01 + n * n * dt * dt * p11 + n * qt
                    + dt * dt * qb * n * (n - 1.0) * (2.0 * n - 1.0) / 6.0 + free * Pm[Q_FREE])
        S[b + 4] = p01 - n * dt * p11 - dt * qb * n * (n - 1.0) / 2.0
        S[b + 5] = p11 + n * qb
    S[INNOV], S[INNOV + 1] = 0.0, 0.0


@njit(cache=True)
def _jump(S, g, t, d, Pm):  # pragma: no cover - compiled
    """The jump test of ``LaserGate``: within gate + v_max · (time since the last accepted
    reading) of it."""
    last = S[g]
    if last == last and abs(d - last) > Pm[GATE_W] + Pm[V_MAX] * (t - S[g + 1]):
        return False
    S[g], S[g + 1] = d, t
    return True


@njit(cache=True)
def _tilt(d, x, z, ux, uz, a0, h):  # pragma: no cover - compiled
    a = a0
    for _ in range(2):
        c, s = math.cos(a), math.sin(a)
        zp = h + (z - h) * c - x * s
        uzp = uz * c - ux * s
        f = -zp / uzp - d
        dzp = -(z - h) * s - x * c
        duz = -uz * s - ux * c
        a -= f / (-(dzp * uzp - zp * duz) / (uzp * uzp))
    return a


@njit(cache=True)
def fusion_step(S, Hst, Pm, t, V, support, laser, valid, gyro, gyro_ok, accel, accel_ok, ax, ay,
                calibrating, double):  # pragma: no cover - compiled
    """One period (``DeflectionFusion.update``). Returns (Δx_g, Δθ, Δφ, beams alive, beams
    used now, gyro alive, σ(Δx_g), Δẋ_g, θ_r change at a support switch, Δθ_s)."""
    fx, fy, x_g, gy = V[0, 0], V[0, 1], V[1, 0], V[1, 1]
    xl, zl, xr, zr = V[2, 0], V[2, 2], V[3, 0], V[3, 2]
    ux, uy, uz, uxr, uzr = V[4, 0], V[4, 1], V[4, 2], V[5, 0], V[5, 2]
    w_root = 1.0
    if double:
        r2 = fx * fx + fy * fy
        lam = (x_g * fx + gy * fy) / r2 if r2 > 1e-6 else 0.5
        w_root = 1.0 - min(1.0, max(0.0, lam))
    phi_load = Pm[LOAD_PITCH] * Pm[WEIGHT] * w_root
    th_r = math.atan2(-ux, -uz)
    ph_r = math.atan2(uy, -uz)
    g_ok = gyro_ok and math.isfinite(gyro[0]) and math.isfinite(gyro[1])
    if g_ok:
        S[GYRO_T] = t
    _predict(S, P_TH, gyro[1], g_ok, Pm)
    _predict(S, R_TH, gyro[0], g_ok, Pm)
    if g_ok:
        S[INT_P] += Pm[DT] * S[P_TH + 2]
        S[INT_R] += Pm[DT] * S[R_TH + 2]
        S[RAW_P] += Pm[DT] * gyro[1]
        S[RAW_R] += Pm[DT] * gyro[0]
        S[N_OK] += 1.0
    gyro_alive = t - S[GYRO_T] <= Pm[HOLD]
    sw = float(support)
    if S[THETA_R] == S[THETA_R] and sw != S[SUPPORT]:
        S[SWITCH_T] = t
        S[INNOV], S[INNOV + 1] = 0.0, 0.0
    monitor = g_ok and t - S[SWITCH_T] >= Pm[MON_HOLD]
    lever = 0.5 * (xl + xr)
    pred0, pred1 = -zl / uz, -zr / uzr
    use0 = use1 = False
    D0 = D1 = 0.0
    if abs(lever) >= Pm[MIN_LEVER]:
        d = laser[0]
        if valid[0] and d == d and _gate(S, Hst, 0, t, d, pred0, gyro_alive, Pm):
            use0, D0 = True, pred0 - d
            S[LAST_OK] = t
        d = laser[1]
        if valid[1] and d == d and _gate(S, Hst, 1, t, d, pred1, gyro_alive, Pm):
            use1, D1 = True, pred1 - d
            S[LAST_OK + 1] = t
    n_now = int(use0) + int(use1)
    n_alive = int(t - S[LAST_OK] <= Pm[HOLD]) + int(t - S[LAST_OK + 1] <= Pm[HOLD])
    dqs = 0.0
    if calibrating and n_now == 2:
        # static hinge deflection the belief expects (fusion module note)
        feet = 2.0 if double else 1.0
        moment = Pm[M_FOOT] * Pm[X_FOOT]
        if double:
            moment += Pm[M_FOOT] * (fx + Pm[X_FOOT])
        x_a = (Pm[M_TOT] * x_g - moment) / (Pm[M_TOT] - feet * Pm[M_FOOT])
        dqs = Pm[MG] * x_a / (feet * Pm[K_THETA] - Pm[MG] * Pm[ELL])
        c = lever * ((1.0 + Pm[RHO]) * dqs + phi_load)
        if S[CAL_N] == 0.0:
            S[CAL_T0] = t
        s_, wd = (Pm[CAL_S2], Pm[CAL_WD2]) if double else (Pm[CAL_S1], Pm[CAL_WD1])
        tau = t - S[CAL_T0]
        e = math.exp(-s_ * tau)
        a = (1.0, e * math.cos(wd * tau), e * math.sin(wd * tau))
        for r in range(3):
            for k in range(3):
                S[CAL_ATA + 3 * r + k] += a[r] * a[k]
            S[CAL_ATB + 2 * r] += a[r] * (D0 - c)
            S[CAL_ATB + 2 * r + 1] += a[r] * (D1 - c)
        S[CAL_N] += 1.0
        S[CAL_SUM] += D0 - c
        S[CAL_SUM + 1] += D1 - c
        S[OFFSET] = S[CAL_SUM] / S[CAL_N]  # the mean until the fit is solved
        S[OFFSET + 1] = S[CAL_SUM + 1] / S[CAL_N]
    Dl, Dr = D0 - S[OFFSET], D1 - S[OFFSET + 1]
    L = Pm[SPACING]
    half = 0.5 * L
    h = Pm[HINGE_H]
    var_d = Pm[VAR_D]
    if n_now == 2:
        droll = (Dr - Dl) / L
        _laser_correct(S, R_TH, ph_r + droll, var_d * 2.0 / (L * L), Pm, monitor)
        a0 = _tilt(pred0 - Dl - half * droll, xl, zl, ux, uz, (Dl + half * droll) / lever, h)
        a1 = _tilt(pred1 - Dr + half * droll, xr, zr, uxr, uzr, (Dr - half * droll) / lever,
                   h)
        _laser_correct(S, P_TH, th_r + 0.5 * (a0 + a1), var_d / (2.0 * lever * lever), Pm,
                       monitor)
    elif n_now == 1:
        droll = S[R_TH] - ph_r
        if use0:
            a0 = _tilt(pred0 - Dl - half * droll, xl, zl, ux, uz, (Dl + half * droll) / lever,
                       h)
        else:
            a0 = _tilt(pred1 - Dr + half * droll, xr, zr, uxr, uzr,
                       (Dr - half * droll) / lever, h)
        _laser_correct(S, P_TH, th_r + a0, (var_d + half * half * S[R_TH + 3]) /
                       (lever * lever), Pm, monitor)
    if accel_ok and accel[2] > 5.0 and math.isfinite(accel[0]) and math.isfinite(accel[1]):
        tilt0 = (ax - accel[0]) / accel[2]
        tilt1 = (accel[1] - ay) / accel[2]
        # the offsets are learnt against the lasers where they see the angle (the pitch on
        # one beam or two, the roll on two); where they do not, the accelerometer bounds
        # the gyro's drift (one beam cannot see the roll: ``laser-imu``'s roll)
        if n_alive > 0:
            S[ACC_OFF] += Pm[ACC_A] * (tilt0 - S[P_TH] - S[ACC_OFF])
        else:
            _correct_angle(S, P_TH, tilt0 - S[ACC_OFF], Pm[ACC_VAR])
        if n_alive == 2:
            S[ACC_OFF + 1] += Pm[ACC_A] * (tilt1 - S[R_TH] - S[ACC_OFF + 1])
        else:
            _correct_angle(S, R_TH, tilt1 - S[ACC_OFF + 1], Pm[ACC_VAR])
    k = 1.0 / (1.0 + Pm[RHO])
    ell = Pm[ELL]
    dq = k * (S[P_TH] - th_r - phi_load)
    dx = ell * math.tan(dq)
    roll = S[R_TH] - ph_r
    switch = 0.0
    dq_rate = 0.0
    prev = S[THETA_R]
    if prev == prev:
        if sw != S[SUPPORT]:
            switch = prev - th_r
        elif g_ok:
            dq_rate = k * (S[P_RATE] - (th_r - prev) / Pm[DT])
    S[THETA_R], S[SUPPORT] = th_r, sw
    j = int(S[COUNT]) % HISTORY
    Hst[j, H_P], Hst[j, H_R] = S[P_TH] - S[INT_P], S[R_TH] - S[INT_R]
    Hst[j, H_BP], Hst[j, H_BR] = S[P_B], S[R_TH + 1]
    Hst[j, H_TH], Hst[j, H_PH] = S[P_TH], S[R_TH]
    Hst[j, H_RAWP], Hst[j, H_RAWR], Hst[j, H_NOK] = S[RAW_P], S[RAW_R], S[N_OK]
    for c in range(3):
        Hst[j, H_COV + c] = S[P_TH + 3 + c]
        Hst[j, H_COV + 3 + c] = S[R_TH + 3 + c]
    S[COUNT] += 1.0
    sigma = ell * k * math.sqrt(max(S[P_TH + 3], 0.0))
    return (dx, dq, roll, n_alive, n_now, gyro_alive, sigma, ell * dq_rate, switch, dqs)
