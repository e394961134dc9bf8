"""Feed-forward through the flexible ankle: the inverse of the pendulum plant.

The load (true COG, relative to the support hinge) obeys, with the motor side x_m ideal,

    M ẍ_l = K_g (x_m − x_l) + (M g/ℓ) x_m                 (D_g = 0)

(the gravity-aware plant of ``control.resonance_ratio``). For the true COG to follow a
desired trajectory x_d(t) the motor side must follow

    x_m = (M ẍ_d + K_g x_d) / (K_g + M g/ℓ),

with ẋ_m, ẍ_m from the derivatives of x_d up to the fourth, and the spring then carries the
expected deflection Δx_d = x_d − x_m. The COG law (22) is then fed x_m, ẋ_m, ẍ_m and the
reaction-force term acts on the deviation of the measured deflection from Δx_d, so that the
closed loop has zero error when the model holds. The LIPM pattern of single support has its
ZMP on the ankle, so Δx_d is only ~3.5 % of x_d there; the feed-forward matters because the
soft gravity-aware gains have a closed-loop DC gain of ≈ 3.4 from x_cmd to the true COG on the
pendulum plant (k_gp / (k_gp − K_r M g/ℓ) · (1 + M g/(ℓ K_g))).
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class PendulumInverse:
    """x_m and its derivatives from x_d and its derivatives (eq. above).

    Args:
        M: M_g [kg]. K: K_g [N/m]. ell: ℓ [m]. g: gravity [m/s²].
    """

    M: float
    K: float
    ell: float
    g: float

    def motor_side(self, x: float, v: float, a: float, j: float, s: float
                   ) -> tuple[float, float, float]:
        """(x_m, ẋ_m, ẍ_m) for x_d = x, ẋ_d = v, ẍ_d = a, x_d⁽³⁾ = j, x_d⁽⁴⁾ = s."""
        den = self.K + self.M * self.g / self.ell
        return ((self.M * a + self.K * x) / den, (self.M * j + self.K * v) / den,
                (self.M * s + self.K * a) / den)
