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

**On a pitched support sole** (``pitch`` θ, the sole's pitch to gravity, toe up +; issue 16's
ramps) the frame's −z is not gravity: gravity is g (−sin θ, −cos θ) in the sole frame, and
the toppling force about the hinge acts on the load's *horizontal* offset from it,
cos θ (x_m − ℓ tan θ) (zero on the gravity line through the hinge, x = ℓ tan θ):

    M ẍ_l = K_g (x_m − x_l) + (M g cos θ/ℓ) x_m − M g sin θ,
    x_m = (M ẍ_d + K_g x_d + M g sin θ) / (K_g + M g cos θ/ℓ).

With θ = 0 this is the level form above, bit for bit. Why it matters: on the +5° ramp the
COG reference leans z_g tan θ ≈ 38 mm forward along the sole (``TerrainSwing.cog_lean``:
over the ankle along gravity), where the spring carries no torque; the level form reads that
lean as a toppling offset, commands the motor side at x_d/1.4 (≈ 11 mm behind) and expects an
11 mm forward deflection that never comes — the reaction-force term then pulls the motor side
back by the difference too (``control.terrain_walk``, measured there).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field


@dataclass(frozen=True)
class PendulumInverse:
    """x_m and its derivatives from x_d and its derivatives (eq. above).

    Args:
        M: M_g [kg]. K: K_g [N/m]. ell: ℓ [m]. g: gravity [m/s²].
        pitch: the support sole's pitch to gravity [rad] (+: toe up; 0: level ground, the
            paper's case). The controller's estimate, never the world's.
    """

    M: float
    K: float
    ell: float
    g: float
    pitch: float = 0.0
    _den: float = field(init=False, repr=False, compare=False)
    _bias: float = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        # K + M g cos θ/ℓ and M g sin θ (cos 0 = 1, sin 0 = 0 exactly: the level form)
        object.__setattr__(self, "_den",
                           self.K + self.M * self.g * math.cos(self.pitch) / self.ell)
        object.__setattr__(self, "_bias", self.M * self.g * math.sin(self.pitch))

    def motor_side(self, x: float, v: float, a: float, j: float, s: float
                   ) -> tuple[float, float, float]:
        """(x_m, ẋ_m, ẍ_m) [m, m/s, m/s²] for x_d = x, ẋ_d = v, ẍ_d = a, x_d⁽³⁾ = j,
        x_d⁽⁴⁾ = s (support-sole frame, relative to the hinge's foot point)."""
        den = self._den
        return ((self.M * a + self.K * x + self._bias) / den, (self.M * j + self.K * v) / den,
                (self.M * s + self.K * a) / den)
