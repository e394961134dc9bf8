"""Posture constraints of the null space, eqs. (19)–(20).

Eq. (20), joints support leg first (0 hip yaw, 1 hip roll, 2 hip pitch, 3 knee, 4 ankle pitch,
5 ankle roll; 6–11 the same of the swing leg):

    q_cmd = [0, −q6, −q4 − q5, −, −, −, q_yaw, −q12, −, −, q_pitch, q_roll]   (1-based)

keeps the hip plate parallel to the support sole (support hip roll = −ankle roll, hip pitch =
−(knee + ankle pitch)), the support hip yaw at zero, the swing hip roll opposite to the swing
ankle roll, and the swing ankle at (q_pitch, q_roll) that make the swing sole parallel to the
support sole. '−' entries carry zero gain in Table I. q_yaw = 0 (straight walking).
"""

from __future__ import annotations

import math

import numpy as np


def swing_foot_level_angles(R_swing_shank: np.ndarray) -> tuple[float, float]:
    """(q_pitch, q_roll) of the swing ankle that make the swing sole parallel to the support
    sole, given the swing shank's orientation M in the support frame (ankle pitch about the
    shank's y, then roll about x). The sole normal M Ry(p) Rx(r) e_z must equal e_z, i.e.
    Ry(p) Rx(r) e_z = (cos r sin p, −sin r, cos r cos p) = Mᵀ e_z, which holds whatever the
    shank's yaw: p = atan2(M₂₀, M₂₂), r = −asin(M₂₁)."""
    M = R_swing_shank
    return level_angles_from_row(float(M[2, 0]), float(M[2, 1]), float(M[2, 2]))


def level_angles_from_row(M20: float, M21: float, M22: float) -> tuple[float, float]:
    """:func:`swing_foot_level_angles` from row 2 of M alone, on floats (the 1 kHz step)."""
    return math.atan2(M20, M22), -math.asin(max(-1.0, min(1.0, M21)))


def posture_command(q: np.ndarray, R_swing_shank: np.ndarray) -> np.ndarray:
    """q_cmd of eq. (20) [rad], (12,), support-first; unconstrained entries are q itself."""
    q_pitch, q_roll = swing_foot_level_angles(R_swing_shank)
    c = q.copy()
    c[0] = 0.0
    c[1] = -q[5]
    c[2] = -q[3] - q[4]
    c[6] = 0.0
    c[7] = -q[11]
    c[10] = q_pitch
    c[11] = q_roll
    return c


def null_space_acceleration(q: np.ndarray, qd: np.ndarray, R_swing_shank: np.ndarray,
                            Kp: np.ndarray, Kv: np.ndarray) -> np.ndarray:
    """φ̈ = K_p^null (q_cmd − q) − K_v^null q̇ [rad/s²] (eq. 19)."""
    return Kp * (posture_command(q, R_swing_shank) - q) - Kv * qd


class PostureLaw:
    """Eq. (19) with eq. (20) as one fixed linear map, for the 1 kHz step.

    q_cmd − q of eq. (20) is linear in q except for the two swing-ankle angles, so
    φ̈ = G q + K_p,10 q_pitch e₁₀ + K_p,11 q_roll e₁₁ − K_v q̇ with G = diag(K_p) P and P the
    fixed matrix of eq. (20) minus the identity on the constrained rows (zero elsewhere).
    Equal to :func:`null_space_acceleration` (tests check it).

    Args:
        Kp, Kv: (12,) null-space gains K_p^null [1/s²], K_v^null [1/s], support-first.
    """

    def __init__(self, Kp: np.ndarray, Kv: np.ndarray):
        P = np.zeros((12, 12))
        for row, terms in {0: {0: -1}, 1: {5: -1, 1: -1}, 2: {3: -1, 4: -1, 2: -1},
                           6: {6: -1}, 7: {11: -1, 7: -1}, 10: {10: -1}, 11: {11: -1}}.items():
            for col, v in terms.items():
                P[row, col] += v
        self.G = np.asarray(Kp, dtype=float)[:, None] * P
        self.Kv = np.asarray(Kv, dtype=float).copy()
        self._kp_pitch, self._kp_roll = float(Kp[10]), float(Kp[11])
        self.phi = np.zeros(12)
        self._damp = np.zeros(12)

    def __call__(self, q: np.ndarray, qd: np.ndarray, q_pitch: float, q_roll: float
                 ) -> np.ndarray:
        """φ̈ (12,) [rad/s²] for support-first q, q̇ and the swing-ankle angles of
        :func:`swing_foot_level_angles`; returns its own buffer (overwritten next call)."""
        phi = self.phi
        np.dot(self.G, q, out=phi)
        np.multiply(self.Kv, qd, out=self._damp)
        phi -= self._damp
        phi[10] += self._kp_pitch * q_pitch
        phi[11] += self._kp_roll * q_roll
        return phi
