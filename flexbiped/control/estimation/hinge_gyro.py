"""The passive hinges' angles from a gyro on each foot and the pelvis gyro (``sensors.foot_gyros``).

Beyond the paper (its Sec. II: the bushes' deformation affects Δx_g, "one more sensor will be
meaningful"). The lasers and the pelvis IMU see the hinge *and* the support foot's pitch on its
bushes; the fusion's laser model (``fusion``: (1 + ρ) Δθ + φ_load) holds while the foot stands
flat, not while it pivots on one bush line (after each support switch, late in double
support: two thirds of the squared walking error, the fusion module's budget). A gyro on the
foot sees the sole's own rotation, so the gyros' difference gives the hinge rate.

**Kinematics.** The pelvis in the sole frame of foot i is Q_i = R_y(Δθ_i) Q_r,i: the passive
hinge about the foot's y, then the rigid chain Q_r,i the encoders give (the controller's rigid
model, pelvis at the identity: Q_r,i = R_sole,iᵀ). The sole-frame angular velocity of the
pelvis relative to the foot is Q_i ω_p − ω_f,i = Δθ̇_i e_y + R_y(Δθ_i) ω_r,i (ω_p, ω_f,i the
pelvis and foot gyros in their own frames, ω_r,i the rigid chain's angular velocity,
[ω_r,i]× = Q̇_r,i Q_r,iᵀ), and R_y keeps the y component:

    Δθ̇_i = [Q_r,i ω_p − ω_f,i]_y − [ω_r,i]_y = u_i                (Q_i ≈ Q_r,i in the product)

(ω_r from successive Q_r: with the legs' roll and yaw the derivative of a pitch angle differs
from it by 0.02 rad/s RMS). Integrated from the true start with the simulator's true rates,
this follows the hinge of the 8-step walk for 13 s within 0.17 mrad RMS (0.04 mm of Δx_g;
``examples/foot_gyro_feasibility.py``).

**Biases.** Standing still in the zero-reference window (both feet flat) every gyro reads its
bias: the means remove it to σ = σ_g/√(dt N) (0.29 mrad/s for N = 700, BMI088 σ_g =
2.44e-4 rad/s/√Hz). What is left is a filter state.

**Filter.** x = [Δθ_R, Δθ_L, β, δ_R, δ_L]: β the pelvis pitch gyro's residual bias (common to
both feet), δ_i foot i's:

    Δθ_i,k+1 = Δθ_i,k + dt (u_i,k − β + δ_i),    β, δ_i constant (their walk, 1e-6 rad/s/√s,
                                                   is nothing over a walk)
    Q: dt σ_g² [[2, 1], [1, 2]] on (Δθ_R, Δθ_L) (the pelvis gyro's noise is in both);
    prior σ(β) = 1 mrad/s (the standing window's 0.29 mrad/s plus the hinge's ringing in it,
    ±0.5 mrad over 0.7 s), σ(δ_i) = 0.3 mrad/s.

The low frequencies come from the fusion's laser model, a reading of the root's hinge
z = Δθ_fusion with R = ``R_MID`` (1 mrad)² 0.25–0.6 s into single support — where the foot stands
flat and the laser model is good (0.12 mm RMS) — and after ``T_STAND`` = 1.5 s on one root (a
stance longer than a walking root's 1.2 s, single 0.8 + double 0.4: a standing foot, flat and
loaded, as in ``identify``'s single-leg stance), ``R_ELSE`` (10 mrad)² elsewhere. As a
complementary filter (steady state, one angle) the crossover is ω_c = √(2 σ_g² / (R dt)):
11 rad/s mid-stance, 1.1 rad/s elsewhere — above it the gyros, below it the lasers. In double
support a weak reading that both soles are flat, Δθ_front − Δθ_root = θ_r,root − θ_r,front
(θ_r,i the rigid pitch of Q_r,i), R = ``R_DS`` (32 mrad)²: it ties the landed foot's hinge,
integrated since its last mid-stance ≈ 1.5 s before, to the root's. With one beam in the
period the root reading's R grows by ``NO_LASER_GAIN``, with none by ``NO_BEAM_GAIN`` (the
fusion's estimate is then the IMU's).

Without a valid pelvis gyro and both foot gyros the filter passes the fusion's estimate on and
restarts from it when they return (the biases of the standing window kept).

These R and windows were chosen on one recorded walk (1 ms delay), then checked on others:
post hoc (``examples/foot_gyro_feasibility.py``, without ``T_STAND``), seeds 0–3 of the walk ×
4 foot-gyro noise seeds, 0.16–0.23 mm RMS (the fusion: 0.42); 0 ms 0.18–0.21, 2 ms 0.19–0.23,
4 ms 0.42–0.45 (the fusion: 2.0). With ideal foot gyros 0.17–0.19 mm: what is left is the
pelvis gyro's noise and bias over the ≈ 1.5 s between a foot's anchors.

**Measured in the loop** (``walk --config fg.toml --seed N --json``, ``fg.toml`` holding
``[sensors] foot_gyros = true``; ``metrics.dx_g_error_rms_m``; the default belief,
gravity-aware, 8 steps; the fusion's Δx_g replaced, its Δθ kept for the spring feed-forward:
see ``fusion``). At 1 ms, sensor seeds 0–3 (seen while designing) 0.169 / 0.160 / 0.173 /
0.217 mm, seeds 4–7 (held out) 0.193 / 0.201 / 0.180 / 0.167 mm: pooled RMS 0.183 mm, 2 of
8 above 0.2 — issue 14's ≤ 0.2 mm is met on average, with no margin (the fusion alone on the
same seeds: 0.417–0.535 mm). Seeds 0–3: 0 ms 0.148–0.192, 2 ms 0.174–0.232, 4 ms
0.490–0.516 mm (the fusion alone at 4 ms, seeds 0–7: 0.67–2.00 mm); 3 ms 0.294 (seed 0).

**The beams every period with the sole's pitch: measured not to help.** The lasers are
precise (σ_D 14 µm, 2.3e-5 rad on two beams) and could bound the pelvis gyro's drift at every
period if their model knew the root sole's pose. Post hoc with the simulator's *true* sole
pitch ψ and the exact beam kinematics (``examples/foot_gyro_feasibility.py --beams``, seeds
0–3), the sole rotated by ψ about its toe or heel bush line gives the hinge to 0.67 mrad RMS
(Δx_g 0.34 mm) — worse than this filter in the loop, because the sole point's **height** on
its bushes (0.27 mm RMS; +0.66 mm just after a switch, the foot also rolling on a bush edge)
moves the beams as 0.6 mrad of hinge and no sensor on the robot sees it (with the true
height too: 0.10 mrad, 0.035 mm). So the beams stay anchors where the fusion's foot model
holds (mid single support) and weak elsewhere, as above.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np
from numba import njit

from flexbiped.model.names import SOLE_SITES

#: Root-hinge reading variances [rad²] (module note) and the DS flat-soles constraint's.
R_MID, R_ELSE, R_DS = 1e-6, 1e-4, 1e-3
#: The root reading's variance grows by this with one beam in the period, and by
#: ``NO_BEAM_GAIN`` with none (the fusion's estimate is then the IMU's: ``--fault lasers@5``,
#: Δx_g error ×1: 3.55 mm, ×100: 3.74, ×1000: 2.57; the fusion alone 2.99 — chosen on that run).
NO_LASER_GAIN, NO_BEAM_GAIN = 100.0, 1000.0
#: Mid-stance window [s] after the support switch (single support only) and the start of
#: the DS constraint [s] after a switch.
MID_T0, MID_T1, DS_T0 = 0.25, 0.6, 0.1
#: A root standing longer than this [s] is a standing foot (flat, loaded): anchored as
#: mid-stance (module note).
T_STAND = 1.5
#: Prior σ of the residual biases [rad/s] (module note): pelvis β, each foot δ_i.
SIGMA_BETA, SIGMA_DELTA = 1e-3, 3e-4

# -- state vector ---------------------------------------------------------------------------
X = 0  # five: h_R, h_L, beta, d_R, d_L
P = 5  # 25: covariance, row-major
ON, N_CAL = 30, 31  # filter running (1/0); standing samples summed
SUM_P, SUM_F = 32, 35  # sums: pelvis gyro (3), feet (2×3)
B_P, B_F = 41, 44  # biases from the standing window: pelvis (3), feet (2×3)
SUPPORT, T_SWITCH = 50, 51
Q_PREV = 52  # 18: previous rigid Q_r of each foot (row-major 3×3)
HAVE_PREV = 70
STATE_SIZE = 71
# -- parameters -----------------------------------------------------------------------------
(DT, QN, RMID, RELSE, RDS, NOLASER, T0, T1, TDS, SB, SD, TST, NOBEAM) = range(13)
PARAM_SIZE = 13


@njit(cache=True)
def _rigid(xmat, sid, Q):  # pragma: no cover - compiled
    """Q_r = R_soleᵀ (the pelvis in the sole frame) from the rigid model's site_xmat row."""
    for r in range(3):
        for c in range(3):
            Q[r, c] = xmat[sid, 3 * c + r]


@njit(cache=True)
def _update(S, h, z, r):  # pragma: no cover - compiled
    """Kalman reading z = h·x + v, var(v) = r."""
    Ph = np.zeros(5)
    for i in range(5):
        for j in range(5):
            Ph[i] += S[P + 5 * i + j] * h[j]
    s = r
    e = z
    for i in range(5):
        s += h[i] * Ph[i]
        e -= h[i] * S[X + i]
    for i in range(5):
        S[X + i] += Ph[i] / s * e
    for i in range(5):
        for j in range(5):
            S[P + 5 * i + j] -= Ph[i] * Ph[j] / s


@njit(cache=True)
def hinge_step(S, Pm, t, gyro, gyro_ok, foot, foot_ok, xmat, sole_ids, support, single,
               calibrating, dq_anchor, lasers_now):  # pragma: no cover - compiled
    """One period. Returns (Δθ of the root [rad], its rate [rad/s], running)."""
    Q = np.zeros((2, 3, 3))
    for i in range(2):
        _rigid(xmat, sole_ids[i], Q[i])
    ok = gyro_ok and foot_ok[0] and foot_ok[1]
    for k in range(3):
        ok = ok and math.isfinite(gyro[k]) and math.isfinite(foot[0, k]) and \
            math.isfinite(foot[1, k])
    dt = Pm[DT]
    if S[SUPPORT] != float(support):
        S[SUPPORT], S[T_SWITCH] = float(support), t
    since = t - S[T_SWITCH]
    wr = np.zeros(2)
    if S[HAVE_PREV] > 0.0:
        for i in range(2):  # y of vee(Q_k Q_{k-1}ᵀ) / dt
            m02 = m20 = 0.0
            for c in range(3):
                m02 += Q[i, 0, c] * S[Q_PREV + 9 * i + 6 + c]
                m20 += Q[i, 2, c] * S[Q_PREV + 9 * i + c]
            wr[i] = 0.5 * (m02 - m20) / dt
    for i in range(2):
        for r in range(3):
            for c in range(3):
                S[Q_PREV + 9 * i + 3 * r + c] = Q[i, r, c]
    S[HAVE_PREV] = 1.0
    if calibrating:
        if ok:
            for k in range(3):
                S[SUM_P + k] += gyro[k]
                S[SUM_F + k] += foot[0, k]
                S[SUM_F + 3 + k] += foot[1, k]
            S[N_CAL] += 1.0
        return dq_anchor, 0.0, False
    if S[N_CAL] == 0.0:
        return dq_anchor, 0.0, False
    if S[B_P] != S[B_P]:  # the window just ended: its means are the biases
        for k in range(3):
            S[B_P + k] = S[SUM_P + k] / S[N_CAL]
            S[B_F + k] = S[SUM_F + k] / S[N_CAL]
            S[B_F + 3 + k] = S[SUM_F + 3 + k] / S[N_CAL]
    root = support
    other = 1 - support
    thr = np.zeros(2)
    for i in range(2):
        thr[i] = math.atan2(Q[i, 0, 2], Q[i, 2, 2])
    if not ok:
        S[ON] = 0.0
        return dq_anchor, 0.0, False
    if S[ON] == 0.0:  # (re)start from the fusion's estimate, both soles flat
        S[X + root] = dq_anchor
        S[X + other] = dq_anchor + thr[root] - thr[other]
        for i in range(25):
            S[P + i] = 0.0
        S[P + 0], S[P + 6] = 1e-6, 1e-6
        S[P + 12], S[P + 18], S[P + 24] = Pm[SB] ** 2, Pm[SD] ** 2, Pm[SD] ** 2
        S[X + 2] = S[X + 3] = S[X + 4] = 0.0
        S[ON] = 1.0
    u = np.zeros(2)
    for i in range(2):
        py = 0.0
        for k in range(3):
            py += Q[i, 1, k] * (gyro[k] - S[B_P + k])
        u[i] = py - (foot[i, 1] - S[B_F + 3 * i + 1]) - wr[i]
    # predict: x0 += dt (u0 − β + δ0), x1 += dt (u1 − β + δ1); P ← F P Fᵀ + Q
    S[X + 0] += dt * (u[0] - S[X + 2] + S[X + 3])
    S[X + 1] += dt * (u[1] - S[X + 2] + S[X + 4])
    F = np.eye(5)
    F[0, 2] = F[1, 2] = -dt
    F[0, 3] = F[1, 4] = dt
    Pk = np.empty((5, 5))
    for i in range(5):
        for j in range(5):
            Pk[i, j] = S[P + 5 * i + j]
    Pk = F @ Pk @ F.T
    Pk[0, 0] += 2.0 * Pm[QN]
    Pk[1, 1] += 2.0 * Pm[QN]
    Pk[0, 1] += Pm[QN]
    Pk[1, 0] += Pm[QN]
    for i in range(5):
        for j in range(5):
            S[P + 5 * i + j] = Pk[i, j]
    h = np.zeros(5)
    if math.isfinite(dq_anchor):
        r = Pm[RMID] if (single and Pm[T0] <= since <= Pm[T1]) or since > Pm[TST] else Pm[RELSE]
        if lasers_now < 2:
            r *= Pm[NOLASER] if lasers_now == 1 else Pm[NOBEAM]
        h[root] = 1.0
        _update(S, h, dq_anchor, r)
    if not single and since > Pm[TDS]:
        h[:] = 0.0
        h[other], h[root] = 1.0, -1.0
        _update(S, h, thr[root] - thr[other], Pm[RDS])
    return S[X + root], u[root] - S[X + 2] + S[X + 3 + root], True


class HingeGyro:
    """Δθ of the root hinge and its rate from the foot gyros and the pelvis gyro (module note).

    Args:
        dt: control period [s]. imu: ``ImuParams`` (the gyros' data-sheet figures and
            noise scale). model: the controller's rigid model (its sole sites).

    Read after :meth:`update`: ``dq`` [rad], ``rate`` [rad/s], ``active`` (the filter ran;
    else ``dq`` is the anchor passed in), ``anchor`` (the fusion's Δθ passed in) [rad].
    """

    def __init__(self, dt: float, imu, model: mujoco.MjModel):
        s = imu.noise_scale
        Pm = np.zeros(PARAM_SIZE)
        Pm[DT], Pm[QN] = dt, (imu.gyro_noise_density * s) ** 2 * dt
        Pm[RMID], Pm[RELSE], Pm[RDS] = R_MID, R_ELSE, R_DS
        Pm[NOLASER], Pm[NOBEAM] = NO_LASER_GAIN, NO_BEAM_GAIN
        Pm[T0], Pm[T1], Pm[TDS], Pm[TST] = MID_T0, MID_T1, DS_T0, T_STAND
        Pm[SB], Pm[SD] = SIGMA_BETA * max(s, 1e-3), SIGMA_DELTA * max(s, 1e-3)
        self.Pm = Pm
        self.S = initial_state()
        self.sole_ids = np.array([mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, n)
                                  for n in SOLE_SITES], dtype=np.int64)
        self.dq = self.rate = self.anchor = 0.0
        self.active = False
        # compile (or load) now, not inside a 1 kHz period
        xm = np.tile(np.eye(3).reshape(9), (model.nsite, 1))
        hinge_step(initial_state(), Pm, 0.0, np.zeros(3), True, np.zeros((2, 3)),
                   np.ones(2, dtype=np.bool_), xm, self.sole_ids, 0, True, True, 0.0, 2)

    def update(self, t: float, gyro: np.ndarray, gyro_ok: bool, foot: np.ndarray,
               foot_ok: np.ndarray, sole_xmat: np.ndarray, support: int, single: bool,
               calibrating: bool, dq_anchor: float, lasers_now: int) -> None:
        """One period. ``sole_xmat``: the rigid model's ``site_xmat`` (pelvis at the
        identity, this period's encoders); ``support``: 0 right, 1 left; ``dq_anchor``: the
        fusion's root Δθ [rad]; ``lasers_now``: beams used this period."""
        self.anchor = dq_anchor
        self.dq, self.rate, self.active = hinge_step(
            self.S, self.Pm, t, gyro, gyro_ok, foot, foot_ok, sole_xmat, self.sole_ids,
            support, single, calibrating, dq_anchor, lasers_now)


def initial_state() -> np.ndarray:
    """A fresh state: nothing summed, the filter off, the biases unknown (NaN)."""
    S = np.zeros(STATE_SIZE)
    S[B_P:B_P + 9] = math.nan
    S[SUPPORT], S[T_SWITCH] = -1.0, -math.inf
    return S
