"""Joint accelerations from the task accelerations: eq. (18) with eqs. (16)–(17) unified.

Reading of eq. (18): the swing-foot and COG tasks are stacked into one 6×12 Jacobian
J = [J_f; J_g] and inverted once with the weighted pseudo-inverse
J⁺ = W⁻¹Jᵀ(JW⁻¹Jᵀ)⁻¹; its first three columns are the paper's J_f⁺ term, the last three its
J_g⁺ term. Two separate inverses (16), (17) would let each task's solution disturb the
other (J_g J_f⁺ ≠ 0 on a 12-joint chain); the stacked form solves both exactly and leaves a
6-dimensional null space for the posture terms, (I − J⁺J) φ̈ (the "null space factor").
Near singularities (stretched knees) JW⁻¹Jᵀ is regularised by λ² I (damped least squares),
so the solution stays bounded.
"""

from __future__ import annotations

import numpy as np


def weighted_pseudo_inverse(J: np.ndarray, w: np.ndarray, damping: float = 0.0) -> np.ndarray:
    """J⁺ = W⁻¹Jᵀ(JW⁻¹Jᵀ + λ²I)⁻¹ for W = diag(w).

    Args:
        J: (m, n) Jacobian. w: (n,) positive weights. damping: λ² ≥ 0.
    Returns:
        (n, m) pseudo-inverse.
    """
    JWi = J / w  # J W⁻¹ (column scaling)
    A = JWi @ J.T
    if damping > 0.0:
        A = A + damping * np.eye(A.shape[0])
    return np.linalg.solve(A, JWi).T


def joint_accelerations(J_f: np.ndarray, J_g: np.ndarray, a_f: np.ndarray, a_g: np.ndarray,
                        phi: np.ndarray, w: np.ndarray, damping: float = 0.0) -> np.ndarray:
    """q̈ = J_f⁺ a_f + J_g⁺ a_g + (I − J⁺J) φ̈ (eq. 18), J = [J_f; J_g] stacked.

    Args:
        J_f, J_g: (3, 12) task Jacobians. a_f, a_g: (3,) task accelerations including the
            workspace observers' estimates [m/s²]. phi: (12,) posture accelerations φ̈
            [rad/s²] (eq. 19). w: (12,) weights of W.
    Returns:
        (12,) joint accelerations [rad/s²], controller joint order.
    """
    J = np.vstack((J_f, J_g))
    Jp = weighted_pseudo_inverse(J, w, damping)
    a = np.concatenate((a_f, a_g))
    return Jp @ a + phi - Jp @ (J @ phi)
