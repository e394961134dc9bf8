"""The encoders-only rung: Δx_g predicted by the belief's pendulum plant from the motor side.

When neither laser nor gyro can be trusted, nothing measures the deflection. The belief's
two-mass plant (Fig. 4 with gravity, ``control.feedforward``), driven by what the encoders
and the controller know of the motor side, still predicts it. With Δ = x_l − x_m (the load
ahead of the encoder COG) and x_m the encoder COG relative to the support hinge [m]:

    single support:  Δ̈ = −(K_g/M) Δ − (D_g/M) Δ̇ + (g/ℓ) x_m − ẍ_m
    double support:  Δ̈ = −(K_2/M) Δ − (2 D_g/M) Δ̇ − ẍ_m,   K_2 = (2 k_θ − M g ℓ)/ℓ²

(two hinges in parallel; the weight rests on the two feet, so no gravity moment drives Δ),
with ẍ_m the COG acceleration the controller commanded last period (eq. 18's input: the
joint DOBs make the motor side an acceleration source). Semi-implicit Euler at the control
period. While a better rung runs, :meth:`follow` keeps the state on the fused estimate, so
the prediction starts from the last trusted Δ, Δ̇ and only the model error accumulates
(the belief's ω_n = √(K_g/M) = 6.3 rad/s, ζ = 0.08: an initial error rings down in ~2 s).
It serves a safe stop (one step and a double support, ≈ 2 s), not walking on.
"""

from __future__ import annotations

import math


class PendulumPrediction:
    """Δx_g [m] and its rate [m/s] from the belief's plant (module note).

    Args:
        dt: period [s]. belief: ``BeliefParams`` (M_g, K_g, D_g, ℓ, g, k_θ).
    """

    def __init__(self, dt: float, belief):
        self.dt = dt
        M, ell, g = belief.mass, belief.pendulum_length, belief.gravity
        self._w1 = belief.stiffness / M
        self._c1 = belief.damping / M
        self._w2 = max(2.0 * belief.k_theta - M * g * ell, 0.0) / (ell * ell) / M
        self._c2 = 2.0 * belief.damping / M
        self._g_ell = g / ell
        self.dx = 0.0
        self.rate = 0.0

    def follow(self, dx: float, rate: float) -> None:
        """Take the state of a trusted estimate [m], [m/s]."""
        if math.isfinite(dx) and math.isfinite(rate):
            self.dx, self.rate = dx, rate

    def predict(self, x_m: float, a_m: float, double: bool) -> float:
        """One period: encoder COG x_m [m] (support frame), commanded ẍ_m [m/s²]; Δ [m]."""
        if double:
            acc = -self._w2 * self.dx - self._c2 * self.rate - a_m
        else:
            acc = -self._w1 * self.dx - self._c1 * self.rate + self._g_ell * x_m - a_m
        self.rate += self.dt * acc
        self.dx += self.dt * self.rate
        return self.dx
