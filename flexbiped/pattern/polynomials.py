"""Polynomial pieces of the walking pattern: C² quintic blends, rest-to-rest moves, foot lift.

Coefficients are ascending (c0 + c1 τ + c2 τ² + ...) in the phase-local time τ [s], stored as
tuples of Python floats so that :func:`poly_eval` stays cheap at 1 kHz.
"""

from __future__ import annotations

import numpy as np


def quintic_map(T: float) -> np.ndarray:
    """The (6, 6) matrix Q with coefficients = Q @ [p0, v0, a0, p1, v1, a1] over a phase of T [s].

    The quintic meets position, velocity and acceleration at τ = 0 and τ = T (C² junctions).
    """
    B = np.array([
        [1, 0, 0, 0, 0, 0],
        [0, 1, 0, 0, 0, 0],
        [0, 0, 2, 0, 0, 0],
        [1, T, T**2, T**3, T**4, T**5],
        [0, 1, 2 * T, 3 * T**2, 4 * T**3, 5 * T**4],
        [0, 0, 2, 6 * T, 12 * T**2, 20 * T**3],
    ], dtype=float)
    return np.linalg.inv(B)


def quintic(T: float, start: tuple[float, float, float], end: tuple[float, float, float]
            ) -> tuple[float, ...]:
    """Ascending coefficients of the quintic from ``start`` to ``end`` = (pos, vel, acc)."""
    return tuple(float(c) for c in quintic_map(T) @ np.array([*start, *end], dtype=float))


def rest_to_rest(T: float, p0: float, p1: float) -> tuple[float, ...]:
    """Fifth-order move from rest at p0 to rest at p1 in T [s]: p0 + (p1-p0)(10s³-15s⁴+6s⁵)."""
    return quintic(T, (p0, 0.0, 0.0), (p1, 0.0, 0.0))


def lift(T: float, height: float) -> tuple[float, ...]:
    """Eighth-order swing height 256 h s⁴(1-s)⁴, s = τ/T.

    Zero position, velocity, acceleration (and jerk) at both ends; its peak, ``height`` [m], at
    mid-swing (s = 1/2).
    """
    s_coeffs = 256.0 * height * np.polynomial.polynomial.polypow([0.0, 1.0], 4)
    s_coeffs = np.polynomial.polynomial.polymul(
        s_coeffs, np.polynomial.polynomial.polypow([1.0, -1.0], 4))
    return tuple(float(c) / T**k for k, c in enumerate(s_coeffs))


def poly_eval(c: tuple[float, ...], tau: float) -> tuple[float, float, float]:
    """Value, first and second derivative of the ascending polynomial ``c`` at ``tau``."""
    p = v = a = 0.0
    for coef in reversed(c):
        a = a * tau + 2.0 * v
        v = v * tau + p
        p = p * tau + coef
    return p, v, a
