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
    return math.atan2(M[2, 0], M[2, 2]), -math.asin(max(-1.0, min(1.0, M[2, 1])))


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
