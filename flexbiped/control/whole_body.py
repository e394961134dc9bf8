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


def joint_accelerations(J: np.ndarray, a: np.ndarray, phi: np.ndarray, w_inv: np.ndarray,
                        damping: float = 0.0) -> np.ndarray:
    """q̈ = J_f⁺ a_f + J_g⁺ a_g + (I − J⁺J) φ̈ (eq. 18), J = [J_f; J_g] stacked.

    Evaluated as q̈ = φ̈ + W⁻¹Jᵀ (JW⁻¹Jᵀ + λ²I)⁻¹ (a − J φ̈): one 6×6 solve with a vector,
    the same as forming J⁺ (see :func:`weighted_pseudo_inverse`).

    Args:
        J: (6, 12) stacked task Jacobian [J_f; J_g]. a: (6,) task accelerations [a_f; a_g]
            including the workspace observers' estimates [m/s²]. phi: (12,) posture
            accelerations φ̈ [rad/s²] (eq. 19). w_inv: (12,) 1/weights of W.
        damping: λ² ≥ 0.
    Returns:
        (12,) joint accelerations [rad/s²], controller joint order.
    """
    JWi = J * w_inv
    A = JWi @ J.T
    if damping > 0.0:
        A.flat[::7] += damping
    b = a - J @ phi
    return phi + JWi.T @ _spd_solve(A, b)


def _spd_solve(A: np.ndarray, b: np.ndarray) -> np.ndarray:
    """y = A⁻¹ b for the symmetric positive semi-definite A = JW⁻¹Jᵀ (+ λ²I): Cholesky, or
    least squares where A is singular — Cholesky failed, or it passed on a rounding-level
    pivot (an exactly rank-deficient J often does), which would blow y up along A's null
    space. The factor's diagonal holds the square roots of the pivots."""
    from scipy.linalg import lapack  # lazily: the compiled step does not need SciPy

    c, y, info = lapack.dposv(A, b)
    if info == 0:
        pivots = c.diagonal().tolist()
        if min(pivots) > 1e-6 * max(pivots):  # pivot ratio above 1e-12
            return y
    return least_squares_or_nan(A, b)


def least_squares_or_nan(A: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Minimum-norm least-squares y of A y = b, or NaNs where A or b is not finite (a NaN
    encoder angle, say): the torque law then turns them into zero torque, flagged as
    saturated, instead of an SVD that does not converge."""
    if not (np.isfinite(A).all() and np.isfinite(b).all()):
        return np.full(len(b), np.nan)
    return np.linalg.lstsq(A, b, rcond=None)[0]


class TaskSpaceSolver:
    """:func:`joint_accelerations` on preallocated buffers, for the 1 kHz step.

    Args:
        w_inv: (12,) 1/weights of W. damping: λ² ≥ 0.
    """

    def __init__(self, w_inv: np.ndarray, damping: float = 0.0):
        self.w_inv = np.asarray(w_inv, dtype=float).copy()
        self.damping = damping
        self._JWi = np.zeros((6, 12))
        self._A = np.zeros((6, 6))
        self._diag = self._A.reshape(36)[::7]  # a view of A's diagonal
        self._b = np.zeros(6)
        self.qdd = np.zeros(12)

    def __call__(self, J: np.ndarray, a: np.ndarray, phi: np.ndarray) -> np.ndarray:
        """q̈ (12,) [rad/s²] of eq. (18) for the stacked Jacobian J (6, 12), the task
        accelerations a (6,) [m/s²] and the posture accelerations φ̈ (12,) [rad/s²], as
        :func:`joint_accelerations`; returns its own buffer (overwritten next call)."""
        JWi, A, b, qdd = self._JWi, self._A, self._b, self.qdd
        np.multiply(J, self.w_inv, out=JWi)
        np.dot(JWi, J.T, out=A)
        np.add(self._diag, self.damping, out=self._diag)
        np.dot(J, phi, out=b)
        np.subtract(a, b, out=b)
        np.dot(_spd_solve(A, b), JWi, out=qdd)
        qdd += phi
        return qdd
