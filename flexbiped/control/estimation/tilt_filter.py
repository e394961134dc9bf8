"""Kalman filter of one tilt angle from a gyro, the rigid kinematics and absolute references.

The ankle deflection Δθ (pitch; the body roll the same way) is what the rigid encoder
kinematics cannot see: the pelvis angle is θ_pelvis = θ_rigid + Δθ, θ_rigid from the encoders
with the support foot flat and the hinge at zero. The gyro measures θ̇_pelvis plus its bias b,
so with u = ω_gyro − θ̇_rigid (both rad/s):

    state x = [Δθ, b]ᵀ,   Δθ_{k+1} = Δθ_k + dt (u_k − b_k) − dt n_g,   b_{k+1} = b_k + n_b
    Q = diag(σ_g² dt, σ_b² dt)          σ_g: gyro noise density [rad/s/√Hz] (ARW),
                                         σ_b: bias walk [rad/s/√s]   (``params.sensors.ImuParams``)

(F = [[1, −dt], [0, 1]]). Absolute references update it as z = Δθ + v, v ~ N(0, R):
the lasers' eq. (3) deflection (R from the laser resolution and noise over the lever l,
e.g. (50 µm/√12 / 0.4 m)² ≈ (3.6e-5 rad)²), or the accelerometer's tilt minus θ_rigid (R
large: walking accelerations of ~1 m/s² tilt the measured gravity by ~0.1 rad, so it only
bounds the slow drift). Without a gyro (``u`` None) it is a random-walk filter of Δθ on the
absolute references alone. Every update is scalar: a handful of float operations per period.
"""

from __future__ import annotations

import math


class TiltFilter:
    """Δθ [rad], its rate [rad/s] and the gyro bias [rad/s] of one axis.

    Args:
        dt: period [s]. gyro_density: σ_g [rad/s/√Hz]. bias_walk: σ_b [rad/s/√s].
        bias_sigma: initial σ of the bias [rad/s] (the data sheet's zero-rate offset).
        free_walk: process noise of Δθ when no gyro reading is used [rad/√s].
    """

    def __init__(self, dt: float, gyro_density: float, bias_walk: float, bias_sigma: float,
                 free_walk: float = 0.05):
        self.dt = dt
        self.q_theta = gyro_density ** 2 * dt
        self.q_bias = bias_walk ** 2 * dt
        self.q_free = free_walk ** 2 * dt
        self.theta = 0.0
        self.bias = 0.0
        self.rate = 0.0
        # covariance [[p00, p01], [p01, p11]]
        self.p00, self.p01, self.p11 = 1e-4, 0.0, bias_sigma ** 2

    def predict(self, u: float | None) -> None:
        """One period with u = ω_gyro − θ̇_rigid [rad/s], or None (no valid gyro)."""
        dt = self.dt
        if u is None or not math.isfinite(u):
            self.rate = 0.0
            self.p00 += self.q_free
            self.p11 += self.q_bias
            return
        self.rate = u - self.bias
        self.theta += dt * self.rate
        p00, p01, p11 = self.p00, self.p01, self.p11
        # P ← F P Fᵀ + Q
        self.p00 = p00 - 2 * dt * p01 + dt * dt * p11 + self.q_theta
        self.p01 = p01 - dt * p11
        self.p11 = p11 + self.q_bias

    def update(self, z: float, r: float) -> None:
        """An absolute reading z = Δθ + v [rad], var(v) = r [rad²]."""
        s = self.p00 + r
        k0, k1 = self.p00 / s, self.p01 / s
        e = z - self.theta
        self.theta += k0 * e
        self.bias += k1 * e
        p00, p01, p11 = self.p00, self.p01, self.p11
        self.p00 = (1 - k0) * p00
        self.p01 = (1 - k0) * p01
        self.p11 = p11 - k1 * p01

    @property
    def sigma(self) -> float:
        """σ of Δθ [rad] (the filter's own claim)."""
        return math.sqrt(max(self.p00, 0.0))
