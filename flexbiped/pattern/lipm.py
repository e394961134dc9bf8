"""Linear inverted pendulum (Fig. 7): the ZMP of a COG trajectory (eq. 30) and its solution (31).

With the ZMP held at p, the COG obeys ẍ = ω² (x - p), ω = sqrt(g/z_g) [rad/s]; eq. (31) is the
solution for p = 0. The walking pattern writes it about the middle of a single support, τ = t -
t_mid: x = p + c cosh(ωτ) + (d/ω) sinh(ωτ), c = x(t_mid) - p, d = ẋ(t_mid).
"""

from __future__ import annotations

import math

import numpy as np

#: Standard gravity [m/s²].
GRAVITY = 9.81


def lipm_omega(z_g: float, gravity: float = GRAVITY) -> float:
    """ω = sqrt(g / z_g) [rad/s] for a COG height z_g [m]."""
    return math.sqrt(gravity / z_g)


def zmp(x_g: np.ndarray | float, xdd_g: np.ndarray | float, z_g: float,
        gravity: float = GRAVITY) -> np.ndarray | float:
    """Eq. (30): x_zmp = x_g - (z_g/g) ẍ_g [m]; works per axis (x or y), any array shape."""
    return x_g - (z_g / gravity) * xdd_g


def lipm_state(x0: float, v0: float, omega: float, t: float, p: float = 0.0
               ) -> tuple[float, float, float]:
    """Eq. (31) with the ZMP at p: position [m], velocity [m/s], acceleration [m/s²] at t [s].

    x(t) = p + (x0 - p) cosh ωt + (v0/ω) sinh ωt, from x(0) = x0, ẋ(0) = v0.
    """
    ch, sh = math.cosh(omega * t), math.sinh(omega * t)
    c = x0 - p
    return (p + c * ch + v0 / omega * sh,
            c * omega * sh + v0 * ch,
            omega * omega * (c * ch) + omega * v0 * sh)
